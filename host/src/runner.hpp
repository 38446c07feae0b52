// Runs an experiment: loads its plugins, validates every problem, then runs each planner on
// each problem, checking and recording every trial as it finishes.
#pragma once

#include "experiment.hpp"
#include "results.hpp"

#include <mra/loader/plugin_loader.hpp>
#include <mra/search/path_check.hpp>
#include <mra/search/search.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace mra::host {

struct RunOptions {
  std::string output_dir;  // overrides the experiment's when non-empty
  bool resume = false;
  bool quiet = false;
};

// Re-derives every step of `path` from the domain's own successors under `resolutions` (a mask
// of domain resolution indices) and sums the step costs. Returns an empty string when the path
// starts at `start`, ends at a goal state and its summed cost matches `cost`; otherwise the
// reason it does not.
std::string check_path(const loader::AbiDomain& domain, const std::vector<int32_t>& path,
                       uint32_t path_length, const int32_t* start, double cost,
                       uint32_t resolutions);

// Returns the process exit code: 0 when every trial ran (whatever it found), 1 when some
// trial ended in an error. Bad input throws InputError or loader::PluginError.
int run_experiment(const Experiment& experiment, const RunOptions& options, std::ostream& log);

}  // namespace mra::host
