/*
 * Template domain in plain C11 (ABI 3.0): an open W x H room, 4-connected, seen at resolutions
 * 1 and 3.
 *
 * Copy this file to start a domain plugin. It implements every function of mra_domain
 * (<mra/abi/domain.h>) with nothing but the installed C ABI headers, and shows each contract:
 * - the entry, exported with MRA_PLUGIN_EXPORT, with init/deinit;
 * - the configuration tree: typed reads, unknown keys refused, errors naming the node at fault
 *   (the host prints its file and line);
 * - last_error: every failing call leaves a one-line message on its instance;
 * - the host: log, should_stop in a long loop, the memory budget before a large allocation;
 * - problems owned by the domain (load_problems, problem_get with a goal text, set_problem);
 * - a goal that need not be one state: the cells within `tolerance` steps of the goal cell;
 * - two heuristics: 0 ("manhattan") admissible and consistent, 1 ("weighted") inadmissible.
 *
 * States are 2 int32 words (x, y). Resolution 0 ("1") moves one cell; resolution 1 ("3") moves
 * three cells and only between cells at x % 3 == 1 and y % 3 == 1, which lie in both spaces.
 *
 * Domain config:   width, height (integers, default 30)
 * Problems config: kind: fixed, start: [x, y], goal: [x, y], tolerance: n (default 0)
 *              or  kind: random, count: n, seed: s, tolerance: n
 */
#include <mra/abi/plugin.h>

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct problem {
  int32_t sx, sy, gx, gy, tolerance;
} problem;

typedef struct room {
  mra_domain vtable; /* first, so a const mra_domain* converts back to the room */
  const mra_host* host;
  int32_t width, height;
  problem current; /* of the last set_problem */
  uint32_t problem_count;
  problem* problems;
  char error[256]; /* last_error: the message of the last failed call */
  const mra_config_node* error_node;
} room;

static const char* const kResolutionNames[2] = {"1", "3"};
static const char* const kHeuristicNames[2] = {"manhattan", "weighted"};

static room* room_of(const mra_domain* self) { return (room*)self->plugin_data; }

/* Writes one line into a caller-owned buffer, truncating it to the buffer's capacity. */
static void write_text(mra_message_buffer buffer, const char* format, ...)
    __attribute__((format(printf, 2, 3)));
static void write_text(mra_message_buffer buffer, const char* format, ...) {
  va_list args;
  if (!buffer.data || buffer.capacity == 0) return;
  va_start(args, format);
  vsnprintf(buffer.data, buffer.capacity, format, args);
  va_end(args);
}

/* Records the last error of an instance and returns `status`, so `return fail(...)` reads well. */
static mra_status fail(room* r, mra_status status, const mra_config_node* node, const char* format,
                       ...) __attribute__((format(printf, 4, 5)));
static mra_status fail(room* r, mra_status status, const mra_config_node* node, const char* format,
                       ...) {
  va_list args;
  va_start(args, format);
  vsnprintf(r->error, sizeof r->error, format, args);
  va_end(args);
  r->error_node = node;
  return status;
}

/* ---- The configuration tree ----------------------------------------------------------------
 * Nodes are the host's and live only during the call that received them: read, copy, forget. */

static const mra_config_node* find(const mra_config_node* map, const char* key) {
  if (!map || map->kind != MRA_CONFIG_MAPPING) return NULL;
  for (uint32_t i = 0; i < map->child_count; ++i)
    if (strcmp(map->children[i]->key, key) == 0) return map->children[i];
  return NULL;
}

/* The first key of `map` not in `allowed` (NULL-terminated), or NULL. */
static const mra_config_node* unknown_key(const mra_config_node* map, const char* const* allowed) {
  if (!map || map->kind != MRA_CONFIG_MAPPING) return NULL;
  for (uint32_t i = 0; i < map->child_count; ++i) {
    const char* const* a = allowed;
    while (*a && strcmp(*a, map->children[i]->key) != 0) ++a;
    if (!*a) return map->children[i];
  }
  return NULL;
}

static int scalar_long(const mra_config_node* node, long lo, long hi, long* out) {
  char* end = NULL;
  long v;
  if (!node || node->kind != MRA_CONFIG_SCALAR || !node->scalar[0]) return 0;
  v = strtol(node->scalar, &end, 10);
  if (*end != '\0' || v < lo || v > hi) return 0;
  *out = v;
  return 1;
}

/* Reads `key: [x, y]` of `map`. */
static int read_cell(const mra_config_node* map, const char* key, int32_t* x, int32_t* y) {
  const mra_config_node* node = find(map, key);
  long a, b;
  if (!node || node->kind != MRA_CONFIG_SEQUENCE || node->child_count != 2) return 0;
  if (!scalar_long(node->children[0], -100000, 100000, &a) ||
      !scalar_long(node->children[1], -100000, 100000, &b))
    return 0;
  *x = (int32_t)a;
  *y = (int32_t)b;
  return 1;
}

/* ---- The room -------------------------------------------------------------------------------- */

static int inside(const room* r, int32_t x, int32_t y) {
  return x >= 0 && y >= 0 && x < r->width && y < r->height;
}

static uint32_t space_mask(int32_t x, int32_t y) {
  return 1u | ((x % 3 == 1 && y % 3 == 1) ? 2u : 0u);
}

/* Steps to the goal cell minus the tolerance: admissible and consistent for both action sets,
 * 0 at every goal state. */
static double manhattan(const room* r, int32_t x, int32_t y) {
  int32_t d = abs(x - r->current.gx) + abs(y - r->current.gy) - r->current.tolerance;
  return d > 0 ? (double)d : 0.0;
}

static int is_goal(const room* r, int32_t x, int32_t y) {
  return abs(x - r->current.gx) + abs(y - r->current.gy) <= r->current.tolerance;
}

/* Writes h for every heuristic the host asked for (`count`, the domain's heuristic_count). */
static void heuristics_of(const room* r, int32_t x, int32_t y, double* h, uint32_t count) {
  if (count > 0) h[0] = manhattan(r, x, y);
  if (count > 1) h[1] = 1.5 * manhattan(r, x, y); /* inadmissible: for inadmissible queues */
}

/* ---- The vtable -------------------------------------------------------------------------------
 */

static mra_status get_info(const mra_domain* self, mra_domain_info* info) {
  room* r = room_of(self);
  /* A host may be older or newer than this file: write only the fields its struct holds. */
  if (!info || info->struct_size < offsetof(mra_domain_info, heuristic_names) + sizeof(void*))
    return fail(r, MRA_ERROR_INVALID_ARGUMENT, NULL, "get_info: info is NULL or too small");
  info->state_words = 2;
  info->resolution_count = 2;
  info->max_successors = 4;
  info->resolution_names = kResolutionNames;
  info->heuristic_count = 2;
  info->heuristic_names = kHeuristicNames;
  return MRA_OK;
}

static mra_status load_problems(const mra_domain* self, const mra_config* config, uint32_t* count) {
  static const char* const kKeys[] = {"kind", "start", "goal", "count", "seed", "tolerance", NULL};
  room* r = room_of(self);
  const mra_config_node* root = config ? config->root : NULL;
  const mra_config_node* kind = find(root, "kind");
  const mra_config_node* bad = unknown_key(root, kKeys);
  problem* list = NULL;
  long n = 1, seed = 1, tolerance = 0;
  if (!root || !count) return fail(r, MRA_ERROR_INVALID_ARGUMENT, NULL, "load_problems: NULL");
  if (bad) return fail(r, MRA_ERROR_INVALID_ARGUMENT, bad, "problems: unknown key '%s'", bad->key);
  if (find(root, "tolerance") && !scalar_long(find(root, "tolerance"), 0, 1000, &tolerance))
    return fail(r, MRA_ERROR_INVALID_ARGUMENT, find(root, "tolerance"),
                "problems: key 'tolerance': expected an integer in 0..1000");
  if (kind && kind->kind == MRA_CONFIG_SCALAR && strcmp(kind->scalar, "fixed") == 0) {
    list = malloc(sizeof(problem));
    if (!list) return fail(r, MRA_ERROR_OUT_OF_MEMORY, NULL, "out of memory");
    if (!read_cell(root, "start", &list[0].sx, &list[0].sy) ||
        !read_cell(root, "goal", &list[0].gx, &list[0].gy)) {
      free(list);
      return fail(r, MRA_ERROR_INVALID_ARGUMENT, root,
                  "problems: kind fixed needs 'start' and 'goal' as [x, y]");
    }
  } else if (kind && kind->kind == MRA_CONFIG_SCALAR && strcmp(kind->scalar, "random") == 0) {
    uint64_t state;
    if (!scalar_long(find(root, "count"), 1, 100000, &n))
      return fail(r, MRA_ERROR_INVALID_ARGUMENT, find(root, "count") ? find(root, "count") : root,
                  "problems: key 'count': expected an integer in 1..100000");
    if (find(root, "seed") && !scalar_long(find(root, "seed"), 0, 2147483647L, &seed))
      return fail(r, MRA_ERROR_INVALID_ARGUMENT, find(root, "seed"),
                  "problems: key 'seed': expected a non-negative integer");
    /* Large fixed memory is checked against the host's budget before it is allocated. */
    if (r->host->memory_budget_bytes &&
        (uint64_t)n * sizeof(problem) > r->host->memory_budget_bytes)
      return fail(r, MRA_ERROR_OUT_OF_MEMORY, find(root, "count"),
                  "problems: key 'count': %ld problems would exceed the memory budget", n);
    list = malloc((size_t)n * sizeof(problem));
    if (!list) return fail(r, MRA_ERROR_OUT_OF_MEMORY, NULL, "out of memory");
    /* A tiny LCG keeps the template dependency-free and the problems identical everywhere. */
    state = (uint64_t)seed * 6364136223846793005ull + 1442695040888963407ull;
    for (long i = 0; i < n; ++i) {
      int32_t* words = &list[i].sx;
      if (r->host->should_stop(r->host)) { /* a long call polls the host */
        free(list);
        return fail(r, MRA_ERROR_CANCELLED, NULL, "cancelled by the host");
      }
      for (int k = 0; k < 4; ++k) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        words[k] = (int32_t)((state >> 33) % (uint64_t)(k % 2 == 0 ? r->width : r->height));
      }
    }
  } else {
    return fail(r, MRA_ERROR_INVALID_ARGUMENT, kind ? kind : root,
                "problems: key 'kind': expected 'fixed' or 'random'");
  }
  for (long i = 0; i < n; ++i) list[i].tolerance = (int32_t)tolerance;
  free(r->problems);
  r->problems = list;
  r->problem_count = (uint32_t)n;
  *count = r->problem_count;
  return MRA_OK;
}

static mra_status problem_get(const mra_domain* self, uint32_t index, mra_problem* problem) {
  room* r = room_of(self);
  const struct problem* p;
  if (!problem || !problem->start || index >= r->problem_count)
    return fail(r, MRA_ERROR_INVALID_ARGUMENT, NULL, "problem_get: no problem %u", index);
  p = &r->problems[index];
  problem->start[0] = p->sx;
  problem->start[1] = p->sy;
  problem->reference_cost = -1.0; /* unknown */
  if (p->tolerance > 0)
    write_text(problem->goal_text, "within %d of (%d, %d)", (int)p->tolerance, (int)p->gx,
               (int)p->gy);
  else
    write_text(problem->goal_text, "(%d, %d)", (int)p->gx, (int)p->gy);
  return MRA_OK;
}

static mra_status set_problem(const mra_domain* self, uint32_t index) {
  room* r = room_of(self);
  const problem* p;
  if (index >= r->problem_count)
    return fail(r, MRA_ERROR_INVALID_ARGUMENT, NULL, "set_problem: no problem %u", index);
  p = &r->problems[index];
  if (!inside(r, p->sx, p->sy) || !inside(r, p->gx, p->gy))
    return fail(r, MRA_ERROR_INVALID_ARGUMENT, NULL,
                "problem %u: start (%d, %d) or goal (%d, %d) is outside the %dx%d room", index,
                (int)p->sx, (int)p->sy, (int)p->gx, (int)p->gy, (int)r->width, (int)r->height);
  r->current = *p;
  return MRA_OK;
}

static mra_status expand(const mra_domain* self, const int32_t* state, uint32_t resolution,
                         mra_successor_batch* out) {
  static const int32_t kMoves[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  room* r = room_of(self);
  const uint32_t hc = out->heuristic_count;
  int32_t step;
  if (resolution > 1)
    return fail(r, MRA_ERROR_INVALID_ARGUMENT, NULL, "expand: no resolution %u", resolution);
  step = resolution == 0 ? 1 : 3;
  if (!(space_mask(state[0], state[1]) & (1u << resolution))) return MRA_OK; /* not in space */
  for (int i = 0; i < 4; ++i) {
    int32_t x = state[0] + step * kMoves[i][0], y = state[1] + step * kMoves[i][1];
    uint32_t k = out->count;
    if (!inside(r, x, y)) continue;
    if (k >= out->capacity)
      return fail(r, MRA_ERROR_BUFFER_TOO_SMALL, NULL, "expand: the batch is full");
    out->states[2 * k] = x;
    out->states[2 * k + 1] = y;
    out->costs[k] = (double)step;
    heuristics_of(r, x, y, out->heuristics + (size_t)k * hc, hc);
    out->space_masks[k] = space_mask(x, y);
    out->flags[k] = is_goal(r, x, y) ? MRA_STATE_FLAG_GOAL : 0u;
    out->count = k + 1;
  }
  return MRA_OK;
}

static mra_status evaluate(const mra_domain* self, const int32_t* states, uint32_t count,
                           double* heuristics, uint32_t* masks, uint32_t* flags) {
  const room* r = room_of(self);
  for (uint32_t i = 0; i < count; ++i) {
    int32_t x = states[2 * i], y = states[2 * i + 1];
    heuristics_of(r, x, y, heuristics + (size_t)i * 2, 2);
    masks[i] = space_mask(x, y);
    flags[i] = is_goal(r, x, y) ? MRA_STATE_FLAG_GOAL : 0u;
  }
  return MRA_OK;
}

static mra_status state_to_text(const mra_domain* self, const int32_t* state,
                                mra_message_buffer text) {
  (void)self;
  write_text(text, "(%d, %d)", (int)state[0], (int)state[1]);
  return MRA_OK;
}

static const void* get_extension(const mra_domain* self, const char* id) {
  (void)self;
  (void)id;
  return NULL; /* no optional capabilities */
}

static void last_error(const mra_domain* self, mra_error* error) {
  const room* r = room_of(self);
  if (!error) return;
  write_text(error->message, "%s", r->error);
  if (error->struct_size >= offsetof(mra_error, node) + sizeof(error->node))
    error->node = r->error_node;
}

static void destroy(const mra_domain* self) {
  room* r = room_of(self);
  free(r->problems);
  free(r);
}

/* ---- Factory and entry ---------------------------------------------------------------------- */

static void create_error(mra_error* error, const mra_config_node* node, const char* message,
                         const char* key) {
  if (!error) return;
  write_text(error->message, message, key);
  if (error->struct_size >= offsetof(mra_error, node) + sizeof(error->node)) error->node = node;
}

#define ROOM_ID "template.room"

/* Creates the plugin `plugin_id` of this library (it holds one, ROOM_ID). */
static mra_status create(const mra_domain_factory* factory, const mra_host* host,
                         const char* plugin_id, const mra_config* config, mra_domain** out,
                         mra_error* error) {
  static const char* const kKeys[] = {"width", "height", NULL};
  const mra_config_node* root = config ? config->root : NULL;
  const mra_config_node* bad = unknown_key(root, kKeys);
  long width = 30, height = 30;
  room* r;
  (void)factory;
  if (out) *out = NULL;
  if (!plugin_id || strcmp(plugin_id, ROOM_ID) != 0) {
    create_error(error, NULL, "create: no plugin '%s' in this library", plugin_id ? plugin_id : "");
    return MRA_ERROR_NOT_FOUND;
  }
  if (!root || !out || !host) {
    create_error(error, NULL, "create: %s must not be NULL", "config, host and out");
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  if (bad) {
    create_error(error, bad, "unknown key '%s'", bad->key);
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  if (find(root, "width") && !scalar_long(find(root, "width"), 1, 100000, &width)) {
    create_error(error, find(root, "width"), "key '%s': expected an integer in 1..100000", "width");
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  if (find(root, "height") && !scalar_long(find(root, "height"), 1, 100000, &height)) {
    create_error(error, find(root, "height"), "key '%s': expected an integer in 1..100000",
                 "height");
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  r = calloc(1, sizeof(room));
  if (!r) {
    create_error(error, NULL, "%s", "out of memory");
    return MRA_ERROR_OUT_OF_MEMORY;
  }
  r->host = host; /* valid until destroy */
  r->width = (int32_t)width;
  r->height = (int32_t)height;
  r->current.gx = r->current.gy = -1;
  r->vtable.struct_size = sizeof(mra_domain);
  r->vtable.plugin_data = r;
  r->vtable.get_info = get_info;
  r->vtable.load_problems = load_problems;
  r->vtable.problem_get = problem_get;
  r->vtable.set_problem = set_problem;
  r->vtable.expand = expand;
  r->vtable.evaluate = evaluate;
  r->vtable.state_to_text = state_to_text;
  r->vtable.get_extension = get_extension;
  r->vtable.last_error = last_error;
  r->vtable.destroy = destroy;
  if (width * height > 1000000)
    host->log(host, MRA_LOG_INFO, "template.room: a large room; random problems may be far apart");
  *out = &r->vtable;
  return MRA_OK;
}

/* What `mra plugins --verbose` lists: the plugin and its configuration keys. */
static const mra_param_info kWidth = {
    sizeof(mra_param_info), MRA_PARAM_INTEGER, MRA_PARAM_FLAG_SWEEP, 0, "width", "30",
    "cells across"};
static const mra_param_info kHeight = {sizeof(mra_param_info),
                                       MRA_PARAM_INTEGER,
                                       MRA_PARAM_FLAG_SWEEP,
                                       0,
                                       "height",
                                       "30",
                                       "cells down"};
static const mra_param_info* const kParams[] = {&kWidth, &kHeight};
static const mra_plugin_descriptor kDescriptor = {
    sizeof(mra_plugin_descriptor),
    ROOM_ID,
    "Room (template)",
    "0.2.0",
    "Template: an open room, 4-connected, resolutions 1 and 3 (plain C)",
    2,
    kParams};

static uint32_t count(const mra_domain_factory* factory) {
  (void)factory;
  return 1;
}

static const mra_plugin_descriptor* descriptor(const mra_domain_factory* factory, uint32_t index) {
  (void)factory;
  return index == 0 ? &kDescriptor : NULL;
}

static const mra_domain_factory kFactory = {sizeof(mra_domain_factory), count, descriptor, create};

static const void* get_factory(const char* factory_id) {
  return factory_id && strcmp(factory_id, MRA_DOMAIN_FACTORY_ID) == 0 ? &kFactory : NULL;
}

/* Runs once, before anything else: a plugin that ships data beside itself finds it from here. */
static mra_status init(const char* plugin_path, mra_message_buffer error) {
  (void)plugin_path;
  (void)error;
  return MRA_OK;
}

/* Runs once, after the last instance is destroyed and before the library is unloaded. */
static void deinit(void) {}

/* The one exported symbol: MRA_PLUGIN_EXPORT keeps it visible under -fvisibility=hidden. */
MRA_PLUGIN_EXPORT const mra_plugin_entry mra_entry = {
    sizeof(mra_plugin_entry),
    MRA_ABI_VERSION_MAJOR,
    MRA_ABI_VERSION_MINOR,
    0, /* min_host_minor: uses nothing past ABI 3.0 */
    init,
    deinit,
    get_factory};
