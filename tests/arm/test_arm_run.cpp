// The arm plugin end to end through `mra run` on MotionBenchMaker's Panda: a problem of each
// scenario solves, eagerly and with lazy edges, every returned trajectory re-checks free at a
// finer step and ends at the request's goal; and every bad scene, request or key is one error line
// naming the file and key.
#include <yaml-cpp/yaml.h>
#include <catch2/catch.hpp>

#include <arm_model.hpp>
#include <moveit_scene.hpp>
#include <srdf.hpp>
#include <support/command.hpp>
#include <support/shared_data.hpp>
#include <support/temp_dir.hpp>

#include "panda.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace mra::arm;

namespace {

const std::string kSource = MRA_SOURCE_DIR;
const std::string kPanda = mra::test::panda_dir();
const std::vector<std::string> kScenarios = {"bookshelf_small", "bookshelf_tall", "box",
                                             "table_pick", "table_under_pick"};

bool have_panda() { return fs::exists(kPanda + "/problems/box/request0001.yaml"); }

using Run = mra::test::CommandRun;
Run run_mra(const std::vector<std::string>& args, const fs::path& dir) {
  return mra::test::run_command(MRA_BIN, args, dir);
}

// The Panda domain of configs/mbm with `extra` keys, and `problems`.
std::string experiment(const std::string& problems, const std::string& extra = "",
                       const std::string& group = "    group: panda_arm\n") {
  return "name: arm_test\nseed: 1\ntime_limit: 20\n"
         "domain:\n  plugin: arm\n  config:\n"
         "    urdf: " +
         kPanda + "/panda.urdf\n    packages: {meshes: " + kPanda +
         "/meshes}\n    srdf: " + kPanda + "/panda.srdf\n" + group +
         "    collision: {urdf: " + kPanda + "/panda_spherized.urdf}\n" + extra +
         "    motion_step: 1\n    heuristics: [goal_joints, bfs3d_pose_joints, bfs3d_pose]\n"
         "    workspace: {voxel_size: 0.04, inflation: 0.04, min: [-1, -1, -1], max: [1, 1, "
         "1.5]}\n"
         "problems:\n" +
         problems +
         "planners:\n  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: [\"3\", "
         "\"9\", \"27\"], heuristics: [bfs3d_pose_joints, bfs3d_pose], scheduler: dts}\n";
}

std::vector<std::vector<double>> waypoints(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    out.emplace_back();
    for (double v; words >> v;) out.back().push_back(v);
  }
  return out;
}

const char* kStart =
    "start_state:\n  joint_state:\n    name: [panda_joint1, panda_joint2, panda_joint3, "
    "panda_joint4, panda_joint5, panda_joint6, panda_joint7, panda_finger_joint1, "
    "panda_finger_joint2]\n    position: [0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.065, 0.065]\n";

std::string request(const std::string& start, const std::vector<double>& goal,
                    const std::string& group = "panda_arm", std::size_t joints = 7) {
  std::string text = "group_name: " + group + "\n" + start + "goal_constraints:\n";
  text += "  - joint_constraints:\n";
  for (std::size_t j = 0; j < joints; ++j)
    text += "      - {joint_name: panda_joint" + std::to_string(j + 1) +
            ", position: " + std::to_string(goal[j]) + "}\n";
  return text;
}

const std::vector<double> kGoal = {0.4534, 1.7628, 0.1941, -0.8668, -0.3799, 2.6069, -0.1899};

std::string scene(const std::string& objects) {
  return "name: test\nworld:\n  collision_objects:\n" + objects;
}

const std::string kFarBox =
    "    - id: far\n      primitives: [{type: box, dimensions: [0.1, 0.1, 0.1]}]\n"
    "      primitive_poses: [{position: [2, 2, 2], orientation: [0, 0, 0, 1]}]\n";

}  // namespace

TEST_CASE(
    "arm end to end: a Panda problem of each MotionBenchMaker scenario solves, eagerly and "
    "with lazy edges",
    "[arm]") {
  if (!have_panda()) return;
  // Lazily the motions are checked by the search only for the states it expands and the path it
  // returns: the re-check below is what shows that no unchecked motion is returned.
  const bool lazy = GENERATE(false, true);
  INFO("lazy_edges: " << lazy);
  mra::test::TempDir dir("arm_run_");
  std::string folders = "  kind: moveit\n  count: 1\n  folder:\n";
  for (const std::string& s : kScenarios) folders += "    - " + kPanda + "/problems/" + s + "\n";
  const std::string config = dir.write(
      "e.yaml", experiment(folders, lazy ? "    lazy_edges: true\n" : "    lazy_edges: false\n"));
  const fs::path out = dir.path() / "out";
  const Run r = run_mra({"run", config, "--output", out.string(), "--quiet"}, dir.path());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  std::ifstream trials(out / "trials.jsonl");
  int solved = 0;
  for (std::string line; std::getline(trials, line);) {
    const YAML::Node n = YAML::Load(line);
    CHECK(n["algorithm"].as<std::string>() == "mra");
    solved += n["status"].as<std::string>() == "solved";
  }
  REQUIRE(solved == 5);

  // The model's own checker, built apart from the plugin, at a quarter of the planner's step;
  // the path starts at the request's start and ends at its goal (hundredths of a degree).
  auto arm = ArmModel::load(mra::test::panda_spec(kPanda + "/panda_spherized.urdf"));
  CollisionSpec collision;
  collision.disabled_pairs = read_srdf(kPanda + "/panda.srdf").disabled_pairs;
  constexpr double kUnit = 3.14159265358979323846 / 18000;
  for (std::size_t i = 0; i < kScenarios.size(); ++i) {
    INFO(kScenarios[i]);
    const std::string folder = kPanda + "/problems/" + kScenarios[i];
    auto checker = CollisionChecker::create(
        *arm,
        scene_from_moveit(mra::moveit::read_scene(folder + "/scene0001.yaml"), "panda_link0", {}),
        collision);
    const mra::moveit::Request req = mra::moveit::read_request(folder + "/request0001.yaml");
    const auto path =
        waypoints(out / "trajectories" / ("MRA_-problem" + std::to_string(i) + ".txt"));
    REQUIRE(path.size() >= 2);
    for (std::size_t j = 0; j < 7; ++j) {
      CHECK(std::abs(path.front()[j] - mra::moveit::start_position(req, arm->joints()[j].name)) <=
            kUnit / 2 + 1e-6);
      CHECK(std::abs(path.back()[j] -
                     mra::moveit::find_joint_goal(req, arm->joints()[j].name)->position) <=
            kUnit + 1e-6);
    }
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
      CHECK(checker->motion_free(path[k].data(), path[k + 1].data(), 0.25 * kUnit * 100));
  }

  // The trajectory as MoveIt's joint_trajectory (tools/arm_trajectory.cpp), read back by the
  // MoveIt reader: the chain's joint names and every waypoint, in order, timed from 0.
  const fs::path text = out / "trajectories" / "MRA_-problem2.txt";
  const std::string command = "'" MRA_ARM_TRAJECTORY
                              "' --joints "
                              "panda_joint1,panda_joint2,panda_joint3,panda_joint4,panda_joint5,"
                              "panda_joint6,panda_joint7 '" +
                              text.string() + "' >/dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  const mra::moveit::JointTrajectory trajectory =
      mra::moveit::read_trajectory((out / "trajectories" / "MRA_-problem2.yaml").string());
  REQUIRE(trajectory.joint_names.size() == 7);
  CHECK(trajectory.joint_names[6] == "panda_joint7");
  const auto path = waypoints(text);
  REQUIRE(trajectory.positions.size() == path.size());
  REQUIRE(trajectory.times.size() == path.size());
  for (std::size_t k = 0; k < path.size(); ++k)
    for (std::size_t j = 0; j < 7; ++j)
      CHECK(trajectory.positions[k][j] == Approx(path[k][j]).margin(1e-12));
  CHECK(trajectory.times.front() == 0);
  for (std::size_t k = 1; k < path.size(); ++k)
    CHECK(trajectory.times[k] > trajectory.times[k - 1]);
}

TEST_CASE("arm end to end: mra run writes each solved trajectory as MoveIt joint_trajectory YAML",
          "[arm]") {
  if (!have_panda()) return;
  mra::test::TempDir dir("arm_yaml_");
  const std::string config = dir.write(
      "e.yaml",
      experiment("  kind: moveit\n  count: 1\n  folder: [" + kPanda + "/problems/box]\n"));
  const fs::path out = dir.path() / "out";
  const Run r = run_mra({"run", config, "--output", out.string(), "--quiet"}, dir.path());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  // STEM.yaml holds what STEM.txt holds (the processed path), STEM-raw.yaml the search's own
  // path: both from the same start to the same goal, in the chain's joint order.
  const fs::path stem = out / "trajectories" / "MRA_-problem0";
  const auto path = waypoints(stem.string() + ".txt");
  REQUIRE(path.size() >= 2);
  const mra::moveit::JointTrajectory processed =
      mra::moveit::read_trajectory(stem.string() + ".yaml");
  const mra::moveit::JointTrajectory raw =
      mra::moveit::read_trajectory(stem.string() + "-raw.yaml");
  for (const auto* t : {&processed, &raw}) {
    REQUIRE(t->joint_names.size() == 7);
    for (std::size_t j = 0; j < 7; ++j)
      CHECK(t->joint_names[j] == "panda_joint" + std::to_string(j + 1));
    CHECK(t->frame == "panda_link0");
    REQUIRE(t->times.size() == t->positions.size());
    CHECK(t->times.front() == 0);
  }
  // The text file rounds to the microradian (state_to_text's six decimals); the YAML keeps every
  // digit.
  constexpr double kText = 5e-7 + 1e-12;
  REQUIRE(processed.positions.size() == path.size());
  for (std::size_t k = 0; k < path.size(); ++k)
    for (std::size_t j = 0; j < 7; ++j)
      CHECK(processed.positions[k][j] == Approx(path[k][j]).margin(kText));
  REQUIRE(raw.positions.size() >= 2);
  for (std::size_t j = 0; j < 7; ++j) {
    CHECK(raw.positions.front()[j] == Approx(path.front()[j]).margin(kText));
    CHECK(raw.positions.back()[j] == Approx(path.back()[j]).margin(kText));
  }
}

TEST_CASE("arm end to end: a MoveIt pose goal on the Panda's flange solves within its region",
          "[arm]") {
  if (!have_panda()) return;
  mra::test::TempDir dir("arm_pose_");
  // The flange pose of box request0001's goal configuration, as position and orientation
  // constraints (a 1 cm ball, 0.05 rad about each axis).
  auto arm = ArmModel::load(mra::test::panda_spec(kPanda + "/panda_spherized.urdf"));
  const std::string folder = kPanda + "/problems/box";
  const mra::moveit::Request goal_request = mra::moveit::read_request(folder + "/request0001.yaml");
  std::vector<double> q(7);
  for (std::size_t j = 0; j < 7; ++j)
    q[j] = mra::moveit::find_joint_goal(goal_request, arm->joints()[j].name)->position;
  const Eigen::Isometry3d target = arm->tip_pose(q.data());
  const Eigen::Quaterniond r(target.linear());
  char text[1024];
  std::snprintf(text, sizeof text,
                "goal_constraints:\n  - position_constraints:\n      - link_name: panda_link8\n"
                "        constraint_region:\n          primitives: [{type: sphere, dimensions: "
                "[0.01]}]\n          primitive_poses: [{position: [%.17g, %.17g, %.17g], "
                "orientation: [0, 0, 0, 1]}]\n    orientation_constraints:\n      - link_name: "
                "panda_link8\n        orientation: [%.17g, %.17g, %.17g, %.17g]\n"
                "        absolute_x_axis_tolerance: 0.05\n        absolute_y_axis_tolerance: 0.05\n"
                "        absolute_z_axis_tolerance: 0.05\n",
                target.translation().x(), target.translation().y(), target.translation().z(), r.x(),
                r.y(), r.z(), r.w());
  const std::string request =
      dir.write("r.yaml", std::string("group_name: panda_arm\n") + kStart + text);
  std::string config = experiment("  {kind: moveit, pairs: [{scene: " + folder +
                                  "/scene0001.yaml, request: " + request + "}]}\n");
  const auto swap = [&](const std::string& from, const std::string& to) {
    config.replace(config.find(from), from.size(), to);
  };
  swap("[goal_joints, bfs3d_pose_joints, bfs3d_pose]", "[pose_distance, bfs3d_pose]");
  swap("[bfs3d_pose_joints, bfs3d_pose]", "[bfs3d_pose]");
  const fs::path out = dir.path() / "out";
  const Run run = run_mra({"run", dir.write("e.yaml", config), "--output", out.string(), "--quiet"},
                          dir.path());
  INFO(run.out << run.err);
  REQUIRE(run.code == 0);
  const auto path = waypoints(out / "trajectories" / "MRA_-problem0.txt");
  REQUIRE(path.size() >= 2);
  const Eigen::Isometry3d reached = arm->tip_pose(path.back().data());
  CHECK((reached.translation() - target.translation()).norm() <= 0.01);
  CHECK(Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle() <= 0.05);
}

TEST_CASE("arm bad input: one error line naming the file and key, exit 2", "[arm]") {
  if (!have_panda()) return;
  mra::test::TempDir dir("arm_bad_");
  struct Case {
    const char* what;
    std::string scene, request;  // the problem's files
    std::string extra, group;    // domain keys
    std::vector<std::string> expected;
  };
  const std::string good_scene = scene(kFarBox);
  const std::string good_request = request(kStart, kGoal);
  std::string missing_start = kStart;
  missing_start.replace(missing_start.find("panda_joint3, "), 14, "");
  missing_start.replace(missing_start.find("0, -2.356"), 3, "");
  std::vector<double> outside = kGoal;
  outside[0] = 3.5;
  std::string start_outside = kStart;  // panda_joint4 above its upper limit, -0.0698
  start_outside.replace(start_outside.find("-2.356"), 6, "0.5");
  std::string start_nan = kStart;
  start_nan.replace(start_nan.find("position: [0,"), 13, "position: [.nan,");
  std::string goal_nan = request(kStart, kGoal);
  goal_nan.replace(goal_nan.find("position: 0.453400"), 18, "position: .nan");
  // The goal is the start's ready pose, whose hand the small block holds; the start is kGoal's
  // configuration, away from it.
  std::string goal_start =
      "start_state:\n  joint_state:\n    name: [panda_joint1, panda_joint2, panda_joint3, "
      "panda_joint4, panda_joint5, panda_joint6, panda_joint7, panda_finger_joint1, "
      "panda_finger_joint2]\n    position: [";
  for (double v : kGoal) goal_start += std::to_string(v) + ", ";
  goal_start += "0.065, 0.065]\n";
  const std::string goal_hit = request(goal_start, {0, -0.785, 0, -2.356, 0, 1.571, 0.785});
  const std::vector<Case> cases = {
      {"a start joint missing",
       good_scene,
       request(missing_start, kGoal),
       "",
       "",
       {"r.yaml", "start_state.joint_state", "panda_joint3"}},
      {"a goal outside the limits",
       good_scene,
       request(kStart, outside),
       "",
       "",
       {"r.yaml", "joint_constraints", "panda_joint1", "outside its limits"}},
      {"a goal joint missing",
       good_scene,
       request(kStart, kGoal, "panda_arm", 6),
       "",
       "",
       {"r.yaml", "joint_constraints", "panda_joint7"}},
      {"another group",
       good_scene,
       request(kStart, kGoal, "hand"),
       "",
       "",
       {"r.yaml", "group_name", "panda_arm"}},
      {"a start in collision",
       scene("    - id: block\n      primitives: [{type: box, dimensions: [0.4, 0.4, 0.4]}]\n"
             "      primitive_poses: [{position: [0.3, 0, 0.5], orientation: [0, 0, 0, 1]}]\n"),
       good_request,
       "",
       "",
       {"r.yaml", "start_state", "in collision", "scene:block"}},
      {"an unknown primitive",
       scene("    - id: odd\n      primitives: [{type: torus, dimensions: [1]}]\n"
             "      primitive_poses: [{position: [2, 2, 2], orientation: [0, 0, 0, 1]}]\n"),
       good_request,
       "",
       "",
       {"s.yaml", "primitives", "torus"}},
      {"a NaN pose",
       scene("    - id: nan\n      primitives: [{type: box, dimensions: [1, 1, 1]}]\n"
             "      primitive_poses: [{position: [.nan, 2, 2], orientation: [0, 0, 0, 1]}]\n"),
       good_request,
       "",
       "",
       {"s.yaml", "position", "finite"}},
      {"a start outside the limits",
       good_scene,
       request(start_outside, kGoal),
       "",
       "",
       {"r.yaml", "start_state.joint_state", "panda_joint4", "outside its limits"}},
      {"a NaN start",
       good_scene,
       request(start_nan, kGoal),
       "",
       "",
       {"r.yaml", "start_state.joint_state", "finite"}},
      {"a NaN goal", good_scene, goal_nan, "", "", {"r.yaml", "joint_constraints", "finite"}},
      {"a goal in collision",
       scene("    - id: low\n      primitives: [{type: box, dimensions: [0.1, 0.1, 0.1]}]\n"
             "      primitive_poses: [{position: [0.31, 0, 0.55], orientation: [0, 0, 0, 1]}]\n"),
       goal_hit,
       "",
       "",
       {"r.yaml", "goal", "in collision", "scene:low"}},
      {"a NaN orientation",
       scene("    - id: nanq\n      primitives: [{type: box, dimensions: [1, 1, 1]}]\n"
             "      primitive_poses: [{position: [2, 2, 2], orientation: [0, 0, .nan, 1]}]\n"),
       good_request,
       "",
       "",
       {"s.yaml", "orientation", "finite"}},
      {"a box of two dimensions",
       scene("    - id: flat\n      primitives: [{type: box, dimensions: [1, 1]}]\n"
             "      primitive_poses: [{position: [2, 2, 2], orientation: [0, 0, 0, 1]}]\n"),
       good_request,
       "",
       "",
       {"s.yaml", "dimensions", "box"}},
      {"an inline mesh",
       scene("    - id: tri\n      meshes: [{vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "
             "triangles: [[0, 1, 2]]}]\n"
             "      mesh_poses: [{position: [2, 2, 2], orientation: [0, 0, 0, 1]}]\n"),
       good_request,
       "",
       "",
       {"s.yaml", "meshes", "inline meshes are not supported"}},
      {"a cone",
       scene("    - id: cone\n      primitives: [{type: cone, dimensions: [1, 0.1]}]\n"
             "      primitive_poses: [{position: [2, 2, 2], orientation: [0, 0, 0, 1]}]\n"),
       good_request,
       "",
       "",
       {"s.yaml", "primitives", "cone"}},
      {"an unknown group",
       good_scene,
       good_request,
       "",
       "    group: arm\n",
       {"e.yaml", "group", "no group 'arm'", "panda_arm"}},
      {"a group without a chain",
       good_scene,
       good_request,
       "",
       "    group: hand\n",
       {"e.yaml", "group", "no <chain>"}},
      {"an unknown disabled_pairs mode",
       good_scene,
       good_request,
       "    collision: {disabled_pairs: all}\n",
       "",
       {"e.yaml", "disabled_pairs", "srdf"}},
      {"an unknown joint_limits mode",
       good_scene,
       good_request,
       "    joint_limits: hard\n",
       "",
       {"e.yaml", "joint_limits", "limit"}},
      {"an unknown SRDF state",
       good_scene,
       good_request,
       "    default_states: [folded]\n",
       "",
       {"e.yaml", "default_states[0]", "no group_state 'folded'"}},
      {"both a group and a tip link",
       good_scene,
       good_request,
       "    tip_link: panda_link7\n",
       "",
       {"e.yaml", "group", "not both"}},
  };
  {
    // Left out instead of refused, every problem: then nothing is left to run.
    const std::string s =
        dir.write("s.yaml", scene("    - id: block\n      primitives: [{type: box, "
                                  "dimensions: [0.4, 0.4, 0.4]}]\n      "
                                  "primitive_poses: [{position: [0.3, 0, 0.5], "
                                  "orientation: [0, 0, 0, 1]}]\n"));
    const std::string q = dir.write("r.yaml", good_request);
    const std::string config =
        dir.write("e.yaml", experiment("  {kind: moveit, in_collision: skip, pairs: [{scene: " + s +
                                       ", request: " + q + "}]}\n"));
    const Run r = run_mra({"run", config, "--output", (dir.path() / "out").string()}, dir.path());
    INFO(r.out << r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.out + r.err, Catch::Contains("left out") && Catch::Contains("r.yaml"));
    CHECK_THAT(r.err, Catch::Contains("e.yaml") &&
                          Catch::Contains("every problem's start or goal is in collision"));
  }
  for (const Case& c : cases) {
    INFO(c.what);
    const std::string s = dir.write("s.yaml", c.scene), q = dir.write("r.yaml", c.request);
    std::string text =
        experiment("  {kind: moveit, pairs: [{scene: " + s + ", request: " + q + "}]}\n", c.extra,
                   c.group.empty() ? "    group: panda_arm\n" : c.group);
    if (!c.extra.empty() && c.extra.find("collision:") != std::string::npos) {
      // The case's collision mapping replaces the default one.
      const std::size_t at = text.find("    collision: {urdf:");
      text.erase(at, text.find('\n', at) - at + 1);
    }
    const std::string config = dir.write("e.yaml", text);
    const Run r = run_mra({"run", config, "--output", (dir.path() / "out").string()}, dir.path());
    INFO(r.out << r.err);
    CHECK(r.code == 2);
    // One line.
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    for (const std::string& e : c.expected) CHECK_THAT(r.err, Catch::Contains(e));
  }
}
