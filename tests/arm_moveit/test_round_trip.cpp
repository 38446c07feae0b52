// Composed poses, ROS's mapping forms, pose goals, problem folders, and write/read round trips.
#include <catch2/catch.hpp>

#include <moveit_files.hpp>
#include <support/shared_data.hpp>
#include <support/temp_dir.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

using namespace mra::moveit;

namespace {

// A scene in ROS's own YAML forms: mappings for points and quaternions, SolidPrimitive numbers,
// an object pose, an inline mesh and a fixed frame.
const char* const kRosScene = R"(name: ros form
fixed_frame_transforms:
  - header: {frame_id: panda_link0}
    child_frame_id: table_frame
    transform:
      translation: {x: 0.5, y: 0, z: 0}
      rotation: {x: 0, y: 0, z: 0, w: 1}
robot_state:
  joint_state:
    name: [j1, j2]
    position: [0.25, -0.5]
world:
  collision_objects:
    - header: {frame_id: table_frame}
      id: turned
      operation: 0
      pose:
        position: {x: 1, y: 0, z: 0}
        orientation: {x: 0, y: 0, z: 0.7071067811865476, w: 0.7071067811865476}
      primitives:
        - {type: 1, dimensions: [0.1, 0.2, 0.3]}
        - {type: 2, dimensions: [0.05]}
      primitive_poses:
        - position: {x: 1, y: 0, z: 0}
          orientation: {x: 0, y: 0, z: 0, w: 1}
        - position: {x: 0, y: 0, z: 2}
          orientation: {x: 0, y: 0, z: 0, w: 1}
    - id: unset_pose
      pose:
        position: {x: 0, y: 0, z: 0}
        orientation: {x: 0, y: 0, z: 0, w: 0}
      primitives:
        - {type: CONE, dimensions: [0.4, 0.1]}
      meshes:
        - vertices: [{x: 0, y: 0, z: 0}, {x: 1, y: 0, z: 0}, {x: 0, y: 1, z: 0}, [0, 0, 1]]
          triangles: [{vertex_indices: [0, 1, 2]}, [0, 2, 3]]
      mesh_poses:
        - position: [0, 0, 1]
          orientation: [0, 0, 0, 1]
)";

// Position and orientation constraints on the hand.
const char* const kPoseRequest = R"(group_name: panda_arm
allowed_planning_time: 5.5
start_state:
  joint_state:
    name: [j1, j2]
    position: [0.1, 0.2]
goal_constraints:
  - name: reach
    position_constraints:
      - header: {frame_id: panda_link0}
        link_name: panda_hand
        target_point_offset: {x: 0, y: 0, z: 0.1}
        constraint_region:
          primitives: [{type: box, dimensions: [0.02, 0.04, 0.06]}]
          primitive_poses:
            - position: {x: 0.5, y: -0.25, z: 0.75}
              orientation: {x: 0, y: 0, z: 0, w: 1}
        weight: 1
    orientation_constraints:
      - header: {frame_id: panda_link0}
        link_name: panda_hand
        orientation: {x: 1, y: 0, z: 0, w: 0}
        absolute_x_axis_tolerance: 0.1
        absolute_y_axis_tolerance: 0.2
        absolute_z_axis_tolerance: 3.14
        weight: 1
    joint_constraints:
      - {joint_name: j2, position: 0.5, tolerance_above: 0.01, tolerance_below: 0.02, weight: 1}
)";

void check_same(const Scene& a, const Scene& b) {
  CHECK(a.name == b.name);
  CHECK(a.frame == b.frame);
  REQUIRE(a.fixed_frames.size() == b.fixed_frames.size());
  for (std::size_t i = 0; i < a.fixed_frames.size(); ++i) {
    CHECK(a.fixed_frames[i].name == b.fixed_frames[i].name);
    CHECK(a.fixed_frames[i].transform.isApprox(b.fixed_frames[i].transform, 1e-15));
  }
  CHECK(a.joint_names == b.joint_names);
  CHECK(a.joint_positions == b.joint_positions);
  REQUIRE(a.objects.size() == b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const CollisionObject &x = a.objects[i], &y = b.objects[i];
    CHECK(x.id == y.id);
    CHECK(x.frame_id == y.frame_id);
    REQUIRE(x.shapes.size() == y.shapes.size());
    for (std::size_t k = 0; k < x.shapes.size(); ++k) {
      const Shape &s = x.shapes[k], &t = y.shapes[k];
      CHECK(s.kind == t.kind);
      CHECK(s.dimensions == t.dimensions);
      CHECK(s.vertices == t.vertices);
      CHECK(s.triangles == t.triangles);
      CHECK(s.resource == t.resource);
      CHECK(s.pose.translation() == t.pose.translation());
      CHECK(s.pose.linear().isApprox(t.pose.linear(), 1e-15));
    }
  }
}

void check_same(const Request& a, const Request& b) {
  CHECK(a.group == b.group);
  CHECK(a.allowed_planning_time == b.allowed_planning_time);
  CHECK(a.start_names == b.start_names);
  CHECK(a.start_positions == b.start_positions);
  REQUIRE(a.joint_goals.size() == b.joint_goals.size());
  for (std::size_t i = 0; i < a.joint_goals.size(); ++i) {
    CHECK(a.joint_goals[i].joint == b.joint_goals[i].joint);
    CHECK(a.joint_goals[i].position == b.joint_goals[i].position);
    CHECK(a.joint_goals[i].tolerance_above == b.joint_goals[i].tolerance_above);
    CHECK(a.joint_goals[i].tolerance_below == b.joint_goals[i].tolerance_below);
  }
  REQUIRE(a.pose_goal.has_value() == b.pose_goal.has_value());
  if (a.pose_goal) {
    const PoseGoal &x = *a.pose_goal, &y = *b.pose_goal;
    CHECK(x.link == y.link);
    CHECK(x.frame == y.frame);
    CHECK(x.position == y.position);
    CHECK(x.target_offset == y.target_offset);
    CHECK(x.position_tolerance == y.position_tolerance);
    CHECK(x.orientation.angularDistance(y.orientation) < 1e-15);
    CHECK(x.orientation_tolerance == y.orientation_tolerance);
  }
}

// read(write(x)) == x. Rotations are compared to 1e-15, not exactly: a shape's pose is a matrix,
// and a quaternion taken from it and turned back into a matrix moves by a rounding error.
template <class T, class Read, class Write>
void round_trip(const T& x, Read read, Write write, const mra::test::TempDir& dir) {
  const std::string path = dir.file("written.yaml");
  write(x, path);
  check_same(x, read(path));
}

const auto kReadScene = [](const std::string& p) { return read_scene(p); };
const auto kWriteScene = [](const Scene& s, const std::string& p) { write_scene(s, p); };
const auto kReadRequest = [](const std::string& p) { return read_request(p); };
const auto kWriteRequest = [](const Request& r, const std::string& p) { write_request(r, p); };

}  // namespace

TEST_CASE("object poses compose with primitive poses in ROS's mapping form", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_rt_");
  const Scene s = read_scene(dir.write("scene.yaml", kRosScene));
  CHECK(s.name == "ros form");
  CHECK(s.frame == "panda_link0");
  CHECK(s.joint_positions == std::vector<double>{0.25, -0.5});
  CHECK(*find_joint_position(s, "j2") == -0.5);
  CHECK(!find_joint_position(s, "j3"));
  REQUIRE(s.objects.size() == 2);
  const CollisionObject& turned = s.objects[0];
  CHECK(turned.frame_id == "table_frame");
  REQUIRE(turned.shapes.size() == 2);
  // Object at (1, 0, 0) turned 90 degrees about z; the box 1 m along the object's x lands at
  // (1, 1, 0), the sphere 2 m up at (1, 0, 2).
  const Shape& box = turned.shapes[0];
  CHECK(box.kind == Shape::Kind::Box);
  CHECK(box.pose.translation().isApprox(Eigen::Vector3d(1, 1, 0), 1e-15));
  CHECK(box.pose.linear().isApprox(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix(),
                                   1e-15));
  CHECK(turned.shapes[1].kind == Shape::Kind::Sphere);
  CHECK(turned.shapes[1].pose.translation().isApprox(Eigen::Vector3d(1, 0, 2), 1e-15));
  // table_frame is 0.5 m along the planning frame's x.
  CHECK(frame_transform(s, "table_frame")->translation() == Eigen::Vector3d(0.5, 0, 0));
  CHECK(frame_transform(s, "panda_link0")->isApprox(Eigen::Isometry3d::Identity()));
  CHECK(frame_transform(s, "")->isApprox(Eigen::Isometry3d::Identity()));

  // An all-zero object pose quaternion (the message default) is the identity.
  const CollisionObject& unset = s.objects[1];
  REQUIRE(unset.shapes.size() == 2);
  CHECK(unset.shapes[0].kind == Shape::Kind::Cone);
  CHECK(unset.shapes[0].dimensions == std::vector<double>{0.4, 0.1});
  CHECK(unset.shapes[0].pose.isApprox(Eigen::Isometry3d::Identity()));
  const Shape& mesh = unset.shapes[1];
  CHECK(mesh.kind == Shape::Kind::Mesh);
  CHECK(mesh.vertices.size() == 4);
  CHECK(mesh.vertices[3] == Eigen::Vector3d(0, 0, 1));
  CHECK(mesh.triangles == std::vector<std::array<uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}});
  CHECK(mesh.pose.translation() == Eigen::Vector3d(0, 0, 1));

  round_trip(s, kReadScene, kWriteScene, dir);
}

TEST_CASE("a pose goal reads its region and offset and tolerances", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_rt_");
  const Request r = read_request(dir.write("request.yaml", kPoseRequest));
  CHECK(r.allowed_planning_time == 5.5);
  REQUIRE(r.joint_goals.size() == 1);
  CHECK(r.joint_goals[0].tolerance_above == 0.01);
  CHECK(r.joint_goals[0].tolerance_below == 0.02);
  REQUIRE(r.pose_goal);
  const PoseGoal& g = *r.pose_goal;
  CHECK(g.link == "panda_hand");
  CHECK(g.frame == "panda_link0");
  CHECK(g.position == Eigen::Vector3d(0.5, -0.25, 0.75));
  CHECK(g.target_offset == Eigen::Vector3d(0, 0, 0.1));
  CHECK(g.position_tolerance == 0.01);  // half the box's smallest side, 0.02
  CHECK(g.orientation.angularDistance(Eigen::Quaterniond(0, 1, 0, 0)) < 1e-15);
  CHECK(g.orientation_tolerance == Eigen::Vector3d(0.1, 0.2, 3.14));
  CHECK(start_position(r, "j2") == 0.2);
  CHECK(!find_start_position(r, "j3"));
  CHECK_THROWS_WITH(start_position(r, "j3"),
                    r.file + ": start_state.joint_state: joint 'j3' is missing");

  // Written back, the box is the sphere of the same tolerance.
  round_trip(r, kReadRequest, kWriteRequest, dir);
}

TEST_CASE("a position-only goal leaves the orientation free", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_rt_");
  const Request r = read_request(dir.write("request.yaml", R"(group_name: arm
goal_constraints:
  - position_constraints:
      - link_name: tip
        constraint_region:
          primitives: [{type: sphere, dimensions: [0.005]}]
          primitive_poses: [{position: [0.1, 0.2, 0.3], orientation: [0, 0, 0, 1]}]
)"));
  REQUIRE(r.pose_goal);
  CHECK(r.pose_goal->position_tolerance == 0.005);
  CHECK(std::isinf(r.pose_goal->orientation_tolerance.x()));
  CHECK(r.joint_goals.empty());
  round_trip(r, kReadRequest, kWriteRequest, dir);
}

TEST_CASE("MotionBenchMaker problems round-trip through the writer", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_rt_");
  for (const char* scenario :
       {"bookshelf_small", "bookshelf_tall", "box", "table_pick", "table_under_pick"}) {
    const std::string folder = mra::test::shared_data_file("mbm/panda/problems", scenario);
    INFO(folder);
    REQUIRE(std::filesystem::is_directory(folder));
    round_trip(read_scene(folder + "/scene0042.yaml"), kReadScene, kWriteScene, dir);
    round_trip(read_request(folder + "/request0042.yaml"), kReadRequest, kWriteRequest, dir);
  }
  const std::string kitchen =
      mra::test::shared_data_file("scenes/motion_bench_maker/scenes/kitchen", "kitchen.yaml");
  round_trip(read_scene(kitchen), kReadScene, kWriteScene, dir);
}

TEST_CASE("a problem folder pairs scenes and requests by number", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_folder_");
  const std::string scene = "world: {collision_objects: []}\n";
  const std::string request =
      "group_name: arm\ngoal_constraints: [{joint_constraints: [{joint_name: j, position: 0}]}]\n";
  for (const char* n : {"0010", "0002", "0001"}) {
    dir.write(std::string("scene") + n + ".yaml", scene);
    dir.write(std::string("request") + n + ".yaml", request);
  }
  dir.write("README.md", "not a problem");
  dir.write("scene_all.yaml", scene);

  const std::vector<ProblemFiles> pairs = problem_folder(dir.path().string());
  REQUIRE(pairs.size() == 3);
  CHECK(pairs[0].index == 1);
  CHECK(pairs[1].index == 2);
  CHECK(pairs[2].index == 10);
  CHECK(pairs[2].scene == dir.file("scene0010.yaml"));
  CHECK(pairs[2].request == dir.file("request0010.yaml"));

  const std::vector<ProblemFiles> shared =
      problem_folder(dir.path().string(), dir.file("scene_all.yaml"));
  REQUIRE(shared.size() == 3);
  for (const ProblemFiles& p : shared) CHECK(p.scene == dir.file("scene_all.yaml"));
  CHECK(shared[1].request == dir.file("request0002.yaml"));

  dir.write("request0003.yaml", request);
  CHECK_THROWS_WITH(
      problem_folder(dir.path().string()),
      dir.file("request0003.yaml") + ": no scene file with the same number beside it");
  // One scene for all: the numbered scenes do not matter.
  CHECK(problem_folder(dir.path().string(), dir.file("scene_all.yaml")).size() == 4);
  dir.write("scene0003.yaml", scene);
  CHECK(problem_folder(dir.path().string()).size() == 4);

  dir.write("scene0004.yaml", scene);
  CHECK_THROWS_WITH(
      problem_folder(dir.path().string()),
      dir.file("scene0004.yaml") + ": no request file with the same number beside it");
  std::filesystem::remove(dir.file("scene0004.yaml"));

  dir.write("request2.yaml", request);
  CHECK_THROWS_WITH(
      problem_folder(dir.path().string()),
      dir.path().string() + ": problem 2 is given twice (request0002.yaml and request2.yaml)");

  mra::test::TempDir empty("mra_moveit_folder_");
  CHECK_THROWS_WITH(problem_folder(empty.path().string()),
                    empty.path().string() + ": no requestNNNN.yaml files");
  CHECK_THROWS_WITH(problem_folder(empty.file("absent")), empty.file("absent") + ": not a folder");
}

TEST_CASE("a trajectory is written as MoveIt's joint_trajectory and read back", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_traj_");
  JointTrajectory t;
  t.frame = "panda_link0";
  t.joint_names = {"panda_joint1", "panda_joint2"};
  t.positions = {{0, -0.785}, {0.1, -0.7}, {1.48904932702624, 2.5e-7}};
  t.times = {0, 0.5, 1.25};
  const std::string path = dir.file("trajectory.yaml");
  write_trajectory(t, path);
  const JointTrajectory r = read_trajectory(path);
  CHECK(r.frame == t.frame);
  CHECK(r.joint_names == t.joint_names);
  CHECK(r.positions == t.positions);
  CHECK(r.times == t.times);

  // The file as written, in ROS 2's Duration form.
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str() == R"(joint_trajectory:
  header:
    frame_id: panda_link0
  joint_names: [panda_joint1, panda_joint2]
  points:
    - positions: [0, -0.785]
      time_from_start: {sec: 0, nanosec: 0}
    - positions: [0.1, -0.7]
      time_from_start: {sec: 0, nanosec: 500000000}
    - positions: [1.48904932702624, 2.5e-07]
      time_from_start: {sec: 1, nanosec: 250000000}
)");

  // Untimed: no time_from_start at all.
  t.times.clear();
  write_trajectory(t, path);
  CHECK(read_trajectory(path).times.empty());
  CHECK(read_trajectory(path).positions == t.positions);

  // ROS 1's Duration.
  const JointTrajectory ros1 = read_trajectory(dir.write("ros1.yaml", R"(joint_trajectory:
  joint_names: [a]
  points:
    - {positions: [1], time_from_start: {secs: 2, nsecs: 5}}
)"));
  CHECK(ros1.times == std::vector<double>{2.000000005});

  // Not well formed.
  t.positions[1].push_back(0);
  CHECK_THROWS_WITH(write_trajectory(t, path),
                    "write_trajectory: waypoint 1 has 3 positions for 2 joints");
  t.positions[1].pop_back();
  t.times = {0, 1, 1};
  CHECK_THROWS_WITH(write_trajectory(t, path),
                    "write_trajectory: times must increase (waypoint 2)");
  const std::string bad = dir.write("bad.yaml", R"(joint_trajectory:
  joint_names: [a]
  points:
    - {positions: [1], time_from_start: {sec: 1, nanosec: 0}}
    - {positions: [2]}
)");
  CHECK_THROWS_WITH(read_trajectory(bad),
                    bad +
                        ":5: joint_trajectory.points[1].time_from_start: either every point has "
                        "a time_from_start or none has");
}
