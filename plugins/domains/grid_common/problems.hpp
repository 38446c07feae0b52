// The problem sets of the grid domains: `kind: random` (seeded draws of distinct, optionally
// connected and distant pairs of states) and the first/count selection of `kind: scenario`.
#pragma once

#include <mra/sdk/config.hpp>
#include <mra/sdk/domain.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace mra::grid_common {

// Bounds rejection sampling: a map whose chosen space is nearly empty fails in well under a
// second instead of spinning.
constexpr uint64_t kMaxDrawsPerProblem = 1000000;
constexpr long long kMaxRandomProblems = 10000000;

// Exactly uniform on [0, n) and identical on every platform, unlike
// std::uniform_int_distribution, whose algorithm the standard leaves open.
inline uint64_t uniform_below(std::mt19937_64& rng, uint64_t n) {
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  const uint64_t limit = max - max % n;  // a multiple of n
  uint64_t r;
  do r = rng();
  while (r >= limit);
  return r % n;
}

// The checked keys of a `kind: random` problem set.
struct RandomRequest {
  long long count = 0;
  long long seed = 1;
  bool connected = true;
  double min_distance = 0.0;
  size_t level_index = 0;  // the lattice: 0 (finest) or the coarsest resolution's index
  std::string space_name;  // "the finest space (resolution 1)", for messages
};

// Throws mra::sdk::Error naming the key. `resolution_names` are the domain's, finest first.
RandomRequest parse_random_request(const mra::sdk::Config& problems,
                                   const std::vector<std::string>& resolution_names);
// Throws unless the chosen space holds a start and a different goal.
void check_state_count(const RandomRequest& request, uint64_t state_count);
// Throws the message of a problem (0-based index) that ran out of draws.
[[noreturn]] void give_up(const RandomRequest& request, long long problem);

// The request's problems for states of N coordinates. draw(rng, s) fills s with a candidate and
// says whether it lies in the space; component(s) labels connectivity (called only when the
// request wants connected pairs); distance(s, g) is compared against min_distance. The order of
// the draws is part of the output: a seed gives the same problems on every platform.
template <size_t N, class Draw, class Component, class Distance>
std::vector<mra::sdk::Problem> draw_problems(const RandomRequest& request, Draw&& draw,
                                             Component&& component, Distance&& distance) {
  std::mt19937_64 rng(static_cast<uint64_t>(request.seed));
  std::vector<mra::sdk::Problem> out;
  out.reserve(static_cast<size_t>(request.count));
  for (long long i = 0; i < request.count; ++i) {
    uint64_t draws = 0;
    int32_t s[N], g[N];
    for (;;) {
      do {
        if (++draws > kMaxDrawsPerProblem) give_up(request, i);
      } while (!draw(rng, s));
      do {
        if (++draws > kMaxDrawsPerProblem) give_up(request, i);
      } while (!draw(rng, g));
      if (std::equal(s, s + N, g)) continue;
      if (request.connected && component(s) != component(g)) continue;
      if (distance(s, g) < request.min_distance) continue;
      break;
    }
    out.push_back(mra::sdk::Problem{{s, s + N}, {g, g + N}, -1.0});
  }
  return out;
}

// The checked keys of a `kind: scenario` problem set.
struct ScenarioRequest {
  std::string path;
  long long first = 0;
  bool has_count = false;
  long long count = 0;
};

// Throws mra::sdk::Error naming the key.
ScenarioRequest parse_scenario_request(const mra::sdk::Config& problems);
// Opens the scenario file and reads its line 1, which must say 'version 1'.
std::ifstream open_scenario(const std::string& path);
// The rows [first, first + count) of all the file's rows; throws when they are not all there.
std::vector<mra::sdk::Problem> select_scenario_rows(const std::vector<mra::sdk::Problem>& rows,
                                                    const ScenarioRequest& request);

}  // namespace mra::grid_common
