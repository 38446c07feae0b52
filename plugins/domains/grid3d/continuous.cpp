// grid3d as a continuous space (mra.continuous_space/1): finest voxels are unit cubes, checks
// are exact cell traversals.
#include "grid3d.hpp"

#include "grid_common/supercover.hpp"

#include <cmath>

namespace mra::grid3d {

namespace {

// Cells off the grid are blocked: is_free says so for any int32, and a cell index past int32
// lies off every grid.
auto free_cell(const Grid3D& grid) {
  return [&grid](const int64_t* c) {
    for (int i = 0; i < 3; ++i)
      if (c[i] < 0 || c[i] >= Grid3D::kMaxSide) return false;
    return grid.is_free(static_cast<int32_t>(c[0]), static_cast<int32_t>(c[1]),
                        static_cast<int32_t>(c[2]));
  };
}

double distance(const double* a, const double* b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

void Grid3D::state_to_point(const int32_t* state, double* point) const {
  for (int i = 0; i < 3; ++i) point[i] = state[i] + 0.5;
}

bool Grid3D::point_valid(const double* point) const {
  return grid_common::point_free<3>(point, free_cell(*this));
}

bool Grid3D::motion_valid(const double* from, const double* to) const {
  return grid_common::segment_free<3>(from, to, free_cell(*this));
}

double Grid3D::motion_cost(const double* from, const double* to) const {
  return distance(from, to);
}

mra::sdk::ContinuousGoal Grid3D::continuous_goal() const {
  if (!has_problem_) throw mra::sdk::Error("get_goal: no problem is set");
  return {MRA_CONTINUOUS_GOAL_STATE, {goal_[0] + 0.5, goal_[1] + 0.5, goal_[2] + 0.5}, 0.0};
}

double Grid3D::goal_distance(const double* point) const {
  if (!has_problem_) throw mra::sdk::Error("goal_distance: no problem is set");
  const double goal[3] = {goal_[0] + 0.5, goal_[1] + 0.5, goal_[2] + 0.5};
  return distance(point, goal);
}

bool Grid3D::sample_goal(uint64_t, double* point) const {
  if (!has_problem_) throw mra::sdk::Error("sample_goal: no problem is set");
  for (int i = 0; i < 3; ++i) point[i] = goal_[i] + 0.5;
  return true;
}

}  // namespace mra::grid3d
