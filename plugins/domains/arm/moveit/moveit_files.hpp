// MoveIt's file formats: planning scenes (moveit_msgs/PlanningScene as YAML) and motion plan
// requests (moveit_msgs/MotionPlanRequest as YAML), as MoveIt and MotionBenchMaker write them.
// Reading is strict: everything the planner would silently get wrong (an unknown primitive, a NaN,
// a zero quaternion, a constraint kind or a scene feature it does not honour) is a FileError
// naming the file, the line and the dotted key. Fields that do not change the problem (planner_id,
// workspace_parameters, the allowed collision matrix, ...) are ignored.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mra::moveit {

// Positions and sizes in metres, here and in the arm's own scene files: far past any arm's reach a
// value is a mistake (and a mesh scaled by 1e300 overflows the collision checker's tree build).
constexpr double kMaxWorkspaceMetres = 1e6;

// One line: "PATH:LINE: KEY: what is wrong"; "PATH: KEY: ..." when the line is unknown (a key
// missing from the file), "PATH: ..." when there is no key (an unreadable file).
class FileError : public std::runtime_error {
 public:
  FileError(std::string path, int line, std::string key, const std::string& message);
  const std::string& path() const { return path_; }
  int line() const { return line_; }  // 1-based; 0 when unknown
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string path_;
  int line_;
  std::string key_;
  std::string message_;
};

// geometry_msgs/Pose. Read as `{position: [x, y, z], orientation: [x, y, z, w]}` (the form
// MotionBenchMaker writes) or with `{x:, y:, z:(, w:)}` mappings (the form ROS writes); the
// quaternion is normalised on reading.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d isometry() const;
};

// One solid primitive (shape_msgs/SolidPrimitive) or mesh (shape_msgs/Mesh) of an object.
struct Shape {
  // SolidPrimitive's type numbers: BOX = 1, SPHERE = 2, CYLINDER = 3, CONE = 4.
  enum class Kind { Box, Cylinder, Sphere, Cone, Mesh };
  Kind kind = Kind::Box;
  // SolidPrimitive's order: box x, y, z (full side lengths); cylinder and cone height, radius
  // (the axis is z, centred on the origin); sphere radius. Empty for a mesh.
  std::vector<double> dimensions;
  // A mesh given inline (shape_msgs/Mesh): vertices and triangles as vertex indices, both in the
  // shape's own frame.
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  // A mesh given by file (`resource: "package://..."`, MotionBenchMaker's form) instead: the URI
  // as written; the caller resolves and loads it. vertices and triangles are then empty.
  std::string resource;
  // The object's pose composed with the shape's own (primitive_poses[i] or mesh_poses[i]): the
  // shape in its object's frame (CollisionObject::frame_id).
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// moveit_msgs/CollisionObject with operation ADD.
struct CollisionObject {
  std::string id;
  // header.frame_id as written; "" (absent) means the planning frame. See frame_transform().
  std::string frame_id;
  std::vector<Shape> shapes;
};

// An entry of fixed_frame_transforms: the frame `name` relative to the planning frame.
struct FixedFrame {
  std::string name;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
};

// moveit_msgs/PlanningScene.
struct Scene {
  std::string file;  // the path it was read from
  std::string name;
  // The planning frame as the file names it (fixed_frame_transforms[0].header.frame_id); "" when
  // the file does not name it, which is what MotionBenchMaker writes.
  std::string frame;
  std::vector<FixedFrame> fixed_frames;
  std::vector<CollisionObject> objects;
  // robot_state.joint_state, when present (otherwise both empty).
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;
};

// moveit_msgs/JointConstraint. Absent tolerances are 0, the message's default.
struct JointGoal {
  std::string joint;
  double position = 0;
  double tolerance_above = 0;
  double tolerance_below = 0;
};

// One position_constraints entry and/or one orientation_constraints entry on the same link.
struct PoseGoal {
  std::string link;
  std::string frame;  // header.frame_id; "" is the planning frame
  // The centre of the constraint region (constraint_region.primitive_poses[0].position).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // target_point_offset: the constrained point in the link's frame.
  Eigen::Vector3d target_offset = Eigen::Vector3d::Zero();
  // The radius of the largest ball about `position` inside the region: a sphere's radius, or half
  // the smallest side of a box (so a box region is read conservatively). Infinite when the goal
  // has only an orientation constraint.
  double position_tolerance = 0;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  // absolute_x/y/z_axis_tolerance (XYZ Euler angles, MoveIt's default parameterization).
  // Infinite when the goal has only a position constraint.
  Eigen::Vector3d orientation_tolerance = Eigen::Vector3d::Zero();
};

// moveit_msgs/MotionPlanRequest with one goal (goal_constraints[0]).
struct Request {
  std::string file;   // the path it was read from
  std::string group;  // group_name
  // start_state.joint_state, when present (otherwise both empty).
  std::vector<std::string> start_names;
  std::vector<double> start_positions;
  std::vector<JointGoal> joint_goals;
  std::optional<PoseGoal> pose_goal;
  double allowed_planning_time = 0;  // seconds; 0 when absent
};

// Reads a planning scene or a request; throws FileError.
Scene read_scene(const std::string& path);
Request read_request(const std::string& path);

// Writes YAML that read_scene / read_request (and MoveIt) read back to an equal value, the
// numbers at full precision. Shapes are written with their composed poses as primitive_poses
// (no object pose). The path forms throw FileError when the file cannot be written.
void write_scene(const Scene& scene, std::ostream& out);
void write_scene(const Scene& scene, const std::string& path);
void write_request(const Request& request, std::ostream& out);
void write_request(const Request& request, const std::string& path);

// A solved path in the form a MoveIt user replays: moveit_msgs/RobotTrajectory's
// joint_trajectory (trajectory_msgs/JointTrajectory), written as
//   joint_trajectory:
//     header: {frame_id: ...}
//     joint_names: [...]
//     points:
//       - positions: [...]
//         time_from_start: {sec: S, nanosec: N}
// ROS 1's {secs:, nsecs:} is read too.
struct JointTrajectory {
  std::string frame;  // header.frame_id
  std::vector<std::string> joint_names;
  std::vector<std::vector<double>> positions;  // per waypoint, in joint_names' order
  // time_from_start of each waypoint in seconds, strictly increasing; empty for a path that is
  // not timed yet (then no time_from_start is written). Written to the nanosecond.
  std::vector<double> times;
};

// Throws std::invalid_argument for a trajectory that is not well formed (a waypoint of the wrong
// size, a non-finite value, times that do not increase); the path form FileError when the file
// cannot be written.
void write_trajectory(const JointTrajectory& trajectory, std::ostream& out);
void write_trajectory(const JointTrajectory& trajectory, const std::string& path);
JointTrajectory read_trajectory(const std::string& path);

// A path's waypoints (joint values in `joint_names`' order) as a trajectory a MoveIt user can
// replay: time_from_start paces each segment so no joint moves faster than `velocity` (rad/s),
// a simple timing (retime with MoveIt's time parameterization to execute); a waypoint equal to
// the one before is dropped, since times must increase. Throws std::invalid_argument for a
// waypoint of the wrong size or a velocity that is not positive.
JointTrajectory paced_trajectory(std::vector<std::string> joint_names,
                                 const std::vector<std::vector<double>>& waypoints,
                                 double velocity = 1.0, std::string frame = {});

// A problem: a scene file and a request file. `index` is the NNNN of requestNNNN.yaml.
struct ProblemFiles {
  std::string scene, request;
  unsigned index = 0;
};

// MotionBenchMaker's layout: sceneNNNN.yaml and requestNNNN.yaml pairs in `dir`, sorted by number.
// A request without its scene, a scene without its request, the same number twice (request1 and
// request0001) and a folder without requests are errors. Other files are ignored.
std::vector<ProblemFiles> problem_folder(const std::string& dir);
// Every requestNNNN.yaml in `dir` with the one scene `scene` (sceneNNNN.yaml files are ignored).
std::vector<ProblemFiles> problem_folder(const std::string& dir, const std::string& scene);

// The start position of `joint`; throws FileError naming the request's file and
// start_state.joint_state when the request does not give it.
double start_position(const Request& request, const std::string& joint);
// The same, or nothing.
std::optional<double> find_start_position(const Request& request, const std::string& joint);
// The joint goal on `joint`, or nullptr.
const JointGoal* find_joint_goal(const Request& request, const std::string& joint);
// robot_state.joint_state's position of `joint`, or nothing.
std::optional<double> find_joint_position(const Scene& scene, const std::string& joint);

// The transform from `frame` to the planning frame: identity for "" and for scene.frame, the
// fixed_frame_transforms entry for one of its frames, nothing for any other frame (a robot link,
// which only the robot model can place).
std::optional<Eigen::Isometry3d> frame_transform(const Scene& scene, const std::string& frame);

const char* kind_name(Shape::Kind kind);  // "box", "cylinder", "sphere", "cone", "mesh"

}  // namespace mra::moveit
