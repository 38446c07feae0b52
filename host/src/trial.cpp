// One trial: a planner on a problem, its path checked against the domain's own successors.
#include "campaign.hpp"
#include "planners/continuous_space.hpp"
#include "text.hpp"

#include <mra/search/path_check.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace mra::host {
namespace {

std::string safe_file_name(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

uint64_t trial_seed(uint64_t seed, const std::string& label, uint32_t problem) {
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64 of the label
  for (unsigned char c : label) h = (h ^ c) * 0x100000001b3ull;
  return mix(mix(seed ^ h) ^ problem);
}

unsigned shard_of(const std::string& label, uint32_t problem, unsigned shards) {
  return shards <= 1 ? 0 : unsigned(trial_seed(0x5eed5eedull, label, problem) % shards);
}

std::string check_path(const loader::AbiDomain& domain, const std::vector<int32_t>& path,
                       uint32_t path_length, const int32_t* start, double cost,
                       uint32_t resolutions) {
  search::PathCheck check = search::check_path(domain, path, path_length, start, cost, resolutions);
  if (check.ok) return "";
  if (check.bad_step == 0xffffffffu) return check.reason;
  const int32_t* from = path.data() + size_t(check.bad_step) * domain.state_words();
  return check.reason + " (" + domain.state_to_text(from) + " -> " +
         domain.state_to_text(from + domain.state_words()) + ")";
}

std::string check_processed_path(const loader::AbiDomain& domain, const ContinuousSpace* space,
                                 const loader::AbiDomain::Processed& processed,
                                 const int32_t* start) {
  if (!space)
    return check_path(
        domain, processed.states, processed.count, start, processed.cost,
        domain.resolution_count() >= 32 ? ~0u : (1u << domain.resolution_count()) - 1);
  // A smoothed path joins states no lattice move joins: its points get the continuous planners'
  // check (every segment by the domain's motion check, the cost by its motion costs).
  std::vector<double> points;
  points.reserve(size_t(processed.count) * space->dimension());
  for (uint32_t i = 0; i < processed.count; ++i) {
    const std::vector<double> point =
        space->point_of(processed.states.data() + size_t(i) * domain.state_words());
    points.insert(points.end(), point.begin(), point.end());
  }
  return check_continuous_path(*space, points, start, processed.cost);
}

TrialRecord trial_header(const ResolvedExperiment& r, size_t planner, uint32_t problem) {
  const PlannerConfig& p = r.experiment->planners[planner];
  TrialRecord rec;
  rec.planner = p.label;
  rec.algorithm = p.algorithm;
  if (p.plugin) {
    rec.planner_plugin = p.plugin->id();
    rec.planner_version = p.plugin->version();
  }
  rec.problem = problem;
  rec.start = r.start_texts[problem];
  rec.goal = r.problems[problem].goal_text;
  rec.reference_cost = r.problems[problem].reference_cost;
  rec.seed = trial_seed(r.experiment->seed, p.seed_label.empty() ? p.label : p.seed_label, problem);
  rec.settings_json = p.settings_json;
  return rec;
}

namespace {

// The domain's processed path of a checked solution: `process` puts its cost, its length and
// its waypoints' texts into the record and the path line (or throws); then the trajectory
// (processed, else raw), one waypoint per line, goes to trajectories/LABEL-problemN.txt. A
// failure costs the processed part only.
// After the text file, `after(stem)` writes the domain's own files (the draft
// mra.trajectory_file/1-draft).
template <class Process, class After>
void post_process(const std::string& output_dir, const std::string& label, uint32_t problem,
                  const std::string& plugin, std::ostream& log, TrialOutcome& out,
                  Process&& process, After&& after) {
  TrialRecord& rec = out.record;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    process();
    rec.processed_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } catch (const std::exception& ex) {
    rec.processed_cost = -1.0;
    rec.processed_states = 0;
    out.processed_path.clear();
    rec.error = "post-processing failed: " + std::string(ex.what());
    log << "warning: " << printable(plugin) << ": " << printable(label) << " problem " << problem
        << ": the processed path is refused, the raw one kept: " << printable(ex.what()) << "\n";
  }
  const fs::path folder = fs::path(output_dir) / "trajectories";
  const fs::path path =
      folder / (safe_file_name(label) + "-problem" + std::to_string(problem) + ".txt");
  // A trajectory that cannot be written fails the trial (status error, so `mra run` exits
  // non-zero) with the file and the reason, instead of leaving a solved trial without its file.
  auto cannot_write = [&](const std::string& why) {
    rec.status = TrialStatus::kError;
    rec.error = (rec.error.empty() ? "" : rec.error + "; ") + "cannot write the trajectory file " +
                path.string() + ": " + why;
  };
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return cannot_write(ec.message());
  std::ofstream file(path);
  if (!file) return cannot_write(std::strerror(errno));
  file << "# " << label << " problem " << problem << ": raw cost " << rec.cost << " ("
       << out.path.size() << " states)";
  if (rec.processed_cost >= 0)
    file << ", processed cost " << rec.processed_cost << " (" << rec.processed_states << " states)";
  file << "\n";
  for (const std::string& line : out.processed_path.empty() ? out.path : out.processed_path)
    file << line << "\n";
  file.close();
  if (!file) return cannot_write(std::strerror(errno));
  after((folder / (safe_file_name(label) + "-problem" + std::to_string(problem))).string());
}

// The domain's trajectory files (mra.trajectory_file/1-draft) for the paths the text file holds.
// A failure is one line naming the plugin and the stem; the record and the text file stay.
void write_trajectory_file(const loader::AbiDomain& domain, const std::string& plugin,
                           const std::string& stem, const TrialOutcome& out,
                           const std::vector<int32_t>& processed_states,
                           const std::vector<double>& processed_points, uint32_t state_words,
                           std::ostream& log) {
  if (!domain.can_write_trajectory_file()) return;
  const bool processed = !out.processed_path.empty();
  mra_trajectory_request request{};
  request.struct_size = sizeof(mra_trajectory_request);
  request.stem = stem.c_str();
  if (!out.states.empty()) {
    request.raw_states = out.states.data();
    request.raw_count = uint32_t(out.states.size() / state_words);
    if (processed && !processed_states.empty()) {
      request.processed_states = processed_states.data();
      request.processed_count = uint32_t(processed_states.size() / state_words);
    }
  } else if (!out.points.empty() && out.dimension > 0) {
    request.point_dimension = out.dimension;
    request.raw_points = out.points.data();
    request.raw_point_count = uint32_t(out.points.size() / out.dimension);
    if (processed && !processed_points.empty()) {
      request.processed_points = processed_points.data();
      request.processed_point_count = uint32_t(processed_points.size() / out.dimension);
    }
  } else {
    return;
  }
  try {
    domain.write_trajectory_file(request);
  } catch (const std::exception& ex) {
    log << "warning: " << printable(plugin) << ": cannot write the trajectory files " << stem
        << ".*: " << printable(ex.what()) << "\n";
  }
}

}  // namespace

void warm_up(ResolvedExperiment& r, size_t planner, uint32_t problem) {
  const double limit = std::min(r.experiment->time_limit, kWarmUpSeconds);
  const int32_t log_level = r.host->log_level();
  r.host->set_log_level(-1);
  try {
    const uint64_t seed = trial_header(r, planner, problem).seed;
    r.host->set_trial_seed(seed);
    const Clock::time_point t0 = Clock::now();
    r.domain->set_problem(problem);
    Termination termination;
    termination.time_limit_seconds = limit - since(t0);
    termination.should_stop = [&r] { return r.host->stop_requested(); };
    TrialContext context{*r.domain, *r.host, seed, false};
    if (termination.time_limit_seconds > 0)
      (void)r.planners[planner]->solve(r.problems[problem].start.data(), context, termination);
  } catch (...) {
  }
  r.host->set_log_level(log_level);
}

TrialOutcome run_trial(ResolvedExperiment& r, size_t planner, uint32_t problem,
                       const std::string& output_dir, std::ostream& log) {
  const Experiment& e = *r.experiment;
  const PlannerConfig& p = e.planners[planner];
  TrialOutcome out;
  TrialRecord& rec = out.record;
  rec = trial_header(r, planner, problem);
  const auto& start = r.problems[problem].start;
  const bool picture =
      r.wants_pictures &&
      std::count(e.pictures.planners.begin(), e.pictures.planners.end(), p.label) &&
      std::count(e.pictures.problems.begin(), e.pictures.problems.end(), problem);

  Termination termination;
  termination.time_limit_seconds = e.time_limit;
  if (p.max_expansions) termination.max_expansions = p.max_expansions;
  // Set by the worker's SIGINT/SIGTERM handler: the campaign is being interrupted.
  termination.should_stop = [&r] { return r.host->stop_requested(); };
  const uint64_t seed = rec.seed;
  // A lattice planner uses what set_problem prepares (heuristic tables): its time counts, and
  // the time limit covers it. A continuous planner (checks and samples only) is not charged.
  const bool counts_problem_time = !r.planners[planner]->continuous_space();
  PlannerResult result;
  try {
    // The seed first: whatever set_problem draws depends on this trial alone.
    r.host->set_trial_seed(seed);
    r.host->set_trial_label(p.label + " problem " + std::to_string(problem));
    const Clock::time_point t0 = Clock::now();
    r.domain->set_problem(problem);
    rec.problem_seconds = since(t0);
    if (counts_problem_time) termination.time_limit_seconds -= rec.problem_seconds;
    TrialContext context{*r.domain, *r.host, seed, picture};
    if (termination.time_limit_seconds > 0)
      result = r.planners[planner]->solve(start.data(), context, termination);
    else
      result.status = TrialStatus::kTimeout;
  } catch (const std::bad_alloc&) {
    throw;  // out_of_memory, recorded by the worker, which is then replaced
  } catch (const std::exception& ex) {
    result.status = TrialStatus::kError;
    result.error = ex.what();
  }
  rec.status = result.status;
  rec.seconds = (counts_problem_time ? rec.problem_seconds : 0.0) + result.setup_seconds +
                result.search_seconds + result.post_seconds;
  rec.setup_seconds = result.setup_seconds;
  rec.search_seconds = result.search_seconds;
  rec.post_seconds = result.post_seconds;
  rec.expansions = result.expansions;
  rec.total_expansions = result.total_expansions;
  rec.generated = result.generated;
  rec.memory_bytes = result.memory_bytes;
  rec.error = result.error;
  rec.planner_stats = result.stats;
  for (const auto& solution : result.solutions)
    rec.solutions.push_back({solution.seconds, solution.cost, solution.bound, solution.expansions});
  // Read before the path check, whose re-expansions the domain would count as this trial's.
  try {
    rec.domain_stats = r.domain->trial_stats();
  } catch (const std::exception& ex) {
    log << "warning: " << printable(ex.what()) << "\n";
  }
  if (result.status == TrialStatus::kSolved) {
    rec.cost = result.cost;
    rec.path_states = result.path_length;
    std::string problem_text;
    try {
      if (const ContinuousSpace* space = r.planners[planner]->continuous_space()) {
        problem_text = check_continuous_path(*space, result.points, start.data(), result.cost);
        if (problem_text.empty()) {
          for (size_t i = 0; i < result.points.size(); i += space->dimension())
            out.path.push_back(space->point_text(result.points.data() + i));
          out.points = result.points;
          out.dimension = space->dimension();
        }
      } else {
        problem_text = check_path(*r.domain, result.path, result.path_length, start.data(),
                                  result.cost, r.planners[planner]->path_resolutions());
        const uint32_t words = r.domain->state_words();
        if (problem_text.empty()) {
          for (uint32_t i = 0; i < result.path_length; ++i)
            out.path.push_back(r.domain->state_to_text(result.path.data() + size_t(i) * words));
          out.states.assign(result.path.begin(),
                            result.path.begin() + size_t{result.path_length} * words);
        }
      }
    } catch (const std::exception& ex) {
      problem_text = ex.what();
    }
    if (!problem_text.empty()) {
      rec.status = TrialStatus::kError;
      rec.error = "path check failed: " + problem_text;
      out.path.clear();
      out.points.clear();
      out.states.clear();
    } else if (const ContinuousSpace* space = r.planners[planner]->continuous_space()) {
      // A continuous path (rrt_*, qdtree) through the extension's process_points, when offered;
      // the processed path must pass the same check as the raw one.
      std::vector<double> processed_points;
      if (r.domain->can_process_points())
        post_process(
            output_dir, p.label, problem, r.domain_plugin.id(), log, out,
            [&] {
              const loader::AbiDomain::ProcessedPoints processed =
                  r.domain->process_points(result.points, space->dimension(), seed);
              const std::string wrong =
                  check_continuous_path(*space, processed.points, start.data(), processed.cost);
              if (!wrong.empty()) throw std::runtime_error("the processed path: " + wrong);
              rec.processed_cost = processed.cost;
              rec.processed_states = uint32_t(processed.points.size() / space->dimension());
              for (size_t i = 0; i < processed.points.size(); i += space->dimension())
                out.processed_path.push_back(space->point_text(processed.points.data() + i));
              processed_points = processed.points;
            },
            [&](const std::string& stem) {
              write_trajectory_file(*r.domain, r.domain_plugin.id(), stem, out, {},
                                    processed_points, r.domain->state_words(), log);
            });
    } else if (r.domain->can_post_process()) {
      std::vector<int32_t> processed_states;
      post_process(
          output_dir, p.label, problem, r.domain_plugin.id(), log, out,
          [&] {
            const uint32_t words = r.domain->state_words();
            const loader::AbiDomain::Processed processed =
                r.domain->post_process(result.path, result.path_length, seed);
            const std::string wrong =
                check_processed_path(*r.domain, r.continuous_space.get(), processed, start.data());
            if (!wrong.empty()) throw std::runtime_error("the processed path: " + wrong);
            rec.processed_cost = processed.cost;
            rec.processed_states = processed.count;
            for (uint32_t i = 0; i < processed.count; ++i)
              out.processed_path.push_back(
                  r.domain->state_to_text(processed.states.data() + size_t(i) * words));
            processed_states.assign(processed.states.begin(),
                                    processed.states.begin() + size_t{processed.count} * words);
          },
          [&](const std::string& stem) {
            write_trajectory_file(*r.domain, r.domain_plugin.id(), stem, out, processed_states, {},
                                  r.domain->state_words(), log);
          });
    }
  }
  if (picture) {
    // The file carries a file-safe form of the label; the request carries the label itself.
    std::string file = (fs::path(output_dir) / "pictures" /
                        (safe_file_name(p.label) + "-problem" + std::to_string(problem) + ".png"))
                           .string();
    mra_render_request request{sizeof(mra_render_request),
                               file.c_str(),
                               result.expanded_states.data(),
                               result.expanded_queues.data(),
                               uint32_t(result.expanded_queues.size()),
                               result.queue_count,
                               result.path.data(),
                               result.path_length,
                               nullptr,
                               0,
                               0,
                               p.label.c_str()};
    // A continuous planner's path is drawn from its points: it has no lattice states (its
    // path_length counts the points).
    if (const ContinuousSpace* space = r.planners[planner]->continuous_space()) {
      request.path_states = nullptr;
      request.path_count = 0;
      request.path_points = result.points.empty() ? nullptr : result.points.data();
      request.point_dimension = space->dimension();
      request.point_count = uint32_t(result.points.size() / space->dimension());
    }
    try {
      r.domain->render_png(request);
    } catch (const std::exception& ex) {
      log << "warning: picture " << file << ": " << printable(ex.what()) << "\n";
    }
  }
  return out;
}

}  // namespace mra::host
