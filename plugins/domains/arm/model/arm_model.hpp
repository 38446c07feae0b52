// The contract between the pr2arm robot model (model/: URDF, kinematics, collision, scenes) and
// the pr2arm domain (domain/: lattice, heuristics, problems, smoothing, the plugin). The domain
// sees the robot only through these types, so either side can change inside without the other.
//
// Units: metres and radians. Every pose is in the robot's base frame (RobotSpec::base_link),
// which is also the frame of scene files.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace mra::arm {

// A model or scene input that cannot be used. `where` names the file (and line when known) or
// the YAML key at fault, so the plugin can turn it into one clear error line.
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string where, const std::string& what)
      : std::runtime_error(what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// What to load. Filled by the domain from its YAML keys.
struct RobotSpec {
  std::string urdf_path;                        // file; `package://P/...` resolves through packages
  std::map<std::string, std::string> packages;  // package name -> folder
  std::string base_link = "base_footprint";     // frame of poses and scenes; "" = the URDF's root
  std::string chain_root = "torso_lift_link";   // first link of the planning chain
  std::string tip_link = "r_wrist_roll_link";   // last link of the chain; links below it ride along
  // Joint values for every non-chain joint (torso height, left arm tucked, head); missing = 0.
  std::map<std::string, double> fixed_joints;
  // When set, every link's collision elements come from this URDF instead (same link names; a
  // spherized URDF, whose bodies are <sphere> elements, as VAMP and cuRobo use).
  std::string collision_urdf;
  // Whether a joint's safety_controller soft limits narrow its <limit> (the PR2's controllers
  // keep them; MoveIt benchmarks such as MotionBenchMaker's Panda use <limit> alone).
  bool soft_limits = true;
};

struct JointInfo {
  std::string name;
  double lower = 0;    // radians; for a wrapping joint, -pi
  double upper = 0;    // radians; for a wrapping joint, +pi
  bool wraps = false;  // continuous joint: angles are taken modulo 2 pi
};

// ---- Angles and poses, shared by the model and the domain (one implementation each) ----------

// An angle in [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 6.28318530717958647692;
  a = std::fmod(a + kTwoPi / 2, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - kTwoPi / 2;
}

// The configuration at fraction t of the straight joint-space motion a -> b; a joint that wraps
// moves the short way round and stays in [-pi, pi).
inline void interpolate_joints(const std::vector<JointInfo>& joints, const double* a,
                               const double* b, double t, double* out) {
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].wraps)
      out[j] = wrap_angle(a[j] + t * wrap_angle(b[j] - a[j]));
    else
      out[j] = a[j] + t * (b[j] - a[j]);
  }
}

// The rotation of roll, pitch, yaw about the fixed axes X, Y, Z (URDF's and the scene files'
// rpy), and back.
inline Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}
inline Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& r) {
  const Eigen::Vector3d ypr = r.eulerAngles(2, 1, 0);  // Z, Y', X'' = fixed X, Y, Z read back
  return {ypr[2], ypr[1], ypr[0]};
}

// The default PR2 under the shared data folder `data_dir` (…/shared/data): urdf/robot.xml,
// `package://moveit_resources_pr2_description/` -> <data_dir>/pr2/pr2_description, and the
// fixed joints of pr2_default_fixed_joints().
RobotSpec pr2_default_spec(const std::string& data_dir);
// torso_lift_joint 0 (all the way down), head straight ahead, the left arm folded at its side
// (pr2_tuck_arms' untucked pose: 0.4, 1.0, 0, -2.05, 0, -0.1, 0); every other non-chain joint
// (grippers, casters) at 0.
std::map<std::string, double> pr2_default_fixed_joints();

// The most chain joints the fixed-size kinematics buffers hold.
constexpr std::size_t kMaxDof = 16;

class ArmModel {
 public:
  virtual ~ArmModel() = default;
  // Throws ModelError naming the file or key.
  static std::unique_ptr<ArmModel> load(const RobotSpec& spec);

  virtual std::size_t dof() const = 0;
  virtual const std::vector<JointInfo>& joints() const = 0;
  // Pose of tip_link in the base frame. Allocation-free; well under 1 µs.
  virtual Eigen::Isometry3d tip_pose(const double* q) const = 0;
  // Origins of the chain's frames, for heuristics and pictures: chain_root first, then the child
  // link of each chain joint (dof() + 1 points), then tip_link when a fixed joint separates it
  // from the last joint's child (the default PR2 chain has none: 8 points).
  virtual void link_origins(const double* q, std::vector<Eigen::Vector3d>& out) const = 0;
  // A bound L with |tip(q) - tip(q')| <= L * sum_i |q_i - q'_i| for all q, q' (the largest
  // distance from any chain joint's axis to any point of the tip frame's origin). It makes
  // "straight-line tip distance / L" an admissible, consistent heuristic for Manhattan joint cost.
  virtual double max_tip_lever() const = 0;
  // Numerical IK for the 6-DoF pose of tip_link, joint-limit-aware, seeded restarts drawn from
  // rng. On success writes dof() values to out and returns true.
  struct IkOptions {
    double position_tolerance = 0.005;    // metres
    double orientation_tolerance = 0.02;  // radians (angle of the rotation error)
    int restarts = 8;
    int iterations = 200;
  };
  virtual bool ik(const Eigen::Isometry3d& target, const double* seed, const IkOptions& options,
                  std::mt19937_64& rng, double* out) const = 0;
  // Frames 0..dof() in the base frame: frames[0] is chain_root, frames[k] the child link of chain
  // joint k. frames_from recomputes frames first+1..dof() only, taking frames 0..first as they
  // are (right when joints 0..first-1 are unchanged); tip_of is tip_link's pose from the frames.
  virtual void frames(const double* q, Eigen::Isometry3d* frames) const = 0;
  virtual void frames_from(const double* q, Eigen::Isometry3d* frames, std::size_t first) const = 0;
  virtual Eigen::Isometry3d tip_of(const Eigen::Isometry3d* frames) const = 0;
  // The frame of poses and scenes (RobotSpec::base_link, the URDF's root when that was empty);
  // "" when the model does not say.
  virtual std::string base_link() const { return {}; }
  // The moving joints off the chain, which stand at fixed values (none when the model does not
  // say).
  virtual std::vector<JointInfo> other_joints() const { return {}; }
  // The values they stand at (RobotSpec::fixed_joints; missing = 0).
  virtual std::map<std::string, double> fixed_joints() const { return {}; }
};

// The chain frames of the last configuration it was given, recomputed from the first joint that
// changed: a lattice motion turns one joint, so the samples of one motion, and the successors of
// one state, share the frames before it. One per user (it is scratch, not thread-safe).
class FrameCache {
 public:
  explicit FrameCache(const ArmModel& arm) : arm_(&arm), q_(arm.dof()) {}
  // Makes the frames q's. Returns the first joint whose value changed (frames 0..that joint are
  // the last call's): dof() for the same configuration, and 0 on the first call.
  std::size_t update(const double* q) {
    const std::size_t dof = q_.size();
    std::size_t first = 0;
    if (valid_)
      while (first < dof && q_[first] == q[first]) ++first;
    if (first == dof) return first;
    if (valid_)
      arm_->frames_from(q, frames_, first);
    else
      arm_->frames(q, frames_);
    valid_ = true;
    std::copy(q + first, q + dof, q_.begin() + static_cast<std::ptrdiff_t>(first));
    return first;
  }
  const Eigen::Isometry3d& frame(std::size_t k) const { return frames_[k]; }
  Eigen::Isometry3d tip() const { return arm_->tip_of(frames_); }

 private:
  const ArmModel* arm_;
  std::vector<double> q_;
  bool valid_ = false;
  Eigen::Isometry3d frames_[kMaxDof + 1];
};

// A world made of primitives and meshes, in the base frame.
struct Shape {
  enum class Kind { box, cylinder, sphere, mesh };
  Kind kind = Kind::box;
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents
  double radius = 0;                               // cylinder (axis z), sphere
  double length = 0;                               // cylinder
  std::string mesh_path;                           // mesh (binary or ASCII STL, any assimp format)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  // mesh: the scaled vertices' bounds in the shape's own frame (load_scene fills it; when empty,
  // Scene::bounds() reads the mesh).
  Eigen::AlignedBox3d mesh_bounds;
};

struct Scene {
  std::string name;
  std::vector<Shape> shapes;
  std::string frame;        // the file's `frame`, "" when not given
  std::string frame_where;  // FILE:LINE of `frame`
  // Axis-aligned bounds of all shapes (for the workspace voxel grid).
  Eigen::AlignedBox3d bounds() const;
};

// Reads a scene YAML file (see docs/pr2arm-model.md). Throws ModelError naming the file and line.
Scene load_scene(const std::string& path);
// The same, and a `frame` other than `base_link` is an error.
Scene load_scene(const std::string& path, const std::string& base_link);

struct CollisionSpec {
  enum class RobotModel { meshes, spheres };
  RobotModel robot_model = RobotModel::meshes;
  std::string spheres_path;  // SMPL sphere model (smpl_collision_model_pr2.yaml) for `spheres`
  // Spheres added to the sphere model's, for `spheres`: a part the model lacks (the PR2's
  // shoulder housing below the shoulder pan joint). Centre in the link's frame, metres.
  struct ExtraSphere {
    std::string link;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };
  std::vector<ExtraSphere> extra_spheres;
  double padding = 0.0;  // metres added around robot geometry
  // Link pairs never checked against each other; empty = compute by sampling (adjacent and
  // always-touching pairs, as MoveIt's setup assistant does).
  std::vector<std::pair<std::string, std::string>> disabled_pairs;
  std::uint64_t sampling_seed = 1;
  // Check with the batched sphere checker (SIMD over configurations, float) when the model
  // allows it: every arm element a sphere, every static one a sphere, box or cylinder. It agrees
  // with the reference (false) to within SphereBatch's 10 micrometre slack, on the safe side.
  bool batch = true;
  // With `batch`: a motion's later batches test only what its first batch found within reach of
  // where the link balls can move. Off tests everything in every batch: the same verdicts and
  // configurations counted, slower (for tests and benchmarks).
  bool batch_culling = true;
};

// pr2arm's default CollisionSpec::extra_spheres (its collision.extra_spheres): the right shoulder
// housing, which hangs from the shoulder pan joint to 0.49 m below it (a cylinder of 0.127 m
// radius about the joint's axis, flat in front 7 cm ahead of it, in shoulder_v0/shoulder_pan.stl)
// and which the SMPL model's one sphere of r_shoulder_pan_link (0.16 m, reaching 0.2 m below the
// joint) leaves out. Six spheres of 0.123 m in two rows (z = -0.255 and -0.41 m), one 4 cm behind
// the axis and two beside it, hold every vertex of the mesh below z = -0.2 m, and with the
// model's sphere every one below -0.17 m, unpadded; none reaches more than 4.5 cm past the
// housing's front, side or bottom.
std::vector<CollisionSpec::ExtraSphere> pr2_shoulder_housing_spheres();

// Checks arm configurations against the scene, the rest of the robot and the arm itself. Not
// thread-safe: one per domain instance.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  static std::unique_ptr<CollisionChecker> create(const ArmModel& arm, const Scene& scene,
                                                  const CollisionSpec& spec);
  // True when q is within joint limits and collides with nothing.
  virtual bool state_free(const double* q) = 0;
  // True when every configuration on the straight joint-space segment a -> b, sampled at most
  // max_step radians apart in every joint (ends included), is free. Wrapping joints move the
  // short way round.
  virtual bool motion_free(const double* a, const double* b, double max_step) = 0;
  // True when the configurations a + (i / steps) (b - a), i = first .. last, are free (a and b
  // within limits; wrapping joints the short way round). The batched checker takes them eight
  // at a time; the default checks them one by one, in order.
  virtual bool samples_free(const double* a, const double* b, int first, int last, int steps,
                            const std::vector<JointInfo>& joints) {
    std::array<double, kMaxDof> q{};
    for (int i = first; i <= last; ++i) {
      interpolate_joints(joints, a, b, static_cast<double>(i) / steps, q.data());
      if (!state_free(q.data())) return false;
    }
    return true;
  }
  // Whether samples_free and motion_free check many configurations at once (then a caller gains
  // by handing it a whole motion rather than its samples one by one).
  virtual bool batched() const { return false; }
  // The link pairs that sampling excluded (or that the spec gave), for caching in config.
  virtual std::vector<std::pair<std::string, std::string>> disabled_pairs() const = 0;
  // Per chain joint, a bound on how far any point of the arm's collision geometry (the moving
  // links' hulls, primitives or spheres, without padding) moves per radian of that joint, over
  // every configuration: along a straight motion no point moves more than
  // sum_j radius_j |dq_j| <= max_j radius_j * sum_j |dq_j|. Unlike max_tip_lever (the tip frame's
  // origin only) it covers the fingertips, so it is what a padding that covers the motion between
  // samples must be measured against. Empty when a checker does not know (then the domain falls
  // back on max_tip_lever).
  virtual const std::vector<double>& joint_sweep_radii() const {
    static const std::vector<double> unknown;
    return unknown;
  }
  // Element pairs (arm-body and arm-arm) that state_free skips because they were proven at
  // construction to stay apart (with padding) over the whole joint range.
  virtual std::size_t separated_pairs() const { return 0; }
  // Full-state checks done so far (for the per-trial count).
  virtual std::uint64_t state_checks() const = 0;
  // The robot's static body (every collision element of a link off the chain), for pictures:
  // per element, points in the base frame whose convex hull is its core, and the radius that its
  // form adds around them (a sphere's; 0 for hulls and boxes). Padding is left out.
  struct Outline {
    std::vector<Eigen::Vector3d> points;
    double radius = 0;
  };
  virtual std::vector<Outline> body_outlines() const { return {}; }
  // Every checked pair in collision at q, for diagnostics (slow: no early exit): (arm link,
  // other link) or (arm link, "scene:OBJECT"). Joint limits are not looked at.
  virtual std::vector<std::pair<std::string, std::string>> contacts(const double* q) = 0;
};

}  // namespace mra::arm
