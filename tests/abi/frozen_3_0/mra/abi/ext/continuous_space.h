/*
 * mra ABI 3.0 domain extension "mra.continuous_space/1": the domain's space as a continuous one,
 * for planners that sample it (RRT-Connect, RRT*) or cut across it (QDTree's waypoints).
 *
 * A domain that offers it returns an mra_continuous_space_extension from
 * get_extension(self, MRA_EXTENSION_CONTINUOUS_SPACE). Extensions version themselves by their
 * id: an incompatible change takes a new id ("mra.continuous_space/2"); a compatible one appends
 * fields, which a reader uses only when struct_size covers them.
 *
 * The space: `dimension` real coordinates, each within [lower, upper]. A wrapping dimension (a
 * continuous joint) is periodic with period upper - lower: lower and upper are the same point,
 * and a motion along it takes the shorter way round. A point is one array of `dimension`
 * doubles; a motion is the straight segment between two points (along the shorter arc on
 * wrapping dimensions). The lattice's states are points of this space (state_to_point), and the
 * checks below are the lattice's own: the same obstacles, the same metric.
 *
 * Every function is [instance-thread] (like the domain's other calls) and refers to the current
 * problem where it involves the goal (after set_problem). Every array is the caller's and holds
 * `dimension` values unless said otherwise. On a status other than MRA_OK the message is the
 * instance's last_error. The host checks every value it reads back (finite, in range).
 */
#ifndef MRA_ABI_EXT_CONTINUOUS_SPACE_H
#define MRA_ABI_EXT_CONTINUOUS_SPACE_H

#include "../domain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_CONTINUOUS_SPACE "mra.continuous_space/1"

/* The most dimensions a continuous space may have. */
#define MRA_CONTINUOUS_MAX_DIMENSION 64u

/* Kinds of goal. */
#define MRA_CONTINUOUS_GOAL_STATE 1u  /* one point: a path must end exactly there */
#define MRA_CONTINUOUS_GOAL_REGION 2u /* a region: goal_distance <= tolerance; sampled */

/* Static facts of the space, filled by get_info. */
typedef struct mra_continuous_info {
  uint32_t struct_size;
  uint32_t dimension; /* 1..MRA_CONTINUOUS_MAX_DIMENSION */
  /* dimension values each, owned by the domain and valid until destroy; lower[i] < upper[i],
   * both finite. */
  const double* lower;
  const double* upper;
  const uint8_t* wraps; /* dimension flags: nonzero when dimension i wraps */
  /* How motion_valid checks a segment: 0 when exactly (a grid's cell traversal), else the
   * largest gap, in the coordinates' max-norm, between the points it checks. Recorded by the
   * host so results say what "valid" meant. Finite, >= 0. */
  double motion_resolution;
} mra_continuous_info;

/* The current problem's goal, filled by get_goal. */
typedef struct mra_continuous_goal {
  uint32_t struct_size;
  uint32_t kind; /* out: MRA_CONTINUOUS_GOAL_STATE or MRA_CONTINUOUS_GOAL_REGION */
  /* in: a caller array of dimension values; out: the goal point (STATE), or one valid point of
   * the region (REGION). */
  double* point;
  /* out, REGION only: a point q satisfies the goal when goal_distance(q) <= tolerance. Finite,
   * >= 0. */
  double tolerance;
} mra_continuous_goal;

typedef struct mra_continuous_space_extension {
  uint32_t struct_size;
  /* Fills caller-owned *info (struct_size set by the caller). */
  mra_status (*get_info)(const mra_domain* self, mra_continuous_info* info);
  /* Writes the point a lattice state stands for (a cell's centre) to `point`. `state` is a state
   * the domain produced (a problem start or a successor). */
  mra_status (*state_to_point)(const mra_domain* self, const int32_t* state, double* point);
  /* *valid = 1 when `point` is inside the bounds and collision-free, else 0. */
  mra_status (*point_valid)(const mra_domain* self, const double* point, int32_t* valid);
  /* *valid = 1 when every point of the motion from -> to is valid (see motion_resolution), else
   * 0. Symmetric. */
  mra_status (*motion_valid)(const mra_domain* self, const double* from, const double* to,
                             int32_t* valid);
  /* The cost of the motion from -> to in the lattice's own metric (Euclidean length for grids,
   * Manhattan joint distance for an arm): finite, >= 0, and no more than the cost of any chain of
   * motions between the same points. The cost of a path is the sum over its motions. */
  mra_status (*motion_cost)(const mra_domain* self, const double* from, const double* to,
                            double* cost);
  /* Describes the current problem's goal into caller-owned *goal. */
  mra_status (*get_goal)(const mra_domain* self, mra_continuous_goal* goal);
  /* *distance = how far `point` is from the goal (0 inside a region; for a STATE goal, the
   * distance to it), finite, >= 0, in the coordinates the tolerance is given in. */
  mra_status (*goal_distance)(const mra_domain* self, const double* point, double* distance);
  /* Writes a valid goal point drawn deterministically from `draw` (the same draw gives the same
   * point) to `point`, for planners that grow a tree from the goal. MRA_ERROR_NOT_FOUND when
   * this draw gave none (an IK attempt that failed): the caller may try another draw. A STATE
   * goal returns its point for every draw. */
  mra_status (*sample_goal)(const mra_domain* self, uint64_t draw, double* point);
} mra_continuous_space_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_EXT_CONTINUOUS_SPACE_H */
