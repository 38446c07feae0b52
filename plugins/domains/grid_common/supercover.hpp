// Exact segment checks on grids of unit cells, for mra.continuous_space/1: cell c is the closed
// box [c, c + 1] in every coordinate, a point is valid when every cell whose box contains it is
// free, and a segment when every cell whose box it touches is free (its "supercover"). A segment
// through a corner touches all the cells around that corner, so the lattice's diagonal move
// between cell centres is valid exactly when the lattice allows it (no corner cutting), and a
// straight move touches only the two cells it joins.
//
// The traversal is Amanatides & Woo's (1987) stepping from boundary to boundary, visiting the
// points where the segment crosses a cell boundary and the open pieces between them; crossings
// of several coordinates within kTie of each other count as one crossing of all of them (a corner),
// which can only add cells, never skip one. No allocation: it runs inside a planner's inner loop.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace mra::grid_common {

// Parameter distance under which two boundary crossings are one (a corner).
constexpr double kTie = 1e-12;

namespace detail {

// Calls free(cell) for each combination of the candidate cells per dimension (one, or two when the
// coordinate lies on a boundary); false as soon as one is not free.
template <size_t N, class Free>
bool cells_free(const int64_t (&low)[N], const bool (&both)[N], Free& free) {
  for (unsigned mask = 0; mask < (1u << N); ++mask) {
    int64_t cell[N];
    bool skip = false;
    for (size_t i = 0; i < N; ++i) {
      const bool upper = (mask >> i) & 1u;
      if (upper && !both[i]) {
        skip = true;
        break;
      }
      cell[i] = low[i] + (upper ? 1 : 0);
    }
    if (!skip && !free(cell)) return false;
  }
  return true;
}

// The cells whose boxes contain point p: per dimension floor(p), and p - 1 too when p is an
// integer.
template <size_t N>
void point_cells(const double* p, int64_t (&low)[N], bool (&both)[N]) {
  for (size_t i = 0; i < N; ++i) {
    const double f = std::floor(p[i]);
    both[i] = f == p[i];
    low[i] = static_cast<int64_t>(f) - (both[i] ? 1 : 0);
  }
}

}  // namespace detail

// Whether every cell whose box contains `p` is free. `free(const int64_t* cell)` answers for any
// cell, off the grid included (blocked there). Non-finite coordinates are never valid.
template <size_t N, class Free>
bool point_free(const double* p, Free&& free) {
  for (size_t i = 0; i < N; ++i)
    if (!std::isfinite(p[i])) return false;
  int64_t low[N];
  bool both[N];
  detail::point_cells<N>(p, low, both);
  return detail::cells_free<N>(low, both, free);
}

// Whether every cell whose box the segment a-b touches is free.
template <size_t N, class Free>
bool segment_free(const double* a, const double* b, Free&& free) {
  for (size_t i = 0; i < N; ++i)
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) return false;
  if (!point_free<N>(a, free) || !point_free<N>(b, free)) return false;
  constexpr double kNever = std::numeric_limits<double>::infinity();
  double d[N], next_t[N];
  int64_t next_k[N];  // the next boundary each coordinate crosses
  int64_t low[N];
  bool both[N];
  for (size_t i = 0; i < N; ++i) {
    d[i] = b[i] - a[i];
    if (d[i] > 0) {
      next_k[i] = static_cast<int64_t>(std::floor(a[i])) + 1;
    } else if (d[i] < 0) {
      next_k[i] = static_cast<int64_t>(std::ceil(a[i])) - 1;
    } else {
      next_k[i] = 0;
    }
    next_t[i] = d[i] != 0 ? (static_cast<double>(next_k[i]) - a[i]) / d[i] : kNever;
  }
  // A still coordinate keeps the cells of its start throughout.
  detail::point_cells<N>(a, low, both);
  // The cell of a moving coordinate between crossings: below its next boundary when rising,
  // above it when falling.
  auto moving_cells = [&]() {
    for (size_t i = 0; i < N; ++i) {
      if (d[i] == 0) continue;
      both[i] = false;
      low[i] = d[i] > 0 ? next_k[i] - 1 : next_k[i];
    }
  };
  for (;;) {
    double t = kNever;
    for (size_t i = 0; i < N; ++i) t = next_t[i] < t ? next_t[i] : t;
    // The open piece up to the next crossing (or the end).
    moving_cells();
    if (!detail::cells_free<N>(low, both, free)) return false;
    if (t >= 1.0 - kTie) return true;  // the end point was checked first
    // The crossing: every coordinate crossing at (about) t sits on its boundary; the others keep
    // the open piece's cells.
    for (size_t i = 0; i < N; ++i) {
      if (next_t[i] > t + kTie) continue;
      low[i] = next_k[i] - 1;
      both[i] = true;
    }
    if (!detail::cells_free<N>(low, both, free)) return false;
    for (size_t i = 0; i < N; ++i) {
      if (next_t[i] > t + kTie) continue;
      next_k[i] += d[i] > 0 ? 1 : -1;
      next_t[i] = (static_cast<double>(next_k[i]) - a[i]) / d[i];
    }
  }
}

}  // namespace mra::grid_common
