// Scene files (docs/pr2arm-model.md): YAML read through the host's configuration tree, so every
// error names FILE:LINE and the key.
#include "arm_model.hpp"
#include "input_file.hpp"
#include "mesh.hpp"
#include "moveit_files.hpp"

#include <mra/loader/config_tree.hpp>
#include <mra/sdk/config.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace mra::arm {

namespace {

using mra::sdk::Config;

constexpr size_t kMaxSceneObjects = 20000;

double positive(const Config& c) {
  const double v = c.as_double();
  if (!(v > 0)) c.fail("must be positive, got " + c.as_string());
  return v;
}

// A radius or length: positive, and a size no workspace has is a typo (or an attack on the tree
// build), refused.
double size(const Config& c) {
  const double v = positive(c);
  if (!std::isfinite(v) || v > mra::moveit::kMaxWorkspaceMetres)
    c.fail("must be finite and at most 1e6 in size, got " + c.as_string());
  return v;
}

Eigen::Vector3d triple(const Config& c, bool must_be_positive) {
  if (!c.is_sequence() || c.size() != 3) c.fail("expected a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    v[i] = must_be_positive ? positive(c.at(i)) : c.at(i).as_double();
    if (!std::isfinite(v[i]) || std::abs(v[i]) > mra::moveit::kMaxWorkspaceMetres)
      c.at(i).fail("must be finite and at most 1e6 in size, got " + c.at(i).as_string());
  }
  return v;
}

Shape read_object(const Config& o, std::set<std::string>& names) {
  o.reject_unknown_keys({"name", "box", "cylinder", "sphere", "mesh", "scale", "position", "rpy"});
  Shape s;
  const Config name = o.require("name");
  s.name = name.as_string();
  if (s.name.empty()) name.fail("must not be empty");
  if (!names.insert(s.name).second) name.fail("object '" + s.name + "' is named twice");
  int kinds = 0;
  for (const char* k : {"box", "cylinder", "sphere", "mesh"}) kinds += o.has(k);
  if (kinds != 1)
    o.fail("object '" + s.name + "' needs exactly one of box, cylinder, sphere, mesh (has " +
           std::to_string(kinds) + ")");
  if (o.has("scale") && !o.has("mesh")) o.get("scale").fail("scale is only for a mesh");
  if (o.has("box")) {
    s.kind = Shape::Kind::box;
    s.size = triple(o.get("box"), true);
  } else if (o.has("cylinder")) {
    const Config c = o.get("cylinder");
    if (!c.is_mapping()) c.fail("expected {radius: R, length: L}");
    c.reject_unknown_keys({"radius", "length"});
    s.kind = Shape::Kind::cylinder;
    s.radius = size(c.require("radius"));
    s.length = size(c.require("length"));
  } else if (o.has("sphere")) {
    s.kind = Shape::Kind::sphere;
    s.radius = size(o.get("sphere"));
  } else {
    const Config m = o.get("mesh");
    s.kind = Shape::Kind::mesh;
    s.mesh_path = m.as_path();
    if (o.has("scale")) s.mesh_scale = triple(o.get("scale"), true);
    s.mesh_bounds =
        read_mesh(s.mesh_path, s.mesh_scale, mra::loader::ConfigTree::where(m.node())).bounds();
  }
  s.pose.translation() = triple(o.require("position"), false);
  if (o.has("rpy")) {
    const Eigen::Vector3d rpy = triple(o.get("rpy"), false);
    // Fixed axes X, then Y, then Z (URDF's convention): R = Rz(yaw) Ry(pitch) Rx(roll).
    s.pose.linear() = rotation_from_rpy(rpy);
  }
  return s;
}

// "FILE:LINE: what" -> ModelError("FILE:LINE", "what").
[[noreturn]] void rethrow_config_error(const std::string& file, const std::string& message) {
  std::size_t at = message.compare(0, file.size() + 1, file + ":") == 0 ? file.size() + 1 : 0;
  std::size_t end = message.find(": ", at);
  if (at == 0 || end == std::string::npos) throw ModelError(file, message);
  throw ModelError(message.substr(0, end), message.substr(end + 2));
}

}  // namespace

Scene load_scene(const std::string& path) {
  const std::string text = read_input_file(path, "scene file", kMaxYamlFileBytes);
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  mra::loader::ConfigTree tree(path, base_dir);
  Scene scene;
  try {
    mra::loader::ConfigTree::parse_into(tree, text);
    const Config root(tree.root(), base_dir);
    if (!root.is_mapping()) root.fail("a scene file is a mapping (name, frame, objects)");
    root.reject_unknown_keys({"name", "frame", "objects"});
    scene.name = root.require_string("name");
    if (root.has("frame")) {
      scene.frame = root.get("frame").as_string();
      scene.frame_where = mra::loader::ConfigTree::where(root.get("frame").node());
    }
    const Config objects = root.require("objects");
    if (!objects.is_sequence() && !objects.is_null()) objects.fail("expected a list of objects");
    // Each object becomes collision elements and memory: a scene of a million boxes is refused
    // here, not after seconds of building.
    if (objects.size() > kMaxSceneObjects)
      objects.fail("holds " + std::to_string(objects.size()) + " objects, more than the " +
                   std::to_string(kMaxSceneObjects) + " a scene may hold");
    std::set<std::string> names;
    for (const Config& o : objects.items()) {
      if (!o.is_mapping()) o.fail("an object is a mapping");
      scene.shapes.push_back(read_object(o, names));
    }
  } catch (const mra::loader::ConfigError& e) {
    rethrow_config_error(path, e.what());
  } catch (const mra::sdk::Error& e) {
    throw ModelError(e.node() ? mra::loader::ConfigTree::where(e.node()) : path, e.what());
  }
  return scene;
}

Scene load_scene(const std::string& path, const std::string& base_link) {
  Scene scene = load_scene(path);
  if (!scene.frame.empty() && scene.frame != base_link)
    throw ModelError(scene.frame_where, "key 'frame': the scene is in '" + scene.frame +
                                            "', the robot's base frame is '" + base_link + "'");
  return scene;
}

Eigen::AlignedBox3d Scene::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Shape& s : shapes) {
    const Eigen::Matrix3d& r = s.pose.linear();
    const Eigen::Vector3d c = s.pose.translation();
    switch (s.kind) {
      case Shape::Kind::box: {
        const Eigen::Vector3d half = r.cwiseAbs() * (s.size / 2);
        box.extend(c - half);
        box.extend(c + half);
        break;
      }
      case Shape::Kind::cylinder: {
        // Per axis: the half length along the cylinder's axis plus the radius across it.
        const Eigen::Vector3d a = r.col(2);
        Eigen::Vector3d half;
        for (int i = 0; i < 3; ++i)
          half[i] =
              std::abs(a[i]) * s.length / 2 + s.radius * std::sqrt(std::max(0.0, 1 - a[i] * a[i]));
        box.extend(c - half);
        box.extend(c + half);
        break;
      }
      case Shape::Kind::sphere: {
        box.extend(c - Eigen::Vector3d::Constant(s.radius));
        box.extend(c + Eigen::Vector3d::Constant(s.radius));
        break;
      }
      case Shape::Kind::mesh: {
        const Eigen::AlignedBox3d local =
            s.mesh_bounds.isEmpty() ? read_mesh(s.mesh_path, s.mesh_scale, s.mesh_path).bounds()
                                    : s.mesh_bounds;
        for (int k = 0; k < 8; ++k)
          box.extend(s.pose * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)));
        break;
      }
    }
  }
  return box;
}

}  // namespace mra::arm
