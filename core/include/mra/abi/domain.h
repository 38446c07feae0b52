/*
 * mra C plugin ABI 3.0: domains.
 *
 * A domain is a discretised planning space seen at several resolutions. A state is a fixed
 * number of int32 words expressed at the finest resolution, so states of different resolutions
 * that coincide are the same words, and the host can hash and compare them without knowing what
 * they mean. Resolution 0 is the finest.
 *
 * Problems belong to the domain. load_problems reads the experiment's `problems` tree and keeps
 * the list; set_problem(index) makes one current. The start of a problem is a state. The goal
 * is the domain's own (a state, a region, a pose with a tolerance): the host only ever sees it as
 * a text form, and recognises goal states by MRA_STATE_FLAG_GOAL. A goal state may lie in no
 * resolution's space (space mask 0, e.g. an IK "snap" successor off every lattice): the search
 * reaches it and never expands it.
 *
 * Heuristics: a domain offers heuristic_count >= 1 heuristics; every successor and every
 * evaluated state carries one value per heuristic. Heuristic 0 is the anchor's: it must be
 * admissible and consistent (h0(goal) = 0, h0(s) <= c(s, s') + h0(s')), which is what bounds
 * MRA*'s cost by w2 times the optimum; `mra validate` checks it. The others may be inadmissible.
 *
 * Life cycle (all calls on one instance come from one thread at a time):
 *   factory->create -> load_problems -> (problem_get | set_problem -> (expand | evaluate)*)*
 *   -> destroy. After any call that returns a status other than MRA_OK, last_error describes it.
 */
#ifndef MRA_ABI_DOMAIN_H
#define MRA_ABI_DOMAIN_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Factory id passed to mra_plugin_entry.get_factory to obtain an mra_domain_factory. */
#define MRA_DOMAIN_FACTORY_ID "mra.domain_factory/3"

/* Bit set in the flags of a state that satisfies the goal of the current problem. */
#define MRA_STATE_FLAG_GOAL 1u

/* The most resolutions a domain may offer: space masks are 32-bit. */
#define MRA_MAX_RESOLUTIONS 32u
/* The most heuristics a domain may offer. */
#define MRA_MAX_HEURISTICS 16u

/* Static facts about a domain instance, filled by mra_domain.get_info. */
typedef struct mra_domain_info {
  uint32_t struct_size;
  uint32_t state_words;      /* int32 words per state, >= 1 */
  uint32_t resolution_count; /* 1..MRA_MAX_RESOLUTIONS; index 0 is the finest */
  uint32_t max_successors;   /* upper bound on successors of one expand call, any resolution */
  /* resolution_count names ("1", "7", "21"), by which experiment files select resolutions. */
  const char* const* resolution_names;
  uint32_t heuristic_count; /* 1..MRA_MAX_HEURISTICS; index 0 is the anchor's, admissible */
  /* heuristic_count names ("octile", "bfs3d"), by which experiment files select heuristics. */
  const char* const* heuristic_names;
  /* All pointers written here are owned by the domain and stay valid until destroy. */
} mra_domain_info;

/* A host-owned buffer of successors, structure of arrays, reused on every expansion.
 * The host allocates every array with room for `capacity` entries (states: capacity *
 * state_words words; heuristics: capacity * heuristic_count values) and sets count = 0. The
 * domain appends entries and sets count; it must never write past capacity (it returns
 * MRA_ERROR_BUFFER_TOO_SMALL instead). The host checks every value it reads back: a count past
 * capacity, a cost that is not finite and > 0, a heuristic that is not finite and >= 0 or a mask
 * bit past resolution_count ends the trial as an error naming the plugin, the call and the state.
 */
typedef struct mra_successor_batch {
  uint32_t struct_size;
  uint32_t capacity;
  uint32_t count;           /* out: number of successors written */
  uint32_t heuristic_count; /* in: values per successor in `heuristics` (the domain's count) */
  int32_t* states;          /* out: count * state_words words */
  double* costs;            /* out: edge cost c(s, s'), finite and > 0 */
  /* out: h_k(s') for the current problem at [i * heuristic_count + k], finite and >= 0 */
  double* heuristics;
  uint32_t* space_masks; /* out: bit r set iff s' lies in the space of resolution r */
  uint32_t* flags;       /* out: MRA_STATE_FLAG_* */
} mra_successor_batch;

/* What the host reads of one problem. Caller-owned; the domain fills it. */
typedef struct mra_problem {
  uint32_t struct_size;
  int32_t* start; /* in: a caller array of state_words; out: the start state */
  /* out: the known optimal cost (e.g. from a benchmark scenario), or a negative value when
   * unknown or no longer valid (a scenario on an upscaled map). */
  double reference_cost;
  /* out: the goal's text form for records ("(12, 40)", "region x 10..20", "pose ... +/- 2 cm"),
   * truncated to the buffer's capacity. */
  mra_message_buffer goal_text;
} mra_problem;

typedef struct mra_domain mra_domain;

/* The vtable of a domain instance. Every function takes the instance it belongs to as `self`.
 * Every function pointer is required (the host refuses a vtable with a NULL one, or whose
 * struct_size does not cover them), except get_extension, which may be NULL. */
struct mra_domain {
  uint32_t struct_size;
  void* plugin_data; /* owned by the plugin; the host never touches it */

  /* Fills caller-owned *info (struct_size set by the caller). [instance-thread] */
  mra_status (*get_info)(const mra_domain* self, mra_domain_info* info);

  /* Reads the problems that `config` (the experiment's `problems` tree) describes and makes them
   * the instance's problem list, replacing any previous one. *count receives their number.
   * Long: poll host->should_stop. [instance-thread] */
  mra_status (*load_problems)(const mra_domain* self, const mra_config* config, uint32_t* count);

  /* Describes problem `index` (< count of the last load_problems) into caller-owned *problem.
   * [instance-thread] */
  mra_status (*problem_get)(const mra_domain* self, uint32_t index, mra_problem* problem);

  /* Makes problem `index` current: heuristics and goal flags refer to it from now on. Fails
   * when its start or goal is invalid (blocked, out of bounds). May precompute (poll
   * host->should_stop). [instance-thread] */
  mra_status (*set_problem)(const mra_domain* self, uint32_t index);

  /* Appends to `out` every valid successor of `state` under the action set of `resolution`,
   * with its cost, heuristics, space mask and flags. `state` is a state the domain produced
   * (a problem start or a successor). When `state` does not lie in the space of `resolution`,
   * the domain writes no successors and returns MRA_OK: the host never asks for that, but
   * checkers may. Deterministic: the same call gives the same batch. [instance-thread] */
  mra_status (*expand)(const mra_domain* self, const int32_t* state, uint32_t resolution,
                       mra_successor_batch* out);

  /* For `count` states laid out contiguously in `states`, writes their heuristics
   * (count * heuristic_count values, state-major), space masks and flags into the caller-owned
   * arrays. [instance-thread] */
  mra_status (*evaluate)(const mra_domain* self, const int32_t* states, uint32_t count,
                         double* heuristics, uint32_t* space_masks, uint32_t* flags);

  /* Writes a short human-readable form of `state` ("(12, 40)") into the caller's `text`
   * buffer, truncated to its capacity. [instance-thread] */
  mra_status (*state_to_text)(const mra_domain* self, const int32_t* state,
                              mra_message_buffer text);

  /* Returns the extension struct registered under `extension_id` (see abi/ext/), owned by the
   * plugin and valid until destroy, or NULL when the domain does not offer it. May itself be
   * NULL. [instance-thread] */
  const void* (*get_extension)(const mra_domain* self, const char* extension_id);

  /* Describes the last failed call on this instance: copies its one-line message into
   * error->message and sets error->node to the configuration node at fault (only for
   * load_problems; NULL otherwise). [instance-thread] */
  void (*last_error)(const mra_domain* self, mra_error* error);

  /* Releases the instance and everything it owns; `self` is invalid afterwards.
   * [instance-thread] */
  void (*destroy)(const mra_domain* self);
};

/* Creates domain instances. Owned by the plugin, static for the library's lifetime. */
typedef struct mra_domain_factory mra_domain_factory;
struct mra_domain_factory {
  uint32_t struct_size;
  /* The number of domain plugins this factory creates. [any-thread] */
  uint32_t (*count)(const mra_domain_factory* factory);
  /* The descriptor of plugin `index` (< count), static for the library's lifetime.
   * [any-thread] */
  const mra_plugin_descriptor* (*get_descriptor)(const mra_domain_factory* factory, uint32_t index);
  /* Creates an instance of the plugin `plugin_id` (one of the descriptors' ids) from `config`
   * (the experiment's domain `config` tree). `host` stays valid until the instance is
   * destroyed. On success *out is a new instance owned by the caller, to be released with
   * destroy. On failure *out is NULL and *error holds one line and the node at fault; an
   * unknown id is MRA_ERROR_NOT_FOUND. [any-thread] */
  mra_status (*create)(const mra_domain_factory* factory, const mra_host* host,
                       const char* plugin_id, const mra_config* config, mra_domain** out,
                       mra_error* error);
};

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_DOMAIN_H */
