// URDF loading (urdfdom), the planning chain, forward kinematics and numerical IK.
#include "urdf_arm.hpp"

#include "input_file.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace mra::arm {

namespace {

constexpr double kPi = 3.14159265358979323846;

// urdfdom reports why a file is malformed only through console_bridge; this keeps the first
// error line for the ModelError and keeps the log off stderr.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  CaptureLog() : previous_(console_bridge::getOutputHandler()) {
    console_bridge::useOutputHandler(this);
  }
  ~CaptureLog() override { console_bridge::useOutputHandler(previous_); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;

 private:
  console_bridge::OutputHandler* previous_;
};

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

Eigen::Vector3d to_eigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

bool moves(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
         j.type == urdf::Joint::PRISMATIC;
}

// The joint's transform parent link -> child link at value v.
Eigen::Isometry3d joint_transform(const urdf::Joint& j, double v) {
  Eigen::Isometry3d t = to_eigen(j.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis = to_eigen(j.axis).normalized();
  if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
    t.rotate(Eigen::AngleAxisd(v, axis));
  else if (j.type == urdf::Joint::PRISMATIC)
    t.translate(v * axis);
  return t;
}

}  // namespace

std::string resolve_robot_path(const std::string& uri,
                               const std::map<std::string, std::string>& packages,
                               const std::string& base_dir, const std::string& where) {
  const std::string kPackage = "package://", kFile = "file://";
  if (uri.compare(0, kPackage.size(), kPackage) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    auto it = packages.find(name);
    if (it == packages.end()) {
      std::string known;
      for (const auto& [k, v] : packages) known += (known.empty() ? "" : ", ") + k;
      throw ModelError(where, "unknown package '" + name + "' in '" + uri +
                                  "' (packages: " + (known.empty() ? "none given" : known) + ")");
    }
    return slash == std::string::npos ? it->second : it->second + rest.substr(slash);
  }
  if (uri.compare(0, kFile.size(), kFile) == 0) return uri.substr(kFile.size());
  if (!uri.empty() && uri[0] != '/' && !base_dir.empty()) return base_dir + "/" + uri;
  return uri;
}

namespace {

// TinyXML parses elements recursively: a file of 60,000 nested elements overflows the stack. A
// URDF nests a few levels (robot, link, collision, geometry, mesh); deeper is refused before
// parsing. Comments, CDATA, declarations and processing instructions nest nothing.
constexpr int kMaxXmlDepth = 64;

std::string xml_depth_problem(const std::string& text) {
  int depth = 0;
  size_t line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '<') continue;
    auto skip_to = [&](const char* end) {
      const size_t at = text.find(end, i);
      const size_t stop = at == std::string::npos ? text.size() : at + std::strlen(end);
      for (size_t k = i; k < stop; ++k) line += text[k] == '\n';
      i = stop - 1;
    };
    if (text.compare(i, 4, "<!--") == 0) {
      skip_to("-->");
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      skip_to("]]>");
    } else if (i + 1 < text.size() && (text[i + 1] == '?' || text[i + 1] == '!')) {
      skip_to(">");
    } else if (i + 1 < text.size() && text[i + 1] == '/') {
      --depth;
      skip_to(">");
    } else {
      const size_t from = i;
      // The tag's end, outside quoted attribute values.
      char quote = 0;
      size_t k = i + 1;
      for (; k < text.size(); ++k) {
        if (quote) {
          if (text[k] == quote) quote = 0;
        } else if (text[k] == '"' || text[k] == '\'') {
          quote = text[k];
        } else if (text[k] == '>') {
          break;
        }
      }
      for (size_t n = from; n < k && n < text.size(); ++n) line += text[n] == '\n';
      const bool empty_element = k < text.size() && k > from && text[k - 1] == '/';
      if (!empty_element && ++depth > kMaxXmlDepth)
        return "line " + std::to_string(line) + ": elements nest deeper than " +
               std::to_string(kMaxXmlDepth) + " levels";
      i = k;
    }
  }
  return "";
}

urdf::ModelInterfaceSharedPtr parse_urdf_file(const std::string& path, const std::string& key) {
  if (path.empty()) throw ModelError(key, "cannot read the URDF file: no file named");
  const std::string text = read_input_file(path, "URDF file");
  const std::string deep = xml_depth_problem(text);
  if (!deep.empty()) throw ModelError(path, "malformed URDF: " + deep);
  CaptureLog capture;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model)
    throw ModelError(
        path, "malformed URDF" + (capture.first_error.empty() ? "" : ": " + capture.first_error));
  return model;
}

// The link's collision elements as shapes in the link frame, mesh paths resolved.
std::vector<Shape> collision_shapes(const urdf::Link& link,
                                    const std::map<std::string, std::string>& packages,
                                    const std::string& base_dir, const std::string& path) {
  std::vector<Shape> out;
  for (const urdf::CollisionSharedPtr& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    Shape s;
    s.name = link.name;
    s.pose = to_eigen(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::BOX: {
        s.kind = Shape::Kind::box;
        s.size = to_eigen(static_cast<const urdf::Box&>(*c->geometry).dim);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& g = static_cast<const urdf::Cylinder&>(*c->geometry);
        s.kind = Shape::Kind::cylinder;
        s.radius = g.radius;
        s.length = g.length;
        break;
      }
      case urdf::Geometry::SPHERE: {
        s.kind = Shape::Kind::sphere;
        s.radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& g = static_cast<const urdf::Mesh&>(*c->geometry);
        s.kind = Shape::Kind::mesh;
        s.mesh_path = resolve_robot_path(g.filename, packages, base_dir, path);
        s.mesh_scale = to_eigen(g.scale);
        break;
      }
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace

UrdfArm::UrdfArm(const RobotSpec& spec) : spec_(spec) {
  const std::string path = resolve_robot_path(spec.urdf_path, spec.packages, "", "urdf_path");
  const urdf::ModelInterfaceSharedPtr model = parse_urdf_file(path, "urdf_path");
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  if (spec_.base_link.empty()) spec_.base_link = model->getRoot()->name;

  auto find_link = [&](const std::string& key, const std::string& name) {
    urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link) throw ModelError(key, "no link '" + name + "' in " + path);
    return link;
  };
  urdf::LinkConstSharedPtr base = find_link("base_link", spec_.base_link);
  urdf::LinkConstSharedPtr root = find_link("chain_root", spec.chain_root);
  urdf::LinkConstSharedPtr tip = find_link("tip_link", spec.tip_link);

  // The chain: tip up to chain_root.
  std::vector<urdf::JointConstSharedPtr> path_joints;  // root -> tip once reversed
  std::vector<urdf::LinkConstSharedPtr> path_links{tip};
  for (urdf::LinkConstSharedPtr l = tip; l != root;) {
    if (!l->parent_joint)
      throw ModelError("chain_root", "link '" + spec.chain_root + "' is not above tip_link '" +
                                         spec.tip_link + "' in " + path);
    path_joints.push_back(l->parent_joint);
    l = l->getParent();
    path_links.push_back(l);
  }
  std::reverse(path_joints.begin(), path_joints.end());
  std::reverse(path_links.begin(), path_links.end());

  for (const auto& [name, value] : spec.fixed_joints) {
    urdf::JointConstSharedPtr j = model->getJoint(name);
    if (!j) throw ModelError("fixed_joints." + name, "no joint '" + name + "' in " + path);
    for (const auto& c : path_joints)
      if (c == j && moves(*j))
        throw ModelError("fixed_joints." + name,
                         "joint '" + name + "' is a planning chain joint, not a fixed one");
    if (!std::isfinite(value)) throw ModelError("fixed_joints." + name, "not a finite value");
  }
  auto fixed_value = [&](const std::string& name) {
    auto it = spec.fixed_joints.find(name);
    return it == spec.fixed_joints.end() ? 0.0 : it->second;
  };

  Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
  std::vector<int> moving_before;  // per path link: chain joints from chain_root down to it
  moving_before.push_back(0);
  for (const urdf::JointConstSharedPtr& j : path_joints) {
    if (moves(*j)) {
      ChainJoint c;
      c.origin = acc * to_eigen(j->parent_to_joint_origin_transform);
      c.axis = to_eigen(j->axis);
      if (c.axis.norm() < 1e-12) throw ModelError(path, "joint '" + j->name + "' has a zero axis");
      c.axis.normalize();
      c.motion = j->type == urdf::Joint::PRISMATIC ? Motion::prismatic : Motion::revolute;
      for (int a = 0; a < 3; ++a)
        if (std::abs(c.axis[a]) == 1.0) {
          c.principal = a;
          c.sign = c.axis[a];
        }
      c.pure_offset = c.origin.linear() == Eigen::Matrix3d::Identity();
      chain_.push_back(c);
      acc.setIdentity();
      JointInfo info;
      info.name = j->name;
      if (j->type == urdf::Joint::CONTINUOUS) {
        info.wraps = true;
        info.lower = -kPi;
        info.upper = kPi;
      } else {
        if (!j->limits) throw ModelError(path, "joint '" + j->name + "' has no <limit>");
        info.lower = j->limits->lower;
        info.upper = j->limits->upper;
        // The PR2's controllers hold a joint inside its safety_controller soft limits, so those
        // are the limits a plan must keep.
        if (spec.soft_limits && j->safety &&
            j->safety->soft_lower_limit < j->safety->soft_upper_limit) {
          info.lower = std::max(info.lower, j->safety->soft_lower_limit);
          info.upper = std::min(info.upper, j->safety->soft_upper_limit);
        }
        if (!(info.lower <= info.upper))
          throw ModelError(path, "joint '" + j->name + "' has lower limit above upper");
      }
      joints_.push_back(info);
    } else if (j->type == urdf::Joint::FIXED) {
      acc = acc * to_eigen(j->parent_to_joint_origin_transform);
    } else {
      throw ModelError(path, "joint '" + j->name + "' on the chain is neither revolute, " +
                                 "continuous, prismatic nor fixed");
    }
    moving_before.push_back(static_cast<int>(chain_.size()));
  }
  if (chain_.empty())
    throw ModelError("tip_link", "no moving joint between '" + spec.chain_root + "' and '" +
                                     spec.tip_link + "' in " + path);
  if (chain_.size() > kMaxDof)
    throw ModelError("tip_link", "the chain has more than " + std::to_string(kMaxDof) + " joints");
  last_to_tip_ = acc;
  tip_is_last_frame_ = acc.isApprox(Eigen::Isometry3d::Identity(), 1e-15);

  // Proof of the bound: along the straight segment q(t) = q + t (q' - q), t in [0, 1],
  //   tip(q') - tip(q) = integral_0^1 J(q(t)) (q' - q) dt,
  // so |tip(q') - tip(q)| <= max_t sum_i |J_i(q(t))| |q'_i - q_i|. Column i of the linear
  // Jacobian is z_i x (p_tip - p_i) for a revolute joint (|.| <= |p_tip - p_i|) and z_i for a
  // prismatic one (|.| = 1). |p_tip - p_i| is at most the sum of the lengths of the fixed
  // translations from joint i to the tip (rotations keep lengths) plus the largest stroke of every
  // prismatic joint in between. Hence L = max_i of those bounds works for every q, q'; for a
  // wrapping joint the short way round gives the same tip, so the wrapped difference may be used.
  std::vector<double> reach(chain_.size() + 1, 0.0);
  reach[chain_.size()] = last_to_tip_.translation().norm();
  for (std::size_t i = chain_.size(); i-- > 0;) {
    double next = i + 1 < chain_.size() ? chain_[i + 1].origin.translation().norm() : 0.0;
    if (i + 1 < chain_.size() && chain_[i + 1].motion == Motion::prismatic)
      next += std::max(std::abs(joints_[i + 1].lower), std::abs(joints_[i + 1].upper));
    reach[i] = reach[i + 1] + next;
  }
  for (std::size_t i = 0; i < chain_.size(); ++i)
    max_tip_lever_ =
        std::max(max_tip_lever_, chain_[i].motion == Motion::prismatic ? 1.0 : reach[i]);

  // Every link's pose from the URDF root with chain joints at 0 and the others at their fixed
  // values; the index of each link; its nearest chain frame.
  std::map<std::string, int> index;
  for (const auto& [name, link] : model->links_) {
    index[name] = static_cast<int>(links_.size());
    RobotLink r;
    r.name = name;
    links_.push_back(r);
  }
  std::vector<Eigen::Isometry3d> from_root(links_.size(), Eigen::Isometry3d::Identity());
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> walk =
      [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& pose) {
        const int i = index.at(link->name);
        from_root[i] = pose;
        for (const urdf::LinkSharedPtr& child : link->child_links) {
          links_[index.at(child->name)].parent = i;
          walk(child, pose * joint_transform(*child->parent_joint,
                                             fixed_value(child->parent_joint->name)));
        }
      };
  walk(model->getRoot(), Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d base_inv = from_root[index.at(spec_.base_link)].inverse();
  base_to_root_ = base_inv * from_root[index.at(spec.chain_root)];

  std::map<int, int> path_frame;  // path link index -> chain frame
  std::vector<int> frame_link(chain_.size() + 1, -1);
  for (std::size_t p = 0; p < path_links.size(); ++p) {
    const int li = index.at(path_links[p]->name);
    path_frame[li] = moving_before[p];
    if (frame_link[moving_before[p]] < 0) frame_link[moving_before[p]] = li;
  }
  for (std::size_t i = 0; i < links_.size(); ++i) {
    RobotLink& r = links_[i];
    int up = static_cast<int>(i);
    while (up >= 0 && !path_frame.count(up)) up = links_[up].parent;
    r.frame = up >= 0 ? path_frame[up] : 0;
    r.pose = r.frame == 0 ? base_inv * from_root[i]
                          : from_root[frame_link[r.frame]].inverse() * from_root[i];
    // With a collision URDF, this one's elements (and their meshes) are not read at all.
    if (spec.collision_urdf.empty())
      r.collision = collision_shapes(*model->getLink(r.name), spec.packages, base_dir, path);
  }
  if (!spec.collision_urdf.empty()) {
    const std::string cpath =
        resolve_robot_path(spec.collision_urdf, spec.packages, "", "collision_urdf");
    const urdf::ModelInterfaceSharedPtr collision = parse_urdf_file(cpath, "collision_urdf");
    const std::string cdir = std::filesystem::path(cpath).parent_path().string();
    for (RobotLink& r : links_) {
      urdf::LinkConstSharedPtr link = collision->getLink(r.name);
      if (!link) throw ModelError(cpath, "no link '" + r.name + "' (a link of " + path + ")");
      r.collision = collision_shapes(*link, spec.packages, cdir, cpath);
    }
  }
  for (const auto& [name, joint] : model->joints_) {
    if (!moves(*joint)) continue;
    bool on_chain = false;
    for (const auto& c : path_joints) on_chain = on_chain || c == joint;
    if (on_chain) continue;
    JointInfo info;
    info.name = name;
    info.wraps = joint->type == urdf::Joint::CONTINUOUS;
    info.lower = info.wraps ? -kPi : joint->limits ? joint->limits->lower : 0.0;
    info.upper = info.wraps ? kPi : joint->limits ? joint->limits->upper : 0.0;
    other_joints_.push_back(info);
  }
}

void UrdfArm::frames(const double* q, Eigen::Isometry3d* f) const {
  f[0] = base_to_root_;
  frames_from(q, f, 0);
}

void UrdfArm::frames_from(const double* q, Eigen::Isometry3d* f, std::size_t first) const {
  for (std::size_t i = first; i < chain_.size(); ++i) {
    const ChainJoint& c = chain_[i];
    Eigen::Isometry3d& next = f[i + 1];
    if (c.pure_offset) {
      next.linear() = f[i].linear();
      next.translation() = f[i].translation() + f[i].linear() * c.origin.translation();
    } else {
      next = f[i] * c.origin;
    }
    if (c.motion == Motion::prismatic) {
      next.translation() += next.linear() * (q[i] * c.axis);
    } else if (c.principal >= 0) {
      // A turn about coordinate axis k mixes only the other two columns (k+1, k+2 cyclic), with
      // the same products a general rotation matrix would multiply by its nonzero entries.
      const double s = c.sign * std::sin(q[i]), cq = std::cos(q[i]);
      const int u = (c.principal + 1) % 3, v = (c.principal + 2) % 3;
      const Eigen::Vector3d cu = next.linear().col(u), cv = next.linear().col(v);
      next.linear().col(u) = cu * cq + cv * s;
      next.linear().col(v) = cv * cq - cu * s;
    } else {
      next.linear() = next.linear() * Eigen::AngleAxisd(q[i], c.axis).toRotationMatrix();
    }
  }
}

Eigen::Isometry3d UrdfArm::tip_of(const Eigen::Isometry3d* f) const {
  return tip_is_last_frame_ ? f[chain_.size()] : f[chain_.size()] * last_to_tip_;
}

Eigen::Isometry3d UrdfArm::tip_pose(const double* q) const {
  Eigen::Isometry3d f[kMaxDof + 1];
  frames(q, f);
  return tip_of(f);
}

void UrdfArm::link_origins(const double* q, std::vector<Eigen::Vector3d>& out) const {
  Eigen::Isometry3d f[kMaxDof + 1];
  frames(q, f);
  out.resize(chain_.size() + (tip_is_last_frame_ ? 1 : 2));
  for (std::size_t i = 0; i <= chain_.size(); ++i) out[i] = f[i].translation();
  if (!tip_is_last_frame_) out.back() = (f[chain_.size()] * last_to_tip_).translation();
}

double UrdfArm::point_lever(std::size_t joint, std::size_t frame, const Eigen::Vector3d& p) const {
  if (chain_[joint].motion == Motion::prismatic) return 1.0;
  // Frame joint+1 is the joint's frame turned about its axis, so there the axis is `axis` through
  // the origin.
  const Eigen::Vector3d& axis = chain_[joint].axis;
  const auto off_axis = [&](const Eigen::Vector3d& v) { return (v - v.dot(axis) * axis).norm(); };
  if (frame == joint + 1) return off_axis(p);
  // The offset to frame joint+2 is fixed in frame joint+1 (unless that joint slides); every later
  // offset, and p, may point anywhere.
  double rest = p.norm();
  for (std::size_t k = joint + 2; k < frame; ++k) {
    rest += chain_[k].origin.translation().norm();
    if (chain_[k].motion == Motion::prismatic)
      rest += std::max(std::abs(joints_[k].lower), std::abs(joints_[k].upper));
  }
  const ChainJoint& next = chain_[joint + 1];
  if (next.motion == Motion::prismatic)
    return next.origin.translation().norm() +
           std::max(std::abs(joints_[joint + 1].lower), std::abs(joints_[joint + 1].upper)) + rest;
  return off_axis(next.origin.translation()) + rest;
}

void UrdfArm::project(double* q) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    q[i] =
        joints_[i].wraps ? wrap_angle(q[i]) : std::clamp(q[i], joints_[i].lower, joints_[i].upper);
}

bool UrdfArm::within_limits(const double* q) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (!std::isfinite(q[i])) return false;
    if (!joints_[i].wraps && (q[i] < joints_[i].lower || q[i] > joints_[i].upper)) return false;
  }
  return true;
}

void UrdfArm::jacobian(const double* q, Eigen::Isometry3d& tip,
                       Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>& jac) const {
  Eigen::Isometry3d f[kMaxDof + 1];
  frames(q, f);
  tip = tip_of(f);
  jac.resize(6, chain_.size());
  for (std::size_t i = 0; i < chain_.size(); ++i) {
    // The joint's axis does not move with its own value: frame i+1's rotation is the joint
    // frame's rotation times a rotation about that axis.
    const Eigen::Vector3d z = f[i + 1].linear() * chain_[i].axis;
    if (chain_[i].motion == Motion::revolute) {
      jac.block<3, 1>(0, i) = z.cross(tip.translation() - f[i + 1].translation());
      jac.block<3, 1>(3, i) = z;
    } else {
      jac.block<3, 1>(0, i) = z;
      jac.block<3, 1>(3, i).setZero();
    }
  }
}

bool UrdfArm::ik(const Eigen::Isometry3d& target, const double* seed, const IkOptions& options,
                 std::mt19937_64& rng, double* out) const {
  const std::size_t n = chain_.size();
  // Orientation error is weighed as if at this lever arm, so a radian counts like 0.3 m.
  constexpr double kOrientationWeight = 0.3;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof> jac(6, n);
  Eigen::Isometry3d tip;
  Vec q(n), trial(n);

  auto error = [&](const Eigen::Isometry3d& pose, Eigen::Matrix<double, 6, 1>& e, double& pos,
                   double& ang) {
    e.head<3>() = target.translation() - pose.translation();
    const Eigen::AngleAxisd aa(target.linear() * pose.linear().transpose());
    e.tail<3>() = aa.axis() * aa.angle();
    pos = e.head<3>().norm();
    ang = std::abs(aa.angle());
  };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    if (attempt == 0 && seed) {
      for (std::size_t i = 0; i < n; ++i) q[i] = seed[i];
    } else if (attempt == 0) {
      continue;
    } else {
      for (std::size_t i = 0; i < n; ++i)
        q[i] = joints_[i].lower + unit(rng) * (joints_[i].upper - joints_[i].lower);
    }
    project(q.data());
    double lambda = 0.05;
    Eigen::Matrix<double, 6, 1> e;
    double pos, ang;
    jacobian(q.data(), tip, jac);
    error(tip, e, pos, ang);
    for (int it = 0; it < options.iterations; ++it) {
      if (pos <= options.position_tolerance && ang <= options.orientation_tolerance) {
        for (std::size_t i = 0; i < n; ++i) out[i] = q[i];
        return true;
      }
      // Damped least squares (Levenberg-Marquardt): dq = J^T (J J^T + lambda^2 I)^-1 e on the
      // weighted error; a step that does not lower the error raises the damping.
      Eigen::Matrix<double, 6, 1> w = e;
      w.tail<3>() *= kOrientationWeight;
      Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof> jw = jac;
      jw.bottomRows<3>() *= kOrientationWeight;
      const double cost = w.squaredNorm();
      Eigen::Matrix<double, 6, 6> a = jw * jw.transpose();
      a.diagonal().array() += lambda * lambda;
      const Eigen::Matrix<double, 6, 1> y = a.ldlt().solve(w);
      double biggest = 0;
      for (std::size_t i = 0; i < n; ++i) {
        trial[i] = jw.col(i).dot(y);
        biggest = std::max(biggest, std::abs(trial[i]));
      }
      const double scale = biggest > 0.5 ? 0.5 / biggest : 1.0;
      for (std::size_t i = 0; i < n; ++i) trial[i] = q[i] + scale * trial[i];
      project(trial.data());
      Eigen::Isometry3d trial_tip;
      Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof> trial_jac(6, n);
      jacobian(trial.data(), trial_tip, trial_jac);
      Eigen::Matrix<double, 6, 1> te;
      double tpos, tang;
      error(trial_tip, te, tpos, tang);
      Eigen::Matrix<double, 6, 1> tw = te;
      tw.tail<3>() *= kOrientationWeight;
      if (tw.squaredNorm() < cost) {
        q = trial;
        jac = trial_jac;
        e = te;
        pos = tpos;
        ang = tang;
        lambda = std::max(lambda * 0.5, 1e-6);
      } else {
        lambda *= 4;
        if (lambda > 1e3) break;  // stuck (a limit or a singularity): restart
      }
    }
    if (pos <= options.position_tolerance && ang <= options.orientation_tolerance) {
      for (std::size_t i = 0; i < n; ++i) out[i] = q[i];
      return true;
    }
  }
  return false;
}

std::unique_ptr<ArmModel> ArmModel::load(const RobotSpec& spec) {
  return std::make_unique<UrdfArm>(spec);
}

RobotSpec pr2_default_spec(const std::string& data_dir) {
  RobotSpec spec;
  const std::string description = data_dir + "/pr2/pr2_description";
  spec.urdf_path = description + "/urdf/robot.xml";
  spec.packages["moveit_resources_pr2_description"] = description;
  spec.fixed_joints = pr2_default_fixed_joints();
  return spec;
}

std::map<std::string, double> pr2_default_fixed_joints() {
  // The left arm in pr2_tuck_arms' "untucked" pose, folded at its own side. Not the full tuck:
  // there the left forearm crosses in front of the right shoulder, inside the convex hull of
  // r_shoulder_pan_link, and 88 % of random right-arm configurations collide with the body
  // (49 % with the sphere model); folded at the side, both models agree at about 50 %.
  return {{"torso_lift_joint", 0.0},      {"head_pan_joint", 0.0},
          {"head_tilt_joint", 0.0},       {"l_shoulder_pan_joint", 0.4},
          {"l_shoulder_lift_joint", 1.0}, {"l_upper_arm_roll_joint", 0.0},
          {"l_elbow_flex_joint", -2.05},  {"l_forearm_roll_joint", 0.0},
          {"l_wrist_flex_joint", -0.1},   {"l_wrist_roll_joint", 0.0}};
}

}  // namespace mra::arm
