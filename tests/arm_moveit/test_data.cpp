// The shared data: all 500 MotionBenchMaker Panda problems and MotionBenchMaker's own MoveIt
// scenes parse, and known files give their literal numbers. The data is required, not skipped.
#include <catch2/catch.hpp>

#include <moveit_files.hpp>
#include <support/shared_data.hpp>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

using namespace mra::moveit;

namespace {

const char* const kScenarios[] = {"bookshelf_small", "bookshelf_tall", "box", "table_pick",
                                  "table_under_pick"};

std::string problems_dir(const std::string& scenario) {
  const std::string dir = mra::test::shared_data_file("mbm/panda/problems", scenario);
  INFO("the shared data must hold " << dir);
  REQUIRE(std::filesystem::is_directory(dir));
  return dir;
}

const std::vector<std::string> kPandaJoints = {
    "panda_joint1", "panda_joint2", "panda_joint3",        "panda_joint4",       "panda_joint5",
    "panda_joint6", "panda_joint7", "panda_finger_joint1", "panda_finger_joint2"};

}  // namespace

TEST_CASE("every MotionBenchMaker Panda problem parses", "[arm][moveit]") {
  std::size_t problems = 0, objects = 0;
  for (const char* scenario : kScenarios) {
    const std::vector<ProblemFiles> files = problem_folder(problems_dir(scenario));
    REQUIRE(files.size() == 100);
    for (std::size_t i = 0; i < files.size(); ++i) {
      INFO(files[i].request);
      CHECK(files[i].index == i + 1);
      const Scene scene = read_scene(files[i].scene);
      const Request request = read_request(files[i].request);
      CHECK(!scene.objects.empty());
      CHECK(scene.joint_names == kPandaJoints);
      for (const CollisionObject& o : scene.objects) {
        CHECK(o.shapes.size() == 1);
        for (const Shape& s : o.shapes) {
          CHECK((s.kind == Shape::Kind::Box || s.kind == Shape::Kind::Cylinder));
          CHECK(s.pose.linear().isUnitary(1e-12));
        }
      }
      CHECK(request.group == "panda_arm");
      CHECK(request.start_names == kPandaJoints);
      CHECK(request.start_positions.size() == 9);
      CHECK(start_position(request, "panda_finger_joint1") == 0.065);
      REQUIRE(request.joint_goals.size() == 7);
      for (int j = 0; j < 7; ++j) CHECK(request.joint_goals[j].joint == kPandaJoints[j]);
      CHECK(!request.pose_goal);
      objects += scene.objects.size();
      ++problems;
    }
  }
  CHECK(problems == 500);
  CHECK(objects == 5300);  // counted independently with a YAML parser in Python
}

TEST_CASE("bookshelf_small problem 1 gives the numbers written in its files", "[arm][moveit]") {
  const std::string dir = problems_dir("bookshelf_small");
  const Scene scene = read_scene(dir + "/scene0001.yaml");
  CHECK(scene.name == "");
  CHECK(scene.frame == "");
  REQUIRE(scene.fixed_frames.size() == 1);
  CHECK(scene.fixed_frames[0].name == "world");
  CHECK(scene.fixed_frames[0].transform.isApprox(Eigen::Isometry3d::Identity()));
  REQUIRE(scene.objects.size() == 7);
  std::vector<std::string> ids;
  for (const CollisionObject& o : scene.objects) ids.push_back(o.id);
  CHECK(ids == std::vector<std::string>{"Can1", "Can2", "Can3", "shelf_bottom", "shelf_top",
                                        "side_left", "side_right"});
  CHECK(scene.joint_positions == std::vector<double>(9, 0.0));

  // shelf_bottom: box [1.2, 1, 0.04] at position [0.5896088862799895, -1.012333107355894,
  // 0.2179866994332423], orientation [0, 0, -0.5233762232815127, 0.8521017127688338].
  const CollisionObject& shelf = scene.objects[3];
  CHECK(shelf.frame_id == "");
  REQUIRE(shelf.shapes.size() == 1);
  const Shape& box = shelf.shapes[0];
  CHECK(box.kind == Shape::Kind::Box);
  CHECK(box.dimensions == std::vector<double>{1.2, 1, 0.04});
  CHECK(box.pose.translation().x() == 0.5896088862799895);
  CHECK(box.pose.translation().y() == -1.012333107355894);
  CHECK(box.pose.translation().z() == 0.2179866994332423);
  const Eigen::Quaterniond q(box.pose.linear());
  const Eigen::Quaterniond want =
      Eigen::Quaterniond(0.8521017127688338, 0, 0, -0.5233762232815127).normalized();
  CHECK(q.angularDistance(want) < 1e-12);
  // A yaw of 2 atan2(z, w) about +z.
  const double yaw = 2 * std::atan2(-0.5233762232815127, 0.8521017127688338);
  CHECK(
      box.pose.linear().isApprox(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix(), 1e-12));

  // Can1: cylinder [0.14, 0.03] = height 0.14, radius 0.03.
  const Shape& can = scene.objects[0].shapes[0];
  CHECK(can.kind == Shape::Kind::Cylinder);
  CHECK(can.dimensions == std::vector<double>{0.14, 0.03});
  CHECK(can.pose.translation().isApprox(
      Eigen::Vector3d(0.2477726773362563, -1.073506349336661, 0.2979866994332424), 0));

  const Request r = read_request(dir + "/request0001.yaml");
  CHECK(r.file == dir + "/request0001.yaml");
  CHECK(r.group == "panda_arm");
  CHECK(r.allowed_planning_time == 60);
  CHECK(r.start_names == kPandaJoints);
  CHECK(r.start_positions ==
        std::vector<double>{0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.065, 0.065});
  const double goals[7] = {1.48904932702624,  -0.1466710603206631, -2.884974659739898,
                           -2.17455683759071, 2.709922823933047,   2.353209641613885,
                           1.06196398075046};
  REQUIRE(r.joint_goals.size() == 7);
  for (int j = 0; j < 7; ++j) {
    CHECK(r.joint_goals[j].joint == kPandaJoints[j]);
    CHECK(r.joint_goals[j].position == goals[j]);
    // The file gives no tolerances: the message's default, 0.
    CHECK(r.joint_goals[j].tolerance_above == 0);
    CHECK(r.joint_goals[j].tolerance_below == 0);
  }
  CHECK(find_joint_goal(r, "panda_joint4")->position == -2.17455683759071);
  CHECK(find_joint_goal(r, "panda_finger_joint1") == nullptr);
}

TEST_CASE("table_under_pick problem 1 starts away from the home configuration", "[arm][moveit]") {
  const Request r = read_request(problems_dir("table_under_pick") + "/request0001.yaml");
  CHECK(r.start_positions == std::vector<double>{0.259545223334237, 1.7628, 1.047662098941416,
                                                 -1.227360797299392, 2.419685742648223,
                                                 2.383341301579456, 0.08066880220773931, 0.065,
                                                 0.065});
  CHECK(r.joint_goals.at(5).position == 3.743816877074496);
}

TEST_CASE("MotionBenchMaker's own MoveIt scenes parse", "[arm][moveit]") {
  const std::string root = mra::test::shared_data_file("scenes/motion_bench_maker", "scenes");
  REQUIRE(std::filesystem::is_directory(root));
  struct Expect {
    const char* file;
    std::size_t objects;
  };
  // Object counts as written in each file.
  const Expect scenes[] = {{"bookshelf/scene_small.yaml", 7}, {"bookshelf/scene_tall.yaml", 15},
                           {"bookshelf/scene_thin.yaml", 21}, {"box/scene_box.yaml", 7},
                           {"cage/scene_cage.yaml", 8},       {"kitchen/kitchen.yaml", 4},
                           {"table/scene_table.yaml", 12}};
  std::set<std::string> parsed;
  for (const Expect& e : scenes) {
    INFO(e.file);
    const Scene s = read_scene(root + "/" + e.file);
    CHECK(s.objects.size() == e.objects);
    for (const CollisionObject& o : s.objects) CHECK(o.frame_id == "base_link");
    parsed.insert(e.file);
  }
  // Every other YAML file there is a query, sensor or variation file, not a planning scene, and
  // is refused as one.
  std::size_t refused = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".yaml") continue;
    const std::string rel = std::filesystem::relative(e.path(), root).string();
    if (parsed.count(rel)) continue;
    INFO(rel);
    CHECK_THROWS_AS(read_scene(e.path().string()), FileError);
    ++refused;
  }
  CHECK(refused == 44);

  // The kitchen's meshes are file references; its cans are cylinders.
  const Scene kitchen = read_scene(root + "/kitchen/kitchen.yaml");
  REQUIRE(kitchen.objects[0].shapes.size() == 1);
  const Shape& dishwasher = kitchen.objects[0].shapes[0];
  CHECK(kitchen.objects[0].id == "diswasher");
  CHECK(dishwasher.kind == Shape::Kind::Mesh);
  CHECK(dishwasher.resource ==
        "package://motion_bench_maker/configs/scenes/kitchen/objs/dishwasher.obj");
  CHECK(dishwasher.vertices.empty());
  // orientation [0.707, 0, 0, 0.707], normalised: +90 degrees about x.
  CHECK(dishwasher.pose.linear().isApprox(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix(), 1e-12));
  CHECK(kitchen.fixed_frames.at(0).name == "base_link");
  CHECK(frame_transform(kitchen, "base_link")->isApprox(Eigen::Isometry3d::Identity()));
  CHECK(!frame_transform(kitchen, "panda_hand"));
  CHECK(kitchen.objects[2].shapes[0].dimensions == std::vector<double>{0.12, 0.03});
}
