// Domain configs and problem sets for domains compiled into a test (any SDK domain class with a
// constructor from mra::sdk::Config and load_problems).
#pragma once

#include <mra/sdk/config.hpp>
#include <mra/sdk/domain.hpp>

#include <string>
#include <utility>
#include <vector>

namespace mra::test {

using Keys = std::vector<std::pair<std::string, std::string>>;

inline mra::sdk::Config config_of(Keys entries) { return mra::sdk::Config(std::move(entries), ""); }

// A domain on `map` with the keys `more` (the map key goes last).
template <class Domain>
Domain make_domain(const std::string& map, Keys more = {}) {
  more.emplace_back("map", map);
  return Domain(config_of(std::move(more)));
}

// Problems of `kind: random` with the keys `keys` (the kind goes last).
template <class Domain>
std::vector<mra::sdk::Problem> random_problems(Domain& domain, Keys keys) {
  keys.emplace_back("kind", "random");
  return domain.load_problems(config_of(std::move(keys)));
}

// `count` random problems drawn with `seed` on `lattice` ("finest" or "coarsest").
template <class Domain>
std::vector<mra::sdk::Problem> random_problems(Domain& domain, int count, int seed,
                                               const std::string& lattice) {
  return domain.load_problems(config_of(Keys{{"kind", "random"},
                                             {"count", std::to_string(count)},
                                             {"seed", std::to_string(seed)},
                                             {"lattice", lattice}}));
}

// The problems of the scenario file `file`, with the keys `keys` (kind and file go last).
template <class Domain>
std::vector<mra::sdk::Problem> scenario(Domain& domain, const std::string& file, Keys keys = {}) {
  keys.emplace_back("kind", "scenario");
  keys.emplace_back("file", file);
  return domain.load_problems(config_of(std::move(keys)));
}

}  // namespace mra::test
