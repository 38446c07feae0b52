// Every malformed scene and request is one FileError whose what() is "FILE:LINE: KEY: message"
// (table-driven: each case is a small file written to a temporary folder).
#include <catch2/catch.hpp>

#include <moveit_files.hpp>
#include <support/temp_dir.hpp>

#include <sstream>
#include <string>
#include <vector>

using namespace mra::moveit;

namespace {

struct Case {
  const char* label;
  const char* text;  // the file; line 1 is the first line of the literal
  int line;
  const char* key;
  const char* message;
};

// A well-formed scene for reference (it must parse, so the cases differ from it in one thing).
const char* const kGoodScene = R"(name: good
world:
  collision_objects:
    - id: box1
      primitives:
        - type: box
          dimensions: [1, 2, 3]
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
)";

const Case kSceneCases[] = {
    {"empty file", "", 0, "", "the file is empty"},
    {"top level is a list", "- 1\n- 2\n", 1, "", "expected a mapping at the top of the file"},
    {"syntax error", "world:\n  collision_objects: [{id: a\n", 3, "",
     "YAML syntax error: end of map flow not found"},
    {"no world", "name: x\n", 1, "world", "missing required key"},
    {"missing id", R"(world:
  collision_objects:
    - primitives:
        - type: box
          dimensions: [1, 2, 3]
)",
     3, "world.collision_objects[0].id", "missing required key"},
    {"unknown primitive name", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: pyramid
          dimensions: [1, 2, 3]
)",
     5, "world.collision_objects[0].primitives[0].type",
     "unknown primitive type 'pyramid' (expected box, sphere, cylinder, cone or SolidPrimitive's "
     "1 to 4)"},
    {"unknown primitive number", R"(world:
  collision_objects:
    - id: a
      primitives:
        - {type: 5, dimensions: [1, 2, 3]}
)",
     5, "world.collision_objects[0].primitives[0].type",
     "unknown primitive type '5' (expected box, sphere, cylinder, cone or SolidPrimitive's 1 to "
     "4)"},
    {"cylinder with 3 dimensions", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: 3
          dimensions: [0.6, 0.2, 0]
)",
     6, "world.collision_objects[0].primitives[0].dimensions",
     "a cylinder has 2 dimensions (height, radius), got 3"},
    {"box without dimensions", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: box
)",
     5, "world.collision_objects[0].primitives[0].dimensions", "missing required key"},
    {"negative dimension", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: box
          dimensions: [1, -2, 3]
)",
     6, "world.collision_objects[0].primitives[0].dimensions[1]", "must be positive, got -2"},
    {"zero radius", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [0]
)",
     6, "world.collision_objects[0].primitives[0].dimensions[0]", "must be positive, got 0"},
    {"sphere radius past 1e6 m", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [1e300]
)",
     6, "world.collision_objects[0].primitives[0].dimensions[0]",
     "must be at most 1e6 (metres), got 1e300"},
    {"infinite sphere radius", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [.inf]
)",
     6, "world.collision_objects[0].primitives[0].dimensions[0]", "must be finite, got .inf"},
    {"cylinder height past 1e6 m", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: cylinder
          dimensions: [2e6, 0.1]
)",
     6, "world.collision_objects[0].primitives[0].dimensions[0]",
     "must be at most 1e6 (metres), got 2e6"},
    {"box side past 1e6 m", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: box
          dimensions: [1, 1, 1e7]
)",
     6, "world.collision_objects[0].primitives[0].dimensions[2]",
     "must be at most 1e6 (metres), got 1e7"},
    {"position past 1e6 m", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: box
          dimensions: [1, 1, 1]
      primitive_poses:
        - position: [0, 1e300, 0]
          orientation: [0, 0, 0, 1]
)",
     8, "world.collision_objects[0].primitive_poses[0].position[1]",
     "must be at most 1e6 (metres) from the origin, got 1e300"},
    {"text as a dimension", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: box
          dimensions: [1, a, 3]
)",
     6, "world.collision_objects[0].primitives[0].dimensions[1]", "expected a number, got 'a'"},
    {"NaN in a position", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [1]
      primitive_poses:
        - position: [0, .nan, 0]
          orientation: [0, 0, 0, 1]
)",
     8, "world.collision_objects[0].primitive_poses[0].position[1]", "must be finite, got .nan"},
    {"infinity in an orientation", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [1]
      primitive_poses:
        - position: [0, 0, 0]
          orientation: {x: 0, y: 0, z: -.inf, w: 1}
)",
     9, "world.collision_objects[0].primitive_poses[0].orientation.z", "must be finite, got -.inf"},
    {"zero quaternion", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [1]
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 0]
)",
     9, "world.collision_objects[0].primitive_poses[0].orientation",
     "zero quaternion: it has no orientation and cannot be normalised"},
    {"quaternion far from unit", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [1]
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0.5, 1]
)",
     9, "world.collision_objects[0].primitive_poses[0].orientation",
     "not a unit quaternion (norm 1.118033988749895)"},
    {"NaN in the object pose", R"(world:
  collision_objects:
    - id: a
      pose:
        position: {x: 0, y: 0, z: .NaN}
        orientation: {x: 0, y: 0, z: 0, w: 1}
      primitives:
        - type: sphere
          dimensions: [1]
)",
     5, "world.collision_objects[0].pose.position.z", "must be finite, got .NaN"},
    {"position with 2 numbers", R"(world:
  collision_objects:
    - id: a
      primitives:
        - type: sphere
          dimensions: [1]
      primitive_poses:
        - position: [0, 0]
          orientation: [0, 0, 0, 1]
)",
     8, "world.collision_objects[0].primitive_poses[0].position",
     "expected 3 numbers [x, y, z], got 2"},
    {"fewer poses than primitives", R"(world:
  collision_objects:
    - id: a
      primitives:
        - {type: sphere, dimensions: [1]}
        - {type: sphere, dimensions: [2]}
      primitive_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
)",
     8, "world.collision_objects[0].primitive_poses", "1 poses for 2 primitives"},
    {"object without shapes", R"(world:
  collision_objects:
    - id: lonely
      primitives: []
)",
     3, "world.collision_objects[0]", "object 'lonely' has no primitives or meshes"},
    {"duplicate object ids", R"(world:
  collision_objects:
    - id: a
      primitives: [{type: sphere, dimensions: [1]}]
    - id: a
      primitives: [{type: sphere, dimensions: [1]}]
)",
     5, "world.collision_objects[1].id",
     "object 'a' is given twice (also world.collision_objects[0])"},
    {"key given twice", R"(world:
  collision_objects:
    - id: a
      primitives: [{type: sphere, dimensions: [1]}]
      id: b
)",
     5, "world.collision_objects[0].id", "key given twice"},
    {"remove operation", R"(world:
  collision_objects:
    - id: a
      operation: 1
      primitives: [{type: sphere, dimensions: [1]}]
)",
     4, "world.collision_objects[0].operation", "operation '1' is not supported (only ADD, 0)"},
    {"mesh index out of range", R"(world:
  collision_objects:
    - id: a
      meshes:
        - vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
          triangles: [{vertex_indices: [0, 1, 3]}]
)",
     6, "world.collision_objects[0].meshes[0].triangles[0].vertex_indices[2]",
     "vertex index 3 is out of range (the mesh has 3 vertices)"},
    {"joint state lengths differ", R"(robot_state:
  joint_state:
    name: [j1, j2]
    position: [0]
world: {}
)",
     4, "robot_state.joint_state.position", "2 joint names but 1 positions"},
    {"joint state names a joint twice", R"(robot_state:
  joint_state:
    name: [j1, j2, j1]
    position: [0, 0, 0]
world: {}
)",
     3, "robot_state.joint_state.name[2]",
     "joint 'j1' is named twice (also robot_state.joint_state.name[0])"},
    {"NaN joint position", R"(robot_state:
  joint_state:
    name: [j1]
    position: [.nan]
world: {}
)",
     4, "robot_state.joint_state.position[0]", "must be finite, got .nan"},
    {"attached object", R"(robot_state:
  attached_collision_objects:
    - link_name: hand
world: {}
)",
     3, "robot_state.attached_collision_objects", "attached collision objects are not supported"},
    {"fixed frame without child", R"(fixed_frame_transforms:
  - transform: {translation: [0, 0, 0], rotation: [0, 0, 0, 1]}
world: {}
)",
     2, "fixed_frame_transforms[0].child_frame_id", "missing required key"},
};

const Case kRequestCases[] = {
    {"no group", R"(goal_constraints:
  - joint_constraints:
      - {joint_name: j1, position: 1}
)",
     1, "group_name", "missing required key"},
    {"no goal", "group_name: arm\n", 1, "goal_constraints", "missing required key"},
    {"goal list empty", "group_name: arm\ngoal_constraints: []\n", 2, "goal_constraints",
     "no goal: the list is empty"},
    {"goal without constraints", R"(group_name: arm
goal_constraints:
  - joint_constraints: []
    name: nothing
)",
     3, "goal_constraints[0]", "the goal has no joint, position or orientation constraints"},
    {"two alternative goals", R"(group_name: arm
goal_constraints:
  - joint_constraints: [{joint_name: j1, position: 1}]
  - joint_constraints: [{joint_name: j1, position: 2}]
)",
     3, "goal_constraints", "2 alternative goals; only one is supported"},
    {"negative tolerance", R"(group_name: arm
goal_constraints:
  - joint_constraints:
      - joint_name: j1
        position: 1
        tolerance_above: 0.1
        tolerance_below: -0.01
)",
     7, "goal_constraints[0].joint_constraints[0].tolerance_below",
     "must not be negative, got -0.01"},
    {"joint goal without position", R"(group_name: arm
goal_constraints:
  - joint_constraints:
      - joint_name: j1
)",
     4, "goal_constraints[0].joint_constraints[0].position", "missing required key"},
    {"joint goal twice", R"(group_name: arm
goal_constraints:
  - joint_constraints:
      - {joint_name: j1, position: 1}
      - {joint_name: j2, position: 1}
      - {joint_name: j1, position: 2}
)",
     6, "goal_constraints[0].joint_constraints[2].joint_name",
     "joint 'j1' is constrained twice (also goal_constraints[0].joint_constraints[0])"},
    {"infinite joint goal", R"(group_name: arm
goal_constraints:
  - joint_constraints:
      - {joint_name: j1, position: .inf}
)",
     4, "goal_constraints[0].joint_constraints[0].position", "must be finite, got .inf"},
    {"start state lengths differ", R"(group_name: arm
start_state:
  joint_state:
    name: [j1, j2]
goal_constraints:
  - joint_constraints: [{joint_name: j1, position: 1}]
)",
     4, "start_state.joint_state", "2 joint names but 0 positions"},
    {"start state names a joint twice", R"(group_name: arm
start_state:
  joint_state:
    name: [j1, j1]
    position: [0, 1]
goal_constraints:
  - joint_constraints: [{joint_name: j1, position: 1}]
)",
     4, "start_state.joint_state.name[1]",
     "joint 'j1' is named twice (also start_state.joint_state.name[0])"},
    {"moving base", R"(group_name: arm
start_state:
  multi_dof_joint_state:
    joint_names: [virtual_joint]
    transforms: [{translation: [1, 0, 0], rotation: [0, 0, 0, 1]}]
goal_constraints:
  - joint_constraints: [{joint_name: j1, position: 1}]
)",
     5, "start_state.multi_dof_joint_state.transforms[0]",
     "a multi-DOF joint away from the identity (a moving robot base) is not supported"},
    {"negative planning time", R"(group_name: arm
allowed_planning_time: -1
goal_constraints:
  - joint_constraints: [{joint_name: j1, position: 1}]
)",
     2, "allowed_planning_time", "must not be negative, got -1"},
    {"position constraint without link", R"(group_name: arm
goal_constraints:
  - position_constraints:
      - constraint_region:
          primitives: [{type: sphere, dimensions: [0.01]}]
          primitive_poses: [{position: [0.5, 0, 0.5], orientation: [0, 0, 0, 1]}]
)",
     4, "goal_constraints[0].position_constraints[0].link_name", "missing required key"},
    {"cone region", R"(group_name: arm
goal_constraints:
  - position_constraints:
      - link_name: hand
        constraint_region:
          primitives: [{type: cone, dimensions: [0.1, 0.01]}]
          primitive_poses: [{position: [0.5, 0, 0.5], orientation: [0, 0, 0, 1]}]
)",
     6, "goal_constraints[0].position_constraints[0].constraint_region.primitives[0].type",
     "a cone region is not supported"},
    {"region without pose", R"(group_name: arm
goal_constraints:
  - position_constraints:
      - link_name: hand
        constraint_region:
          primitives: [{type: sphere, dimensions: [0.01]}]
)",
     6, "goal_constraints[0].position_constraints[0].constraint_region.primitive_poses",
     "missing required key"},
    {"zero goal orientation", R"(group_name: arm
goal_constraints:
  - orientation_constraints:
      - link_name: hand
        orientation: {x: 0, y: 0, z: 0, w: 0}
        absolute_x_axis_tolerance: 0.1
)",
     5, "goal_constraints[0].orientation_constraints[0].orientation",
     "zero quaternion: it has no orientation and cannot be normalised"},
    {"negative orientation tolerance", R"(group_name: arm
goal_constraints:
  - orientation_constraints:
      - link_name: hand
        orientation: [0, 0, 0, 1]
        absolute_x_axis_tolerance: 0.1
        absolute_y_axis_tolerance: -0.1
)",
     7, "goal_constraints[0].orientation_constraints[0].absolute_y_axis_tolerance",
     "must not be negative, got -0.1"},
    {"orientation on another link", R"(group_name: arm
goal_constraints:
  - position_constraints:
      - link_name: hand
        constraint_region:
          primitives: [{type: sphere, dimensions: [0.01]}]
          primitive_poses: [{position: [0.5, 0, 0.5], orientation: [0, 0, 0, 1]}]
    orientation_constraints:
      - link_name: wrist
        orientation: [0, 0, 0, 1]
)",
     9, "goal_constraints[0].orientation_constraints[0].link_name",
     "link 'wrist' differs from the position constraint's 'hand'"},
    {"path constraints", R"(group_name: arm
goal_constraints:
  - joint_constraints: [{joint_name: j1, position: 1}]
path_constraints:
  joint_constraints: [{joint_name: j1, position: 1}]
)",
     5, "path_constraints", "path constraints are not supported"},
};

void check_case(const Case& c, bool request) {
  mra::test::TempDir dir("mra_moveit_errors_");
  const std::string path = dir.write(request ? "request.yaml" : "scene.yaml", c.text);
  INFO(c.label << "\n" << c.text);
  try {
    if (request)
      read_request(path);
    else
      read_scene(path);
    FAIL("no error for: " << c.label);
  } catch (const FileError& e) {
    CHECK(e.path() == path);
    CHECK(e.line() == c.line);
    CHECK(e.key() == c.key);
    CHECK(e.message() == c.message);
    std::string want = path + (c.line > 0 ? ":" + std::to_string(c.line) : std::string()) + ": ";
    if (*c.key) want += std::string(c.key) + ": ";
    CHECK(e.what() == want + c.message);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
  }
}

}  // namespace

TEST_CASE("the reference scene for the error cases parses", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_errors_");
  const Scene s = read_scene(dir.write("scene.yaml", kGoodScene));
  REQUIRE(s.objects.size() == 1);
  CHECK(s.objects[0].shapes[0].dimensions == std::vector<double>{1, 2, 3});
}

TEST_CASE("each malformed scene gives its one-line error", "[arm][moveit]") {
  for (const Case& c : kSceneCases) check_case(c, false);
}

TEST_CASE("each malformed request gives its one-line error", "[arm][moveit]") {
  for (const Case& c : kRequestCases) check_case(c, true);
}

TEST_CASE("unreadable files name the file and the reason", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_errors_");
  const std::string missing = dir.file("absent.yaml");
  CHECK_THROWS_WITH(read_scene(missing),
                    missing + ": cannot read the file: No such file or directory");
  CHECK_THROWS_WITH(read_request(missing),
                    missing + ": cannot read the file: No such file or directory");
  CHECK_THROWS_WITH(read_scene(dir.path().string()),
                    dir.path().string() + ": cannot read the file: it is a directory");
}

namespace {

// Parses `text` as a scene (or request); true when it parsed, false on a one-line FileError.
// Any other exception fails the test.
bool parses(const mra::test::TempDir& dir, const std::string& text, bool request) {
  const std::string path = dir.write("mutant.yaml", text);
  try {
    if (request)
      read_request(path);
    else
      read_scene(path);
    return true;
  } catch (const FileError& e) {
    const std::string what = e.what();
    CHECK(what.rfind(path + ":", 0) == 0);
    CHECK(what.find('\n') == std::string::npos);
    // Located by a key, unless the file as a whole is wrong.
    const bool whole_file = e.message().rfind("YAML syntax error: ", 0) == 0 ||
                            e.message() == "the file is empty" ||
                            e.message() == "expected a mapping at the top of the file";
    if (!whole_file) CHECK(!e.key().empty());
    return false;
  }
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

void mutate_all(const std::string& text, bool request) {
  mra::test::TempDir dir("mra_moveit_mutants_");
  REQUIRE(parses(dir, text, request));
  const std::vector<std::string> lines = lines_of(text);
  std::size_t refused = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    // Each line dropped; each line's value replaced by something of the wrong kind.
    std::vector<std::string> dropped = lines;
    dropped.erase(dropped.begin() + i);
    INFO("without line " << i + 1 << ": " << lines[i]);
    refused += !parses(dir, join(dropped), request);
    for (const char* value : {"", "[]", "{}", "x", "-1", ".nan", "[1, 2]", "{a: 1}"}) {
      const std::size_t colon = lines[i].find(": ");
      if (colon == std::string::npos) continue;
      std::vector<std::string> changed = lines;
      changed[i] = lines[i].substr(0, colon + 2) + value;
      INFO("line " << i + 1 << " as: " << changed[i]);
      refused += !parses(dir, join(changed), request);
    }
  }
  // Each prefix of the file, cut mid-line.
  for (std::size_t n = 0; n < text.size(); n += 7) {
    INFO("first " << n << " characters");
    refused += !parses(dir, text.substr(0, n), request);
  }
  CHECK(refused > lines.size());
}

}  // namespace

TEST_CASE("damaged scenes and requests give a FileError and nothing else", "[arm][moveit]") {
  mutate_all(R"(name: mutant
fixed_frame_transforms:
  - header: {frame_id: root}
    child_frame_id: world
    transform: {translation: [0, 0, 0], rotation: [0, 0, 0, 1]}
  - header: {frame_id: root}
    child_frame_id: table
    transform: {translation: [1, 0, 0], rotation: [0, 0, 0, 1]}
robot_state:
  joint_state:
    name: [j1, j2]
    position: [0, 1]
  multi_dof_joint_state:
    joint_names: [virtual_joint]
    transforms: [{translation: [0, 0, 0], rotation: [0, 0, 0, 1]}]
world:
  collision_objects:
    - id: a
      header: {frame_id: table}
      pose: {position: {x: 0, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}}
      primitives:
        - type: box
          dimensions: [1, 2, 3]
        - type: 3
          dimensions: [1, 0.5]
      primitive_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
        - position: [0, 0, 1]
          orientation: [0, 0, 0, 1]
      meshes:
        - vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
          triangles: [{vertex_indices: [0, 1, 2]}]
      mesh_poses:
        - position: [0, 0, 0]
          orientation: [0, 0, 0, 1]
  octomap:
    octomap:
      data: []
)",
             false);
  mutate_all(R"(group_name: arm
allowed_planning_time: 1
start_state:
  joint_state:
    name: [j1, j2]
    position: [0, 1]
goal_constraints:
  - joint_constraints:
      - joint_name: j1
        position: 1
        tolerance_above: 0.1
        tolerance_below: 0.1
    position_constraints:
      - header: {frame_id: root}
        link_name: hand
        target_point_offset: [0, 0, 0]
        constraint_region:
          primitives:
            - type: sphere
              dimensions: [0.01]
          primitive_poses:
            - position: [0, 0, 0]
              orientation: [0, 0, 0, 1]
    orientation_constraints:
      - header: {frame_id: root}
        link_name: hand
        orientation: [0, 0, 0, 1]
        absolute_x_axis_tolerance: 0.1
        parameterization: 0
path_constraints:
  joint_constraints: []
)",
             true);
}

TEST_CASE("optional sections may be given in part", "[arm][moveit]") {
  mra::test::TempDir dir("mra_moveit_errors_");
  for (const char* text : {"world: {octomap: {}}\n", "world: {octomap: {octomap: {}}}\n",
                           "world:\n  collision_objects:\n", "robot_state: {}\nworld: {}\n",
                           "robot_state: {joint_state: {}, multi_dof_joint_state: {}}\nworld: {}\n",
                           "fixed_frame_transforms: []\nworld: {collision_objects: []}\n"}) {
    INFO(text);
    const Scene s = read_scene(dir.write("scene.yaml", text));
    CHECK(s.objects.empty());
    CHECK(s.joint_names.empty());
  }
}
