// The pr2arm plugin end to end through `mra run`: the quick start, every returned trajectory
// re-checked by the model's checker at a finer step, determinism for a fixed seed, and the bad
// inputs a user can give, each one error line naming the file or the key.
#include <yaml-cpp/yaml.h>
#include <catch2/catch.hpp>

#include <arm_model.hpp>
#include <lattice.hpp>
#include <support/command.hpp>
#include <support/pr2_data.hpp>
#include <support/shared_data.hpp>
#include <support/temp_dir.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace mra::arm;

namespace {

using mra::test::have_pr2;

using Run = mra::test::CommandRun;
Run run_mra(const std::vector<std::string>& args, const fs::path& dir) {
  return mra::test::run_command(MRA_BIN, args, dir);
}
std::string read(const fs::path& path) { return mra::test::read_file(path); }

const std::string kSource = MRA_SOURCE_DIR;
const std::string kData = mra::test::shared_data_dir();
const std::string kSpheres = kData + "/pr2/sbpl_collision_models/smpl_collision_model_pr2.yaml";

const std::string kMraPlanner =
    "  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: [\"3\", \"9\", \"27\"], "
    "heuristics: [bfs3d], scheduler: dts}\n";

// An experiment with the given domain keys and problems.
std::string experiment(const std::string& domain_extra, const std::string& problems,
                       const std::string& planners = kMraPlanner, const std::string& urdf = "") {
  return "name: pr2arm_test\nseed: 1\ntime_limit: 60\n"
         "domain:\n  plugin: pr2arm\n  config:\n"
         "    urdf: " +
         (urdf.empty() ? kData + "/pr2/pr2_description/urdf/robot.xml" : urdf) +
         "\n"
         "    packages: {moveit_resources_pr2_description: " +
         kData + "/pr2/pr2_description}\n" + domain_extra +
         "    collision: {robot_model: spheres, padding: 0.028, spheres: " + kSpheres + "}\n" +
         "problems:\n" + problems + "planners:\n" + planners;
}

const std::string kScene = "    scene: " + kSource + "/configs/pr2arm/scenes/bookshelf.yaml\n" +
                           "    fixed_joints: pr2_default\n";
const std::string kRandom =
    "  {kind: random, count: 3, seed: 2, min_distance: 0.3,\n"
    "   start_region: {min: [-1, -1.5, 0], max: [0.44, 1, 2]},\n"
    "   goal_region: {min: [0.47, -0.88, 0.0], max: [0.80, 0.28, 1.42]}}\n";

// Every solved trajectory (raw and processed) of an output folder, as radians per waypoint.
std::vector<std::vector<std::vector<double>>> trajectories(const fs::path& output) {
  std::vector<std::vector<std::vector<double>>> out;
  std::ifstream in(output / "paths.jsonl");
  for (std::string line; std::getline(in, line);) {
    const YAML::Node n = YAML::Load(line);
    for (const char* key : {"states", "processed"}) {
      if (!n[key]) continue;
      std::vector<std::vector<double>> path;
      for (const auto& state : n[key]) {
        std::istringstream words(state.as<std::string>());
        std::vector<double> q;
        for (double v; words >> v;) q.push_back(v);
        path.push_back(q);
      }
      out.push_back(path);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("pr2arm end to end: the quick start solves, every trajectory re-checks free at 0.5 deg",
          "[pr2arm]") {
  if (!have_pr2()) return;
  mra::test::TempDir dir("pr2arm_run_");
  const Run r = run_mra({"run", kSource + "/configs/pr2arm/quickstart.yaml", "--output",
                         (dir.path() / "out").string(), "--quiet"},
                        dir.path());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const fs::path out = dir.path() / "out";
  // Trial records carry the raw and the processed cost and the domain's counters.
  std::ifstream trials(out / "trials.jsonl");
  int solved = 0, records = 0, counted = 0;
  for (std::string line; std::getline(trials, line); ++records) {
    const YAML::Node n = YAML::Load(line);
    // A worker the host killed past the time limit (the goal's workspace Dijkstra under a
    // sanitizer can outlast it) returned no counters; every other record has them.
    const bool killed = n["error"] && n["error"].as<std::string>().rfind("killed after ", 0) == 0;
    if (!killed) {
      REQUIRE(n["domain_stats"]["collision_checks"]);
      CHECK(n["domain_stats"]["collision_checks"].as<double>() > 0);
      CHECK(n["domain_stats"]["heuristic_setup_s"].as<double>() > 0);
      ++counted;
    }
    if (n["status"].as<std::string>() != "solved") continue;
    ++solved;
    CHECK(n["processed_cost"].as<double>() <= n["cost"].as<double>() + 1e-9);
    CHECK(n["processed_cost"].as<double>() > 0);
  }
  CHECK(records == 8);
  CHECK(counted >= 1);
  // The quick start runs on the clock (5 s per trial), so how many solve depends on the machine;
  // the budgeted run below is the load-independent one.
  CHECK(solved >= 1);
  CHECK(fs::exists(out / "pictures" / "MRA_-problem0.png"));

  // The model's own checker, built independently of the plugin, at a sixth of the planner's step.
  auto arm = ArmModel::load(pr2_default_spec(kData));
  const Scene scene = load_scene(kSource + "/configs/pr2arm/scenes/bookshelf.yaml");
  CollisionSpec spec;
  spec.robot_model = CollisionSpec::RobotModel::spheres;
  spec.spheres_path = kSpheres;
  auto checker = CollisionChecker::create(*arm, scene, spec);
  const auto paths = trajectories(out);
  REQUIRE(paths.size() == 2 * static_cast<std::size_t>(solved));
  std::size_t segments = 0;
  for (const auto& path : paths) {
    REQUIRE(path.size() >= 2);
    for (std::size_t i = 0; i + 1 < path.size(); ++i, ++segments) {
      REQUIRE(path[i].size() == 7);
      CHECK(checker->motion_free(path[i].data(), path[i + 1].data(), 0.5 * kPi / 180));
    }
  }
  CHECK(segments >= 5);
  // One text file per solved trial, one waypoint (7 radians) per line after the header, and
  // beside it the processed and the raw path as MoveIt joint_trajectory YAML.
  std::size_t files = 0, yaml_files = 0;
  for (const auto& entry : fs::directory_iterator(out / "trajectories")) {
    if (entry.path().extension() == ".yaml") ++yaml_files;
    if (entry.path().extension() != ".txt") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string header, line;
    std::getline(in, header);
    CHECK(header.find("processed cost") != std::string::npos);
    while (std::getline(in, line)) {
      std::istringstream words(line);
      int n = 0;
      for (double v; words >> v;) ++n;
      CHECK(n == 7);
    }
  }
  CHECK(files == static_cast<std::size_t>(solved));
  CHECK(yaml_files == 2 * static_cast<std::size_t>(solved));
}

TEST_CASE("pr2arm end to end: a fixed seed gives the same paths twice", "[pr2arm]") {
  if (!have_pr2()) return;
  mra::test::TempDir dir("pr2arm_det_");
  // An expansion budget, not a clock, ends a search here: the same work whatever the load. Also
  // with the experiments' queues on bfs3d_pose and bfs3d_pose_joints (the goal's IK solutions).
  const bool joints = GENERATE(false, true);
  const std::string config = dir.write(
      "e.yaml",
      experiment(kScene + (joints ? "    heuristics: [pose_distance, bfs3d_pose_joints, "
                                    "bfs3d_pose]\n    goal_joints_weight: 0.1\n"
                                  : ""),
                 kRandom,
                 std::string("  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: "
                             "[\"3\", \"9\", \"27\"], heuristics: ") +
                     (joints ? "[bfs3d_pose, bfs3d_pose_joints]" : "[bfs3d]") +
                     ", scheduler: dts, max_expansions: 6000}\n"));
  std::vector<std::string> lines[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir.path() / ("out" + std::to_string(k));
    const Run r = run_mra({"run", config, "--output", out.string(), "--quiet"}, dir.path());
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    std::ifstream in(out / "paths.jsonl");
    for (std::string line; std::getline(in, line);) lines[k].push_back(line);
    std::sort(lines[k].begin(), lines[k].end());
  }
  CHECK(lines[0].size() >= 1);
  CHECK(lines[0] == lines[1]);
}

TEST_CASE("pr2arm end to end: a trajectory file that cannot be written fails the trial",
          "[pr2arm]") {
  if (!have_pr2()) return;
  mra::test::TempDir dir("pr2arm_traj_");
  const std::string config = dir.write(
      "e.yaml",
      experiment(kScene + "    heuristics: [pose_distance, bfs3d_pose]\n", kRandom,
                 "  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: [\"3\", \"9\", "
                 "\"27\"], heuristics: [bfs3d_pose], scheduler: dts, max_expansions: 20000}\n"));
  // A plain file where the trajectories folder should go.
  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  std::ofstream(out / "trajectories") << "in the way\n";
  const Run r = run_mra({"run", config, "--output", out.string()}, dir.path());
  INFO(r.out << r.err);
  CHECK(r.code != 0);
  CHECK_THAT(r.out + r.err, Catch::Contains("cannot write the trajectory file") &&
                                Catch::Contains((out / "trajectories").string()));
  const std::string trials = read(out / "trials.jsonl");
  CHECK_THAT(trials, Catch::Contains("\"status\":\"error\""));
}

TEST_CASE("pr2arm bad input: one error line naming the file or key, exit 2", "[pr2arm]") {
  if (!have_pr2()) return;
  mra::test::TempDir dir("pr2arm_bad_");
  auto fails = [&](const std::string& name, const std::string& text) {
    const std::string config = dir.write(name, text);
    const Run r =
        run_mra({"run", config, "--output", (dir.path() / (name + ".out")).string()}, dir.path());
    INFO(r.out << r.err);
    CHECK(r.code == 2);
    return r.err;
  };
  const std::string list_start = "  {kind: list, problems: [{start: ";

  SECTION("malformed scene") {
    dir.write("scene.yaml",
              "name: bad\nobjects:\n  - {name: a, box: [0.1, 0.2], position: [1, 0, 0]}\n");
    const std::string err = fails("e.yaml", experiment("    scene: " + dir.file("scene.yaml") +
                                                           "\n    fixed_joints: pr2_default\n",
                                                       kRandom));
    CHECK_THAT(err, Catch::Contains("scene.yaml:3"));
    CHECK_THAT(err, Catch::Contains("scene"));
  }
  SECTION("missing URDF") {
    const std::string err =
        fails("e.yaml", experiment(kScene, kRandom, kMraPlanner, dir.file("no_such_robot.urdf")));
    CHECK_THAT(err, Catch::Contains("urdf") && Catch::Contains("no_such_robot.urdf"));
  }
  SECTION("unknown joint name") {
    const std::string err = fails(
        "e.yaml", experiment("    scene: " + kSource + "/configs/pr2arm/scenes/bookshelf.yaml\n" +
                                 "    fixed_joints: {torso_lift_joint: 0.1, no_such_joint: 0}\n",
                             kRandom));
    CHECK_THAT(err, Catch::Contains("no_such_joint"));
    CHECK_THAT(err, Catch::Contains("e.yaml:"));
  }
  SECTION("unknown link name") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    tip_link: r_wrist_roll_linkk\n", kRandom));
    CHECK_THAT(err, Catch::Contains("r_wrist_roll_linkk"));
    CHECK_THAT(err, Catch::Contains("tip_link"));
  }
  SECTION("start in collision") {
    // The arm straight down through the base.
    const std::string err =
        fails("e.yaml",
              experiment(kScene, list_start + "[0, 72, 0, -27, 0, -27, 0], goal: {position: [0.6, "
                                              "-0.2, 0.9]}}]}\n"));
    CHECK_THAT(err, Catch::Contains("problems[0].start") && Catch::Contains("in collision"));
  }
  SECTION("unreachable goal pose") {
    const std::string err = fails(
        "e.yaml", experiment(kScene, list_start + "[-54, 0, 0, -81, 0, -27, 0], goal: {position: "
                                                  "[2.5, 0, 1.0]}}]}\n"));
    CHECK_THAT(err, Catch::Contains("problems[0].goal") && Catch::Contains("unreachable"));
  }
  SECTION("negative orientation weight") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    orientation_weight: -1\n", kRandom));
    CHECK_THAT(err, Catch::Contains("orientation_weight") && Catch::Contains("must be >= 0"));
  }
  SECTION("zero goal joints weight") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    goal_joints_weight: 0\n", kRandom));
    CHECK_THAT(err, Catch::Contains("goal_joints_weight") && Catch::Contains("must be a finite"));
  }
  SECTION("negative snap jitter") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    snap: {jitter: -0.1}\n", kRandom));
    CHECK_THAT(err, Catch::Contains("snap.jitter") && Catch::Contains("must be >= 0"));
  }
  SECTION("negative snap goal candidates") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    snap: {goal_candidates: -1}\n", kRandom));
    CHECK_THAT(err, Catch::Contains("snap.goal_candidates") && Catch::Contains("must be in"));
  }
  SECTION("ik_restarts past int is refused, not wrapped to 0") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    snap: {ik_restarts: 4294967296}\n", kRandom));
    CHECK_THAT(err, Catch::Contains("snap.ik_restarts") && Catch::Contains("must be in"));
  }
  SECTION("negative min_distance") {
    std::string problems = kRandom;
    problems.replace(problems.find("min_distance: 0.3"), 17, "min_distance: -1");
    const std::string err = fails("e.yaml", experiment(kScene, problems));
    CHECK_THAT(err, Catch::Contains("min_distance") && Catch::Contains(">= 0"));
  }
  SECTION("negative partial shortcut attempts") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    smoothing: {partial_attempts: -5}\n", kRandom));
    CHECK_THAT(err, Catch::Contains("smoothing.partial_attempts") && Catch::Contains("must be in"));
  }
  SECTION("unknown heuristic") {
    const std::string err =
        fails("e.yaml", experiment(kScene + "    heuristics: [tip_distance, bfs4d]\n", kRandom));
    CHECK_THAT(err, Catch::Contains("heuristics[1]") && Catch::Contains("bfs4d") &&
                        Catch::Contains("bfs3d_pose"));
  }
  SECTION("unknown domain key") {
    const std::string err = fails("e.yaml", experiment(kScene + "    resolution: [3]\n", kRandom));
    CHECK_THAT(err, Catch::Contains("unknown key 'resolution'"));
  }
}
