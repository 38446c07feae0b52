/*
 * The ABI 3.0 headers as strict C11 (-std=c11 -Wall -Wextra -pedantic -Werror): every struct is
 * built with designated initialisers naming every field, every function pointer is assigned a
 * function of exactly its type (a signature change is an incompatible-pointer error), field
 * types are pinned with _Generic, and the layout of abi_layout.h is asserted with
 * _Static_assert. The program then drives the vtables once, as a host would (a config tree, a
 * host, last_error after a failure), and exits 0 when all is well.
 */
#include <mra/abi/ext/render_png.h>
#include <mra/abi/plugin.h>

#include "abi_layout.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int mra_abi_alone_common_c(void);
int mra_abi_alone_domain_c(void);
int mra_abi_alone_scheduler_c(void);
int mra_abi_alone_plugin_c(void);
int mra_abi_alone_render_png_c(void);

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

/* ---- a miniature host ------------------------------------------------------------------------ */

static int logged = 0;
static void h_log(const mra_host* host, int32_t level, const char* message) {
  (void)host;
  if (level == MRA_LOG_INFO && strcmp(message, "created") == 0) ++logged;
}
static int32_t h_should_stop(const mra_host* host) {
  (void)host;
  return 0;
}
static uint64_t h_trial_seed(const mra_host* host) {
  (void)host;
  return UINT64_C(42);
}
static const void* h_get_extension(const mra_host* host, const char* extension_id) {
  (void)host;
  (void)extension_id;
  return NULL;
}
static const mra_host kHost = {.struct_size = sizeof(mra_host),
                               .host_data = NULL,
                               .name = "abi_c11_check",
                               .version = "0.0.0",
                               .memory_budget_bytes = 0,
                               .log = h_log,
                               .should_stop = h_should_stop,
                               .trial_seed = h_trial_seed,
                               .get_extension = h_get_extension};

/* ---- a miniature domain: one state word, one resolution, successor x+1 ------------------- */

static const char* const kNames[] = {"1"};
static const char* const kHeuristicNames[] = {"remaining", "twice"};
static char last_message[64] = "";
static const mra_config_node* last_node = NULL;

static mra_status d_get_info(const mra_domain* self, mra_domain_info* info) {
  (void)self;
  info->state_words = 1;
  info->resolution_count = 1;
  info->max_successors = 1;
  info->resolution_names = kNames;
  info->heuristic_count = 2;
  info->heuristic_names = kHeuristicNames;
  return MRA_OK;
}
static mra_status d_load_problems(const mra_domain* self, const mra_config* config,
                                  uint32_t* count) {
  (void)self;
  if (config->root->kind == MRA_CONFIG_MAPPING && config->root->child_count != 0) {
    snprintf(last_message, sizeof last_message, "unknown key '%s'", config->root->children[0]->key);
    last_node = config->root->children[0];
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  *count = 1;
  return MRA_OK;
}
static mra_status d_problem_get(const mra_domain* self, uint32_t index, mra_problem* problem) {
  (void)self;
  if (index != 0) return MRA_ERROR_INVALID_ARGUMENT;
  problem->start[0] = 0;
  problem->reference_cost = 3.0;
  snprintf(problem->goal_text.data, problem->goal_text.capacity, "x >= %d", 3);
  return MRA_OK;
}
static mra_status d_set_problem(const mra_domain* self, uint32_t index) {
  (void)self;
  return index == 0 ? MRA_OK : MRA_ERROR_INVALID_ARGUMENT;
}
static mra_status d_expand(const mra_domain* self, const int32_t* state, uint32_t resolution,
                           mra_successor_batch* out) {
  const uint32_t i = out->count;
  (void)self;
  if (resolution != 0) return MRA_ERROR_INVALID_ARGUMENT;
  if (i >= out->capacity) return MRA_ERROR_BUFFER_TOO_SMALL;
  out->states[i] = state[0] + 1;
  out->costs[i] = 1.0;
  out->heuristics[(size_t)i * out->heuristic_count] = 0.0;
  out->heuristics[(size_t)i * out->heuristic_count + 1] = 0.0;
  out->space_masks[i] = 0u; /* a goal off every lattice */
  out->flags[i] = MRA_STATE_FLAG_GOAL;
  out->count = i + 1;
  return MRA_OK;
}
static mra_status d_evaluate(const mra_domain* self, const int32_t* states, uint32_t count,
                             double* heuristics, uint32_t* space_masks, uint32_t* flags) {
  uint32_t i;
  (void)self;
  for (i = 0; i < count; ++i) {
    heuristics[2 * i] = (double)states[i];
    heuristics[2 * i + 1] = 2.0 * states[i];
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
static mra_status d_render(const mra_domain* self, const mra_render_request* request) {
  (void)self;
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
static void d_last_error(const mra_domain* self, mra_error* error) {
  (void)self;
  snprintf(error->message.data, error->message.capacity, "%s", last_message);
  error->node = last_node;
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
    .last_error = d_last_error,
    .destroy = d_destroy,
};

static mra_status d_create(const mra_domain_factory* factory, const mra_host* host,
                           const char* plugin_id, const mra_config* config, mra_domain** out,
                           mra_error* error) {
  (void)factory;
  (void)config;
  (void)error;
  *out = NULL;
  if (strcmp(plugin_id, "abi_c11_domain") != 0) return MRA_ERROR_NOT_FOUND;
  host->log(host, MRA_LOG_INFO, "created");
  *out = &the_domain;
  return MRA_OK;
}
/* One library, two plugins: the domain and the scheduler below, each with a descriptor. */
static const mra_param_info kSideParam = {.struct_size = sizeof(mra_param_info),
                                          .kind = MRA_PARAM_INTEGER,
                                          .flags = MRA_PARAM_FLAG_SWEEP,
                                          .key = "side",
                                          .default_value = "4",
                                          .description = "cells per side"};
static const mra_param_info* const kDomainParams[] = {&kSideParam};
static const mra_plugin_descriptor kDomainDescriptor = {
    .struct_size = sizeof(mra_plugin_descriptor),
    .id = "abi_c11_domain",
    .name = "C11 check domain",
    .version = "0.0.0",
    .description = "C11 compile check",
    .param_count = 1,
    .params = kDomainParams};
static uint32_t d_count(const mra_domain_factory* factory) {
  (void)factory;
  return 1;
}
static const mra_plugin_descriptor* d_descriptor(const mra_domain_factory* factory,
                                                 uint32_t index) {
  (void)factory;
  return index == 0 ? &kDomainDescriptor : NULL;
}
static const mra_domain_factory kDomainFactory = {
    .struct_size = sizeof(mra_domain_factory),
    .count = d_count,
    .get_descriptor = d_descriptor,
    .create = d_create,
};

/* ---- a miniature scheduler: always the first non-empty queue ----------------------------- */

static uint64_t scheduler_seed = 0;
static mra_status s_reset(const mra_scheduler* self, const mra_search_info* search) {
  (void)self;
  return search->queue_count > 0 && search->w2 >= 1.0 &&
                 strcmp(search->queues[search->queue_count - 1].resolution_name, "7") == 0
             ? MRA_OK
             : MRA_ERROR_INVALID_ARGUMENT;
}
static mra_status s_choose(const mra_scheduler* self, const mra_queue_stats* stats,
                           uint32_t queue_count, uint32_t* chosen) {
  uint32_t q;
  (void)self;
  for (q = 0; q < queue_count; ++q) {
    if (stats[q].size > 0 && stats[q].min_key <= stats[q].anchor_bound) {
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
static void s_last_error(const mra_scheduler* self, mra_error* error) {
  (void)self;
  snprintf(error->message.data, error->message.capacity, "no queue");
  error->node = NULL;
}
static void s_destroy(const mra_scheduler* self) { (void)self; }
static mra_scheduler the_scheduler = {
    .struct_size = sizeof(mra_scheduler),
    .plugin_data = NULL,
    .reset = s_reset,
    .choose = s_choose,
    .feedback = s_feedback,
    .last_error = s_last_error,
    .destroy = s_destroy,
};
static mra_status s_create(const mra_scheduler_factory* factory, const mra_host* host,
                           const char* plugin_id, const mra_config* config, uint64_t seed,
                           mra_scheduler** out, mra_error* error) {
  (void)factory;
  (void)config;
  (void)error;
  *out = NULL;
  if (strcmp(plugin_id, "abi_c11_scheduler") != 0) return MRA_ERROR_NOT_FOUND;
  scheduler_seed = seed + host->trial_seed(host);
  *out = &the_scheduler;
  return MRA_OK;
}
static const mra_plugin_descriptor kSchedulerDescriptor = {
    .struct_size = sizeof(mra_plugin_descriptor),
    .id = "abi_c11_scheduler",
    .name = "C11 check scheduler",
    .version = "0.0.0",
    .description = "C11 compile check",
    .param_count = 0,
    .params = NULL};
static uint32_t s_count(const mra_scheduler_factory* factory) {
  (void)factory;
  return 1;
}
static const mra_plugin_descriptor* s_descriptor(const mra_scheduler_factory* factory,
                                                 uint32_t index) {
  (void)factory;
  return index == 0 ? &kSchedulerDescriptor : NULL;
}
static const mra_scheduler_factory kSchedulerFactory = {
    .struct_size = sizeof(mra_scheduler_factory),
    .count = s_count,
    .get_descriptor = s_descriptor,
    .create = s_create,
};

/* ---- the entry ---------------------------------------------------------------------------------
 */

static int initialised = 0;
static mra_status p_init(const char* plugin_path, mra_message_buffer error) {
  (void)error;
  initialised = plugin_path[0] == '/';
  return MRA_OK;
}
static void p_deinit(void) { initialised = 0; }
static const void* get_factory(const char* factory_id) {
  if (strcmp(factory_id, MRA_DOMAIN_FACTORY_ID) == 0) return &kDomainFactory;
  if (strcmp(factory_id, MRA_SCHEDULER_FACTORY_ID) == 0) return &kSchedulerFactory;
  return NULL;
}
static const mra_plugin_entry kEntry = {
    .struct_size = sizeof(mra_plugin_entry),
    .abi_major = MRA_ABI_VERSION_MAJOR,
    .abi_minor = MRA_ABI_VERSION_MINOR,
    .min_host_minor = 0,
    .init = p_init,
    .deinit = p_deinit,
    .get_factory = get_factory,
};

/* ---- field types ---------------------------------------------------------------------------- */

static void check_types(void) {
  mra_plugin_entry e = kEntry;
  mra_successor_batch b = {0};
  mra_queue_stats q = {0};
  mra_problem p = {0};
  mra_config c = {0};
  mra_config_node n = {0};
  mra_error err = {0};
  mra_host h = kHost;
  mra_message_buffer m = {0};
  mra_render_request r = {0};
  EXPECT(HAS_TYPE(e.struct_size, uint32_t) && HAS_TYPE(e.abi_major, uint32_t) &&
         HAS_TYPE(e.abi_minor, uint32_t) && HAS_TYPE(e.min_host_minor, uint32_t) &&
         HAS_TYPE(e.get_factory, const void* (*)(const char*)));
  EXPECT(HAS_TYPE(kDomainDescriptor.params, const mra_param_info* const*) &&
         HAS_TYPE(kSideParam.key, const char*) && HAS_TYPE(kSideParam.flags, uint32_t));
  EXPECT(HAS_TYPE(e.init, mra_status(*)(const char*, mra_message_buffer)) &&
         HAS_TYPE(e.deinit, void (*)(void)));
  EXPECT(HAS_TYPE(b.heuristic_count, uint32_t) && HAS_TYPE(b.states, int32_t*) &&
         HAS_TYPE(b.costs, double*) && HAS_TYPE(b.heuristics, double*) &&
         HAS_TYPE(b.space_masks, uint32_t*) && HAS_TYPE(b.flags, uint32_t*));
  EXPECT(HAS_TYPE(q.size, uint64_t) && HAS_TYPE(q.expansions, uint64_t) &&
         HAS_TYPE(q.min_key, double) && HAS_TYPE(q.min_h, double) &&
         HAS_TYPE(q.heuristic, uint32_t) && HAS_TYPE(q.anchor_bound, double));
  EXPECT(HAS_TYPE(p.start, int32_t*) && HAS_TYPE(p.reference_cost, double) &&
         HAS_TYPE(p.goal_text, mra_message_buffer));
  EXPECT(HAS_TYPE(c.root, const mra_config_node*) && HAS_TYPE(c.base_dir, const char*));
  EXPECT(HAS_TYPE(n.kind, uint32_t) && HAS_TYPE(n.scalar, const char*) &&
         HAS_TYPE(n.key, const char*) && HAS_TYPE(n.children, const mra_config_node* const*) &&
         HAS_TYPE(n.file, const char*) && HAS_TYPE(n.line, uint32_t));
  EXPECT(HAS_TYPE(err.message, mra_message_buffer) && HAS_TYPE(err.node, const mra_config_node*));
  EXPECT(HAS_TYPE(h.memory_budget_bytes, uint64_t) &&
         HAS_TYPE(h.log, void (*)(const mra_host*, int32_t, const char*)) &&
         HAS_TYPE(h.should_stop, int32_t(*)(const mra_host*)) &&
         HAS_TYPE(h.trial_seed, uint64_t(*)(const mra_host*)));
  EXPECT(HAS_TYPE(m.data, char*) && HAS_TYPE(m.capacity, size_t));
  EXPECT(HAS_TYPE(r.expanded_states, const int32_t*) &&
         HAS_TYPE(r.expanded_queue, const uint32_t*) && HAS_TYPE(r.label, const char*));
  EXPECT(HAS_TYPE(e.get_factory, const void* (*)(const char*)));
  EXPECT(sizeof(*b.space_masks) * 8 == MRA_MAX_RESOLUTIONS);
}

/* ---- drive everything once ----------------------------------------------------------------- */

int main(void) {
  char text[64], goal_text[32];
  mra_message_buffer buffer = {.data = text, .capacity = sizeof text};
  /* The tree {kind: fixed}, as a host builds it. */
  mra_config_node kind = {.struct_size = sizeof(mra_config_node),
                          .kind = MRA_CONFIG_SCALAR,
                          .scalar = "fixed",
                          .key = "kind",
                          .child_count = 0,
                          .children = NULL,
                          .file = "x.yaml",
                          .line = 3,
                          .column = 3};
  const mra_config_node* children[1] = {&kind};
  mra_config_node mapping = {.struct_size = sizeof(mra_config_node),
                             .kind = MRA_CONFIG_MAPPING,
                             .scalar = "",
                             .key = NULL,
                             .child_count = 1,
                             .children = children,
                             .file = "x.yaml",
                             .line = 2,
                             .column = 1};
  mra_config_node empty = {.struct_size = sizeof(mra_config_node),
                           .kind = MRA_CONFIG_NULL,
                           .scalar = "",
                           .key = NULL,
                           .child_count = 0,
                           .children = NULL,
                           .file = "x.yaml",
                           .line = 0,
                           .column = 0};
  mra_config config = {.struct_size = sizeof(mra_config), .root = &empty, .base_dir = ""};
  mra_error error = {.struct_size = sizeof(mra_error), .message = buffer, .node = NULL};
  const mra_domain_factory* df;
  const mra_scheduler_factory* sf;
  mra_domain* domain = NULL;
  mra_scheduler* scheduler = NULL;
  mra_domain_info info = {.struct_size = sizeof(mra_domain_info)};
  int32_t start[1], succ_states[1];
  double succ_costs[1], succ_h[2], h[2];
  uint32_t succ_masks[1], succ_flags[1], mask, flags, count = 0, chosen = 99;
  mra_problem problem = {.struct_size = sizeof(mra_problem),
                         .start = start,
                         .reference_cost = -1.0,
                         .goal_text = {.data = goal_text, .capacity = sizeof goal_text}};
  mra_successor_batch batch = {.struct_size = sizeof(mra_successor_batch),
                               .capacity = 1,
                               .count = 0,
                               .heuristic_count = 2,
                               .states = succ_states,
                               .costs = succ_costs,
                               .heuristics = succ_h,
                               .space_masks = succ_masks,
                               .flags = succ_flags};
  const mra_queue_info queues[2] = {{.struct_size = sizeof(mra_queue_info),
                                     .resolution = 0,
                                     .weight = 2.0,
                                     .resolution_name = "1",
                                     .heuristic_name = "h"},
                                    {.struct_size = sizeof(mra_queue_info),
                                     .resolution = 1,
                                     .weight = 2.0,
                                     .resolution_name = "7",
                                     .heuristic_name = "h"}};
  const mra_search_info search = {.struct_size = sizeof(mra_search_info),
                                  .queue_count = 2,
                                  .queues = queues,
                                  .w2 = 3.0,
                                  .variant = "alg1"};
  mra_queue_stats stats[2] = {{.struct_size = sizeof(mra_queue_stats),
                               .resolution = 0,
                               .size = 0,
                               .expansions = 0,
                               .min_key = HUGE_VAL,
                               .min_h = HUGE_VAL,
                               .heuristic = 0,
                               .reserved = 0,
                               .anchor_bound = 6.0},
                              {.struct_size = sizeof(mra_queue_stats),
                               .resolution = 1,
                               .size = 4,
                               .expansions = 2,
                               .min_key = 1.5,
                               .min_h = 0.5,
                               .heuristic = 1,
                               .reserved = 0,
                               .anchor_bound = 6.0}};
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
  EXPECT(mra_abi_alone_render_png_c() == 0);

  EXPECT(strcmp(MRA_PLUGIN_ENTRY_SYMBOL, "mra_entry") == 0);
  EXPECT(strcmp(MRA_DOMAIN_FACTORY_ID, "mra.domain_factory/3") == 0);
  EXPECT(strcmp(MRA_SCHEDULER_FACTORY_ID, "mra.scheduler_factory/3") == 0);
  EXPECT(strcmp(MRA_PLANNER_FACTORY_ID, "mra.planner_factory/3") == 0);
  EXPECT(strcmp(MRA_HOST_EXTENSION_SCHEDULERS, "mra.host_schedulers/1") == 0);
  EXPECT(kEntry.get_factory(MRA_PLANNER_FACTORY_ID) == NULL);
  EXPECT(strcmp(MRA_EXTENSION_RENDER_PNG, "mra.render_png/1") == 0);
  EXPECT(kEntry.get_factory("no such factory") == NULL);
  EXPECT(kEntry.min_host_minor <= kEntry.abi_minor);

  EXPECT(kEntry.init("/plugins/abi_c11_check.so", buffer) == MRA_OK && initialised);
  df = (const mra_domain_factory*)kEntry.get_factory(MRA_DOMAIN_FACTORY_ID);
  EXPECT(df && df->struct_size == sizeof(mra_domain_factory));
  EXPECT(df->count(df) == 1 && df->get_descriptor(df, 0) == &kDomainDescriptor &&
         df->get_descriptor(df, 0)->params[0]->flags == MRA_PARAM_FLAG_SWEEP);
  EXPECT(df->create(df, &kHost, "abi_c11_scheduler", &config, &domain, &error) ==
             MRA_ERROR_NOT_FOUND &&
         domain == NULL);
  EXPECT(df->create(df, &kHost, "abi_c11_domain", &config, &domain, &error) == MRA_OK &&
         domain == &the_domain);
  EXPECT(logged == 1);
  EXPECT(domain->get_info(domain, &info) == MRA_OK);
  EXPECT(info.state_words == 1 && info.resolution_count == 1 && info.heuristic_count == 2 &&
         strcmp(info.resolution_names[0], "1") == 0 &&
         strcmp(info.heuristic_names[1], "twice") == 0);
  config.root = &mapping;
  EXPECT(domain->load_problems(domain, &config, &count) == MRA_ERROR_INVALID_ARGUMENT);
  error.node = NULL;
  domain->last_error(domain, &error);
  EXPECT(strcmp(text, "unknown key 'kind'") == 0 && error.node == &kind && error.node->line == 3);
  config.root = &empty;
  EXPECT(domain->load_problems(domain, &config, &count) == MRA_OK && count == 1);
  EXPECT(domain->problem_get(domain, 0, &problem) == MRA_OK && problem.reference_cost == 3.0);
  EXPECT(strcmp(goal_text, "x >= 3") == 0);
  EXPECT(domain->set_problem(domain, 0) == MRA_OK);
  EXPECT(domain->set_problem(domain, 1) == MRA_ERROR_INVALID_ARGUMENT);
  EXPECT(domain->expand(domain, start, 0, &batch) == MRA_OK && batch.count == 1);
  EXPECT(succ_states[0] == 1 && (succ_flags[0] & MRA_STATE_FLAG_GOAL) && succ_masks[0] == 0u);
  EXPECT(domain->expand(domain, start, 0, &batch) == MRA_ERROR_BUFFER_TOO_SMALL);
  start[0] = 3;
  EXPECT(domain->evaluate(domain, start, 1, h, &mask, &flags) == MRA_OK && h[0] == 3.0 &&
         h[1] == 6.0);
  EXPECT(domain->state_to_text(domain, start, buffer) == MRA_OK && strcmp(text, "x=3") == 0);
  ext = (const mra_render_png_extension*)domain->get_extension(domain, MRA_EXTENSION_RENDER_PNG);
  EXPECT(ext && ext->render(domain, &request) == MRA_OK);
  EXPECT(domain->get_extension(domain, "mra.unknown/1") == NULL);
  domain->destroy(domain);
  EXPECT(destroyed == 1);

  sf = (const mra_scheduler_factory*)kEntry.get_factory(MRA_SCHEDULER_FACTORY_ID);
  EXPECT(sf && sf->count(sf) == 1 && sf->get_descriptor(sf, 0)->param_count == 0);
  EXPECT(sf->create(sf, &kHost, "abi_c11_scheduler", &config, UINT64_C(1), &scheduler, &error) ==
         MRA_OK);
  EXPECT(scheduler_seed == 43);
  EXPECT(scheduler->reset(scheduler, &search) == MRA_OK);
  EXPECT(scheduler->choose(scheduler, stats, 2, &chosen) == MRA_OK && chosen == 1);
  EXPECT(scheduler->feedback(scheduler, chosen, stats, 2) == MRA_OK);
  stats[1].size = 0;
  EXPECT(scheduler->choose(scheduler, stats, 2, &chosen) == MRA_ERROR_INTERNAL);
  scheduler->last_error(scheduler, &error);
  EXPECT(strcmp(text, "no queue") == 0 && error.node == NULL);
  scheduler->destroy(scheduler);
  kEntry.deinit();
  EXPECT(!initialised);

  if (failures == 0)
    printf("ABI headers OK as C11 (ABI %d.%d)\n", MRA_ABI_VERSION_MAJOR, MRA_ABI_VERSION_MINOR);
  return failures == 0 ? 0 : 1;
}
