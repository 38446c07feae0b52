/*
 * Template domain in plain C11: an open W x H room, 4-connected, seen at resolutions 1 and 3.
 *
 * Copy this file to start a domain plugin. It implements every function of mra_domain
 * (core/include/mra/abi/domain.h) with nothing but the C ABI headers:
 * - a state is 2 int32 words (x, y);
 * - resolution 0 ("1") moves one cell; resolution 1 ("3") moves three cells and only between
 *   states at x % 3 == 1 and y % 3 == 1, which therefore lie in both spaces;
 * - the heuristic is the Manhattan distance, consistent for both action sets.
 * Config keys: width, height (default 30). Problems: `kind: fixed` with `start: "x,y"` and
 * `goal: "x,y"`, or `kind: random` with `count` and `seed`.
 */
#include <mra/abi/plugin.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct room {
  mra_domain vtable; /* first, so a const mra_domain* converts back to the room */
  int32_t width, height;
  int32_t goal_x, goal_y;
  uint32_t problem_count;
  int32_t* problems; /* problem_count * 4 words: sx, sy, gx, gy */
} room;

static const char* const kResolutionNames[2] = {"1", "3"};

static room* room_of(const mra_domain* self) { return (room*)self->plugin_data; }

static void set_message(mra_message_buffer buffer, const char* text) {
  if (buffer.data && buffer.capacity > 0) {
    strncpy(buffer.data, text, buffer.capacity - 1);
    buffer.data[buffer.capacity - 1] = '\0';
  }
}

/* Finds `key` in a flattened config; NULL when absent. */
static const char* config_value(const mra_config* config, const char* key) {
  for (uint32_t i = 0; i < config->count; ++i)
    if (strcmp(config->entries[i].key, key) == 0) return config->entries[i].value;
  return NULL;
}

static int parse_int(const char* text, long* out) {
  char* end = NULL;
  *out = strtol(text, &end, 10);
  return end != text && *end == '\0';
}

static int parse_pair(const char* text, int32_t* x, int32_t* y) {
  long a, b;
  char* end = NULL;
  a = strtol(text, &end, 10);
  if (end == text || *end != ',') return 0;
  if (!parse_int(end + 1, &b)) return 0;
  *x = (int32_t)a;
  *y = (int32_t)b;
  return 1;
}

static int inside(const room* r, int32_t x, int32_t y) {
  return x >= 0 && y >= 0 && x < r->width && y < r->height;
}

static uint32_t space_mask(int32_t x, int32_t y) {
  return 1u | ((x % 3 == 1 && y % 3 == 1) ? 2u : 0u);
}

static double heuristic(const room* r, int32_t x, int32_t y) {
  return (double)(abs(x - r->goal_x) + abs(y - r->goal_y));
}

static mra_status get_info(const mra_domain* self, mra_domain_info* info) {
  (void)self;
  if (!info || info->struct_size < sizeof(mra_domain_info)) return MRA_ERROR_INVALID_ARGUMENT;
  info->state_words = 2;
  info->resolution_count = 2;
  info->max_successors = 4;
  info->resolution_names = kResolutionNames;
  return MRA_OK;
}

static mra_status load_problems(const mra_domain* self, const mra_config* config, uint32_t* count,
                                mra_message_buffer error) {
  room* r = room_of(self);
  const char* kind = config_value(config, "kind");
  int32_t* list = NULL;
  uint32_t n = 0;
  for (uint32_t i = 0; i < config->count; ++i) {
    const char* key = config->entries[i].key;
    if (strcmp(key, "kind") && strcmp(key, "start") && strcmp(key, "goal") &&
        strcmp(key, "count") && strcmp(key, "seed")) {
      char message[160];
      snprintf(message, sizeof message, "unknown key '%s'", key);
      set_message(error, message);
      return MRA_ERROR_INVALID_ARGUMENT;
    }
  }
  if (kind && strcmp(kind, "fixed") == 0) {
    const char* start = config_value(config, "start");
    const char* goal = config_value(config, "goal");
    list = malloc(4 * sizeof(int32_t));
    if (!list) return MRA_ERROR_INTERNAL;
    if (!start || !goal || !parse_pair(start, &list[0], &list[1]) ||
        !parse_pair(goal, &list[2], &list[3])) {
      free(list);
      set_message(error, "kind fixed needs 'start' and 'goal' as \"x,y\"");
      return MRA_ERROR_INVALID_ARGUMENT;
    }
    n = 1;
  } else if (kind && strcmp(kind, "random") == 0) {
    long c = 0, seed = 1;
    const char* count_text = config_value(config, "count");
    const char* seed_text = config_value(config, "seed");
    if (!count_text || !parse_int(count_text, &c) || c < 1 || c > 100000 ||
        (seed_text && !parse_int(seed_text, &seed))) {
      set_message(error, "key 'count': expected an integer in 1..100000 (and 'seed' an integer)");
      return MRA_ERROR_INVALID_ARGUMENT;
    }
    n = (uint32_t)c;
    list = malloc((size_t)n * 4 * sizeof(int32_t));
    if (!list) return MRA_ERROR_INTERNAL;
    /* A tiny LCG keeps the template dependency-free and the problems identical everywhere. */
    uint64_t state = (uint64_t)seed * 6364136223846793005ull + 1442695040888963407ull;
    for (uint32_t i = 0; i < 4 * n; ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      int32_t bound = (i % 2 == 0) ? r->width : r->height;
      list[i] = (int32_t)((state >> 33) % (uint64_t)bound);
    }
  } else {
    set_message(error, "key 'kind': expected 'fixed' or 'random'");
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  free(r->problems);
  r->problems = list;
  r->problem_count = n;
  *count = n;
  return MRA_OK;
}

static mra_status problem_get(const mra_domain* self, uint32_t index, mra_problem* problem) {
  const room* r = room_of(self);
  if (!problem || index >= r->problem_count) return MRA_ERROR_INVALID_ARGUMENT;
  memcpy(problem->start, r->problems + 4 * index, 2 * sizeof(int32_t));
  memcpy(problem->goal, r->problems + 4 * index + 2, 2 * sizeof(int32_t));
  problem->reference_cost = -1.0;
  return MRA_OK;
}

static mra_status set_problem(const mra_domain* self, const int32_t* start, const int32_t* goal,
                              mra_message_buffer error) {
  room* r = room_of(self);
  if (!inside(r, start[0], start[1]) || !inside(r, goal[0], goal[1])) {
    char message[160];
    snprintf(message, sizeof message, "start (%d, %d) or goal (%d, %d) is outside the %dx%d room",
             (int)start[0], (int)start[1], (int)goal[0], (int)goal[1], (int)r->width,
             (int)r->height);
    set_message(error, message);
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  r->goal_x = goal[0];
  r->goal_y = goal[1];
  return MRA_OK;
}

static mra_status expand(const mra_domain* self, const int32_t* state, uint32_t resolution,
                         mra_successor_batch* out) {
  static const int32_t kMoves[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  const room* r = room_of(self);
  if (resolution > 1) return MRA_ERROR_INVALID_ARGUMENT;
  int32_t step = resolution == 0 ? 1 : 3;
  if (!(space_mask(state[0], state[1]) & (1u << resolution))) return MRA_OK; /* not in space */
  for (int i = 0; i < 4; ++i) {
    int32_t x = state[0] + step * kMoves[i][0], y = state[1] + step * kMoves[i][1];
    if (!inside(r, x, y)) continue;
    if (out->count >= out->capacity) return MRA_ERROR_BUFFER_TOO_SMALL;
    uint32_t k = out->count++;
    out->states[2 * k] = x;
    out->states[2 * k + 1] = y;
    out->costs[k] = (double)step;
    out->heuristics[k] = heuristic(r, x, y);
    out->space_masks[k] = space_mask(x, y);
    out->flags[k] = (x == r->goal_x && y == r->goal_y) ? MRA_STATE_FLAG_GOAL : 0u;
  }
  return MRA_OK;
}

static mra_status evaluate(const mra_domain* self, const int32_t* states, uint32_t count,
                           double* heuristics, uint32_t* masks, uint32_t* flags) {
  const room* r = room_of(self);
  for (uint32_t i = 0; i < count; ++i) {
    int32_t x = states[2 * i], y = states[2 * i + 1];
    heuristics[i] = heuristic(r, x, y);
    masks[i] = space_mask(x, y);
    flags[i] = (x == r->goal_x && y == r->goal_y) ? MRA_STATE_FLAG_GOAL : 0u;
  }
  return MRA_OK;
}

static mra_status state_to_text(const mra_domain* self, const int32_t* state,
                                mra_message_buffer text) {
  (void)self;
  char buffer[64];
  snprintf(buffer, sizeof buffer, "(%d, %d)", (int)state[0], (int)state[1]);
  set_message(text, buffer);
  return MRA_OK;
}

static const void* get_extension(const mra_domain* self, const char* id) {
  (void)self;
  (void)id;
  return NULL; /* no optional capabilities */
}

static void destroy(const mra_domain* self) {
  room* r = room_of(self);
  free(r->problems);
  free(r);
}

static mra_status create(const mra_config* config, mra_domain** out, mra_message_buffer error) {
  long width = 30, height = 30;
  *out = NULL;
  for (uint32_t i = 0; i < config->count; ++i) {
    const char* key = config->entries[i].key;
    long* target = strcmp(key, "width") == 0 ? &width : strcmp(key, "height") == 0 ? &height : NULL;
    char message[160];
    if (!target) {
      snprintf(message, sizeof message, "unknown key '%s'", key);
      set_message(error, message);
      return MRA_ERROR_INVALID_ARGUMENT;
    }
    if (!parse_int(config->entries[i].value, target) || *target < 1 || *target > 100000) {
      snprintf(message, sizeof message, "key '%s': expected an integer in 1..100000, got '%s'",
               key, config->entries[i].value);
      set_message(error, message);
      return MRA_ERROR_INVALID_ARGUMENT;
    }
  }
  room* r = calloc(1, sizeof(room));
  if (!r) return MRA_ERROR_INTERNAL;
  r->width = (int32_t)width;
  r->height = (int32_t)height;
  r->goal_x = r->goal_y = -1;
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
  r->vtable.destroy = destroy;
  *out = &r->vtable;
  return MRA_OK;
}

static const mra_domain_factory kFactory = {sizeof(mra_domain_factory), create};

static const void* get_factory(const char* factory_id) {
  return factory_id && strcmp(factory_id, MRA_DOMAIN_FACTORY_ID) == 0 ? &kFactory : NULL;
}

/* The one exported symbol. */
__attribute__((visibility("default"))) const mra_plugin_entry mra_entry = {
    sizeof(mra_plugin_entry), MRA_ABI_VERSION_MAJOR, MRA_ABI_VERSION_MINOR,
    MRA_PLUGIN_KIND_DOMAIN, "template.room", "0.1.0",
    "Template: an open room, 4-connected, resolutions 1 and 3 (plain C)", get_factory};
