// The host side of mra.continuous_space/1 and mra.grid_occupancy/1: the checked readers of the
// loader (mra/loader/extensions.hpp) under the host's names, and the independent check of a
// continuous path, the counterpart of the lattice path check.
#pragma once

#include <mra/loader/extensions.hpp>
#include <mra/loader/plugin_loader.hpp>

#include "experiment.hpp"
#include "planners/planner.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mra::host {

using loader::ContinuousSpace;
using loader::covers;
using loader::extension_failure;
using loader::GridOccupancy;

// The error of a planner kind that needs an extension the domain lacks.
std::string missing_extension(const std::string& label, const std::string& algorithm,
                              const char* extension, const loader::AbiDomain& domain);

// The checked wrapper `find(domain)` returns (a std::unique_ptr) for planner `config`: a
// malformed extension (PluginError) and a missing one are InputErrors at the planner's line.
template <class Find>
auto require_extension(const PlannerConfig& config, const loader::AbiDomain& domain,
                       const char* extension, Find&& find) {
  decltype(find(domain)) found;
  try {
    found = find(domain);
  } catch (const loader::PluginError& ex) {
    throw InputError(config.location.where() + ": planner '" + config.label + "': " + ex.what());
  }
  if (!found)
    throw InputError(config.location.where() + ": " +
                     missing_extension(config.label, config.algorithm, extension, domain));
  return found;
}

// A continuous planner's solved result from its path `out.points`: path_length, the cost as
// the sum of the domain's motion costs, status solved.
void fill_continuous_result(PlannerResult& out, const ContinuousSpace& space);

// Independent check of a continuous path (`points`: count * dimension values): it begins at the
// start state's point, every point is valid, every motion between consecutive points is valid
// by the domain's own motion check, it ends in the goal, and the costs of its motions (in the
// domain's metric) sum to `cost` within 1e-9 relative. Empty when all holds; else why not.
std::string check_continuous_path(const ContinuousSpace& space, const std::vector<double>& points,
                                  const int32_t* start, double cost);

}  // namespace mra::host
