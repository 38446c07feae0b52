// grid2d as a continuous space (mra.continuous_space/1) and as occupancy
// (mra.grid_occupancy/1): finest cells are unit squares, checks are exact cell traversals.
#include "grid2d.hpp"

#include "grid_common/supercover.hpp"

#include <cmath>

namespace mra::grid2d {

namespace {

// Cells off the grid are blocked: is_free says so for any int32, and a cell index past int32
// lies off every grid.
template <class Grid>
auto free_cell(const Grid& grid) {
  return [&grid](const int64_t* c) {
    if (c[0] < 0 || c[1] < 0 || c[0] >= Grid2D::kMaxSide || c[1] >= Grid2D::kMaxSide) return false;
    return grid.is_free(static_cast<int32_t>(c[0]), static_cast<int32_t>(c[1]));
  };
}

}  // namespace

void Grid2D::state_to_point(const int32_t* state, double* point) const {
  point[0] = state[0] + 0.5;
  point[1] = state[1] + 0.5;
}

bool Grid2D::point_valid(const double* point) const {
  return grid_common::point_free<2>(point, free_cell(*this));
}

bool Grid2D::motion_valid(const double* from, const double* to) const {
  return grid_common::segment_free<2>(from, to, free_cell(*this));
}

double Grid2D::motion_cost(const double* from, const double* to) const {
  return std::hypot(to[0] - from[0], to[1] - from[1]);
}

mra::sdk::ContinuousGoal Grid2D::continuous_goal() const {
  if (!has_problem_) throw mra::sdk::Error("get_goal: no problem is set");
  return {MRA_CONTINUOUS_GOAL_STATE, {goal_x_ + 0.5, goal_y_ + 0.5}, 0.0};
}

double Grid2D::goal_distance(const double* point) const {
  if (!has_problem_) throw mra::sdk::Error("goal_distance: no problem is set");
  return std::hypot(point[0] - (goal_x_ + 0.5), point[1] - (goal_y_ + 0.5));
}

bool Grid2D::sample_goal(uint64_t, double* point) const {
  if (!has_problem_) throw mra::sdk::Error("sample_goal: no problem is set");
  point[0] = goal_x_ + 0.5;
  point[1] = goal_y_ + 0.5;
  return true;
}

void Grid2D::read_occupancy_row(uint32_t y, uint32_t x0, uint32_t count,
                                uint8_t* free_cells) const {
  for (uint32_t i = 0; i < count; ++i)
    free_cells[i] = is_free(static_cast<int32_t>(x0 + i), static_cast<int32_t>(y)) ? 1 : 0;
}

void Grid2D::state_to_cell(const int32_t* state, uint32_t* x, uint32_t* y) const {
  *x = static_cast<uint32_t>(state[0]);
  *y = static_cast<uint32_t>(state[1]);
}

}  // namespace mra::grid2d
