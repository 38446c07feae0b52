#include "grid_common/problems.hpp"

#include "grid_common/text.hpp"

#include <cmath>
#include <sstream>

namespace mra::grid_common {

using mra::sdk::Config;
using mra::sdk::Error;
using mra::sdk::Problem;

RandomRequest parse_random_request(const Config& problems,
                                   const std::vector<std::string>& resolution_names) {
  problems.reject_unknown_keys({"kind", "count", "seed", "lattice", "connected", "min_distance"});
  RandomRequest request;
  request.count = Config::parse_int("count", problems.require("count"));
  if (request.count < 1 || request.count > kMaxRandomProblems)
    throw Error("key 'count': expected an integer in [1, " + std::to_string(kMaxRandomProblems) +
                "], got " + std::to_string(request.count));
  request.seed = problems.get_int("seed", 1);
  const std::string lattice = problems.get_string("lattice", "finest");
  if (lattice != "finest" && lattice != "coarsest")
    throw Error("key 'lattice': expected 'finest' or 'coarsest', got " + in_quotes(lattice));
  request.connected = problems.get_bool("connected", true);
  request.min_distance = problems.get_double("min_distance", 0.0);
  if (!(request.min_distance >= 0.0) || !std::isfinite(request.min_distance))
    throw Error("key 'min_distance': expected a number >= 0, got " +
                problems.get_string("min_distance", ""));
  request.level_index = lattice == "finest" ? 0 : resolution_names.size() - 1;
  request.space_name =
      "the " + lattice + " space (resolution " + resolution_names[request.level_index] + ")";
  return request;
}

void check_state_count(const RandomRequest& request, uint64_t state_count) {
  if (state_count < 2)
    throw Error("kind random: " + request.space_name + " has " + std::to_string(state_count) +
                " free states, too few for a start and a different goal");
}

void give_up(const RandomRequest& request, long long problem) {
  std::ostringstream message;
  message << "kind random: gave up on problem " << problem + 1 << " of " << request.count
          << " after " << kMaxDrawsPerProblem << " draws: too few pairs of distinct states in "
          << request.space_name << (request.connected ? " that are connected" : "");
  if (request.min_distance > 0) message << " and at least " << request.min_distance << " apart";
  throw Error(message.str());
}

ScenarioRequest parse_scenario_request(const Config& problems) {
  problems.reject_unknown_keys({"kind", "file", "first", "count"});
  ScenarioRequest request;
  request.path = problems.require_path("file");
  request.first = problems.get_int("first", 0);
  if (request.first < 0)
    throw Error("key 'first': expected an integer >= 0, got " + std::to_string(request.first));
  request.has_count = problems.has("count");
  request.count = problems.get_int("count", 0);
  if (request.has_count && request.count < 1)
    throw Error("key 'count': expected an integer >= 1, got " + std::to_string(request.count));
  return request;
}

std::ifstream open_scenario(const std::string& path) {
  std::ifstream in = open_input(path, "scenario");
  const std::string where = line_prefix("scenario", path);
  std::string line;
  if (!std::getline(in, line)) throw Error(where + "1: expected 'version 1', got end of file");
  strip_line_end(line);
  const std::string version = trim(line);
  if (version != "version 1" && version != "version 1.0")
    throw Error(where + "1: expected 'version 1', got " + in_quotes(version));
  return in;
}

std::vector<Problem> select_scenario_rows(const std::vector<Problem>& rows,
                                          const ScenarioRequest& request) {
  const std::string& path = request.path;
  const long long first = request.first;
  const long long total = static_cast<long long>(rows.size());
  if (total == 0) throw Error("scenario file " + in_quotes(path) + " has no problems");
  if (first >= total)
    throw Error("key 'first': " + std::to_string(first) + " is out of range, scenario file " +
                in_quotes(path) + " has " + std::to_string(total) + " problems");
  const long long count = request.has_count ? request.count : total - first;
  if (count > total - first)
    throw Error("key 'count': first " + std::to_string(first) + " + count " +
                std::to_string(count) + " exceeds the " + std::to_string(total) +
                " problems of scenario file " + in_quotes(path));
  return std::vector<Problem>(rows.begin() + first, rows.begin() + first + count);
}

}  // namespace mra::grid_common
