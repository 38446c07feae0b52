// MoveIt planning scenes and motion plan requests in YAML; see moveit_files.hpp. Field names and
// meanings follow moveit_msgs (PlanningScene, CollisionObject, MotionPlanRequest, Constraints)
// and shape_msgs (SolidPrimitive, Mesh).
#include "moveit_files.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace mra::moveit {

namespace {

std::string where(const std::string& path, int line, const std::string& key,
                  const std::string& message) {
  std::string s = path;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + message;
}

// Shortest decimal text that reads back as exactly `v`. Integers are written as such, and an
// exponent always follows a mantissa with a point ("1.0e-05"): YAML 1.1 readers such as PyYAML
// take "1e-05" for a string.
std::string number_text(double v) {
  char buf[48];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  const std::size_t e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

// A node of the file being read, with its dotted key and line, so that every check can say
// where it failed.
class Value {
 public:
  Value(const std::string* file, YAML::Node node, std::string key, int line)
      : file_(file), node_(std::move(node)), key_(std::move(key)), line_(line) {}

  const std::string& key() const { return key_; }
  int line() const { return line_; }
  const YAML::Node& node() const { return node_; }

  [[noreturn]] void fail(const std::string& message) const {
    throw FileError(*file_, line_, key_, message);
  }
  // Present and not null (`key:` with nothing after it counts as absent).
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }

  void expect_map() const {
    if (!node_.IsMap()) fail(present() ? "expected a mapping" : "missing required key");
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) child_value(k, kv.second).fail("key given twice");
    }
  }
  void expect_seq() const {
    if (!node_.IsSequence()) fail(present() ? "expected a list" : "missing required key");
  }

  // The child `k` of a mapping, present or not; absent too when this value is absent, so that
  // optional paths such as world.octomap.octomap.data can be followed without checks.
  Value get(const std::string& k) const {
    if (!present()) return child_value(k, YAML::Node(YAML::NodeType::Undefined));
    expect_map();
    return child_value(k, node_[k]);
  }
  bool has(const std::string& k) const { return get(k).present(); }
  Value require(const std::string& k) const {
    Value v = get(k);
    if (!v.present()) throw FileError(*file_, line_, v.key_, "missing required key");
    return v;
  }
  std::size_t size() const {
    expect_seq();
    return node_.size();
  }
  Value at(std::size_t i) const {
    expect_seq();
    const YAML::Node n = node_[i];
    return Value(file_, n, key_ + "[" + std::to_string(i) + "]", line_of(n));
  }
  // A list, or nothing when absent.
  std::size_t optional_size() const { return present() ? size() : 0; }

  std::string str() const {
    if (!node_.IsScalar()) fail(present() ? "expected a string" : "missing required key");
    return node_.Scalar();
  }
  std::string nonempty_str() const {
    std::string s = str();
    if (s.empty()) fail("must not be empty");
    return s;
  }
  double number() const {
    if (!node_.IsScalar()) fail(present() ? "expected a number" : "missing required key");
    double v;
    try {
      v = node_.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + node_.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail("must be finite, got " + node_.Scalar());
    return v;
  }
  double non_negative() const {
    const double v = number();
    if (v < 0) fail("must not be negative, got " + node_.Scalar());
    return v;
  }
  double positive() const {
    const double v = number();
    if (!(v > 0)) fail("must be positive, got " + node_.Scalar());
    return v;
  }
  // A coordinate in metres, within kMaxWorkspaceMetres of the origin.
  double coordinate() const {
    const double v = number();
    if (std::fabs(v) > kMaxWorkspaceMetres)
      fail("must be at most 1e6 (metres) from the origin, got " + node_.Scalar());
    return v;
  }
  // A dimension in metres: positive and within kMaxWorkspaceMetres.
  double extent() const {
    const double v = positive();
    if (v > kMaxWorkspaceMetres) fail("must be at most 1e6 (metres), got " + node_.Scalar());
    return v;
  }
  long integer() const {
    const double v = number();
    if (v != std::floor(v) || std::fabs(v) > 1e15)
      fail("expected an integer, got " + node_.Scalar());
    return static_cast<long>(v);
  }

 private:
  // yaml-cpp's look-up of an absent key gives a node on which every query throws; an undefined
  // node answers them.
  Value child_value(const std::string& k, const YAML::Node& n) const {
    const std::string key = key_.empty() ? k : key_ + "." + k;
    if (!n.IsDefined()) return Value(file_, YAML::Node(YAML::NodeType::Undefined), key, line_);
    return Value(file_, n, key, line_of(n));
  }
  int line_of(const YAML::Node& n) const {
    if (!n.IsDefined()) return line_;
    const YAML::Mark m = n.Mark();
    return m.is_null() || m.line < 0 ? line_ : m.line + 1;
  }

  const std::string* file_;
  YAML::Node node_;
  std::string key_;
  int line_;
};

// The file's root mapping.
Value load(const std::string& path, const YAML::Node& storage, const std::string* file) {
  if (storage.IsNull() || !storage.IsDefined()) throw FileError(path, 0, "", "the file is empty");
  Value root(file, storage, "", storage.Mark().is_null() ? 1 : storage.Mark().line + 1);
  if (!storage.IsMap()) root.fail("expected a mapping at the top of the file");
  root.expect_map();
  return root;
}

YAML::Node parse_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FileError(path, 0, "", "cannot read the file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError(path, 0, "", std::string("cannot read the file: ") + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(path, 0, "", "cannot read the file");
  try {
    return YAML::Load(text.str());
  } catch (const YAML::ParserException& e) {
    throw FileError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                    "YAML syntax error: " + e.msg);
  }
}

// geometry_msgs Point/Vector3: [x, y, z] or {x:, y:, z:}.
Eigen::Vector3d vector3(const Value& v) {
  Eigen::Vector3d p;
  if (v.node().IsSequence()) {
    if (v.size() != 3) v.fail("expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
    for (int i = 0; i < 3; ++i) p[i] = v.at(i).coordinate();
  } else if (v.node().IsMap()) {
    p = {v.require("x").coordinate(), v.require("y").coordinate(), v.require("z").coordinate()};
  } else {
    v.fail("expected [x, y, z] or {x:, y:, z:}");
  }
  return p;
}

// geometry_msgs/Quaternion, [x, y, z, w] or {x:, y:, z:, w:}, normalised. A message's default
// quaternion is all zeros; MoveIt reads it as the identity, and so does this where
// `zero_is_identity` (an object's own `pose`, which older writers leave unset).
Eigen::Quaterniond quaternion(const Value& v, bool zero_is_identity) {
  double c[4];  // x, y, z, w
  if (v.node().IsSequence()) {
    if (v.size() != 4) v.fail("expected 4 numbers [x, y, z, w], got " + std::to_string(v.size()));
    for (int i = 0; i < 4; ++i) c[i] = v.at(i).number();
  } else if (v.node().IsMap()) {
    const char* names[4] = {"x", "y", "z", "w"};
    for (int i = 0; i < 4; ++i) c[i] = v.require(names[i]).number();
  } else {
    v.fail("expected [x, y, z, w] or {x:, y:, z:, w:}");
  }
  Eigen::Quaterniond q(c[3], c[0], c[1], c[2]);
  const double norm = q.norm();
  if (norm == 0 && zero_is_identity) return Eigen::Quaterniond::Identity();
  if (norm < 1e-9) v.fail("zero quaternion: it has no orientation and cannot be normalised");
  // Hand-written files round (0.707 for sqrt(1/2)); anything further off is a typo.
  if (std::fabs(norm - 1) > 0.01) v.fail("not a unit quaternion (norm " + number_text(norm) + ")");
  return q.normalized();
}

Pose pose(const Value& v, bool zero_is_identity = false) {
  v.expect_map();
  Pose p;
  p.position = vector3(v.require("position"));
  p.orientation = quaternion(v.require("orientation"), zero_is_identity);
  return p;
}

const char* const kDimensionNames[] = {"x, y, z", "height, radius", "radius", "height, radius"};

// shape_msgs/SolidPrimitive: `type` as SolidPrimitive's number or name, exact dimension counts.
Shape primitive(const Value& v) {
  v.expect_map();
  Shape s;
  const Value type = v.require("type");
  const std::string t = type.str();
  std::string lower = t;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (t == "1" || lower == "box") {
    s.kind = Shape::Kind::Box;
  } else if (t == "2" || lower == "sphere") {
    s.kind = Shape::Kind::Sphere;
  } else if (t == "3" || lower == "cylinder") {
    s.kind = Shape::Kind::Cylinder;
  } else if (t == "4" || lower == "cone") {
    s.kind = Shape::Kind::Cone;
  } else {
    type.fail("unknown primitive type '" + t +
              "' (expected box, sphere, cylinder, cone or SolidPrimitive's 1 to 4)");
  }
  std::size_t want = 0;
  const char* names = "";
  switch (s.kind) {
    case Shape::Kind::Box: want = 3, names = kDimensionNames[0]; break;
    case Shape::Kind::Cylinder: want = 2, names = kDimensionNames[1]; break;
    case Shape::Kind::Sphere: want = 1, names = kDimensionNames[2]; break;
    case Shape::Kind::Cone: want = 2, names = kDimensionNames[3]; break;
    case Shape::Kind::Mesh: break;
  }
  const Value dims = v.require("dimensions");
  if (dims.size() != want)
    dims.fail(std::string("a ") + kind_name(s.kind) + " has " + std::to_string(want) +
              (want == 1 ? " dimension (" : " dimensions (") + names + "), got " +
              std::to_string(dims.size()));
  for (std::size_t i = 0; i < want; ++i) s.dimensions.push_back(dims.at(i).extent());
  return s;
}

// shape_msgs/Mesh inline (vertices, triangles[].vertex_indices), or MotionBenchMaker's
// `resource` URI.
Shape mesh(const Value& v) {
  v.expect_map();
  Shape s;
  s.kind = Shape::Kind::Mesh;
  if (v.has("resource")) {
    if (v.has("vertices") || v.has("triangles"))
      v.fail("a mesh has either a resource or vertices and triangles, not both");
    s.resource = v.get("resource").nonempty_str();
    return s;
  }
  const Value vertices = v.require("vertices");
  if (vertices.size() == 0) vertices.fail("a mesh needs vertices");
  for (std::size_t i = 0; i < vertices.size(); ++i) s.vertices.push_back(vector3(vertices.at(i)));
  const Value triangles = v.require("triangles");
  if (triangles.size() == 0) triangles.fail("a mesh needs triangles");
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Value t = triangles.at(i);
    const Value idx = t.node().IsMap() ? t.require("vertex_indices") : t;
    if (idx.size() != 3)
      idx.fail("a triangle has 3 vertex indices, got " + std::to_string(idx.size()));
    std::array<uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const Value e = idx.at(k);
      const long n = e.integer();
      if (n < 0 || n >= static_cast<long>(s.vertices.size()))
        e.fail("vertex index " + std::to_string(n) + " is out of range (the mesh has " +
               std::to_string(s.vertices.size()) + " vertices)");
      tri[k] = static_cast<uint32_t>(n);
    }
    s.triangles.push_back(tri);
  }
  return s;
}

// sensor_msgs/JointState's name and position.
void joint_state(const Value& v, std::vector<std::string>& names, std::vector<double>& positions) {
  v.expect_map();
  const Value n = v.get("name"), p = v.get("position");
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < n.optional_size(); ++i) {
    const Value e = n.at(i);
    names.push_back(e.nonempty_str());
    if (!seen.emplace(names.back(), i).second)
      e.fail("joint '" + names.back() + "' is named twice (also " + n.key() + "[" +
             std::to_string(seen[names.back()]) + "])");
  }
  for (std::size_t i = 0; i < p.optional_size(); ++i) positions.push_back(p.at(i).number());
  if (names.size() != positions.size())
    (p.present() ? p : v)
        .fail(std::to_string(names.size()) + " joint names but " +
              std::to_string(positions.size()) + " positions");
}

// A moveit_msgs/RobotState (a scene's robot_state or a request's start_state): the joint state,
// checking that it holds nothing this reader would drop.
void robot_state(const Value& v, std::vector<std::string>& names, std::vector<double>& positions) {
  v.expect_map();
  if (v.has("joint_state")) joint_state(v.get("joint_state"), names, positions);
  const Value attached = v.get("attached_collision_objects");
  if (attached.optional_size() > 0) attached.fail("attached collision objects are not supported");
  // MoveIt writes the virtual joint that fixes the robot to the world; it must stay the identity.
  const Value multi = v.get("multi_dof_joint_state");
  if (multi.present()) {
    const Value transforms = multi.get("transforms");
    for (std::size_t i = 0; i < transforms.optional_size(); ++i) {
      const Value t = transforms.at(i);
      t.expect_map();
      const Eigen::Vector3d x = vector3(t.require("translation"));
      const Eigen::Quaterniond q = quaternion(t.require("rotation"), false);
      if (x.norm() > 1e-9 || q.angularDistance(Eigen::Quaterniond::Identity()) > 1e-9)
        t.fail("a multi-DOF joint away from the identity (a moving robot base) is not supported");
    }
  }
}

CollisionObject collision_object(const Value& v) {
  v.expect_map();
  CollisionObject o;
  o.id = v.require("id").nonempty_str();
  if (v.has("header")) {
    const Value h = v.get("header");
    if (h.has("frame_id")) o.frame_id = h.get("frame_id").str();
  }
  if (v.has("operation")) {
    const Value op = v.get("operation");
    const std::string s = op.str();
    if (s != "0" && s != "ADD" && s != "add")
      op.fail("operation '" + s + "' is not supported (only ADD, 0)");
  }
  const Eigen::Isometry3d object_pose =
      v.has("pose") ? pose(v.get("pose"), true).isometry() : Eigen::Isometry3d::Identity();
  // primitives with primitive_poses, meshes with mesh_poses; absent poses are the identity.
  auto shapes = [&](const char* list, const char* poses, Shape (*read)(const Value&)) {
    const Value l = v.get(list), p = v.get(poses);
    const std::size_t n = l.optional_size();
    if (p.present() && p.size() != n)
      p.fail(std::to_string(p.size()) + " poses for " + std::to_string(n) + " " + list);
    for (std::size_t i = 0; i < n; ++i) {
      Shape s = read(l.at(i));
      s.pose =
          object_pose * (p.present() ? pose(p.at(i)).isometry() : Eigen::Isometry3d::Identity());
      o.shapes.push_back(std::move(s));
    }
  };
  shapes("primitives", "primitive_poses", primitive);
  shapes("meshes", "mesh_poses", mesh);
  const Value planes = v.get("planes");
  if (planes.optional_size() > 0) planes.fail("planes are not supported");
  if (o.shapes.empty()) v.fail("object '" + o.id + "' has no primitives or meshes");
  return o;
}

}  // namespace

FileError::FileError(std::string path, int line, std::string key, const std::string& message)
    : std::runtime_error(where(path, line, key, message)),
      path_(std::move(path)),
      line_(line),
      key_(std::move(key)),
      message_(message) {}

Eigen::Isometry3d Pose::isometry() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation.toRotationMatrix();
  t.translation() = position;
  return t;
}

const char* kind_name(Shape::Kind kind) {
  switch (kind) {
    case Shape::Kind::Box: return "box";
    case Shape::Kind::Cylinder: return "cylinder";
    case Shape::Kind::Sphere: return "sphere";
    case Shape::Kind::Cone: return "cone";
    case Shape::Kind::Mesh: return "mesh";
  }
  return "?";
}

namespace {

// yaml-cpp throws from a few queries (a conversion, a bad key type); none should get past the
// checks, but if one does it still becomes one line naming the file.
template <class F>
auto guarded(const std::string& path, F read) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw FileError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                    "unexpected YAML error: " + e.msg);
  }
}

Scene scene_from(const std::string& path) {
  const YAML::Node doc = parse_file(path);
  const Value root = load(path, doc, &path);
  Scene scene;
  scene.file = path;
  if (root.has("name")) scene.name = root.get("name").str();

  const Value fixed = root.get("fixed_frame_transforms");
  std::map<std::string, std::size_t> frame_names;
  for (std::size_t i = 0; i < fixed.optional_size(); ++i) {
    const Value f = fixed.at(i);
    f.expect_map();
    FixedFrame frame;
    const Value child = f.require("child_frame_id");
    frame.name = child.nonempty_str();
    if (!frame_names.emplace(frame.name, i).second)
      child.fail("frame '" + frame.name + "' is given twice");
    std::string parent;
    if (f.has("header") && f.get("header").has("frame_id"))
      parent = f.get("header").get("frame_id").str();
    if (i == 0) {
      scene.frame = parent;
    } else if (parent != scene.frame) {
      f.get("header")
          .get("frame_id")
          .fail("fixed frames must share one parent frame, '" + scene.frame + "' before, '" +
                parent + "' here");
    }
    const Value t = f.require("transform");
    t.expect_map();
    Pose p;
    p.position = vector3(t.require("translation"));
    p.orientation = quaternion(t.require("rotation"), false);
    frame.transform = p.isometry();
    scene.fixed_frames.push_back(std::move(frame));
  }

  if (root.has("robot_state"))
    robot_state(root.get("robot_state"), scene.joint_names, scene.joint_positions);

  const Value world = root.require("world");
  world.expect_map();
  const Value objects = world.get("collision_objects");
  std::map<std::string, std::size_t> ids;
  for (std::size_t i = 0; i < objects.optional_size(); ++i) {
    const Value v = objects.at(i);
    CollisionObject o = collision_object(v);
    if (!ids.emplace(o.id, i).second)
      v.get("id").fail("object '" + o.id + "' is given twice (also " + objects.key() + "[" +
                       std::to_string(ids[o.id]) + "])");
    scene.objects.push_back(std::move(o));
  }
  if (world.has("octomap")) {
    const Value data = world.get("octomap").get("octomap").get("data");
    if (data.optional_size() > 0) data.fail("octomaps are not supported");
  }
  return scene;
}

}  // namespace

Scene read_scene(const std::string& path) {
  return guarded(path, [&] { return scene_from(path); });
}

namespace {

bool constraint_lists_empty(const Value& c, const char* const* lists, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (c.get(lists[i]).optional_size() > 0) return false;
  return true;
}

const char* const kConstraintLists[] = {"joint_constraints", "position_constraints",
                                        "orientation_constraints", "visibility_constraints"};

void position_constraint(const Value& v, PoseGoal& g) {
  v.expect_map();
  g.link = v.require("link_name").nonempty_str();
  if (v.has("header") && v.get("header").has("frame_id"))
    g.frame = v.get("header").get("frame_id").str();
  if (v.has("target_point_offset")) g.target_offset = vector3(v.get("target_point_offset"));
  const Value region = v.require("constraint_region");
  region.expect_map();
  const Value meshes = region.get("meshes");
  if (meshes.optional_size() > 0) meshes.fail("mesh constraint regions are not supported");
  const Value prims = region.require("primitives");
  if (prims.size() != 1)
    prims.fail("exactly one primitive (a sphere or a box) is supported, got " +
               std::to_string(prims.size()));
  const Value poses = region.require("primitive_poses");
  if (poses.size() != 1)
    poses.fail("one pose for the one primitive, got " + std::to_string(poses.size()));
  const Shape s = primitive(prims.at(0));
  switch (s.kind) {
    case Shape::Kind::Sphere: g.position_tolerance = s.dimensions[0]; break;
    case Shape::Kind::Box:
      g.position_tolerance = *std::min_element(s.dimensions.begin(), s.dimensions.end()) / 2;
      break;
    case Shape::Kind::Cylinder:
      g.position_tolerance = std::min(s.dimensions[0] / 2, s.dimensions[1]);
      break;
    default:
      prims.at(0).get("type").fail("a " + std::string(kind_name(s.kind)) +
                                   " region is not supported");
  }
  g.position = pose(poses.at(0)).position;
}

void orientation_constraint(const Value& v, PoseGoal& g, bool has_position) {
  v.expect_map();
  const Value link = v.require("link_name");
  const std::string l = link.nonempty_str();
  if (has_position && l != g.link)
    link.fail("link '" + l + "' differs from the position constraint's '" + g.link + "'");
  g.link = l;
  std::string frame;
  if (v.has("header") && v.get("header").has("frame_id")) {
    const Value f = v.get("header").get("frame_id");
    frame = f.str();
    if (has_position && frame != g.frame)
      f.fail("frame '" + frame + "' differs from the position constraint's '" + g.frame + "'");
  } else if (has_position && !g.frame.empty()) {
    v.fail("no header.frame_id, the position constraint's is '" + g.frame + "'");
  }
  g.frame = frame;
  g.orientation = quaternion(v.require("orientation"), false);
  const char* axes[3] = {"absolute_x_axis_tolerance", "absolute_y_axis_tolerance",
                         "absolute_z_axis_tolerance"};
  for (int i = 0; i < 3; ++i)
    g.orientation_tolerance[i] = v.has(axes[i]) ? v.get(axes[i]).non_negative() : 0.0;
  if (v.has("parameterization")) {
    const Value p = v.get("parameterization");
    if (p.integer() != 0) p.fail("only parameterization 0 (XYZ Euler angles) is supported");
  }
}

Request request_from(const std::string& path) {
  const YAML::Node doc = parse_file(path);
  const Value root = load(path, doc, &path);
  Request r;
  r.file = path;
  r.group = root.require("group_name").nonempty_str();
  if (root.has("start_state"))
    robot_state(root.get("start_state"), r.start_names, r.start_positions);
  if (root.has("allowed_planning_time"))
    r.allowed_planning_time = root.get("allowed_planning_time").non_negative();

  const Value goals = root.require("goal_constraints");
  if (goals.size() == 0) goals.fail("no goal: the list is empty");
  if (goals.size() > 1)
    goals.fail(std::to_string(goals.size()) + " alternative goals; only one is supported");
  const Value goal = goals.at(0);
  goal.expect_map();
  if (constraint_lists_empty(goal, kConstraintLists, 3))
    goal.fail("the goal has no joint, position or orientation constraints");
  const Value visibility = goal.get("visibility_constraints");
  if (visibility.optional_size() > 0) visibility.fail("visibility constraints are not supported");

  const Value joints = goal.get("joint_constraints");
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < joints.optional_size(); ++i) {
    const Value j = joints.at(i);
    j.expect_map();
    JointGoal g;
    const Value name = j.require("joint_name");
    g.joint = name.nonempty_str();
    if (!seen.emplace(g.joint, i).second)
      name.fail("joint '" + g.joint + "' is constrained twice (also " + joints.key() + "[" +
                std::to_string(seen[g.joint]) + "])");
    g.position = j.require("position").number();
    if (j.has("tolerance_above")) g.tolerance_above = j.get("tolerance_above").non_negative();
    if (j.has("tolerance_below")) g.tolerance_below = j.get("tolerance_below").non_negative();
    r.joint_goals.push_back(g);
  }

  const Value positions = goal.get("position_constraints");
  const Value orientations = goal.get("orientation_constraints");
  if (positions.optional_size() > 1)
    positions.at(1).fail("only one position constraint is supported");
  if (orientations.optional_size() > 1)
    orientations.at(1).fail("only one orientation constraint is supported");
  const bool has_position = positions.optional_size() == 1;
  const bool has_orientation = orientations.optional_size() == 1;
  if (has_position || has_orientation) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    PoseGoal g;
    g.position_tolerance = kInf;
    g.orientation_tolerance = Eigen::Vector3d::Constant(kInf);
    if (has_position) position_constraint(positions.at(0), g);
    if (has_orientation) orientation_constraint(orientations.at(0), g, has_position);
    r.pose_goal = g;
  }

  if (root.has("path_constraints")) {
    const Value p = root.get("path_constraints");
    p.expect_map();
    if (!constraint_lists_empty(p, kConstraintLists, 4))
      p.fail("path constraints are not supported");
  }
  if (root.has("trajectory_constraints")) {
    const Value c = root.get("trajectory_constraints").get("constraints");
    if (c.optional_size() > 0) c.fail("trajectory constraints are not supported");
  }
  return r;
}

}  // namespace

Request read_request(const std::string& path) {
  return guarded(path, [&] { return request_from(path); });
}

// --- writing ---------------------------------------------------------------------------------

namespace {

void emit(YAML::Emitter& out, double v) { out << number_text(v); }

void emit_list(YAML::Emitter& out, const double* v, std::size_t n) {
  out << YAML::Flow << YAML::BeginSeq;
  for (std::size_t i = 0; i < n; ++i) emit(out, v[i]);
  out << YAML::EndSeq;
}

void emit_vector(YAML::Emitter& out, const Eigen::Vector3d& v) { emit_list(out, v.data(), 3); }

void emit_quaternion(YAML::Emitter& out, const Eigen::Quaterniond& q) {
  const double c[4] = {q.x(), q.y(), q.z(), q.w()};
  emit_list(out, c, 4);
}

void emit_pose(YAML::Emitter& out, const Eigen::Isometry3d& t) {
  out << YAML::BeginMap << YAML::Key << "position" << YAML::Value;
  emit_vector(out, t.translation());
  out << YAML::Key << "orientation" << YAML::Value;
  emit_quaternion(out, Eigen::Quaterniond(t.linear()).normalized());
  out << YAML::EndMap;
}

void emit_joint_state(YAML::Emitter& out, const std::vector<std::string>& names,
                      const std::vector<double>& positions) {
  out << YAML::BeginMap << YAML::Key << "joint_state" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << YAML::Flow << names;
  out << YAML::Key << "position" << YAML::Value;
  emit_list(out, positions.data(), positions.size());
  out << YAML::EndMap << YAML::EndMap;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f)
    throw FileError(path, 0, "", std::string("cannot write the file: ") + std::strerror(errno));
  f << text;
  f.close();
  if (!f) throw FileError(path, 0, "", "cannot write the file");
}

}  // namespace

void write_scene(const Scene& scene, std::ostream& os) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << scene.name;
  if (!scene.fixed_frames.empty()) {
    out << YAML::Key << "fixed_frame_transforms" << YAML::Value << YAML::BeginSeq;
    for (const FixedFrame& f : scene.fixed_frames) {
      out << YAML::BeginMap;
      if (!scene.frame.empty())
        out << YAML::Key << "header" << YAML::Value << YAML::BeginMap << YAML::Key << "frame_id"
            << YAML::Value << scene.frame << YAML::EndMap;
      out << YAML::Key << "child_frame_id" << YAML::Value << f.name;
      out << YAML::Key << "transform" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "translation" << YAML::Value;
      emit_vector(out, f.transform.translation());
      out << YAML::Key << "rotation" << YAML::Value;
      emit_quaternion(out, Eigen::Quaterniond(f.transform.linear()).normalized());
      out << YAML::EndMap << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!scene.joint_names.empty()) {
    out << YAML::Key << "robot_state" << YAML::Value;
    emit_joint_state(out, scene.joint_names, scene.joint_positions);
  }
  out << YAML::Key << "world" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "collision_objects" << YAML::Value << YAML::BeginSeq;
  for (const CollisionObject& o : scene.objects) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << o.id;
    if (!o.frame_id.empty())
      out << YAML::Key << "header" << YAML::Value << YAML::BeginMap << YAML::Key << "frame_id"
          << YAML::Value << o.frame_id << YAML::EndMap;
    for (const bool meshes : {false, true}) {
      std::vector<const Shape*> list;
      for (const Shape& s : o.shapes)
        if ((s.kind == Shape::Kind::Mesh) == meshes) list.push_back(&s);
      if (list.empty()) continue;
      out << YAML::Key << (meshes ? "meshes" : "primitives") << YAML::Value << YAML::BeginSeq;
      for (const Shape* s : list) {
        out << YAML::BeginMap;
        if (!meshes) {
          out << YAML::Key << "type" << YAML::Value << kind_name(s->kind);
          out << YAML::Key << "dimensions" << YAML::Value;
          emit_list(out, s->dimensions.data(), s->dimensions.size());
        } else if (!s->resource.empty()) {
          out << YAML::Key << "resource" << YAML::Value << s->resource;
        } else {
          out << YAML::Key << "vertices" << YAML::Value << YAML::BeginSeq;
          for (const Eigen::Vector3d& p : s->vertices) emit_vector(out, p);
          out << YAML::EndSeq << YAML::Key << "triangles" << YAML::Value << YAML::BeginSeq;
          for (const auto& t : s->triangles)
            out << YAML::BeginMap << YAML::Key << "vertex_indices" << YAML::Value << YAML::Flow
                << YAML::BeginSeq << t[0] << t[1] << t[2] << YAML::EndSeq << YAML::EndMap;
          out << YAML::EndSeq;
        }
        out << YAML::EndMap;
      }
      out << YAML::EndSeq;
      out << YAML::Key << (meshes ? "mesh_poses" : "primitive_poses") << YAML::Value
          << YAML::BeginSeq;
      for (const Shape* s : list) emit_pose(out, s->pose);
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  os << out.c_str() << "\n";
}

void write_request(const Request& r, std::ostream& os) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "group_name" << YAML::Value << r.group;
  out << YAML::Key << "allowed_planning_time" << YAML::Value;
  emit(out, r.allowed_planning_time);
  if (!r.start_names.empty()) {
    out << YAML::Key << "start_state" << YAML::Value;
    emit_joint_state(out, r.start_names, r.start_positions);
  }
  out << YAML::Key << "goal_constraints" << YAML::Value << YAML::BeginSeq << YAML::BeginMap;
  if (!r.joint_goals.empty()) {
    out << YAML::Key << "joint_constraints" << YAML::Value << YAML::BeginSeq;
    for (const JointGoal& g : r.joint_goals) {
      out << YAML::BeginMap << YAML::Key << "joint_name" << YAML::Value << g.joint;
      out << YAML::Key << "position" << YAML::Value;
      emit(out, g.position);
      out << YAML::Key << "tolerance_above" << YAML::Value;
      emit(out, g.tolerance_above);
      out << YAML::Key << "tolerance_below" << YAML::Value;
      emit(out, g.tolerance_below);
      out << YAML::Key << "weight" << YAML::Value << 1 << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (r.pose_goal) {
    const PoseGoal& g = *r.pose_goal;
    const bool all_inf = std::isinf(g.orientation_tolerance[0]) &&
                         std::isinf(g.orientation_tolerance[1]) &&
                         std::isinf(g.orientation_tolerance[2]);
    if (!all_inf && !g.orientation_tolerance.allFinite())
      throw std::invalid_argument(
          "write_request: orientation tolerances must all be finite or all infinite");
    auto header = [&] {
      out << YAML::Key << "header" << YAML::Value << YAML::BeginMap << YAML::Key << "frame_id"
          << YAML::Value << g.frame << YAML::EndMap;
      out << YAML::Key << "link_name" << YAML::Value << g.link;
    };
    if (std::isfinite(g.position_tolerance)) {
      out << YAML::Key << "position_constraints" << YAML::Value << YAML::BeginSeq << YAML::BeginMap;
      header();
      out << YAML::Key << "target_point_offset" << YAML::Value;
      emit_vector(out, g.target_offset);
      out << YAML::Key << "constraint_region" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "primitives" << YAML::Value << YAML::BeginSeq << YAML::BeginMap;
      out << YAML::Key << "type" << YAML::Value << "sphere";
      out << YAML::Key << "dimensions" << YAML::Value;
      emit_list(out, &g.position_tolerance, 1);
      out << YAML::EndMap << YAML::EndSeq;
      Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
      at.translation() = g.position;
      out << YAML::Key << "primitive_poses" << YAML::Value << YAML::BeginSeq;
      emit_pose(out, at);
      out << YAML::EndSeq << YAML::EndMap;
      out << YAML::Key << "weight" << YAML::Value << 1 << YAML::EndMap << YAML::EndSeq;
    }
    if (!all_inf) {
      out << YAML::Key << "orientation_constraints" << YAML::Value << YAML::BeginSeq
          << YAML::BeginMap;
      header();
      out << YAML::Key << "orientation" << YAML::Value;
      emit_quaternion(out, g.orientation);
      const char* axes[3] = {"absolute_x_axis_tolerance", "absolute_y_axis_tolerance",
                             "absolute_z_axis_tolerance"};
      for (int i = 0; i < 3; ++i) {
        out << YAML::Key << axes[i] << YAML::Value;
        emit(out, g.orientation_tolerance[i]);
      }
      out << YAML::Key << "weight" << YAML::Value << 1 << YAML::EndMap << YAML::EndSeq;
    }
  }
  out << YAML::EndMap << YAML::EndSeq << YAML::EndMap;
  os << out.c_str() << "\n";
}

void write_scene(const Scene& scene, const std::string& path) {
  std::ostringstream s;
  write_scene(scene, s);
  write_file(path, s.str());
}

void write_request(const Request& request, const std::string& path) {
  std::ostringstream s;
  write_request(request, s);
  write_file(path, s.str());
}

// --- trajectories ----------------------------------------------------------------------------

namespace {

void check_trajectory(const JointTrajectory& t) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("write_trajectory: " + what);
  };
  if (!t.times.empty() && t.times.size() != t.positions.size())
    bad(std::to_string(t.times.size()) + " times for " + std::to_string(t.positions.size()) +
        " waypoints");
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    if (t.positions[i].size() != t.joint_names.size())
      bad("waypoint " + std::to_string(i) + " has " + std::to_string(t.positions[i].size()) +
          " positions for " + std::to_string(t.joint_names.size()) + " joints");
    for (double v : t.positions[i])
      if (!std::isfinite(v)) bad("waypoint " + std::to_string(i) + " is not finite");
  }
  for (std::size_t i = 0; i < t.times.size(); ++i) {
    if (!std::isfinite(t.times[i]) || t.times[i] < 0)
      bad("time " + std::to_string(i) + " is not a finite, non-negative number");
    if (i > 0 && !(t.times[i] > t.times[i - 1]))
      bad("times must increase (waypoint " + std::to_string(i) + ")");
  }
}

// A duration as whole seconds and nanoseconds, rounded to the nearest nanosecond.
std::pair<long long, long long> split_seconds(double t) {
  const long long total = std::llround(t * 1e9);
  return {total / 1000000000, total % 1000000000};
}

JointTrajectory trajectory_from(const std::string& path) {
  const YAML::Node doc = parse_file(path);
  const Value root = load(path, doc, &path);
  const Value jt = root.require("joint_trajectory");
  jt.expect_map();
  JointTrajectory t;
  if (jt.get("header").has("frame_id")) t.frame = jt.get("header").get("frame_id").str();
  const Value names = jt.require("joint_names");
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Value n = names.at(i);
    t.joint_names.push_back(n.nonempty_str());
    if (!seen.emplace(t.joint_names.back(), i).second)
      n.fail("joint '" + t.joint_names.back() + "' is named twice");
  }
  const Value points = jt.require("points");
  bool timed = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Value p = points.at(i);
    p.expect_map();
    const Value q = p.require("positions");
    if (q.size() != t.joint_names.size())
      q.fail(std::to_string(q.size()) + " positions for " + std::to_string(t.joint_names.size()) +
             " joints");
    std::vector<double> w;
    for (std::size_t k = 0; k < q.size(); ++k) w.push_back(q.at(k).number());
    t.positions.push_back(std::move(w));
    const Value time = p.get("time_from_start");
    if (i == 0) timed = time.present();
    if (time.present() != timed) time.fail("either every point has a time_from_start or none has");
    if (!timed) continue;
    time.expect_map();
    const bool ros1 = time.has("secs");
    const double sec = time.require(ros1 ? "secs" : "sec").integer();
    const double nsec = time.require(ros1 ? "nsecs" : "nanosec").integer();
    if (nsec < 0 || nsec >= 1e9)
      time.get(ros1 ? "nsecs" : "nanosec").fail("must be in [0, 999999999]");
    const double seconds = sec + nsec * 1e-9;
    if (seconds < 0) time.fail("must not be negative");
    if (!t.times.empty() && !(seconds > t.times.back()))
      time.fail("times must increase, " + number_text(seconds) + " s follows " +
                number_text(t.times.back()) + " s");
    t.times.push_back(seconds);
  }
  return t;
}

}  // namespace

void write_trajectory(const JointTrajectory& t, std::ostream& os) {
  check_trajectory(t);
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "joint_trajectory" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "header" << YAML::Value << YAML::BeginMap << YAML::Key << "frame_id"
      << YAML::Value << t.frame << YAML::EndMap;
  out << YAML::Key << "joint_names" << YAML::Value << YAML::Flow << t.joint_names;
  out << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    out << YAML::BeginMap << YAML::Key << "positions" << YAML::Value;
    emit_list(out, t.positions[i].data(), t.positions[i].size());
    if (!t.times.empty()) {
      const auto [sec, nsec] = split_seconds(t.times[i]);
      out << YAML::Key << "time_from_start" << YAML::Value << YAML::Flow << YAML::BeginMap
          << YAML::Key << "sec" << YAML::Value << sec << YAML::Key << "nanosec" << YAML::Value
          << nsec << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  os << out.c_str() << "\n";
}

void write_trajectory(const JointTrajectory& t, const std::string& path) {
  std::ostringstream s;
  write_trajectory(t, s);
  write_file(path, s.str());
}

JointTrajectory paced_trajectory(std::vector<std::string> joint_names,
                                 const std::vector<std::vector<double>>& waypoints, double velocity,
                                 std::string frame) {
  if (!(velocity > 0) || !std::isfinite(velocity))
    throw std::invalid_argument("the velocity must be a positive number");
  JointTrajectory t;
  t.frame = std::move(frame);
  t.joint_names = std::move(joint_names);
  double time = 0;
  for (const std::vector<double>& q : waypoints) {
    if (q.size() != t.joint_names.size())
      throw std::invalid_argument("a waypoint has " + std::to_string(q.size()) +
                                  " joint values, expected " +
                                  std::to_string(t.joint_names.size()));
    if (!t.positions.empty()) {
      double longest = 0;
      for (std::size_t j = 0; j < q.size(); ++j)
        longest = std::max(longest, std::abs(q[j] - t.positions.back()[j]));
      if (longest == 0) continue;
      time += longest / velocity;
    }
    t.positions.push_back(q);
    t.times.push_back(time);
  }
  return t;
}

JointTrajectory read_trajectory(const std::string& path) {
  return guarded(path, [&] { return trajectory_from(path); });
}

// --- folders and look-ups --------------------------------------------------------------------

namespace {

struct Numbered {
  std::map<unsigned, std::string> scenes, requests;
};

Numbered list_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw FileError(dir, 0, "", "not a folder");
  static const std::regex pattern(R"((scene|request)([0-9]{1,9})\.yaml)");
  Numbered n;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, pattern)) continue;
    const unsigned index = static_cast<unsigned>(std::stoul(m[2].str()));
    auto& into = m[1].str() == "scene" ? n.scenes : n.requests;
    const auto [it, fresh] = into.emplace(index, e.path().string());
    if (!fresh) {
      const std::string a = fs::path(it->second).filename().string();
      throw FileError(dir, 0, "",
                      "problem " + std::to_string(index) + " is given twice (" + std::min(a, name) +
                          " and " + std::max(a, name) + ")");
    }
  }
  if (ec) throw FileError(dir, 0, "", "cannot list the folder: " + ec.message());
  if (n.requests.empty()) throw FileError(dir, 0, "", "no requestNNNN.yaml files");
  return n;
}

}  // namespace

std::vector<ProblemFiles> problem_folder(const std::string& dir) {
  const Numbered n = list_folder(dir);
  std::vector<ProblemFiles> out;
  for (const auto& [index, request] : n.requests) {
    const auto scene = n.scenes.find(index);
    if (scene == n.scenes.end())
      throw FileError(request, 0, "", "no scene file with the same number beside it");
    out.push_back({scene->second, request, index});
  }
  for (const auto& [index, scene] : n.scenes)
    if (!n.requests.count(index))
      throw FileError(scene, 0, "", "no request file with the same number beside it");
  return out;
}

std::vector<ProblemFiles> problem_folder(const std::string& dir, const std::string& scene) {
  const Numbered n = list_folder(dir);
  std::vector<ProblemFiles> out;
  for (const auto& [index, request] : n.requests) out.push_back({scene, request, index});
  return out;
}

std::optional<double> find_start_position(const Request& r, const std::string& joint) {
  for (std::size_t i = 0; i < r.start_names.size(); ++i)
    if (r.start_names[i] == joint) return r.start_positions[i];
  return std::nullopt;
}

double start_position(const Request& r, const std::string& joint) {
  const std::optional<double> p = find_start_position(r, joint);
  if (!p) throw FileError(r.file, 0, "start_state.joint_state", "joint '" + joint + "' is missing");
  return *p;
}

const JointGoal* find_joint_goal(const Request& r, const std::string& joint) {
  for (const JointGoal& g : r.joint_goals)
    if (g.joint == joint) return &g;
  return nullptr;
}

std::optional<double> find_joint_position(const Scene& s, const std::string& joint) {
  for (std::size_t i = 0; i < s.joint_names.size(); ++i)
    if (s.joint_names[i] == joint) return s.joint_positions[i];
  return std::nullopt;
}

std::optional<Eigen::Isometry3d> frame_transform(const Scene& s, const std::string& frame) {
  if (frame.empty() || frame == s.frame) return Eigen::Isometry3d::Identity();
  for (const FixedFrame& f : s.fixed_frames)
    if (f.name == frame) return f.transform;
  return std::nullopt;
}

}  // namespace mra::moveit
