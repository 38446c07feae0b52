/*
 * Compile-time checks of the ABI's layout, shared by the C11 and the C++17 check so that both
 * languages are proven to see the same structs.
 *
 * - Every growable struct has `uint32_t struct_size` as its first member (offset 0).
 * - Within ABI major 1 no field may move: the offsets below are those of ABI 1.0 on LP64
 *   (x86_64, aarch64 Linux), where a field's offset can only change by breaking the ABI.
 * - The sizes are exactly those of ABI 1.0; a new minor may append fields, so they are checked
 *   only while the headers say 1.0.
 * - The numeric values of status codes, kinds and flags are part of the ABI too.
 */
#ifndef MRA_TESTS_ABI_LAYOUT_H
#define MRA_TESTS_ABI_LAYOUT_H

#include <mra/abi/plugin.h>

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
#define MRA_CHECK(cond, msg) static_assert(cond, msg)
#define MRA_MEMBER_SIZE(type, field) sizeof(type::field)
#else
#define MRA_CHECK(cond, msg) _Static_assert(cond, msg)
#define MRA_MEMBER_SIZE(type, field) sizeof(((type*)0)->field)
#endif

#define MRA_CHECK_OFFSET(type, field, offset) \
  MRA_CHECK(offsetof(type, field) == (offset), #type "." #field " moved")

/* ---- struct_size first in every growable struct ------------------------------------------ */
MRA_CHECK_OFFSET(mra_config, struct_size, 0);
MRA_CHECK_OFFSET(mra_domain_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_successor_batch, struct_size, 0);
MRA_CHECK_OFFSET(mra_problem, struct_size, 0);
MRA_CHECK_OFFSET(mra_domain, struct_size, 0);
MRA_CHECK_OFFSET(mra_domain_factory, struct_size, 0);
MRA_CHECK_OFFSET(mra_render_request, struct_size, 0);
MRA_CHECK_OFFSET(mra_render_png_extension, struct_size, 0);
MRA_CHECK_OFFSET(mra_queue_stats, struct_size, 0);
MRA_CHECK_OFFSET(mra_scheduler, struct_size, 0);
MRA_CHECK_OFFSET(mra_scheduler_factory, struct_size, 0);
MRA_CHECK_OFFSET(mra_plugin_entry, struct_size, 0);

/* ---- fixed-width scalars -------------------------------------------------------------------- */
MRA_CHECK(sizeof(mra_status) == 4, "mra_status is int32_t");
MRA_CHECK(MRA_MEMBER_SIZE(mra_plugin_entry, struct_size) == 4, "struct_size is uint32_t");
MRA_CHECK(MRA_MEMBER_SIZE(mra_queue_stats, size) == 8, "queue size is uint64_t");

/* ---- constants ------------------------------------------------------------------------------ */
MRA_CHECK(MRA_ABI_VERSION_MAJOR == 1, "these layout checks describe ABI major 1");
MRA_CHECK(MRA_OK == 0, "status value");
MRA_CHECK(MRA_ERROR_INVALID_ARGUMENT == 1, "status value");
MRA_CHECK(MRA_ERROR_NOT_FOUND == 2, "status value");
MRA_CHECK(MRA_ERROR_IO == 3, "status value");
MRA_CHECK(MRA_ERROR_BUFFER_TOO_SMALL == 4, "status value");
MRA_CHECK(MRA_ERROR_UNSUPPORTED == 5, "status value");
MRA_CHECK(MRA_ERROR_INTERNAL == 6, "status value");
MRA_CHECK(MRA_PLUGIN_KIND_DOMAIN == 1u, "kind value");
MRA_CHECK(MRA_PLUGIN_KIND_SCHEDULER == 2u, "kind value");
MRA_CHECK(MRA_STATE_FLAG_GOAL == 1u, "flag value");
MRA_CHECK(MRA_MAX_RESOLUTIONS == 32u, "space masks are 32-bit");

/* ---- field offsets of ABI 1.0 on LP64 ------------------------------------------------------ */
#if defined(__LP64__) || defined(_LP64)
MRA_CHECK(sizeof(void*) == 8 && sizeof(size_t) == 8, "LP64");

MRA_CHECK_OFFSET(mra_config_entry, key, 0);
MRA_CHECK_OFFSET(mra_config_entry, value, 8);

MRA_CHECK_OFFSET(mra_config, count, 4);
MRA_CHECK_OFFSET(mra_config, entries, 8);
MRA_CHECK_OFFSET(mra_config, base_dir, 16);

MRA_CHECK_OFFSET(mra_message_buffer, data, 0);
MRA_CHECK_OFFSET(mra_message_buffer, capacity, 8);

MRA_CHECK_OFFSET(mra_domain_info, state_words, 4);
MRA_CHECK_OFFSET(mra_domain_info, resolution_count, 8);
MRA_CHECK_OFFSET(mra_domain_info, max_successors, 12);
MRA_CHECK_OFFSET(mra_domain_info, resolution_names, 16);

MRA_CHECK_OFFSET(mra_successor_batch, capacity, 4);
MRA_CHECK_OFFSET(mra_successor_batch, count, 8);
MRA_CHECK_OFFSET(mra_successor_batch, states, 16);
MRA_CHECK_OFFSET(mra_successor_batch, costs, 24);
MRA_CHECK_OFFSET(mra_successor_batch, heuristics, 32);
MRA_CHECK_OFFSET(mra_successor_batch, space_masks, 40);
MRA_CHECK_OFFSET(mra_successor_batch, flags, 48);

MRA_CHECK_OFFSET(mra_problem, start, 8);
MRA_CHECK_OFFSET(mra_problem, goal, 16);
MRA_CHECK_OFFSET(mra_problem, reference_cost, 24);

MRA_CHECK_OFFSET(mra_domain, plugin_data, 8);
MRA_CHECK_OFFSET(mra_domain, get_info, 16);
MRA_CHECK_OFFSET(mra_domain, load_problems, 24);
MRA_CHECK_OFFSET(mra_domain, problem_get, 32);
MRA_CHECK_OFFSET(mra_domain, set_problem, 40);
MRA_CHECK_OFFSET(mra_domain, expand, 48);
MRA_CHECK_OFFSET(mra_domain, evaluate, 56);
MRA_CHECK_OFFSET(mra_domain, state_to_text, 64);
MRA_CHECK_OFFSET(mra_domain, get_extension, 72);
MRA_CHECK_OFFSET(mra_domain, destroy, 80);

MRA_CHECK_OFFSET(mra_domain_factory, create, 8);

MRA_CHECK_OFFSET(mra_render_request, path, 8);
MRA_CHECK_OFFSET(mra_render_request, expanded_states, 16);
MRA_CHECK_OFFSET(mra_render_request, expanded_queue, 24);
MRA_CHECK_OFFSET(mra_render_request, expanded_count, 32);
MRA_CHECK_OFFSET(mra_render_request, queue_count, 36);
MRA_CHECK_OFFSET(mra_render_request, path_states, 40);
MRA_CHECK_OFFSET(mra_render_request, path_count, 48);

MRA_CHECK_OFFSET(mra_render_png_extension, render, 8);

MRA_CHECK_OFFSET(mra_queue_stats, resolution, 4);
MRA_CHECK_OFFSET(mra_queue_stats, size, 8);
MRA_CHECK_OFFSET(mra_queue_stats, expansions, 16);
MRA_CHECK_OFFSET(mra_queue_stats, min_key, 24);
MRA_CHECK_OFFSET(mra_queue_stats, min_h, 32);

MRA_CHECK_OFFSET(mra_scheduler, plugin_data, 8);
MRA_CHECK_OFFSET(mra_scheduler, reset, 16);
MRA_CHECK_OFFSET(mra_scheduler, choose, 24);
MRA_CHECK_OFFSET(mra_scheduler, feedback, 32);
MRA_CHECK_OFFSET(mra_scheduler, destroy, 40);

MRA_CHECK_OFFSET(mra_scheduler_factory, create, 8);

MRA_CHECK_OFFSET(mra_plugin_entry, abi_major, 4);
MRA_CHECK_OFFSET(mra_plugin_entry, abi_minor, 8);
MRA_CHECK_OFFSET(mra_plugin_entry, kind, 12);
MRA_CHECK_OFFSET(mra_plugin_entry, id, 16);
MRA_CHECK_OFFSET(mra_plugin_entry, version, 24);
MRA_CHECK_OFFSET(mra_plugin_entry, description, 32);
MRA_CHECK_OFFSET(mra_plugin_entry, get_factory, 40);

/* The vtables are frozen for major 1; the other structs grow only with a new minor. */
MRA_CHECK(sizeof(mra_domain) == 88, "mra_domain is frozen for ABI major 1");
MRA_CHECK(sizeof(mra_scheduler) == 48, "mra_scheduler is frozen for ABI major 1");
#if MRA_ABI_VERSION_MINOR == 0
MRA_CHECK(sizeof(mra_config_entry) == 16, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_config) == 24, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_message_buffer) == 16, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_domain_info) == 24, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_successor_batch) == 56, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_problem) == 32, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_domain_factory) == 16, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_render_request) == 56, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_render_png_extension) == 16, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_queue_stats) == 40, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_scheduler_factory) == 16, "ABI 1.0 size");
MRA_CHECK(sizeof(mra_plugin_entry) == 48, "ABI 1.0 size");
#endif
#endif /* LP64 */

#endif /* MRA_TESTS_ABI_LAYOUT_H */
