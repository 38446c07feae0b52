// Shortcut smoothing of a waypoint path: a randomised shortcutter that replaces the stretch
// between two waypoints with the straight joint-space segment when that segment is valid and
// cheaper. The result is a subsequence of the input (first and last kept), so it never grows.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace mra::pr2arm {

// `n` waypoints 0..n-1; cost(i, j) is the straight segment's cost from i to j, valid(i, j)
// whether that segment is free. Tries `attempts` random pairs of the kept waypoints, then one
// greedy pass from the start (the farthest valid waypoint from each kept one). Returns the kept
// indices, ascending.
std::vector<uint32_t> shortcut(uint32_t n, const std::function<double(uint32_t, uint32_t)>& cost,
                               const std::function<bool(uint32_t, uint32_t)>& valid,
                               uint32_t attempts, std::mt19937_64& rng);

}  // namespace mra::pr2arm
