/*
 * Compile-time checks of the ABI's layout, shared by the C11 and the C++17 check so that both
 * languages are proven to see the same structs.
 *
 * - Every growable struct has `uint32_t struct_size` as its first member (offset 0).
 * - Within ABI major 3 no field may move: the offsets below are those of ABI 3.0 on LP64
 *   (x86_64, aarch64 Linux), where a field's offset can only change by breaking the ABI. They
 *   are the frozen 3.0 layout: a 3.x minor may only append.
 * - The sizes are exactly those of ABI 3.0, except what 3.1 appended (mra_planner_output's
 *   add_solution_bounded) and 3.2 (mra_render_request's label); a new minor may append fields,
 *   so they are checked only while the headers say 3.0 to 3.2. The vtables are frozen for the
 *   major.
 * - The numeric values of status codes, kinds, node kinds, log levels and flags are part of the
 *   ABI too.
 */
#ifndef MRA_TESTS_ABI_LAYOUT_H
#define MRA_TESTS_ABI_LAYOUT_H

#include <mra/abi/ext/continuous_space.h>
#include <mra/abi/ext/grid_occupancy.h>
#include <mra/abi/ext/projection.h>
#include <mra/abi/ext/render_png.h>
#include <mra/abi/planner.h>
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
MRA_CHECK_OFFSET(mra_config_node, struct_size, 0);
MRA_CHECK_OFFSET(mra_config, struct_size, 0);
MRA_CHECK_OFFSET(mra_error, struct_size, 0);
MRA_CHECK_OFFSET(mra_host, struct_size, 0);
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
MRA_CHECK_OFFSET(mra_param_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_plugin_descriptor, struct_size, 0);
MRA_CHECK_OFFSET(mra_queue_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_search_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_planner_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_termination, struct_size, 0);
MRA_CHECK_OFFSET(mra_planner_output, struct_size, 0);
MRA_CHECK_OFFSET(mra_planner, struct_size, 0);
MRA_CHECK_OFFSET(mra_planner_factory, struct_size, 0);
MRA_CHECK_OFFSET(mra_host_schedulers, struct_size, 0);

/* ---- fixed-width scalars -------------------------------------------------------------------- */
MRA_CHECK(sizeof(mra_status) == 4, "mra_status is int32_t");
MRA_CHECK(MRA_MEMBER_SIZE(mra_plugin_entry, struct_size) == 4, "struct_size is uint32_t");
MRA_CHECK(MRA_MEMBER_SIZE(mra_queue_stats, size) == 8, "queue size is uint64_t");
MRA_CHECK(MRA_MEMBER_SIZE(mra_host, memory_budget_bytes) == 8, "the budget is uint64_t");

/* ---- constants ------------------------------------------------------------------------------ */
MRA_CHECK(MRA_ABI_VERSION_MAJOR == 3, "these layout checks describe ABI major 3");
MRA_CHECK(MRA_OK == 0, "status value");
MRA_CHECK(MRA_ERROR_INVALID_ARGUMENT == 1, "status value");
MRA_CHECK(MRA_ERROR_NOT_FOUND == 2, "status value");
MRA_CHECK(MRA_ERROR_IO == 3, "status value");
MRA_CHECK(MRA_ERROR_BUFFER_TOO_SMALL == 4, "status value");
MRA_CHECK(MRA_ERROR_UNSUPPORTED == 5, "status value");
MRA_CHECK(MRA_ERROR_INTERNAL == 6, "status value");
MRA_CHECK(MRA_ERROR_CANCELLED == 7, "status value");
MRA_CHECK(MRA_ERROR_OUT_OF_MEMORY == 8, "status value");
MRA_CHECK(MRA_CONFIG_NULL == 0u && MRA_CONFIG_SCALAR == 1u && MRA_CONFIG_SEQUENCE == 2u &&
              MRA_CONFIG_MAPPING == 3u,
          "node kind values");
MRA_CHECK(MRA_LOG_ERROR == 0 && MRA_LOG_WARNING == 1 && MRA_LOG_INFO == 2 && MRA_LOG_DEBUG == 3,
          "log level values");
MRA_CHECK(MRA_PARAM_NUMBER == 1u && MRA_PARAM_INTEGER == 2u && MRA_PARAM_BOOLEAN == 3u &&
              MRA_PARAM_STRING == 4u && MRA_PARAM_LIST == 5u && MRA_PARAM_TREE == 6u,
          "param kind values");
MRA_CHECK(MRA_PARAM_FLAG_SWEEP == 1u, "param flag value");
MRA_CHECK(MRA_PATH_STATES == 1u && MRA_PATH_POINTS == 2u, "path kind values");
MRA_CHECK(MRA_SOLVE_SOLVED == 1u && MRA_SOLVE_NO_PATH == 2u && MRA_SOLVE_TIMEOUT == 3u &&
              MRA_SOLVE_EXPANSION_LIMIT == 4u && MRA_SOLVE_STOPPED == 5u,
          "solve outcome values");
MRA_CHECK(MRA_STATE_FLAG_GOAL == 1u, "flag value");
MRA_CHECK(MRA_MAX_RESOLUTIONS == 32u, "space masks are 32-bit");
MRA_CHECK(MRA_MAX_HEURISTICS == 16u, "heuristic limit");

/* ---- field offsets of ABI 3.0 on LP64 ------------------------------------------------------ */
#if defined(__LP64__) || defined(_LP64)
MRA_CHECK(sizeof(void*) == 8 && sizeof(size_t) == 8, "LP64");

MRA_CHECK_OFFSET(mra_config_node, kind, 4);
MRA_CHECK_OFFSET(mra_config_node, scalar, 8);
MRA_CHECK_OFFSET(mra_config_node, key, 16);
MRA_CHECK_OFFSET(mra_config_node, child_count, 24);
MRA_CHECK_OFFSET(mra_config_node, children, 32);
MRA_CHECK_OFFSET(mra_config_node, file, 40);
MRA_CHECK_OFFSET(mra_config_node, line, 48);
MRA_CHECK_OFFSET(mra_config_node, column, 52);

MRA_CHECK_OFFSET(mra_config, root, 8);
MRA_CHECK_OFFSET(mra_config, base_dir, 16);

MRA_CHECK_OFFSET(mra_message_buffer, data, 0);
MRA_CHECK_OFFSET(mra_message_buffer, capacity, 8);

MRA_CHECK_OFFSET(mra_error, message, 8);
MRA_CHECK_OFFSET(mra_error, node, 24);

MRA_CHECK_OFFSET(mra_host, host_data, 8);
MRA_CHECK_OFFSET(mra_host, name, 16);
MRA_CHECK_OFFSET(mra_host, version, 24);
MRA_CHECK_OFFSET(mra_host, memory_budget_bytes, 32);
MRA_CHECK_OFFSET(mra_host, log, 40);
MRA_CHECK_OFFSET(mra_host, should_stop, 48);
MRA_CHECK_OFFSET(mra_host, trial_seed, 56);
MRA_CHECK_OFFSET(mra_host, get_extension, 64);

MRA_CHECK_OFFSET(mra_domain_info, state_words, 4);
MRA_CHECK_OFFSET(mra_domain_info, resolution_count, 8);
MRA_CHECK_OFFSET(mra_domain_info, max_successors, 12);
MRA_CHECK_OFFSET(mra_domain_info, resolution_names, 16);
MRA_CHECK_OFFSET(mra_domain_info, heuristic_count, 24);
MRA_CHECK_OFFSET(mra_domain_info, heuristic_names, 32);

MRA_CHECK_OFFSET(mra_successor_batch, capacity, 4);
MRA_CHECK_OFFSET(mra_successor_batch, count, 8);
MRA_CHECK_OFFSET(mra_successor_batch, heuristic_count, 12);
MRA_CHECK_OFFSET(mra_successor_batch, states, 16);
MRA_CHECK_OFFSET(mra_successor_batch, costs, 24);
MRA_CHECK_OFFSET(mra_successor_batch, heuristics, 32);
MRA_CHECK_OFFSET(mra_successor_batch, space_masks, 40);
MRA_CHECK_OFFSET(mra_successor_batch, flags, 48);

MRA_CHECK_OFFSET(mra_problem, start, 8);
MRA_CHECK_OFFSET(mra_problem, reference_cost, 16);
MRA_CHECK_OFFSET(mra_problem, goal_text, 24);

MRA_CHECK_OFFSET(mra_domain, plugin_data, 8);
MRA_CHECK_OFFSET(mra_domain, get_info, 16);
MRA_CHECK_OFFSET(mra_domain, load_problems, 24);
MRA_CHECK_OFFSET(mra_domain, problem_get, 32);
MRA_CHECK_OFFSET(mra_domain, set_problem, 40);
MRA_CHECK_OFFSET(mra_domain, expand, 48);
MRA_CHECK_OFFSET(mra_domain, evaluate, 56);
MRA_CHECK_OFFSET(mra_domain, state_to_text, 64);
MRA_CHECK_OFFSET(mra_domain, get_extension, 72);
MRA_CHECK_OFFSET(mra_domain, last_error, 80);
MRA_CHECK_OFFSET(mra_domain, destroy, 88);

MRA_CHECK_OFFSET(mra_domain_factory, count, 8);
MRA_CHECK_OFFSET(mra_domain_factory, get_descriptor, 16);
MRA_CHECK_OFFSET(mra_domain_factory, create, 24);

MRA_CHECK_OFFSET(mra_param_info, kind, 4);
MRA_CHECK_OFFSET(mra_param_info, flags, 8);
MRA_CHECK_OFFSET(mra_param_info, reserved, 12);
MRA_CHECK_OFFSET(mra_param_info, key, 16);
MRA_CHECK_OFFSET(mra_param_info, default_value, 24);
MRA_CHECK_OFFSET(mra_param_info, description, 32);

MRA_CHECK_OFFSET(mra_plugin_descriptor, id, 8);
MRA_CHECK_OFFSET(mra_plugin_descriptor, name, 16);
MRA_CHECK_OFFSET(mra_plugin_descriptor, version, 24);
MRA_CHECK_OFFSET(mra_plugin_descriptor, description, 32);
MRA_CHECK_OFFSET(mra_plugin_descriptor, param_count, 40);
MRA_CHECK_OFFSET(mra_plugin_descriptor, params, 48);

MRA_CHECK_OFFSET(mra_render_request, path, 8);
MRA_CHECK_OFFSET(mra_render_request, expanded_states, 16);
MRA_CHECK_OFFSET(mra_render_request, expanded_queue, 24);
MRA_CHECK_OFFSET(mra_render_request, expanded_count, 32);
MRA_CHECK_OFFSET(mra_render_request, queue_count, 36);
MRA_CHECK_OFFSET(mra_render_request, path_states, 40);
MRA_CHECK_OFFSET(mra_render_request, path_count, 48);
/* Appended to mra.render_png/1's request (a compatible change of the extension: a plugin reads
 * them only when struct_size covers them). */
MRA_CHECK_OFFSET(mra_render_request, path_points, 56);
MRA_CHECK_OFFSET(mra_render_request, point_count, 64);
MRA_CHECK_OFFSET(mra_render_request, point_dimension, 68);
#if MRA_ABI_VERSION_MINOR >= 2
MRA_CHECK_OFFSET(mra_render_request, label, 72); /* appended in 3.2 */
#endif

MRA_CHECK_OFFSET(mra_render_png_extension, render, 8);

/* mra.continuous_space/1 and mra.grid_occupancy/1 */
MRA_CHECK_OFFSET(mra_continuous_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_continuous_info, dimension, 4);
MRA_CHECK_OFFSET(mra_continuous_info, lower, 8);
MRA_CHECK_OFFSET(mra_continuous_info, upper, 16);
MRA_CHECK_OFFSET(mra_continuous_info, wraps, 24);
MRA_CHECK_OFFSET(mra_continuous_info, motion_resolution, 32);
MRA_CHECK_OFFSET(mra_continuous_goal, struct_size, 0);
MRA_CHECK_OFFSET(mra_continuous_goal, kind, 4);
MRA_CHECK_OFFSET(mra_continuous_goal, point, 8);
MRA_CHECK_OFFSET(mra_continuous_goal, tolerance, 16);
MRA_CHECK_OFFSET(mra_continuous_space_extension, struct_size, 0);
MRA_CHECK_OFFSET(mra_continuous_space_extension, get_info, 8);
MRA_CHECK_OFFSET(mra_continuous_space_extension, state_to_point, 16);
MRA_CHECK_OFFSET(mra_continuous_space_extension, point_valid, 24);
MRA_CHECK_OFFSET(mra_continuous_space_extension, motion_valid, 32);
MRA_CHECK_OFFSET(mra_continuous_space_extension, motion_cost, 40);
MRA_CHECK_OFFSET(mra_continuous_space_extension, get_goal, 48);
MRA_CHECK_OFFSET(mra_continuous_space_extension, goal_distance, 56);
MRA_CHECK_OFFSET(mra_continuous_space_extension, sample_goal, 64);
MRA_CHECK_OFFSET(mra_grid_occupancy_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_grid_occupancy_info, width, 4);
MRA_CHECK_OFFSET(mra_grid_occupancy_info, height, 8);
MRA_CHECK_OFFSET(mra_grid_occupancy_extension, struct_size, 0);
MRA_CHECK_OFFSET(mra_grid_occupancy_extension, get_info, 8);
MRA_CHECK_OFFSET(mra_grid_occupancy_extension, read_row, 16);
MRA_CHECK_OFFSET(mra_grid_occupancy_extension, state_to_cell, 24);

/* mra.projection/1 */
MRA_CHECK_OFFSET(mra_projection_info, struct_size, 0);
MRA_CHECK_OFFSET(mra_projection_info, low_words, 4);
MRA_CHECK_OFFSET(mra_projection_info, max_low_successors, 8);
MRA_CHECK_OFFSET(mra_projection_info, max_lifted, 12);
MRA_CHECK_OFFSET(mra_projection_extension, struct_size, 0);
MRA_CHECK_OFFSET(mra_projection_extension, get_info, 8);
MRA_CHECK_OFFSET(mra_projection_extension, project, 16);
MRA_CHECK_OFFSET(mra_projection_extension, lift, 24);
MRA_CHECK_OFFSET(mra_projection_extension, expand_low, 32);
MRA_CHECK_OFFSET(mra_projection_extension, low_heuristic, 40);
MRA_CHECK_OFFSET(mra_projection_extension, low_distance, 48);
MRA_CHECK_OFFSET(mra_projection_extension, goal_projection, 56);

MRA_CHECK_OFFSET(mra_queue_stats, resolution, 4);
MRA_CHECK_OFFSET(mra_queue_stats, size, 8);
MRA_CHECK_OFFSET(mra_queue_stats, expansions, 16);
MRA_CHECK_OFFSET(mra_queue_stats, min_key, 24);
MRA_CHECK_OFFSET(mra_queue_stats, min_h, 32);
MRA_CHECK_OFFSET(mra_queue_stats, heuristic, 40);
MRA_CHECK_OFFSET(mra_queue_stats, reserved, 44);
MRA_CHECK_OFFSET(mra_queue_stats, anchor_bound, 48);

MRA_CHECK_OFFSET(mra_scheduler, plugin_data, 8);
MRA_CHECK_OFFSET(mra_scheduler, reset, 16);
MRA_CHECK_OFFSET(mra_scheduler, choose, 24);
MRA_CHECK_OFFSET(mra_scheduler, feedback, 32);
MRA_CHECK_OFFSET(mra_scheduler, last_error, 40);
MRA_CHECK_OFFSET(mra_scheduler, destroy, 48);

MRA_CHECK_OFFSET(mra_scheduler_factory, count, 8);
MRA_CHECK_OFFSET(mra_scheduler_factory, get_descriptor, 16);
MRA_CHECK_OFFSET(mra_scheduler_factory, create, 24);

MRA_CHECK_OFFSET(mra_queue_info, resolution, 4);
MRA_CHECK_OFFSET(mra_queue_info, heuristic, 8);
MRA_CHECK_OFFSET(mra_queue_info, reserved, 12);
MRA_CHECK_OFFSET(mra_queue_info, weight, 16);
MRA_CHECK_OFFSET(mra_queue_info, resolution_name, 24);
MRA_CHECK_OFFSET(mra_queue_info, heuristic_name, 32);

MRA_CHECK_OFFSET(mra_search_info, queue_count, 4);
MRA_CHECK_OFFSET(mra_search_info, queues, 8);
MRA_CHECK_OFFSET(mra_search_info, w2, 16);
MRA_CHECK_OFFSET(mra_search_info, variant, 24);

MRA_CHECK_OFFSET(mra_planner_info, path_kind, 4);
MRA_CHECK_OFFSET(mra_planner_info, path_resolutions, 8);
MRA_CHECK_OFFSET(mra_planner_info, queue_count, 12);

MRA_CHECK_OFFSET(mra_termination, reserved, 4);
MRA_CHECK_OFFSET(mra_termination, time_limit_seconds, 8);
MRA_CHECK_OFFSET(mra_termination, max_expansions, 16);

MRA_CHECK_OFFSET(mra_planner_output, host_data, 8);
MRA_CHECK_OFFSET(mra_planner_output, record_expansions, 16);
MRA_CHECK_OFFSET(mra_planner_output, outcome, 20);
MRA_CHECK_OFFSET(mra_planner_output, generated, 24);
MRA_CHECK_OFFSET(mra_planner_output, memory_bytes, 32);
MRA_CHECK_OFFSET(mra_planner_output, iterations, 40);
MRA_CHECK_OFFSET(mra_planner_output, reserved, 44);
MRA_CHECK_OFFSET(mra_planner_output, setup_seconds, 48);
MRA_CHECK_OFFSET(mra_planner_output, search_seconds, 56);
MRA_CHECK_OFFSET(mra_planner_output, post_seconds, 64);
MRA_CHECK_OFFSET(mra_planner_output, set_path, 72);
MRA_CHECK_OFFSET(mra_planner_output, set_points, 80);
MRA_CHECK_OFFSET(mra_planner_output, set_expansions, 88);
MRA_CHECK_OFFSET(mra_planner_output, add_stat, 96);
MRA_CHECK_OFFSET(mra_planner_output, add_solution, 104);
MRA_CHECK_OFFSET(mra_planner_output, record_expansion, 112);
#if MRA_ABI_VERSION_MINOR >= 1
MRA_CHECK_OFFSET(mra_planner_output, add_solution_bounded, 120); /* appended in 3.1 */
#endif

MRA_CHECK_OFFSET(mra_planner, plugin_data, 8);
MRA_CHECK_OFFSET(mra_planner, get_info, 16);
MRA_CHECK_OFFSET(mra_planner, solve, 24);
MRA_CHECK_OFFSET(mra_planner, last_error, 32);
MRA_CHECK_OFFSET(mra_planner, destroy, 40);

MRA_CHECK_OFFSET(mra_planner_factory, count, 8);
MRA_CHECK_OFFSET(mra_planner_factory, get_descriptor, 16);
MRA_CHECK_OFFSET(mra_planner_factory, create, 24);

MRA_CHECK_OFFSET(mra_host_schedulers, create, 8);

MRA_CHECK_OFFSET(mra_plugin_entry, abi_major, 4);
MRA_CHECK_OFFSET(mra_plugin_entry, abi_minor, 8);
MRA_CHECK_OFFSET(mra_plugin_entry, min_host_minor, 12);
MRA_CHECK_OFFSET(mra_plugin_entry, init, 16);
MRA_CHECK_OFFSET(mra_plugin_entry, deinit, 24);
MRA_CHECK_OFFSET(mra_plugin_entry, get_factory, 32);

/* The vtables are frozen for major 3; the other structs grow only with a new minor. */
MRA_CHECK(sizeof(mra_domain) == 96, "mra_domain is frozen for ABI major 3");
MRA_CHECK(sizeof(mra_scheduler) == 56, "mra_scheduler is frozen for ABI major 3");
MRA_CHECK(sizeof(mra_planner) == 48, "mra_planner is frozen for ABI major 3");
#if MRA_ABI_VERSION_MINOR <= 2
MRA_CHECK(sizeof(mra_config_node) == 56, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_config) == 24, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_message_buffer) == 16, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_error) == 32, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_host) == 72, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_param_info) == 40, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_plugin_descriptor) == 56, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_domain_info) == 40, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_successor_batch) == 56, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_problem) == 40, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_domain_factory) == 32, "ABI 3.0 size");
#if MRA_ABI_VERSION_MINOR <= 1
MRA_CHECK(sizeof(mra_render_request) == 72, "mra.render_png/1 with the continuous path");
#else
MRA_CHECK(sizeof(mra_render_request) == 80, "ABI 3.2 size: label appended");
#endif
MRA_CHECK(sizeof(mra_render_png_extension) == 16, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_queue_stats) == 56, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_queue_info) == 40, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_search_info) == 32, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_scheduler_factory) == 32, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_planner_info) == 16, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_termination) == 24, "ABI 3.0 size");
#if MRA_ABI_VERSION_MINOR == 0
MRA_CHECK(sizeof(mra_planner_output) == 120, "ABI 3.0 size");
#else
MRA_CHECK(sizeof(mra_planner_output) == 128, "ABI 3.1 size: add_solution_bounded appended");
#endif
MRA_CHECK(sizeof(mra_planner_factory) == 32, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_host_schedulers) == 16, "ABI 3.0 size");
MRA_CHECK(sizeof(mra_plugin_entry) == 40, "ABI 3.0 size");
#endif
#endif /* LP64 */

#endif /* MRA_TESTS_ABI_LAYOUT_H */
