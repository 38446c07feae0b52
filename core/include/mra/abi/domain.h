/*
 * mra C plugin ABI: domains.
 *
 * A domain is a discretised planning space seen at several resolutions. A state is a fixed
 * number of int32 words expressed at the finest resolution, so states of different resolutions
 * that coincide are the same words, and the host can hash and compare them without knowing what
 * they mean. Resolution 0 is the finest; every state a domain produces lies in it.
 *
 * Life cycle (all calls on one instance come from one thread at a time):
 *   factory->create -> [load_problems, problem_get]* -> (set_problem -> expand*)* -> destroy
 */
#ifndef MRA_ABI_DOMAIN_H
#define MRA_ABI_DOMAIN_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Factory id passed to mra_plugin_entry.get_factory to obtain an mra_domain_factory. */
#define MRA_DOMAIN_FACTORY_ID "mra.domain_factory/1"

/* Bit set in mra_successor_batch.flags when the state satisfies the goal of the current problem. */
#define MRA_STATE_FLAG_GOAL 1u

/* The most resolutions a domain may offer: space masks are 32-bit. */
#define MRA_MAX_RESOLUTIONS 32u

/* Static facts about a domain instance, filled by mra_domain.get_info. */
typedef struct mra_domain_info {
  uint32_t struct_size;
  uint32_t state_words;      /* int32 words per state, >= 1 */
  uint32_t resolution_count; /* 1..MRA_MAX_RESOLUTIONS; index 0 is the finest */
  uint32_t max_successors;   /* upper bound on successors of one expand call, any resolution */
  /* resolution_count names ("1", "7", "21"), by which experiment files select resolutions.
   * Owned by the domain, valid until destroy. */
  const char* const* resolution_names;
} mra_domain_info;

/* A host-owned buffer of successors, structure of arrays, reused on every expansion.
 * The host allocates every array with room for `capacity` entries (states: capacity *
 * state_words words) and sets count = 0. The domain appends entries and sets count; it must
 * never write past capacity (it returns MRA_ERROR_BUFFER_TOO_SMALL instead). */
typedef struct mra_successor_batch {
  uint32_t struct_size;
  uint32_t capacity;
  uint32_t count;        /* out: number of successors written */
  int32_t* states;       /* out: count * state_words words */
  double* costs;         /* out: edge cost c(s, s') > 0 */
  double* heuristics;    /* out: h(s') for the current problem, consistent and >= 0 */
  uint32_t* space_masks; /* out: bit r set iff s' lies in the space of resolution r */
  uint32_t* flags;       /* out: MRA_STATE_FLAG_* */
} mra_successor_batch;

/* One planning problem: start and goal as state words, owned by the caller. */
typedef struct mra_problem {
  uint32_t struct_size;
  int32_t* start; /* state_words words */
  int32_t* goal;  /* state_words words */
  /* out: the known optimal cost in the resolution-0 space (e.g. from a benchmark scenario),
   * or a negative value when unknown. */
  double reference_cost;
} mra_problem;

typedef struct mra_domain mra_domain;

/* The vtable of a domain instance. Frozen for ABI major 1: new functions arrive as extensions.
 * Every function takes the instance it belongs to as `self`. [instance-thread] for all. */
struct mra_domain {
  uint32_t struct_size;
  void* plugin_data; /* owned by the plugin; the host never touches it */

  /* Fills caller-owned *info (struct_size set by the caller). The pointers written into it are
   * owned by the domain and stay valid until destroy. [instance-thread] */
  mra_status (*get_info)(const mra_domain* self, mra_domain_info* info);

  /* Reads the problems that `config` (the experiment's `problems` mapping, flattened) describes
   * and makes them the instance's problem list, replacing any previous one. *count receives
   * their number. `config` is the host's, valid only during the call; the list is the domain's.
   * On failure writes one line to `error` naming the key or file. [instance-thread] */
  mra_status (*load_problems)(const mra_domain* self, const mra_config* config, uint32_t* count,
                              mra_message_buffer error);

  /* Copies problem `index` (< count of the last load_problems) into caller-owned *problem,
   * whose start and goal point to caller-owned arrays of state_words. [instance-thread] */
  mra_status (*problem_get)(const mra_domain* self, uint32_t index, mra_problem* problem);

  /* Makes (start, goal) the current problem: heuristics and goal flags refer to it from now on.
   * Fails with a message when start or goal is invalid (blocked, out of bounds). The words are
   * copied; the caller keeps ownership. [instance-thread] */
  mra_status (*set_problem)(const mra_domain* self, const int32_t* start, const int32_t* goal,
                            mra_message_buffer error);

  /* Appends to `out` every valid successor of `state` under the action set of `resolution`,
   * with its cost, heuristic, space mask and flags. `state` must be a state the domain produced
   * (a problem start or a successor). When `state` does not lie in the space of `resolution`,
   * the domain writes no successors and returns MRA_OK: the host never asks for that, but
   * checkers may. Deterministic: the same call gives the same batch. `state` and `out` are the
   * host's; the domain only writes into the arrays `out` points to. [instance-thread] */
  mra_status (*expand)(const mra_domain* self, const int32_t* state, uint32_t resolution,
                       mra_successor_batch* out);

  /* For `count` states laid out contiguously in `states`, writes their heuristic, space mask and
   * flags into the three caller-owned arrays of `count` entries each. [instance-thread] */
  mra_status (*evaluate)(const mra_domain* self, const int32_t* states, uint32_t count,
                         double* heuristics, uint32_t* space_masks, uint32_t* flags);

  /* Writes a short human-readable form of `state` ("(12, 40)") into the caller's `text`
   * buffer, truncated to its capacity. [instance-thread] */
  mra_status (*state_to_text)(const mra_domain* self, const int32_t* state,
                              mra_message_buffer text);

  /* Returns the extension struct registered under `extension_id` ("mra.render_png/1"), owned by
   * the plugin and valid until destroy, or NULL when the domain does not offer it.
   * [instance-thread] */
  const void* (*get_extension)(const mra_domain* self, const char* extension_id);

  /* Releases the instance and everything it owns; `self` is invalid afterwards.
   * [instance-thread] */
  void (*destroy)(const mra_domain* self);
};

/* Creates domain instances. Owned by the plugin, static for the plugin's lifetime. */
typedef struct mra_domain_factory {
  uint32_t struct_size;
  /* Creates an instance from `config` (the experiment's domain `config` mapping, flattened).
   * On success *out is a new instance owned by the caller, to be released with destroy.
   * On failure *out is NULL and `error` holds one line naming the key or file and the problem.
   * [any-thread] */
  mra_status (*create)(const mra_config* config, mra_domain** out, mra_message_buffer error);
} mra_domain_factory;

/* ---- Optional extension: pictures of a search ------------------------------------------- */

#define MRA_EXTENSION_RENDER_PNG "mra.render_png/1"

/* What a picture shows. All arrays are owned by the host and valid for the call. */
typedef struct mra_render_request {
  uint32_t struct_size;
  const char* path;               /* PNG file to write */
  const int32_t* expanded_states; /* expanded_count * state_words words, in expansion order */
  const uint32_t* expanded_queue; /* the queue (0 = anchor) that expanded each state */
  uint32_t expanded_count;
  uint32_t queue_count;
  const int32_t* path_states; /* path_count * state_words words, start first; may be empty */
  uint32_t path_count;
} mra_render_request;

typedef struct mra_render_png_extension {
  uint32_t struct_size;
  /* Writes a picture of the current problem's search. [instance-thread] */
  mra_status (*render)(const mra_domain* self, const mra_render_request* request,
                       mra_message_buffer error);
} mra_render_png_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_DOMAIN_H */
