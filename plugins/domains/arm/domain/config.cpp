// The pr2arm domain's keys (docs/pr2arm.md): the robot, the scene, the collision model and the
// lattice, turned into the parts the (parts) constructor takes. Kept apart from arm_domain.cpp so a
// test that brings its own ArmModel links none of the model library.
#include "arm_domain.hpp"
#include "input_file.hpp"
#include "srdf.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

namespace mra::arm {
namespace {

using mra::sdk::Config;

double positive(const Config& c, const std::string& key, double fallback) {
  const double v = c.get_double(key, fallback);
  if (!(v > 0)) c.get(key).fail("must be > 0");
  return v;
}

std::string existing_file(const Config& key) {
  const std::string path = key.as_path();
  // Stat, never open: a FIFO would block, /dev/zero read without end.
  const std::string problem = mra::arm::input_file_problem(path);
  if (!problem.empty()) key.fail(path + ": " + problem);
  return path;
}

// A ModelError as one line about the key whose value the model could not use.
[[noreturn]] void model_failed(const ModelError& e, const Config& key) {
  throw mra::sdk::Error(
      (key.path().empty() ? "" : "key '" + key.path() + "': ") + e.where() + ": " + e.what(),
      key.nearest_node());
}

RobotSpec robot_spec(const Config& c, ArmDomain::Flavor flavor, const Srdf* srdf) {
  RobotSpec spec;
  if (flavor == ArmDomain::Flavor::arm) {
    spec.base_link.clear();  // the URDF's root
    spec.chain_root.clear();
    spec.tip_link.clear();
  }
  spec.urdf_path = existing_file(c.require("urdf"));
  const Config packages = c.get("packages");
  if (!packages.is_null()) {
    if (!packages.is_mapping()) packages.fail("expected a mapping of package name to folder");
    for (std::size_t i = 0; i < packages.size(); ++i)
      spec.packages[packages.at(i).key()] = packages.at(i).as_path();
  }
  spec.base_link = c.get_string("base_link", spec.base_link);
  // The arm plugin takes the URDF's <limit>s as they are; pr2arm the PR2's soft limits.
  spec.soft_limits = flavor == ArmDomain::Flavor::pr2;
  const std::string limits = c.get_string("joint_limits", spec.soft_limits ? "soft" : "limit");
  if (limits != "soft" && limits != "limit")
    c.get("joint_limits")
        .fail("expected 'limit' (the URDF's <limit>) or 'soft' (narrowed by safety_controller)");
  spec.soft_limits = limits == "soft";
  if (c.has("group")) {
    if (!srdf) c.require("srdf");
    if (c.has("chain_root") || c.has("tip_link"))
      c.get("group").fail("give either group or chain_root and tip_link, not both");
    const std::string name = c.get("group").as_string();
    const Srdf::Group* group = srdf->group(name);
    if (!group) {
      std::string known;
      for (const Srdf::Group& g : srdf->groups) known += (known.empty() ? "" : ", ") + g.name;
      c.get("group").fail("no group '" + name + "' in " + srdf->path + " (groups: " + known + ")");
    }
    if (group->base_link.empty())
      c.get("group").fail("group '" + name + "' (" + group->where +
                          ") has no <chain>: the arm domain plans for one serial chain");
    spec.chain_root = group->base_link;
    spec.tip_link = group->tip_link;
  }
  spec.chain_root = c.get_string("chain_root", spec.chain_root);
  spec.tip_link = c.get_string("tip_link", spec.tip_link);
  if (spec.chain_root.empty()) c.require("chain_root");
  if (spec.tip_link.empty()) c.require("tip_link");
  // Joints off the chain: the SRDF's named states first, then fixed_joints over them.
  for (const Config& name : c.get("default_states").items()) {
    if (!srdf) c.require("srdf");
    const Srdf::State* state = srdf->state(name.as_string());
    if (!state) name.fail("no group_state '" + name.as_string() + "' in " + srdf->path);
    for (const auto& [joint, value] : state->joints) spec.fixed_joints[joint] = value;
  }
  const Config fixed = c.get("fixed_joints");
  if (fixed.is_scalar()) {
    if (fixed.as_string() != "pr2_default")
      fixed.fail("expected a mapping of joint name to radians, or 'pr2_default'");
    for (const auto& [joint, value] : pr2_default_fixed_joints()) spec.fixed_joints[joint] = value;
  } else if (!fixed.is_null()) {
    if (!fixed.is_mapping()) fixed.fail("expected a mapping of joint name to radians");
    for (std::size_t i = 0; i < fixed.size(); ++i)
      spec.fixed_joints[fixed.at(i).key()] = fixed.at(i).as_double();
  }
  const Config collision = c.get("collision");
  if (collision.is_mapping() && collision.has("urdf"))
    spec.collision_urdf = existing_file(collision.get("urdf"));
  return spec;
}

CollisionSpec collision_spec(const Config& c, const Srdf* srdf, bool batch_default,
                             const std::vector<CollisionSpec::ExtraSphere>& extra_default) {
  CollisionSpec spec;
  c.reject_unknown_keys({"robot_model", "spheres", "extra_spheres", "urdf", "padding",
                         "disabled_pairs", "sampling_seed", "batch"});
  const std::string model = c.get_string("robot_model", "meshes");
  if (model == "meshes")
    spec.robot_model = CollisionSpec::RobotModel::meshes;
  else if (model == "spheres")
    spec.robot_model = CollisionSpec::RobotModel::spheres;
  else
    c.get("robot_model").fail("expected 'meshes' or 'spheres', got '" + model + "'");
  if (c.has("spheres")) spec.spheres_path = existing_file(c.get("spheres"));
  if (spec.robot_model == CollisionSpec::RobotModel::spheres && spec.spheres_path.empty())
    c.require("spheres");
  if (!c.has("extra_spheres") && spec.robot_model == CollisionSpec::RobotModel::spheres)
    spec.extra_spheres = extra_default;
  for (const Config& s : c.get("extra_spheres").items()) {
    if (spec.robot_model != CollisionSpec::RobotModel::spheres)
      c.get("extra_spheres").fail("needs robot_model: spheres");
    s.reject_unknown_keys({"link", "x", "y", "z", "radius"});
    CollisionSpec::ExtraSphere extra;
    extra.link = s.require("link").as_string();
    extra.center = {s.require("x").as_double(), s.require("y").as_double(),
                    s.require("z").as_double()};
    extra.radius = s.require("radius").as_double();
    if (!(extra.radius > 0)) s.get("radius").fail("must be positive");
    spec.extra_spheres.push_back(extra);
  }
  spec.padding = c.get_double("padding", 0.0);
  if (spec.padding < 0) c.get("padding").fail("must be >= 0");
  const Config pairs = c.get("disabled_pairs");
  if (pairs.is_scalar()) {
    // "srdf": the SRDF's disable_collisions; "sample": found by sampling, as without an SRDF.
    const std::string how = pairs.as_string();
    if (how == "srdf") {
      if (!srdf) pairs.fail("'srdf' needs the domain's srdf key");
      spec.disabled_pairs = srdf->disabled_pairs;
    } else if (how != "sample") {
      pairs.fail("expected 'srdf', 'sample' or a list of [link_a, link_b]");
    }
  } else {
    for (const Config& pair : pairs.items()) {
      const std::vector<std::string> names = pair.as_string_list();
      if (names.size() != 2) pair.fail("expected [link_a, link_b]");
      spec.disabled_pairs.emplace_back(names[0], names[1]);
    }
    if (pairs.is_null() && srdf) spec.disabled_pairs = srdf->disabled_pairs;
  }
  spec.sampling_seed = static_cast<std::uint64_t>(c.get_int("sampling_seed", 1));
  spec.batch = c.get_bool("batch", batch_default);
  return spec;
}

Settings settings_from(const Config& c) {
  Settings s;
  if (c.has("resolutions")) {
    s.steps.clear();
    for (const Config& item : c.get("resolutions").items()) {
      const double units = item.as_double() * kUnitsPerDegree;
      if (std::abs(units - std::round(units)) > 1e-6 || units <= 0)
        item.fail("a step must be a positive multiple of 0.01 degrees");
      s.steps.push_back(static_cast<int32_t>(std::lround(units)));
    }
    if (s.steps.empty()) c.get("resolutions").fail("expected a non-empty list of degrees");
    try {
      Lattice({Lattice::Joint()}, s.steps);  // the steps' own rules: ascending, nested
    } catch (const std::invalid_argument& e) {
      c.get("resolutions").fail(e.what());
    }
  }
  s.motion_step = positive(c, "motion_step", 3.0) * kPi / 180;
  s.lazy_edges = c.get_bool("lazy_edges", s.lazy_edges);
  if (c.has("heuristics")) {
    s.heuristics = c.get("heuristics").as_string_list();
    const std::vector<std::string>& known = ArmDomain::known_heuristics();
    for (std::size_t i = 0; i < s.heuristics.size(); ++i)
      if (std::find(known.begin(), known.end(), s.heuristics[i]) == known.end())
        c.get("heuristics")
            .at(i)
            .fail("expected one of " + ArmDomain::known_heuristics_text() + ", got '" +
                  s.heuristics[i] + "'");
    if (s.heuristics.empty() || s.heuristics.size() > known.size())
      c.get("heuristics")
          .fail("expected 1 to " + std::to_string(known.size()) + " of " +
                ArmDomain::known_heuristics_text());
  }
  s.orientation_weight = c.get_double("orientation_weight", s.orientation_weight);
  if (!(s.orientation_weight >= 0)) c.get("orientation_weight").fail("must be >= 0");
  s.goal_joints_weight = c.get_double("goal_joints_weight", s.goal_joints_weight);
  if (!(s.goal_joints_weight > 0) || !std::isfinite(s.goal_joints_weight))
    c.get("goal_joints_weight").fail("must be a finite number > 0");
  s.elbow_weight = c.get_double("elbow_weight", s.elbow_weight);
  if (!(s.elbow_weight > 0) || !std::isfinite(s.elbow_weight))
    c.get("elbow_weight").fail("must be a finite number > 0");
  s.elbow_radius = c.get_double("elbow_radius", s.elbow_radius);
  if (!(s.elbow_radius >= 0)) c.get("elbow_radius").fail("must be >= 0");
  s.elbow_cap = c.get_double("elbow_cap", s.elbow_cap);
  if (!(s.elbow_cap > 0) || !std::isfinite(s.elbow_cap))
    c.get("elbow_cap").fail("must be a finite number > 0");
  const Config w = c.get("workspace");
  w.reject_unknown_keys({"voxel_size", "inflation", "min", "max"});
  s.voxel_size = positive(w, "voxel_size", s.voxel_size);
  s.inflation = w.get_double("inflation", s.inflation);
  if (s.inflation < 0) w.get("inflation").fail("must be >= 0");
  if (w.has("min") != w.has("max")) w.require(w.has("min") ? "max" : "min");
  if (w.has("min")) {
    const std::vector<double> lo = w.get("min").as_double_list(),
                              hi = w.get("max").as_double_list();
    if (lo.size() != 3) w.get("min").fail("expected [x, y, z]");
    if (hi.size() != 3) w.get("max").fail("expected [x, y, z]");
    s.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(lo[0], lo[1], lo[2]),
                                   Eigen::Vector3d(hi[0], hi[1], hi[2]));
    if (!(hi[0] > lo[0] && hi[1] > lo[1] && hi[2] > lo[2])) w.get("max").fail("must exceed min");
    s.has_bounds = true;
  }
  const Config goal = c.get("goal_tolerance");
  goal.reject_unknown_keys({"position", "orientation"});
  s.position_tolerance = positive(goal, "position", s.position_tolerance);
  s.orientation_tolerance = positive(goal, "orientation", s.orientation_tolerance);
  const Config snap = c.get("snap");
  snap.reject_unknown_keys({"distance", "joint_distance", "ik_restarts", "ik_iterations", "jitter",
                            "goal_solutions", "goal_candidates"});
  s.snap_joint_distance = snap.get_double("joint_distance", s.snap_joint_distance);
  if (!(s.snap_joint_distance >= 0)) snap.get("joint_distance").fail("must be >= 0");
  const long long solutions = snap.get_int("goal_solutions", s.snap_goal_solutions);
  if (solutions < 0 || solutions > 10000) snap.get("goal_solutions").fail("must be in 0..10000");
  s.snap_goal_solutions = static_cast<int>(solutions);
  const long long candidates = snap.get_int("goal_candidates", s.snap_goal_candidates);
  if (candidates < 0 || candidates > 10000) snap.get("goal_candidates").fail("must be in 0..10000");
  s.snap_goal_candidates = static_cast<int>(candidates);
  s.snap_jitter = snap.get_double("jitter", s.snap_jitter);
  if (!(s.snap_jitter >= 0)) snap.get("jitter").fail("must be >= 0");
  s.snap_distance = snap.get_double("distance", s.snap_distance);
  if (s.snap_distance < 0) snap.get("distance").fail("must be >= 0");
  // Range-checked before the narrowing: 4294967296 must not wrap to 0.
  const long long restarts = snap.get_int("ik_restarts", s.snap_ik.restarts);
  if (restarts < 0 || restarts > 1000000) snap.get("ik_restarts").fail("must be in 0..1000000");
  const long long iterations = snap.get_int("ik_iterations", s.snap_ik.iterations);
  if (iterations < 1 || iterations > 1000000)
    snap.get("ik_iterations").fail("must be in 1..1000000");
  s.snap_ik.restarts = static_cast<int>(restarts);
  s.snap_ik.iterations = static_cast<int>(iterations);
  const Config smoothing = c.get("smoothing");
  smoothing.reject_unknown_keys({"attempts", "partial_attempts"});
  const long long attempts = smoothing.get_int("attempts", s.smoothing_attempts);
  if (attempts < 0 || attempts > 1000000) smoothing.get("attempts").fail("must be in 0..1000000");
  s.smoothing_attempts = static_cast<uint32_t>(attempts);
  const long long partial = smoothing.get_int("partial_attempts", s.smoothing_partial_attempts);
  if (partial < 0 || partial > 1000000)
    smoothing.get("partial_attempts").fail("must be in 0..1000000");
  s.smoothing_partial_attempts = static_cast<uint32_t>(partial);
  const long long size = c.get_int("picture_size", s.picture_size);
  if (size < 64 || size > 4096) c.get("picture_size").fail("must be in 64..4096");
  s.picture_size = static_cast<int>(size);
  return s;
}

}  // namespace

ArmDomain::ArmDomain(const Config& config, const mra::sdk::Host& host, Flavor flavor)
    : host_(host) {
  if (!config.is_mapping())
    config.fail(flavor == Flavor::arm ? "expected a mapping with 'urdf'"
                                      : "expected a mapping with 'urdf' and 'scene'");
  config.reject_unknown_keys({"urdf",
                              "packages",
                              "srdf",
                              "group",
                              "default_states",
                              "base_link",
                              "joint_limits",
                              "chain_root",
                              "tip_link",
                              "fixed_joints",
                              "scene",
                              "collision",
                              "resolutions",
                              "motion_step",
                              "lazy_edges",
                              "heuristics",
                              "orientation_weight",
                              "goal_joints_weight",
                              "elbow_weight",
                              "elbow_radius",
                              "elbow_cap",
                              "workspace",
                              "goal_tolerance",
                              "snap",
                              "smoothing",
                              "picture_size"});
  std::optional<Srdf> srdf;
  if (config.has("srdf")) {
    try {
      srdf = read_srdf(existing_file(config.get("srdf")));
    } catch (const ModelError& e) {
      model_failed(e, config.get("srdf"));
    }
  }
  const RobotSpec robot = robot_spec(config, flavor, srdf ? &*srdf : nullptr);
  robot_spec_ = robot;
  if (config.has("group")) group_name_ = config.get("group").as_string();
  // The arm plugin may take its scenes from its problems (MoveIt planning scenes) instead.
  std::string scene_path;
  const Config scene_key = flavor == Flavor::arm ? config.get("scene") : config.require("scene");
  if (!scene_key.is_null()) scene_path = existing_file(scene_key);
  // The batched checker pays on the Panda (MotionBenchMaker 2-3x faster); on the PR2's scenes
  // it measured no faster (docs/arm.md), so pr2arm keeps the reference unless asked.
  const CollisionSpec collision =
      collision_spec(config.get("collision"), srdf ? &*srdf : nullptr, flavor == Flavor::arm,
                     flavor == Flavor::pr2 ? pr2_shoulder_housing_spheres()
                                           : std::vector<CollisionSpec::ExtraSphere>{});
  settings_ = settings_from(config);
  // Lazy edges measured faster on MotionBenchMaker's Panda (docs/arm.md); pr2arm keeps the
  // eager checks of its published figures unless asked.
  if (!config.has("lazy_edges")) settings_.lazy_edges = flavor == Flavor::arm;
  try {
    arm_ = ArmModel::load(robot);
  } catch (const ModelError& e) {
    // The model names the RobotSpec field at fault ("chain_root", "fixed_joints.JOINT") or a
    // file; only a field name, exactly, is blamed on that key, so a path that merely contains
    // "tip_link" is not.
    const std::string& where = e.where();
    for (const char* key : {"fixed_joints", "chain_root", "tip_link", "base_link", "packages"}) {
      const std::string k = key;
      const bool names_key = where == k || where.compare(0, k.size() + 1, k + ".") == 0;
      if (names_key && config.has(key)) model_failed(e, config.get(key));
    }
    model_failed(e, config.get("urdf"));
  }
  try {
    if (!scene_path.empty()) scene_ = load_scene(scene_path, arm_->base_link());
  } catch (const ModelError& e) {
    model_failed(e, scene_key);
  }
  try {
    checker_ = CollisionChecker::create(*arm_, scene_, collision);
  } catch (const ModelError& e) {
    model_failed(e, config.has("collision") ? config.get("collision") : config.get("urdf"));
  }
  own_scene_ = scene_;
  // A problem's own scene (MoveIt problems) gets a checker of the same robot and model.
  make_checker_ = [this, collision](const Scene& scene) {
    return CollisionChecker::create(*arm_, scene, collision);
  };
  moveit_loader_ = [this](const Config& problems) { return load_moveit(problems); };
  try {
    finish_setup();
    // Between two samples no point of the collision geometry moves more than its largest sweep
    // radius times motion_step (the tip's lever would miss the fingertips, 0.2 m further out).
    const std::vector<double>& sweep = checker_->joint_sweep_radii();
    const double radius = sweep.empty() ? lever_ : *std::max_element(sweep.begin(), sweep.end());
    const double cover = radius * settings_.motion_step / 2;
    if (collision.padding < cover)
      host_.log(MRA_LOG_INFO, std::string(flavor == Flavor::arm ? "arm" : "pr2arm") +
                                  ": collision.padding " + std::to_string(collision.padding) +
                                  " m is below the collision geometry's sweep radius " +
                                  std::to_string(radius) +
                                  " m * motion_step / 2 = " + std::to_string(cover) +
                                  " m: motions are checked at their samples only, not in between");
  } catch (const std::invalid_argument& e) {
    // settings_from has checked every key finish_setup looks at (heuristics, resolutions,
    // motion_step, workspace), so what is left is the robot model's (its max_tip_lever).
    throw mra::sdk::Error(std::string("key 'urdf': ") + e.what(),
                          config.get("urdf").nearest_node());
  }
}

}  // namespace mra::arm
