// pr2arm problems: seeded random (a free start on the coarsest lattice, the tip pose of another
// free configuration as the goal) or an explicit list (start angles, goal pose).
#include "pr2arm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mra::pr2arm {
namespace {

using mra::sdk::Config;

Eigen::Isometry3d pose_from(const Config& goal) {
  goal.reject_unknown_keys({"position", "rpy", "position_tolerance", "orientation_tolerance"});
  const std::vector<double> p = goal.require("position").as_double_list();
  if (p.size() != 3) goal.get("position").fail("expected [x, y, z]");
  std::vector<double> rpy{0, 0, 0};
  if (goal.has("rpy")) {
    rpy = goal.get("rpy").as_double_list();
    if (rpy.size() != 3) goal.get("rpy").fail("expected [roll, pitch, yaw]");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  pose.linear() = rotation_from_rpy(Eigen::Vector3d(rpy[0], rpy[1], rpy[2]));
  return pose;
}

// An axis-aligned box {min: [x, y, z], max: [x, y, z]}, or everything when the key is absent.
Eigen::AlignedBox3d region(const Config& key) {
  const double inf = std::numeric_limits<double>::infinity();
  if (key.is_null())
    return Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf));
  key.reject_unknown_keys({"min", "max"});
  const std::vector<double> lo = key.require("min").as_double_list(),
                            hi = key.require("max").as_double_list();
  if (lo.size() != 3) key.get("min").fail("expected [x, y, z]");
  if (hi.size() != 3) key.get("max").fail("expected [x, y, z]");
  if (!(hi[0] > lo[0] && hi[1] > lo[1] && hi[2] > lo[2])) key.get("max").fail("must exceed min");
  return Eigen::AlignedBox3d(Eigen::Vector3d(lo[0], lo[1], lo[2]),
                             Eigen::Vector3d(hi[0], hi[1], hi[2]));
}

double positive(const Config& c, const std::string& key, double fallback) {
  const double v = c.get_double(key, fallback);
  if (!(v > 0)) c.get(key).fail("must be > 0");
  return v;
}

}  // namespace

std::vector<mra::sdk::Problem> Pr2Arm::load_problems(const Config& problems) {
  if (!problems.is_mapping()) problems.fail("expected a mapping with 'kind'");
  const std::string kind = problems.require_string("kind");
  if (kind == "random") return load_random(problems);
  if (kind == "list") return load_list(problems);
  problems.get("kind").fail("expected 'random' or 'list', got '" + kind + "'");
}

std::vector<mra::sdk::Problem> Pr2Arm::load_random(const Config& problems) {
  problems.reject_unknown_keys({"kind", "count", "seed", "min_distance", "max_attempts",
                                "position_tolerance", "orientation_tolerance", "start_region",
                                "goal_region"});
  const Eigen::AlignedBox3d start_region = region(problems.get("start_region"));
  const Eigen::AlignedBox3d goal_region = region(problems.get("goal_region"));
  const long long count = problems.require("count").as_int();
  if (count < 1 || count > 100000) problems.get("count").fail("must be in 1..100000");
  const uint64_t seed = static_cast<uint64_t>(problems.get_int("seed", 1));
  const double min_distance = problems.get_double("min_distance", 0.2);
  const long long max_attempts = problems.get_int("max_attempts", 100000);
  GoalPose tolerances;
  tolerances.position_tolerance =
      positive(problems, "position_tolerance", settings_.position_tolerance);
  tolerances.orientation_tolerance =
      positive(problems, "orientation_tolerance", settings_.orientation_tolerance);

  std::mt19937_64 rng(seed);
  const std::size_t n = lattice_.dof();
  const int32_t coarse = lattice_.step(lattice_.resolution_count() - 1);
  std::vector<int32_t> start(n), goal_state(n);
  std::vector<double> q(n);
  // A start on the coarsest lattice lies in every resolution's space.
  auto draw_start = [&] {
    for (std::size_t j = 0; j < n; ++j) {
      const Lattice::Joint& joint = lattice_.joint(j);
      const int32_t lo = joint.wraps ? -kHalfTurn : joint.lower;
      const int32_t hi = joint.wraps ? kHalfTurn - 1 : joint.upper;
      const int32_t first = static_cast<int32_t>(std::ceil(double(lo) / coarse)),
                    last = static_cast<int32_t>(std::floor(double(hi) / coarse));
      start[j] = coarse * std::uniform_int_distribution<int32_t>(first, last)(rng);
    }
    lattice_.to_radians(start.data(), q.data());
    return start_region.contains(arm_->tip_pose(q.data()).translation()) &&
           state_free(start.data());
  };
  auto draw_goal = [&] {
    for (std::size_t j = 0; j < n; ++j) {
      const Lattice::Joint& joint = lattice_.joint(j);
      const int32_t lo = joint.wraps ? -kHalfTurn : joint.lower;
      const int32_t hi = joint.wraps ? kHalfTurn - 1 : joint.upper;
      goal_state[j] = std::uniform_int_distribution<int32_t>(lo, hi)(rng);
    }
    lattice_.to_radians(goal_state.data(), q.data());
    return goal_region.contains(arm_->tip_pose(q.data()).translation()) &&
           state_free(goal_state.data());
  };

  std::vector<mra::sdk::Problem> out;
  problem_goals_.clear();
  long long attempts = 0;
  auto give_up = [&] {
    problems.get("max_attempts")
        .fail("drew " + std::to_string(attempts) + " configurations and found only " +
              std::to_string(out.size()) + " of " + std::to_string(count) +
              " problems: the scene leaves too little free space (or raise max_attempts)");
  };
  while (static_cast<long long>(out.size()) < count) {
    host_.check_stop();
    do {
      if (++attempts > max_attempts) give_up();
    } while (!draw_start());
    GoalPose goal = tolerances;
    bool found = false;
    while (!found) {
      if (++attempts > max_attempts) give_up();
      if (!draw_goal()) continue;
      lattice_.to_radians(goal_state.data(), q.data());
      goal.pose = arm_->tip_pose(q.data());
      lattice_.to_radians(start.data(), q.data());
      const Eigen::Vector3d start_tip = arm_->tip_pose(q.data()).translation();
      found = (start_tip - goal.pose.translation()).norm() >= min_distance;
    }
    mra::sdk::Problem p;
    p.start = start;
    p.goal_text = goal_text(goal);
    out.push_back(std::move(p));
    problem_goals_.push_back({goal});
  }
  return out;
}

std::vector<mra::sdk::Problem> Pr2Arm::load_list(const Config& problems) {
  problems.reject_unknown_keys({"kind", "problems"});
  const std::vector<Config> items = problems.require("problems").items();
  if (items.empty()) problems.get("problems").fail("expected a non-empty list");
  const std::size_t n = lattice_.dof();
  std::vector<mra::sdk::Problem> out;
  std::vector<ProblemGoal> goals;
  std::vector<double> q(n), solution(n);
  std::vector<int32_t> s(n);
  for (const Config& item : items) {
    host_.check_stop();
    item.reject_unknown_keys({"start", "goal"});
    const Config start_key = item.require("start");
    const std::vector<double> degrees = start_key.as_double_list();
    if (degrees.size() != n)
      start_key.fail("expected " + std::to_string(n) + " joint angles in degrees, got " +
                     std::to_string(degrees.size()));
    mra::sdk::Problem p;
    for (std::size_t j = 0; j < n; ++j) {
      const double units = degrees[j] * kUnitsPerDegree;
      const int32_t u = static_cast<int32_t>(std::lround(units));
      if (std::abs(units - u) > 1e-6 || u % lattice_.step(0) != 0)
        start_key.at(j).fail("the angle is not on the finest lattice (a multiple of " +
                             degrees_name(lattice_.step(0)) + " degrees)");
      p.start.push_back(lattice_.joint(j).wraps ? wrap_units(u) : u);
    }
    if (!lattice_.within_limits(p.start.data())) start_key.fail("outside the joint limits");
    if (!state_free(p.start.data())) start_key.fail("the start is in collision");

    const Config goal_key = item.require("goal");
    GoalPose goal;
    goal.pose = pose_from(goal_key);
    goal.position_tolerance =
        positive(goal_key, "position_tolerance", settings_.position_tolerance);
    goal.orientation_tolerance =
        positive(goal_key, "orientation_tolerance", settings_.orientation_tolerance);
    // The pose must have a collision-free IK solution, or no planner could ever reach it.
    std::mt19937_64 rng(0x676f616cull + out.size());
    ArmModel::IkOptions options;
    options.position_tolerance = goal.position_tolerance / 2;
    options.orientation_tolerance = goal.orientation_tolerance / 2;
    lattice_.to_radians(p.start.data(), q.data());
    bool reachable = false;
    for (int attempt = 0; attempt < settings_.goal_ik_attempts && !reachable; ++attempt) {
      if (attempt > 0)
        for (std::size_t j = 0; j < n; ++j) {
          const JointInfo& info = arm_->joints()[j];
          q[j] = std::uniform_real_distribution<double>(info.lower, info.upper)(rng);
        }
      if (!arm_->ik(goal.pose, q.data(), options, rng, solution.data())) continue;
      reachable = lattice_.from_radians(solution.data(), s.data()) && state_free(s.data());
    }
    if (!reachable)
      goal_key.fail("the goal pose is unreachable: no collision-free IK solution in " +
                    std::to_string(settings_.goal_ik_attempts) + " attempts");
    p.goal_text = goal_text(goal);
    out.push_back(std::move(p));
    goals.push_back({goal});
  }
  problem_goals_ = std::move(goals);
  return out;
}

}  // namespace mra::pr2arm
