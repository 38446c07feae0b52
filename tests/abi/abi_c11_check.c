/*
 * The ABI headers as strict C11 (-std=c11 -Wall -Wextra -pedantic -Werror): every struct is
 * built with designated initialisers naming every field, every function pointer is assigned a
 * function of exactly its type (a signature change is an incompatible-pointer error), field
 * types are pinned with _Generic, and the layout of abi_layout.h is asserted with
 * _Static_assert. The program then drives the vtables once and exits 0 when all is well.
 */
#include <mra/abi/plugin.h>

#include "abi_layout.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int mra_abi_alone_common_c(void);
int mra_abi_alone_domain_c(void);
int mra_abi_alone_scheduler_c(void);
int mra_abi_alone_plugin_c(void);

#if !defined(__STDC_VERSION__) || __STDC_VERSION__ != 201112L
#error "this check must be compiled as C11 (-std=c11)"
#endif

/* _Generic pins the exact type of a field: 1 when `expr` has type `type`. */
#define HAS_TYPE(expr, type) _Generic((expr), type : 1, default : 0)

static int failures = 0;
#define EXPECT(cond)                                                           \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

/* ---- a miniature domain: one state word, one resolution, successor x+1 ------------------- */

static const char* const kNames[] = {"1"};

static mra_status d_get_info(const mra_domain* self, mra_domain_info* info) {
  (void)self;
  info->state_words = 1;
  info->resolution_count = 1;
  info->max_successors = 1;
  info->resolution_names = kNames;
  return MRA_OK;
}
static mra_status d_load_problems(const mra_domain* self, const mra_config* config, uint32_t* count,
                                  mra_message_buffer error) {
  (void)self;
  if (config->count != 0) {
    snprintf(error.data, error.capacity, "unknown key '%s'", config->entries[0].key);
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  *count = 1;
  return MRA_OK;
}
static mra_status d_problem_get(const mra_domain* self, uint32_t index, mra_problem* problem) {
  (void)self;
  if (index != 0) return MRA_ERROR_INVALID_ARGUMENT;
  problem->start[0] = 0;
  problem->goal[0] = 3;
  problem->reference_cost = 3.0;
  return MRA_OK;
}
static mra_status d_set_problem(const mra_domain* self, const int32_t* start, const int32_t* goal,
                                mra_message_buffer error) {
  (void)self;
  (void)error;
  return start[0] <= goal[0] ? MRA_OK : MRA_ERROR_INVALID_ARGUMENT;
}
static mra_status d_expand(const mra_domain* self, const int32_t* state, uint32_t resolution,
                           mra_successor_batch* out) {
  (void)self;
  if (resolution != 0) return MRA_ERROR_INVALID_ARGUMENT;
  if (out->count >= out->capacity) return MRA_ERROR_BUFFER_TOO_SMALL;
  out->states[out->count] = state[0] + 1;
  out->costs[out->count] = 1.0;
  out->heuristics[out->count] = 0.0;
  out->space_masks[out->count] = 1u;
  out->flags[out->count] = MRA_STATE_FLAG_GOAL;
  ++out->count;
  return MRA_OK;
}
static mra_status d_evaluate(const mra_domain* self, const int32_t* states, uint32_t count,
                             double* heuristics, uint32_t* space_masks, uint32_t* flags) {
  uint32_t i;
  (void)self;
  for (i = 0; i < count; ++i) {
    heuristics[i] = (double)states[i];
    space_masks[i] = 1u;
    flags[i] = 0u;
  }
  return MRA_OK;
}
static mra_status d_state_to_text(const mra_domain* self, const int32_t* state,
                                  mra_message_buffer text) {
  (void)self;
  snprintf(text.data, text.capacity, "x=%d", (int)state[0]);
  return MRA_OK;
}
static mra_status d_render(const mra_domain* self, const mra_render_request* request,
                           mra_message_buffer error) {
  (void)self;
  (void)error;
  return request->path ? MRA_OK : MRA_ERROR_IO;
}
static const mra_render_png_extension kRender = {
    .struct_size = sizeof(mra_render_png_extension),
    .render = d_render,
};
static const void* d_get_extension(const mra_domain* self, const char* extension_id) {
  (void)self;
  return strcmp(extension_id, MRA_EXTENSION_RENDER_PNG) == 0 ? &kRender : NULL;
}
static int destroyed = 0;
static void d_destroy(const mra_domain* self) {
  (void)self;
  ++destroyed;
}

static mra_domain the_domain = {
    .struct_size = sizeof(mra_domain),
    .plugin_data = NULL,
    .get_info = d_get_info,
    .load_problems = d_load_problems,
    .problem_get = d_problem_get,
    .set_problem = d_set_problem,
    .expand = d_expand,
    .evaluate = d_evaluate,
    .state_to_text = d_state_to_text,
    .get_extension = d_get_extension,
    .destroy = d_destroy,
};

static mra_status d_create(const mra_config* config, mra_domain** out, mra_message_buffer error) {
  (void)config;
  (void)error;
  *out = &the_domain;
  return MRA_OK;
}
static const mra_domain_factory kDomainFactory = {
    .struct_size = sizeof(mra_domain_factory),
    .create = d_create,
};

/* ---- a miniature scheduler: always the first non-empty queue ----------------------------- */

static mra_status s_reset(const mra_scheduler* self, uint32_t queue_count) {
  (void)self;
  return queue_count > 0 ? MRA_OK : MRA_ERROR_INVALID_ARGUMENT;
}
static mra_status s_choose(const mra_scheduler* self, const mra_queue_stats* stats,
                           uint32_t queue_count, uint32_t* chosen) {
  uint32_t q;
  (void)self;
  for (q = 0; q < queue_count; ++q) {
    if (stats[q].size > 0) {
      *chosen = q;
      return MRA_OK;
    }
  }
  return MRA_ERROR_INTERNAL;
}
static mra_status s_feedback(const mra_scheduler* self, uint32_t queue,
                             const mra_queue_stats* stats, uint32_t queue_count) {
  (void)self;
  (void)stats;
  return queue < queue_count ? MRA_OK : MRA_ERROR_INVALID_ARGUMENT;
}
static void s_destroy(const mra_scheduler* self) { (void)self; }
static mra_scheduler the_scheduler = {
    .struct_size = sizeof(mra_scheduler),
    .plugin_data = NULL,
    .reset = s_reset,
    .choose = s_choose,
    .feedback = s_feedback,
    .destroy = s_destroy,
};
static mra_status s_create(const mra_config* config, uint64_t seed, mra_scheduler** out,
                           mra_message_buffer error) {
  (void)config;
  (void)seed;
  (void)error;
  *out = &the_scheduler;
  return MRA_OK;
}
static const mra_scheduler_factory kSchedulerFactory = {
    .struct_size = sizeof(mra_scheduler_factory),
    .create = s_create,
};

static const void* get_factory(const char* factory_id) {
  if (strcmp(factory_id, MRA_DOMAIN_FACTORY_ID) == 0) return &kDomainFactory;
  if (strcmp(factory_id, MRA_SCHEDULER_FACTORY_ID) == 0) return &kSchedulerFactory;
  return NULL;
}
static const mra_plugin_entry kEntry = {
    .struct_size = sizeof(mra_plugin_entry),
    .abi_major = MRA_ABI_VERSION_MAJOR,
    .abi_minor = MRA_ABI_VERSION_MINOR,
    .kind = MRA_PLUGIN_KIND_DOMAIN,
    .id = "abi_c11_check",
    .version = "0.0.0",
    .description = "C11 compile check",
    .get_factory = get_factory,
};

/* ---- field types ---------------------------------------------------------------------------- */

static void check_types(void) {
  mra_plugin_entry e = kEntry;
  mra_successor_batch b = {0};
  mra_queue_stats q = {0};
  mra_problem p = {0};
  mra_config c = {0};
  mra_message_buffer m = {0};
  mra_render_request r = {0};
  EXPECT(HAS_TYPE(e.struct_size, uint32_t) && HAS_TYPE(e.abi_major, uint32_t) &&
         HAS_TYPE(e.abi_minor, uint32_t) && HAS_TYPE(e.kind, uint32_t) &&
         HAS_TYPE(e.id, const char*));
  EXPECT(HAS_TYPE(b.states, int32_t*) && HAS_TYPE(b.costs, double*) &&
         HAS_TYPE(b.heuristics, double*) && HAS_TYPE(b.space_masks, uint32_t*) &&
         HAS_TYPE(b.flags, uint32_t*));
  EXPECT(HAS_TYPE(q.size, uint64_t) && HAS_TYPE(q.expansions, uint64_t) &&
         HAS_TYPE(q.min_key, double) && HAS_TYPE(q.min_h, double));
  EXPECT(HAS_TYPE(p.start, int32_t*) && HAS_TYPE(p.reference_cost, double));
  EXPECT(HAS_TYPE(c.entries, const mra_config_entry*) && HAS_TYPE(c.base_dir, const char*));
  EXPECT(HAS_TYPE(m.data, char*) && HAS_TYPE(m.capacity, size_t));
  EXPECT(HAS_TYPE(r.expanded_states, const int32_t*) &&
         HAS_TYPE(r.expanded_queue, const uint32_t*));
  EXPECT(HAS_TYPE(e.get_factory, const void* (*)(const char*)));
  EXPECT(sizeof(*b.space_masks) * 8 == MRA_MAX_RESOLUTIONS);
}

/* ---- drive everything once ----------------------------------------------------------------- */

int main(void) {
  char text[64];
  mra_message_buffer buffer = {.data = text, .capacity = sizeof text};
  mra_config_entry entries[1] = {{.key = "kind", .value = "fixed"}};
  mra_config config = {
      .struct_size = sizeof(mra_config), .count = 0, .entries = entries, .base_dir = ""};
  const mra_domain_factory* df;
  const mra_scheduler_factory* sf;
  mra_domain* domain = NULL;
  mra_scheduler* scheduler = NULL;
  mra_domain_info info = {.struct_size = sizeof(mra_domain_info)};
  int32_t start[1], goal[1], succ_states[1];
  double succ_costs[1], succ_h[1], h;
  uint32_t succ_masks[1], succ_flags[1], mask, flags, count = 0, chosen = 99;
  mra_problem problem = {
      .struct_size = sizeof(mra_problem), .start = start, .goal = goal, .reference_cost = -1.0};
  mra_successor_batch batch = {.struct_size = sizeof(mra_successor_batch),
                               .capacity = 1,
                               .count = 0,
                               .states = succ_states,
                               .costs = succ_costs,
                               .heuristics = succ_h,
                               .space_masks = succ_masks,
                               .flags = succ_flags};
  mra_queue_stats stats[2] = {{.struct_size = sizeof(mra_queue_stats),
                               .resolution = 0,
                               .size = 0,
                               .expansions = 0,
                               .min_key = HUGE_VAL,
                               .min_h = HUGE_VAL},
                              {.struct_size = sizeof(mra_queue_stats),
                               .resolution = 1,
                               .size = 4,
                               .expansions = 2,
                               .min_key = 1.5,
                               .min_h = 0.5}};
  mra_render_request request = {.struct_size = sizeof(mra_render_request),
                                .path = "out.png",
                                .expanded_states = start,
                                .expanded_queue = succ_masks,
                                .expanded_count = 1,
                                .queue_count = 1,
                                .path_states = start,
                                .path_count = 1};
  const mra_render_png_extension* ext;

  check_types();
  EXPECT(mra_abi_alone_common_c() == 0);
  EXPECT(mra_abi_alone_domain_c() == 0);
  EXPECT(mra_abi_alone_scheduler_c() == 0);
  EXPECT(mra_abi_alone_plugin_c() == 0);

  EXPECT(strcmp(MRA_PLUGIN_ENTRY_SYMBOL, "mra_entry") == 0);
  EXPECT(strcmp(MRA_DOMAIN_FACTORY_ID, "mra.domain_factory/1") == 0);
  EXPECT(strcmp(MRA_SCHEDULER_FACTORY_ID, "mra.scheduler_factory/1") == 0);
  EXPECT(strcmp(MRA_EXTENSION_RENDER_PNG, "mra.render_png/1") == 0);
  EXPECT(kEntry.get_factory("no such factory") == NULL);

  df = (const mra_domain_factory*)kEntry.get_factory(MRA_DOMAIN_FACTORY_ID);
  EXPECT(df && df->struct_size == sizeof(mra_domain_factory));
  EXPECT(df->create(&config, &domain, buffer) == MRA_OK && domain == &the_domain);
  EXPECT(domain->get_info(domain, &info) == MRA_OK);
  EXPECT(info.state_words == 1 && info.resolution_count == 1 &&
         strcmp(info.resolution_names[0], "1") == 0);
  config.count = 1;
  EXPECT(domain->load_problems(domain, &config, &count, buffer) == MRA_ERROR_INVALID_ARGUMENT);
  EXPECT(strcmp(text, "unknown key 'kind'") == 0);
  config.count = 0;
  EXPECT(domain->load_problems(domain, &config, &count, buffer) == MRA_OK && count == 1);
  EXPECT(domain->problem_get(domain, 0, &problem) == MRA_OK && problem.reference_cost == 3.0);
  EXPECT(domain->set_problem(domain, start, goal, buffer) == MRA_OK);
  EXPECT(domain->expand(domain, start, 0, &batch) == MRA_OK && batch.count == 1);
  EXPECT(succ_states[0] == 1 && (succ_flags[0] & MRA_STATE_FLAG_GOAL));
  EXPECT(domain->expand(domain, start, 0, &batch) == MRA_ERROR_BUFFER_TOO_SMALL);
  EXPECT(domain->evaluate(domain, goal, 1, &h, &mask, &flags) == MRA_OK && h == 3.0);
  EXPECT(domain->state_to_text(domain, goal, buffer) == MRA_OK && strcmp(text, "x=3") == 0);
  ext = (const mra_render_png_extension*)domain->get_extension(domain, MRA_EXTENSION_RENDER_PNG);
  EXPECT(ext && ext->render(domain, &request, buffer) == MRA_OK);
  EXPECT(domain->get_extension(domain, "mra.unknown/1") == NULL);
  domain->destroy(domain);
  EXPECT(destroyed == 1);

  sf = (const mra_scheduler_factory*)kEntry.get_factory(MRA_SCHEDULER_FACTORY_ID);
  EXPECT(sf && sf->create(&config, UINT64_C(42), &scheduler, buffer) == MRA_OK);
  EXPECT(scheduler->reset(scheduler, 2) == MRA_OK);
  EXPECT(scheduler->choose(scheduler, stats, 2, &chosen) == MRA_OK && chosen == 1);
  EXPECT(scheduler->feedback(scheduler, chosen, stats, 2) == MRA_OK);
  scheduler->destroy(scheduler);

  if (failures == 0)
    printf("ABI headers OK as C11 (ABI %d.%d)\n", MRA_ABI_VERSION_MAJOR, MRA_ABI_VERSION_MINOR);
  return failures == 0 ? 0 : 1;
}
