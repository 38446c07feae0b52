/*
 * mra ABI 3.0 domain extension "mra.projection/1": a low-dimensional projection of the domain's
 * states, for planning with adaptive dimensionality (WA-AD: Gochev, Safonova & Likhachev, ICAPS
 * 2013), which searches the low-dimensional space except in regions where it needs the full one.
 *
 * A domain that offers it returns an mra_projection_extension from
 * get_extension(self, MRA_EXTENSION_PROJECTION). Extensions version themselves by their id: an
 * incompatible change takes a new id ("mra.projection/2"); a compatible one appends fields,
 * which a reader uses only when struct_size covers them.
 *
 * A low-dimensional state is `low_words` int32 words. project() maps a (full) state, as the
 * domain's expand produces it at resolution 0, to one; lift() goes back, listing the full states
 * that project onto it. The low-dimensional transitions must never cost more than a full one:
 * for every full move s -> s' (resolution 0), project(s') equals project(s) or is one of its low
 * successors at a cost of at most c(s, s'), and low_heuristic is consistent for the low moves
 * (hence, by the first rule, for the full ones too). That is what bounds WA-AD's cost.
 *
 * Every function is [instance-thread] and refers to the current problem where it involves the
 * goal. Arrays are the caller's; on a status other than MRA_OK the message is the instance's
 * last_error.
 */
#ifndef MRA_ABI_EXT_PROJECTION_H
#define MRA_ABI_EXT_PROJECTION_H

#include "../domain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_PROJECTION "mra.projection/1"

/* Filled by get_info. */
typedef struct mra_projection_info {
  uint32_t struct_size;
  uint32_t low_words;          /* 1..state_words */
  uint32_t max_low_successors; /* upper bound on expand_low's count */
  uint32_t max_lifted;         /* upper bound on lift's count */
} mra_projection_info;

typedef struct mra_projection_extension {
  uint32_t struct_size;
  mra_status (*get_info)(const mra_domain* self, mra_projection_info* info);
  /* Writes the low_words words of the projection of `state` to `low`. */
  mra_status (*project)(const mra_domain* self, const int32_t* state, int32_t* low);
  /* Writes the full states (state_words words each) that project onto `low` and are valid, at
   * most `capacity`, to `states`, and their number to *count. */
  mra_status (*lift)(const mra_domain* self, const int32_t* low, uint32_t capacity, int32_t* states,
                     uint32_t* count);
  /* The low moves from `low`: at most `capacity` successors (low_words words each) to `states`
   * with their costs (finite, > 0), their number to *count. */
  mra_status (*expand_low)(const mra_domain* self, const int32_t* low, uint32_t capacity,
                           int32_t* states, double* costs, uint32_t* count);
  /* *h = the low heuristic of `low` to the current goal (finite, >= 0). */
  mra_status (*low_heuristic)(const mra_domain* self, const int32_t* low, double* h);
  /* *distance = the distance between two low states, by which regions and tunnels are measured
   * (finite, >= 0, 0 only for equal states). */
  mra_status (*low_distance)(const mra_domain* self, const int32_t* a, const int32_t* b,
                             double* distance);
  /* Writes the projection of the current goal (a representative, for a region) to `low`. */
  mra_status (*goal_projection)(const mra_domain* self, int32_t* low);
} mra_projection_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_EXT_PROJECTION_H */
