/*
 * mra ABI 3.0 domain extension "mra.grid_occupancy/1": a 2D domain's finest grid as occupancy,
 * for planners that decompose the map themselves (QDTree's quadtree) instead of expanding
 * lattice states.
 *
 * A domain that offers it returns an mra_grid_occupancy_extension from
 * get_extension(self, MRA_EXTENSION_GRID_OCCUPANCY). Extensions version themselves by their id:
 * an incompatible change takes a new id ("mra.grid_occupancy/2"); a compatible one appends
 * fields, which a reader uses only when struct_size covers them.
 *
 * The grid is width x height cells, cell (x, y) with 0 <= x < width, 0 <= y < height. When the
 * domain also offers mra.continuous_space/1, cell (x, y) is the unit square [x, x + 1] x
 * [y, y + 1] of that space's first two coordinates, so a planner can turn cells into waypoints.
 * The grid may be larger than anything the domain keeps in memory (an upscaled map): it is read
 * a row at a time, never handed over whole.
 *
 * Every function is [instance-thread]. On a status other than MRA_OK the message is the
 * instance's last_error.
 */
#ifndef MRA_ABI_EXT_GRID_OCCUPANCY_H
#define MRA_ABI_EXT_GRID_OCCUPANCY_H

#include "../domain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MRA_EXTENSION_GRID_OCCUPANCY "mra.grid_occupancy/1"

/* Filled by get_info. */
typedef struct mra_grid_occupancy_info {
  uint32_t struct_size;
  uint32_t width;  /* >= 1 */
  uint32_t height; /* >= 1 */
} mra_grid_occupancy_info;

typedef struct mra_grid_occupancy_extension {
  uint32_t struct_size;
  /* Fills caller-owned *info (struct_size set by the caller). */
  mra_status (*get_info)(const mra_domain* self, mra_grid_occupancy_info* info);
  /* Writes `count` bytes to the caller's `free_cells`: 1 when cell (x0 + i, y) is free, 0 when
   * blocked. One cell is a row of count 1. MRA_ERROR_INVALID_ARGUMENT when the cells leave the
   * grid. */
  mra_status (*read_row)(const mra_domain* self, uint32_t y, uint32_t x0, uint32_t count,
                         uint8_t* free_cells);
  /* The cell a lattice state lies in (`state` as the domain produced it). */
  mra_status (*state_to_cell)(const mra_domain* self, const int32_t* state, uint32_t* x,
                              uint32_t* y);
} mra_grid_occupancy_extension;

#ifdef __cplusplus
}
#endif

#endif /* MRA_ABI_EXT_GRID_OCCUPANCY_H */
