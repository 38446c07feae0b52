// grid3d projected onto its ground plane (mra.projection/1): low states are columns (x, y).
#include "grid3d.hpp"

#include <cmath>

namespace mra::grid3d {

void Grid3D::build_open_columns() {
  Bitset open(size_t{size_x_} * size_y_);
  for (uint32_t cy = 0; cy < size_y_; ++cy)
    for (uint32_t cx = 0; cx < size_x_; ++cx)
      for (uint32_t z = 0; z < size_z_; ++z)
        if (is_free(int32_t(cx), int32_t(cy), int32_t(z))) {
          open.set(size_t{cy} * size_x_ + cx);
          break;
        }
  open_columns_ = std::move(open);
}

bool Grid3D::column_open(int32_t x, int32_t y) const {
  const uint32_t ux = static_cast<uint32_t>(x), uy = static_cast<uint32_t>(y);
  if (ux >= size_x_ || uy >= size_y_) return false;
  return open_columns_.test(size_t{uy} * size_x_ + ux);
}

mra::sdk::ProjectionInfo Grid3D::projection_info() const { return {2, 8, size_z_}; }

void Grid3D::project(const int32_t* state, int32_t* low) const {
  low[0] = state[0];
  low[1] = state[1];
}

uint32_t Grid3D::lift(const int32_t* low, uint32_t capacity, int32_t* states) const {
  uint32_t count = 0;
  for (uint32_t z = 0; z < size_z_ && count < capacity; ++z) {
    if (!is_free(low[0], low[1], int32_t(z))) continue;
    states[3 * count] = low[0];
    states[3 * count + 1] = low[1];
    states[3 * count + 2] = int32_t(z);
    ++count;
  }
  return count;
}

uint32_t Grid3D::expand_low(const int32_t* low, uint32_t capacity, int32_t* states,
                            double* costs) const {
  constexpr double kSqrt2 = 1.41421356237309504880;
  const int32_t x = low[0], y = low[1];
  uint32_t count = 0;
  if (!column_open(x, y)) return 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx == 0 && dy == 0) || !column_open(x + dx, y + dy)) continue;
      if (dx != 0 && dy != 0 && !(column_open(x + dx, y) && column_open(x, y + dy))) continue;
      if (count >= capacity) throw mra::sdk::BatchFull();
      states[2 * count] = x + dx;
      states[2 * count + 1] = y + dy;
      costs[count] = dx != 0 && dy != 0 ? kSqrt2 : 1.0;
      ++count;
    }
  return count;
}

double Grid3D::low_heuristic(const int32_t* low) const {
  if (!has_problem_) throw mra::sdk::Error("low_heuristic: no problem is set");
  // The plane's Euclidean distance: below both 3D heuristics, consistent for the low moves.
  return std::hypot(double(low[0] - goal_[0]), double(low[1] - goal_[1]));
}

double Grid3D::low_distance(const int32_t* a, const int32_t* b) const {
  return std::hypot(double(a[0] - b[0]), double(a[1] - b[1]));
}

void Grid3D::goal_projection(int32_t* low) const {
  if (!has_problem_) throw mra::sdk::Error("goal_projection: no problem is set");
  low[0] = goal_[0];
  low[1] = goal_[1];
}

}  // namespace mra::grid3d
