// The baseline planner kinds through the host's own runner: experiments written by the test are
// parsed, resolved (real grid2d/grid3d plugins) and run trial by trial, so every path passes the
// same continuous path check a campaign applies. Also the check itself (a tampered path fails),
// seeding, the errors of domains without the extensions, bad planner keys, and one end-to-end
// `mra run` of all the new kinds beside MRA*.
#include <catch2/catch.hpp>

#include "campaign.hpp"
#include "experiment.hpp"
#include "planners/continuous_space.hpp"
#include "planners/planner.hpp"

#include "host_run.hpp"

#include <yaml-cpp/yaml.h>
#include <support/maps.hpp>
#include <support/png_rgb.hpp>
#include <support/temp_dir.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

using mra::host::Experiment;
using mra::host::InputError;
using mra::host::PlannerResult;
using mra::test::Run;
using mra::test::write_experiment;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A 64x64 map: two walls, each with a gap at the opposite end, so every path winds.
std::string winding_map(bool sealed = false) {
  std::vector<std::string> rows(64, std::string(64, '.'));
  for (int y = 0; y < 64; ++y) {
    if (y <= 50 || sealed) rows[y][20] = '@';
    if (y >= 13 || sealed) rows[y][40] = '@';
  }
  return mra::test::octile_map(rows);
}

// A 16^3 voxel map with a floor at z = 8 holed at x, y in 12..13.
std::string holed_floor() {
  std::vector<mra::test::Voxel> blocked;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      if (!(x >= 12 && x <= 13 && y >= 12 && y <= 13)) blocked.push_back({x, y, 8});
  return mra::test::voxel_map(16, 16, 16, blocked);
}

const char* kPlanners2d =
    "planners:\n"
    "  - {label: MRA, algorithm: mra, w1: 2, w2: 2, resolutions: [1, 3]}\n"
    "  - {label: RRTC, algorithm: rrt_connect}\n"
    "  - {label: RRTS, algorithm: rrt_star, range: 10}\n"
    "  - {label: QDT, algorithm: qdtree, weight: 3}\n";

std::string grid2d_domain(const std::string& map) {
  return std::string("domain:\n  plugin: ") + MRA_GRID2D_PLUGIN + "\n  config: {map: " + map +
         ", resolutions: [1, 3]}\n";
}

// The InputError resolving (or loading) `yaml` raises.
std::string input_error(const std::string& yaml) {
  try {
    Run run(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("RRT-Connect, RRT* and QDTree solve 2D problems and their paths pass the check",
          "[baselines][grid2d][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  Run run(write_experiment(dir, grid2d_domain(map),
                           "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}, "
                           "{start: [5, 60], goal: [60, 3]}]}\n",
                           kPlanners2d));
  for (const char* label : {"MRA", "RRTC", "RRTS", "QDT"})
    for (uint32_t problem = 0; problem < 2; ++problem) {
      INFO(label << " problem " << problem);
      const mra::host::TrialOutcome out = run.trial(label, problem);
      INFO(out.record.error);
      REQUIRE(out.record.status == mra::host::TrialStatus::kSolved);
      REQUIRE(out.path.size() >= 3);  // the walls are in the way: no straight line
      // Lattice paths in the domain's text, continuous ones as points (cell centres).
      const bool lattice = std::string(label) == "MRA";
      CHECK(out.path.front() == (problem == 0 ? (lattice ? "(5, 5)" : "(5.5, 5.5)")
                                              : (lattice ? "(5, 60)" : "(5.5, 60.5)")));
      // At least the straight-line distance, at most a generous detour.
      const double straight = problem == 0 ? std::hypot(55, 55) : std::hypot(55, 57);
      CHECK(out.record.cost > straight);
      CHECK(out.record.cost < 20 * straight);
    }
  // QDTree's precompute holds the map's bits (64 rows of one word) and its leaves.
  const PlannerResult qdt = run.solve("QDT", 0, 1);
  CHECK(qdt.memory_bytes >= 64 * sizeof(uint64_t));
  CHECK(qdt.total_expansions > 0);
  CHECK(qdt.total_expansions == qdt.expansions.at(0));
}

TEST_CASE("a start that is the goal is a one-point path of cost 0 for every planner",
          "[baselines][grid2d][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  Run run(write_experiment(dir, grid2d_domain(map),
                           "problems: {kind: list, problems: [{start: [5, 5], goal: [5, 5]}]}\n",
                           kPlanners2d));
  for (const char* label : {"MRA", "RRTC", "RRTS", "QDT"}) {
    INFO(label);
    const mra::host::TrialOutcome out = run.trial(label, 0);
    INFO(out.record.error);
    REQUIRE(out.record.status == mra::host::TrialStatus::kSolved);
    CHECK(out.path.size() == 1);
    CHECK(out.record.cost == 0.0);
  }
}

TEST_CASE("QDTree's time limit covers its precompute", "[baselines][qdtree]") {
  mra::test::TempDir dir("mra-baselines-");
  // An open 1024x1024 map: a few leaves, searched at once, but 64 rows of 1024 cells are read
  // through the ABI before the build first looks at the clock, far longer than the limit.
  const std::string map = dir.write(
      "o.map", mra::test::octile_map(std::vector<std::string>(1024, std::string(1024, '.'))));
  Run run(
      write_experiment(dir, grid2d_domain(map),
                       "problems: {kind: list, problems: [{start: [5, 5], goal: [1000, 1000]}]}\n",
                       kPlanners2d, 1e-6));
  const mra::host::TrialOutcome out = run.trial("QDT", 0);
  CHECK(out.record.status == mra::host::TrialStatus::kTimeout);
  CHECK(out.record.total_expansions == 0);
  CHECK(out.path.empty());
}

TEST_CASE("the continuous path check fails tampered paths", "[baselines][check][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  Run run(write_experiment(dir, grid2d_domain(map),
                           "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n",
                           kPlanners2d));
  for (const char* label : {"RRTC", "QDT"}) {
    const PlannerResult result = run.solve(label, 0, 3);
    REQUIRE(result.status == mra::host::TrialStatus::kSolved);
    const mra::host::ContinuousSpace& space = run.space(label);
    const int32_t* start = run.resolved.problems[0].start.data();
    REQUIRE(mra::host::check_continuous_path(space, result.points, start, result.cost) == "");

    std::vector<double> through_wall = result.points;
    through_wall.insert(through_wall.begin() + 2, {20.5, 30.5});  // a blocked cell
    CHECK(contains(mra::host::check_continuous_path(space, through_wall, start, result.cost),
                   "is not valid"));
    std::vector<double> shortcut = {result.points[0], result.points[1], result.points.end()[-2],
                                    result.points.end()[-1]};
    CHECK(contains(mra::host::check_continuous_path(space, shortcut, start, std::hypot(55.0, 55.0)),
                   "motion 0 is not valid"));
    CHECK(contains(mra::host::check_continuous_path(space, result.points, start, result.cost + 1),
                   "sum to"));
    std::vector<double> short_of_goal(result.points.begin(), result.points.end() - 2);
    CHECK(contains(mra::host::check_continuous_path(space, short_of_goal, start, result.cost),
                   "does not end in the goal"));
    std::vector<double> moved_start = result.points;
    moved_start[0] += 0.25;
    CHECK(contains(mra::host::check_continuous_path(space, moved_start, start, result.cost),
                   "does not begin at the start"));
  }
}

TEST_CASE("RRT-Connect and RRT* solve a 3D problem through a hole", "[baselines][grid3d][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("f.3dmap", holed_floor());
  Run run(
      write_experiment(dir,
                       std::string("domain:\n  plugin: ") + MRA_GRID3D_PLUGIN +
                           "\n  config: {map: " + map + ", resolutions: [1, 3]}\n",
                       "problems: {kind: list, problems: [{start: [2, 2, 2], goal: [3, 3, 13]}]}\n",
                       "planners:\n  - {label: RRTC, algorithm: rrt_connect}\n"
                       "  - {label: RRTS, algorithm: rrt_star}\n"));
  for (const char* label : {"RRTC", "RRTS"}) {
    INFO(label);
    const mra::host::TrialOutcome out = run.trial(label, 0);
    INFO(out.record.error);
    REQUIRE(out.record.status == mra::host::TrialStatus::kSolved);
    CHECK(out.path.front() == "(2.5, 2.5, 2.5)");
    CHECK(out.path.back() == "(3.5, 3.5, 13.5)");
    // Through the hole: at least the distance via its nearest point.
    CHECK(out.record.cost >= std::hypot(9.5, 9.5, 5.5) + std::hypot(8.5, 8.5, 5.5) - 1e-9);
  }
}

TEST_CASE("RRT-Connect with a fixed seed gives the same path, whatever ran before",
          "[baselines][seed][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  Run run(write_experiment(dir, grid2d_domain(map),
                           "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}, "
                           "{start: [5, 60], goal: [60, 3]}]}\n",
                           kPlanners2d));
  mra::test::check_seeded_repeat(run, "RRTC", "RRTS");
  const PlannerResult star = run.solve("RRTS", 0, 9), star_again = run.solve("RRTS", 0, 9);
  CHECK(star.points == star_again.points);
}

TEST_CASE("RRT* stops at its first solution unless told to refine", "[baselines][rrt_star][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  Run run(write_experiment(dir, grid2d_domain(map),
                           "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n",
                           "planners:\n  - {label: First, algorithm: rrt_star}\n"
                           "  - {label: Refine, algorithm: rrt_star, refine: true}\n",
                           1.5));
  const mra::host::TrialOutcome first = run.trial("First", 0), refined = run.trial("Refine", 0);
  REQUIRE(first.record.status == mra::host::TrialStatus::kSolved);
  REQUIRE(refined.record.status == mra::host::TrialStatus::kSolved);
  // Refining keeps extending the trees after the first solution, until the time limit.
  CHECK(refined.record.total_expansions > first.record.total_expansions);
}

TEST_CASE("QDTree reports failure when start and goal are disconnected", "[baselines][qdtree]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("s.map", winding_map(true));
  Run run(write_experiment(dir, grid2d_domain(map),
                           "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}, "
                           "{start: [5, 5], goal: [10, 60]}]}\n",
                           kPlanners2d));
  const mra::host::TrialOutcome cut = run.trial("QDT", 0);
  CHECK(cut.record.status == mra::host::TrialStatus::kNoPath);
  CHECK(cut.record.total_expansions > 0);
  CHECK(cut.path.empty());
  CHECK(run.trial("QDT", 1).record.status == mra::host::TrialStatus::kSolved);
}

TEST_CASE("a domain without the extensions gets an error naming planner and domain",
          "[baselines][errors]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string line =
      std::string("domain:\n  plugin: ") + MRA_FIXTURE_C_DOMAIN + "\n  config: {length: 64}\n";
  const std::string problems = "problems: {start: [0], goal: [40]}\n";
  std::string message = input_error(
      write_experiment(dir, line, problems, "planners:\n  - {label: R, algorithm: rrt_connect}\n"));
  CHECK(contains(message, "planner 'R'"));
  CHECK(contains(message,
                 "algorithm 'rrt_connect' needs extension "
                 "mra.continuous_space/1, which domain 'mra.test.c_domain' does not "
                 "provide"));
  CHECK(contains(message, dir.file("exp.yaml") + ":"));
  message = input_error(
      write_experiment(dir, line, problems, "planners:\n  - {label: S, algorithm: rrt_star}\n"));
  CHECK(contains(message, "algorithm 'rrt_star' needs extension mra.continuous_space/1"));
  message = input_error(
      write_experiment(dir, line, problems, "planners:\n  - {label: Q, algorithm: qdtree}\n"));
  CHECK(contains(message, "algorithm 'qdtree' needs extension mra.grid_occupancy/1"));
  // grid3d has a continuous space but no 2D occupancy.
  const std::string map = dir.write("f.3dmap", holed_floor());
  message = input_error(
      write_experiment(dir,
                       std::string("domain:\n  plugin: ") + MRA_GRID3D_PLUGIN +
                           "\n  config: {map: " + map + ", resolutions: [1, 3]}\n",
                       "problems: {kind: list, problems: [{start: [2, 2, 2], goal: [3, 3, 13]}]}\n",
                       "planners:\n  - {label: Q, algorithm: qdtree}\n"));
  CHECK(contains(message, "which domain 'grid3d' does not provide"));
}

TEST_CASE("QDTree refuses a grid whose bits exceed the memory budget", "[baselines][qdtree]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  // Upscaled 64 times: grid2d keeps the 64x64 map, QDTree would keep 4096 x 4096 bits (2 MiB).
  const std::string domain = std::string("domain:\n  plugin: ") + MRA_GRID2D_PLUGIN +
                             "\n  config: {map: " + map + ", resolutions: [1], scale: 64}\n";
  const std::string yaml = write_experiment(
      dir, domain,
      "memory_budget: 1MiB\nproblems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n",
      "planners:\n  - {label: Q, algorithm: qdtree}\n");
  const std::string message = input_error(yaml);
  CHECK(contains(message, "planner 'Q'"));
  CHECK(contains(message,
                 "algorithm 'qdtree' would hold the 4096x4096 occupancy "
                 "grid in 2097152 bytes, over the memory budget of 1048576 bytes"));
  CHECK(contains(message, dir.file("exp.yaml") + ":"));
}

TEST_CASE("bad keys of the baseline planners are named", "[baselines][errors]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  const std::string problems =
      "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n";
  struct Case {
    const char* planner;
    const char* says;
  };
  const Case cases[] = {
      {"{label: R, algorithm: rrt_connect, weight: 3}", "planners[0].weight"},
      {"{label: R, algorithm: rrt_connect, range: abc}", "key 'range': expected a finite number"},
      {"{label: R, algorithm: rrt_connect, range: -1}", "key 'range': must be > 0"},
      {"{label: R, algorithm: rrt_star, refine: maybe}",
       "key 'refine': expected true or false, got 'maybe'"},
      {"{label: R, algorithm: rrt_star, goal_bias: 2}", "key 'goal_bias': must be in [0, 1]"},
      {"{label: R, algorithm: rrt_connect, refine: true}", "planners[0].refine"},
      {"{label: Q, algorithm: qdtree, weight: 0.5}", "key 'weight': must be >= 1"},
      {"{label: Q, algorithm: qdtree, weight: [1, x]}",
       "key 'weight': expected a finite number, got 'x'"},
      {"{label: Q, algorithm: qdtre}", "qdtre"},
  };
  for (const Case& c : cases) {
    INFO(c.planner);
    const std::string message = input_error(write_experiment(
        dir, grid2d_domain(map), problems, std::string("planners:\n  - ") + c.planner + "\n"));
    CHECK(contains(message, c.says));
    CHECK(contains(message, dir.file("exp.yaml") + ":"));
  }
}

TEST_CASE("mra run: RRT-Connect, RRT* and QDTree beside MRA*, every path recorded",
          "[baselines][e2e][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  const std::string yaml = write_experiment(
      dir, grid2d_domain(map), "problems: {kind: random, count: 3, seed: 4, min_distance: 30}\n",
      kPlanners2d);
  const std::string command = std::string(MRA_BIN) + " run " + yaml + " --quiet > " +
                              dir.file("stdout") + " 2> " + dir.file("stderr");
  const int status = std::system(command.c_str());
  INFO(read_text(dir.file("stderr")));
  REQUIRE(status == 0);
  const std::vector<std::string> trials = lines_of(read_text(dir.file("out/trials.jsonl")));
  const std::vector<std::string> paths = lines_of(read_text(dir.file("out/paths.jsonl")));
  REQUIRE(trials.size() == 12);
  REQUIRE(paths.size() == 12);
  for (const char* label : {"MRA", "RRTC", "RRTS", "QDT"}) {
    int solved = 0, recorded = 0;
    for (const std::string& t : trials)
      if (contains(t, std::string("\"planner\":\"") + label + "\"") &&
          contains(t, "\"status\":\"solved\""))
        ++solved;
    for (const std::string& p : paths)
      if (contains(p, std::string("\"planner\":\"") + label + "\"")) ++recorded;
    INFO(label);
    CHECK(solved == 3);
    CHECK(recorded == 3);
  }
  const std::string summary = read_text(dir.file("stdout"));
  CHECK(contains(summary, "RRTC"));
  CHECK(contains(summary, "QDT"));
  // OMPL's console never reaches the output.
  CHECK(!contains(summary, "Info:"));
  CHECK(!contains(summary, "Debug:"));
  CHECK(!contains(read_text(dir.file("stderr")), "RRTConnect"));
}

// ---- WA-AD ------------------------------------------------------------------------------------

namespace {

// A 24 x 24 x 12 box split by a floor at z = 6, holed only far from the straight line between
// the test's start and goal: every column holds a free voxel, so the ground-plane projection sees
// open space and the first tracking fails, until regions make the planner look at the floor.
std::string floor_far_hole(bool sealed) {
  std::vector<mra::test::Voxel> blocked;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      if (sealed || !(x >= 20 && y >= 20)) blocked.push_back({x, y, 6});
  return mra::test::voxel_map(24, 24, 12, blocked);
}

std::string grid3d_domain(const std::string& map) {
  return std::string("domain:\n  plugin: ") + MRA_GRID3D_PLUGIN + "\n  config: {map: " + map +
         ", resolutions: [1, 3]}\n";
}

}  // namespace

TEST_CASE("WA-AD solves 3D problems with valid full-dimensional paths", "[baselines][wa_ad]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("f.3dmap", floor_far_hole(false));
  Run run(write_experiment(
      dir, grid3d_domain(map),
      "problems: {kind: list, problems: [{start: [2, 2, 2], goal: [3, 3, 10]}, "
      "{start: [2, 2, 2], goal: [18, 3, 2]}]}\n",
      "planners:\n  - {label: AD, algorithm: wa_ad, weight: 2, track_weight: 1.5, tunnel: 2}\n"
      "  - {label: AStar, algorithm: astar}\n"));
  for (uint32_t problem = 0; problem < 2; ++problem) {
    INFO("problem " << problem);
    // run_trial re-derives every step from grid3d's own 26-connected moves.
    const mra::host::TrialOutcome ad = run.trial("AD", problem);
    INFO(ad.record.error);
    REQUIRE(ad.record.status == mra::host::TrialStatus::kSolved);
    CHECK(ad.path.front() == "(2, 2, 2)");
    const mra::host::TrialOutcome optimal = run.trial("AStar", problem);
    REQUIRE(optimal.record.status == mra::host::TrialStatus::kSolved);
    // The documented bound: weight * track_weight times the optimum.
    CHECK(ad.record.cost >= optimal.record.cost - 1e-9);
    CHECK(ad.record.cost <= 2 * 1.5 * optimal.record.cost + 1e-9);
  }
  // Through the floor the straight low-dimensional plan cannot be tracked: regions were added.
  const PlannerResult through = run.solve("AD", 0, 1);
  REQUIRE(through.status == mra::host::TrialStatus::kSolved);
  CHECK(through.iterations > 1);  // tracking failed, a region was added or grown
  CHECK(through.expansions.size() == 2);
  CHECK(through.expansions[1] > 0);
  // Beside the floor it tracks at once.
  const PlannerResult beside = run.solve("AD", 1, 1);
  REQUIRE(beside.status == mra::host::TrialStatus::kSolved);
  CHECK(beside.iterations == 1);
}

TEST_CASE("WA-AD fails cleanly on an unreachable goal", "[baselines][wa_ad]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("f.3dmap", floor_far_hole(true));
  Run run(
      write_experiment(dir, grid3d_domain(map),
                       "problems: {kind: list, problems: [{start: [2, 2, 2], goal: [3, 3, 10]}]}\n",
                       "planners:\n  - {label: AD, algorithm: wa_ad}\n"));
  const mra::host::TrialOutcome out = run.trial("AD", 0);
  CHECK(out.record.status == mra::host::TrialStatus::kNoPath);
  CHECK(out.record.error.empty());
  CHECK(out.path.empty());
}

TEST_CASE("WA-AD needs mra.projection/1 and checks its keys", "[baselines][wa_ad][errors]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  const std::string problems =
      "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n";
  const std::string missing = input_error(write_experiment(
      dir, grid2d_domain(map), problems, "planners:\n  - {label: AD, algorithm: wa_ad}\n"));
  CHECK(contains(missing, "planner 'AD'"));
  CHECK(contains(missing,
                 "algorithm 'wa_ad' needs extension mra.projection/1, which domain "
                 "'grid2d' does not provide"));
  const std::string map3 = dir.write("f.3dmap", floor_far_hole(false));
  const std::string problems3 =
      "problems: {kind: list, problems: [{start: [2, 2, 2], goal: [3, 3, 10]}]}\n";
  for (auto [planner, says] : std::vector<std::pair<std::string, std::string>>{
           {"{label: AD, algorithm: wa_ad, track_weight: 0.5}", "key 'track_weight': must be >= 1"},
           {"{label: AD, algorithm: wa_ad, tunnel: 0}", "key 'tunnel': must be > 0"},
           {"{label: AD, algorithm: wa_ad, region_radius: x}",
            "key 'region_radius': expected a finite number"},
           {"{label: AD, algorithm: wa_ad, track_search_weight: 0}",
            "key 'track_search_weight': must be >= 1"},
           {"{label: AD, algorithm: wa_ad, track_heuristic: tip}",
            "key 'track_heuristic': expected domain or low, got 'tip'"},
           {"{label: AD, algorithm: wa_ad, track_heuristic: [low]}",
            "key 'track_heuristic': expected"},
           {"{label: AD, algorithm: wa_ad, range: 3}", "planners[0].range"}}) {
    INFO(planner);
    CHECK(contains(input_error(write_experiment(dir, grid3d_domain(map3), problems3,
                                                "planners:\n  - " + planner + "\n")),
                   says));
  }
}

// ---- Domains that misbehave --------------------------------------------------------------------

namespace {

// tests/baselines/fixtures/bad_domain.cpp built for `mode`, on `map`.
std::string bad_domain(const std::string& mode, const std::string& map) {
  return std::string("domain:\n  plugin: ") + MRA_BAD_DOMAIN_DIR + "/baselines_bad_" + mode +
         ".so\n  config: {map: " + map + ", resolutions: [1, 3]}\n";
}

}  // namespace

TEST_CASE("a processed lattice path is checked segment by segment in the continuous space",
          "[baselines][errors][bad][post_process]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  const std::string problems =
      "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n";
  const std::string planners = "planners:\n  - {label: A, algorithm: astar}\n";
  // Start and goal alone, straight through the walls, at that line's cost; and the raw path
  // kept with a cost of 0. Each is refused, the raw path stands.
  const std::pair<const char*, const char*> cases[] = {
      {"through_wall", "post-processing failed: the processed path: motion 0 is not valid"},
      {"points", "post-processing failed: the processed path: the motions sum to "},
  };
  for (const auto& [mode, says] : cases) {
    INFO(mode);
    Run run(write_experiment(dir, bad_domain(mode, map), problems, planners));
    const mra::host::TrialOutcome out = run.trial("A", 0);
    INFO(out.record.error);
    CHECK(out.record.status == mra::host::TrialStatus::kSolved);
    CHECK(contains(out.record.error, says));
    CHECK(out.record.processed_cost == -1.0);
    CHECK(out.processed_path.empty());
    CHECK(out.path.size() > 2);
  }
}

TEST_CASE("bad values from a domain's extensions end the trial as an error naming the call",
          "[baselines][errors][bad]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  const std::string problems =
      "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n";
  const std::string planners = "planners:\n  - {label: QDT, algorithm: qdtree}\n";
  struct Case {
    const char* mode;
    std::vector<std::string> says;
  };
  const Case cases[] = {
      {"nan_cost", {"mra.continuous_space/1 motion_cost: the cost from (5.5, 5.5)", "is nan"}},
      {"negative_cost", {"mra.continuous_space/1 motion_cost:", "is -1, not finite and >= 0"}},
      {"occupancy", {"mra.grid_occupancy/1 read_row: cell (3, 7) is 2, not 0 or 1"}},
      // The SDK refuses to copy 3 values into the host's 2 (cs_get_goal).
      {"goal_dimension",
       {"mra.continuous_space/1 get_goal:",
        "continuous_goal() has a point of 3 values in a 2-dimensional space"}},
  };
  for (const Case& c : cases) {
    INFO(c.mode);
    Run run(write_experiment(dir, bad_domain(c.mode, map), problems, planners));
    const mra::host::TrialOutcome out = run.trial("QDT", 0);
    INFO(out.record.error);
    CHECK(out.record.status == mra::host::TrialStatus::kError);
    for (const std::string& part : c.says) CHECK(contains(out.record.error, part));
    CHECK(out.path.empty());
  }
  // A processed continuous path through the walls: the continuous path check refuses it, the
  // raw result stands and the processed part is dropped.
  {
    Run run(write_experiment(dir, bad_domain("points", map), problems, planners));
    const mra::host::TrialOutcome out = run.trial("QDT", 0);
    CHECK(out.record.status == mra::host::TrialStatus::kSolved);
    CHECK(contains(out.record.error,
                   "post-processing failed: the processed path: motion 0 is not valid"));
    CHECK(out.record.processed_cost == -1.0);
    CHECK(out.processed_path.empty());
    CHECK(!out.path.empty());
  }
  // Bounds of different sizes: the SDK's get_info refuses them, so the planner is never made.
  const std::string message =
      input_error(write_experiment(dir, bad_domain("bounds", map), problems, planners));
  CHECK(contains(message, "planner 'QDT': "));
  CHECK(contains(message, "mra.continuous_space/1 get_info:"));
  CHECK(contains(message, "continuous_space() has 2 lower, 1 upper and 2 wraps values"));
  // A struct_size holding only get_info: the first pointer past it is named, none is read.
  const std::string short_struct =
      input_error(write_experiment(dir, bad_domain("short_struct", map), problems, planners));
  INFO(short_struct);
  CHECK(contains(short_struct, "planner 'QDT': "));
  CHECK(contains(short_struct,
                 "mra.continuous_space/1: function 'state_to_point' is missing "
                 "(struct_size " +
                     std::to_string(offsetof(mra_continuous_space_extension, state_to_point)) +
                     ")"));
}

namespace {

// The pixels of a PNG (RGB) equal to `rgb`, or -1 when it cannot be read.
long count_pixels(const std::string& file, const uint8_t (&rgb)[3]) {
  const std::optional<mra::test::RgbImage> image = mra::test::read_png_rgb(file);
  if (!image) return -1;
  const std::vector<uint8_t>& pixels = image->pixels;
  long count = 0;
  for (size_t i = 0; i + 2 < pixels.size(); i += 3)
    count += pixels[i] == rgb[0] && pixels[i + 1] == rgb[1] && pixels[i + 2] == rgb[2];
  return count;
}

}  // namespace

TEST_CASE("pictures of continuous planners draw their path from its points",
          "[baselines][pictures][ompl]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  const std::string yaml = write_experiment(
      dir, grid2d_domain(map),
      "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n",
      std::string(kPlanners2d) + "pictures: {planners: [MRA, RRTC, QDT], problems: [0]}\n");
  const std::string command = std::string(MRA_BIN) + " run " + yaml + " --quiet > " +
                              dir.file("stdout") + " 2> " + dir.file("stderr");
  const int status = std::system(command.c_str());
  const std::string err = read_text(dir.file("stderr"));
  INFO(err);
  REQUIRE(status == 0);
  CHECK_FALSE(contains(err, "warning: picture"));
  // grid_common's path colour: the lattice path of MRA* and the point paths of RRT-Connect and
  // QDTree all show, each a line across the winding map.
  const uint8_t path_colour[3] = {20, 60, 230};
  for (const char* label : {"MRA", "RRTC", "QDT"}) {
    INFO(label);
    const long drawn =
        count_pixels(dir.file(std::string("out/pictures/") + label + "-problem0.png"), path_colour);
    CHECK(drawn > 100);
  }
}

TEST_CASE("mra validate: broken continuous extensions fail the extensions check by name",
          "[baselines][errors][bad][validate]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("w.map", winding_map());
  const std::string problems =
      "problems: {kind: list, problems: [{start: [5, 5], goal: [60, 60]}]}\n";
  const std::string planners = "planners:\n  - {label: QDT, algorithm: qdtree}\n";
  const std::pair<const char*, const char*> cases[] = {
      {"points",
       "process_points returned a path that fails the continuous path check: motion 0 "
       "is not valid"},
      {"short_struct", "mra.continuous_space/1: function 'state_to_point' is missing"},
      {"nan_cost", "mra.continuous_space/1 motion_cost: the cost from (5.5, 5.5)"},
  };
  for (const auto& [mode, says] : cases) {
    INFO(mode);
    const std::string yaml = write_experiment(dir, bad_domain(mode, map), problems, planners);
    const std::string plugin = std::string(MRA_BAD_DOMAIN_DIR) + "/baselines_bad_" + mode + ".so";
    const std::string command = std::string(MRA_BIN) + " validate " + plugin + " --experiment " +
                                yaml + " > " + dir.file("stdout") + " 2> " + dir.file("stderr");
    const int status = std::system(command.c_str());
    const std::string out = read_text(dir.file("stdout"));
    INFO(out);
    CHECK(WEXITSTATUS(status) == 1);
    std::string line;
    for (const std::string& l : lines_of(out))
      if (l.rfind("FAIL  extensions: ", 0) == 0) line = l;
    CHECK(contains(line, says));
    CHECK(contains(out, "PASS  consistency"));  // the lattice itself is sound
  }
}

TEST_CASE("WA-AD ends the trial when a lifted state does not project back",
          "[baselines][wa_ad][errors][bad]") {
  mra::test::TempDir dir("mra-baselines-");
  const std::string map = dir.write("f.3dmap", floor_far_hole(false));
  Run run(
      write_experiment(dir, bad_domain("lift", map),
                       "problems: {kind: list, problems: [{start: [2, 2, 2], goal: [3, 3, 10]}]}\n",
                       "planners:\n  - {label: AD, algorithm: wa_ad}\n"));
  const mra::host::TrialOutcome out = run.trial("AD", 0);
  INFO(out.record.error);
  CHECK(out.record.status == mra::host::TrialStatus::kError);
  CHECK(contains(out.record.error, "mra.projection/1 lift: state ("));
  CHECK(contains(out.record.error, "does not project back onto the low state"));
  CHECK(out.path.empty());
}

// configs/baselines/pr2arm_<scene>.yaml put every planner of the paper's Table 2 on the problems
// of configs/pr2arm/<scene>.yaml: the domain, the problems and MRA* must stay those of the scene's
// experiment (a copy that drifts compares planners on other problems than the paper tables').
TEST_CASE("the arm baselines experiments keep their scene experiment's domain, problems and MRA*",
          "[baselines][configs]") {
  const std::string root = MRA_SOURCE_DIR;
  for (const std::string scene : {"kitchen", "bookshelf", "industrial", "narrow_passage"}) {
    INFO(scene);
    YAML::Node own = YAML::LoadFile(root + "/configs/pr2arm/" + scene + ".yaml");
    YAML::Node copy = YAML::LoadFile(root + "/configs/baselines/pr2arm_" + scene + ".yaml");
    // The scene file is named relative to each experiment's folder.
    CHECK(own["domain"]["config"]["scene"].as<std::string>() == "scenes/" + scene + ".yaml");
    CHECK(copy["domain"]["config"]["scene"].as<std::string>() ==
          "../pr2arm/scenes/" + scene + ".yaml");
    own["domain"]["config"].remove("scene");
    copy["domain"]["config"].remove("scene");
    CHECK(YAML::Dump(copy["domain"]) == YAML::Dump(own["domain"]));
    CHECK(YAML::Dump(copy["problems"]) == YAML::Dump(own["problems"]));
    CHECK(copy["seed"].as<std::string>() == own["seed"].as<std::string>());
    // The MRA* beside the baselines is the scene experiment's (its heuristics drifted once).
    auto labelled = [](const YAML::Node& planners, const std::string& label) {
      for (const YAML::Node& p : planners)
        if (p["label"].as<std::string>() == label) return YAML::Dump(p);
      return std::string("no planner labelled ") + label;
    };
    CHECK(labelled(copy["planners"], "MRA*") == labelled(own["planners"], "MRA*"));
  }
}
