/*
 * mra ABI 3.0 domain extension "mra.post_process/1" (and, for the plugins written when both
 * lived here, "mra.trial_stats/1" through ext/trial_stats.h).
 *
 * post_process: a domain that can improve a solved path after the search (shortcut smoothing of
 * a joint path) returns an mra_post_process_extension from get_extension(self,
 * MRA_EXTENSION_POST_PROCESS). The host calls it on every solved, checked path of any planner
 * and records the processed cost beside the raw one, and the processed path beside the raw one.
 * A processed path need not consist of successors: its steps are the domain's own motions (a
 * straight joint-space segment). The host checks every step before it keeps the path: with the
 * domain's mra.continuous_space/1, each segment by motion_valid and the cost as the sum of
 * motion_cost; without it, each step as one of the domain's moves.
 *
 * Extensions version themselves by their id: an incompatible change takes a new id.
 */
#ifndef MRA_ABI_EXT_POST_PROCESS_H
#define MRA_ABI_EXT_POST_PROCESS_H

#include "../domain.h"
#include "trial_stats.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_POST_PROCESS "mra.post_process/1"

/* One path to process. Caller-owned, arrays included. */
typedef struct mra_post_process_request {
  uint32_t struct_size;
  const int32_t* path_states; /* in: path_count * state_words words, start first, goal last */
  uint32_t path_count;        /* in: >= 1 */
  uint64_t seed;              /* in: the trial's seed; the domain draws its randomness from it */
  /* out: the processed path, at most path_count states (room for path_count * state_words
   * words), starting at the path's start and ending at a goal state. */
  int32_t* processed_states;
  uint32_t processed_count; /* out: 1..path_count */
  double processed_cost;    /* out: its cost in the domain's units, finite and >= 0 */
} mra_post_process_request;

/* One continuous path to process: waypoints of the domain's mra.continuous_space/1 (the paths
 * of RRT-Connect, RRT* and QDTree). Caller-owned, arrays included. */
typedef struct mra_post_process_points_request {
  uint32_t struct_size;
  const double* path_points; /* in: path_count * dimension values, start first, goal last */
  uint32_t path_count;       /* in: >= 1 */
  uint32_t dimension;        /* in: the continuous space's dimension */
  uint64_t seed;             /* in: the trial's seed */
  /* out: the processed path, at most path_count points (room for path_count * dimension
   * values), starting at the path's first point and ending in the goal; each motion between
   * consecutive points valid by the extension's motion_valid. */
  double* processed_points;
  uint32_t processed_count; /* out: 1..path_count */
  double processed_cost;    /* out: the sum of its motion costs, finite and >= 0 */
} mra_post_process_points_request;

typedef struct mra_post_process_extension {
  uint32_t struct_size;
  /* Processes the current problem's solved path. On failure the message is the instance's
   * last_error. [instance-thread] */
  mra_status (*process)(const mra_domain* self, mra_post_process_request* request);
  /* Appended (read only when struct_size covers it): processes a continuous path the same way,
   * or NULL when the domain processes lattice paths only. The host checks the result with the
   * continuous path check. [instance-thread] */
  mra_status (*process_points)(const mra_domain* self, mra_post_process_points_request* request);
} mra_post_process_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_EXT_POST_PROCESS_H */
