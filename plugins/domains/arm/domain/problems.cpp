// pr2arm problems: seeded random (a free start on the coarsest lattice, the tip pose of another
// free configuration as the goal) or an explicit list (start angles, goal pose).
#include "arm_domain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mra::arm {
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

// An axis-aligned box {min: [x, y, z], max: [x, y, z]}.
Eigen::AlignedBox3d box_from(const Config& key) {
  key.reject_unknown_keys({"min", "max"});
  const std::vector<double> lo = key.require("min").as_double_list(),
                            hi = key.require("max").as_double_list();
  if (lo.size() != 3) key.get("min").fail("expected [x, y, z]");
  if (hi.size() != 3) key.get("max").fail("expected [x, y, z]");
  if (!(hi[0] > lo[0] && hi[1] > lo[1] && hi[2] > lo[2])) key.get("max").fail("must exceed min");
  return Eigen::AlignedBox3d(Eigen::Vector3d(lo[0], lo[1], lo[2]),
                             Eigen::Vector3d(hi[0], hi[1], hi[2]));
}

// A region: one box, or a list of boxes that the problems take in turn (problem k's tip lies in
// box k mod the list's length: a small box far in the joint space gets its share of the
// problems), or everything when the key is absent.
std::vector<Eigen::AlignedBox3d> region(const Config& key) {
  const double inf = std::numeric_limits<double>::infinity();
  if (key.is_null())
    return {Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf))};
  if (!key.is_sequence()) return {box_from(key)};
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const Config& item : key.items()) boxes.push_back(box_from(item));
  if (boxes.empty()) key.fail("expected a box {min, max} or a non-empty list of boxes");
  return boxes;
}

double positive(const Config& c, const std::string& key, double fallback) {
  const double v = c.get_double(key, fallback);
  if (!(v > 0)) c.get(key).fail("must be > 0");
  return v;
}

// RRT-Connect's step: the most joint motion (Manhattan, radians) of one extension.
constexpr double kConnectStep = 1.0;
// IK solutions of the goal pose, besides the drawn configuration, that the goal tree starts from.
constexpr int kConnectGoalSeeds = 8;

}  // namespace

long ArmDomain::connect(const double* start, const std::vector<double>& goals, uint32_t samples,
                        uint64_t seed) const {
  const std::size_t n = lattice_.dof();
  if (goals.empty() || goals.size() % n != 0) return -1;
  std::mt19937_64 rng(seed);
  std::vector<double> trees[2];
  trees[0].assign(start, start + n);
  trees[1] = goals;
  std::vector<double> target(n), step(n);
  auto wraps = [&](std::size_t j) { return continuous_.wraps[j] != 0; };
  auto nearest = [&](const std::vector<double>& tree, const double* q) {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < tree.size() / n; ++i) {
      const double d = motion_cost(tree.data() + i * n, q);
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  };
  // One step from node `from` of `tree` towards q; appends the new node. 0: blocked, 1: a step
  // short of q, 2: reached q.
  auto extend = [&](std::vector<double>& tree, std::size_t from, const double* q) {
    double length = 0;
    for (std::size_t j = 0; j < n; ++j) {
      step[j] = joint_difference(tree[from * n + j], q[j], wraps(j));
      length += std::abs(step[j]);
    }
    const bool reaches = length <= kConnectStep;
    const double t = reaches ? 1.0 : kConnectStep / length;
    const std::size_t at = tree.size();
    for (std::size_t j = 0; j < n; ++j) {
      const double v = tree[from * n + j] + t * step[j];
      tree.push_back(wraps(j) ? wrap_radians(v) : v);
    }
    if (!motion_valid(tree.data() + from * n, tree.data() + at)) {
      tree.resize(at);
      return 0;
    }
    return reaches ? 2 : 1;
  };
  for (uint32_t sample = 1; sample <= samples; ++sample) {
    host_.check_stop();
    std::vector<double>& a = trees[sample & 1u];
    std::vector<double>& b = trees[(sample & 1u) ^ 1u];
    for (std::size_t j = 0; j < n; ++j)
      target[j] =
          std::uniform_real_distribution<double>(continuous_.lower[j], continuous_.upper[j])(rng);
    if (extend(a, nearest(a, target.data()), target.data()) == 0) continue;
    // Connect: the other tree grows towards the new node until it reaches it or is blocked.
    const std::vector<double> added(a.end() - static_cast<std::ptrdiff_t>(n), a.end());
    std::size_t from = nearest(b, added.data());
    for (;;) {
      const int result = extend(b, from, added.data());
      if (result == 2) return sample;
      if (result == 0) break;
      from = b.size() / n - 1;
    }
  }
  return -1;
}

std::vector<mra::sdk::Problem> ArmDomain::load_problems(const Config& problems) {
  refused_problems_ = 0;
  if (!problems.is_mapping()) problems.fail("expected a mapping with 'kind'");
  const std::string kind = problems.require_string("kind");
  if (kind == "random") return load_random(problems);
  if (kind == "list") return load_list(problems);
  if (kind == "moveit") {
    if (!moveit_loader_) problems.get("kind").fail("MoveIt problems need the arm or pr2arm plugin");
    return moveit_loader_(problems);
  }
  problems.get("kind").fail("expected 'random', 'list' or 'moveit', got '" + kind + "'");
}

std::vector<mra::sdk::Problem> ArmDomain::load_random(const Config& problems) {
  problems.reject_unknown_keys({"kind", "count", "seed", "min_distance", "max_attempts",
                                "position_tolerance", "orientation_tolerance", "start_region",
                                "goal_region", "connect_samples", "drop_straight"});
  const std::vector<Eigen::AlignedBox3d> start_region = region(problems.get("start_region"));
  const std::vector<Eigen::AlignedBox3d> goal_region = region(problems.get("goal_region"));
  // A problem one straight joint motion solves tests no planner: drawn again when asked.
  const bool drop_straight = problems.get_bool("drop_straight", false);
  const long long count = problems.require("count").as_int();
  if (count < 1 || count > 100000) problems.get("count").fail("must be in 1..100000");
  const uint64_t seed = static_cast<uint64_t>(problems.get_int("seed", 1));
  const double min_distance = problems.get_double("min_distance", 0.2);
  if (!(min_distance >= 0) || !std::isfinite(min_distance))
    problems.get("min_distance").fail("must be a finite distance >= 0 (metres)");
  const long long max_attempts = problems.get_int("max_attempts", 100000);
  const long long connect_samples = problems.get_int("connect_samples", 20000);
  if (connect_samples < 0 || connect_samples > 10000000)
    problems.get("connect_samples").fail("must be in 0..10000000");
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
  std::vector<mra::sdk::Problem> out;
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
    return start_region[out.size() % start_region.size()].contains(
               arm_->tip_pose(q.data()).translation()) &&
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
    return goal_region[out.size() % goal_region.size()].contains(
               arm_->tip_pose(q.data()).translation()) &&
           state_free(goal_state.data());
  };

  // The goal's configurations for the connection check: the drawn one and the collision-free IK
  // solutions of its pose from random seeds (another solution may be the one the start reaches).
  std::vector<double> goal_configurations, seed_q(n), solution(n);
  std::vector<int32_t> solution_state(n);
  auto collect_goals = [&](const GoalPose& goal, uint64_t key) {
    lattice_.to_radians(goal_state.data(), q.data());
    goal_configurations.assign(q.begin(), q.end());
    std::mt19937_64 ik_rng(key ^ 0x696b676f616cull);
    ArmModel::IkOptions options;
    options.position_tolerance = goal.position_tolerance / 2;
    options.orientation_tolerance = goal.orientation_tolerance / 2;
    options.restarts = 0;
    for (int k = 0; k < kConnectGoalSeeds; ++k) {
      for (std::size_t j = 0; j < n; ++j)
        seed_q[j] = std::uniform_real_distribution<double>(continuous_.lower[j],
                                                           continuous_.upper[j])(ik_rng);
      if (!arm_->ik(goal.pose, seed_q.data(), options, ik_rng, solution.data())) continue;
      for (std::size_t j = 0; j < n; ++j)
        if (continuous_.wraps[j]) solution[j] = wrap_radians(solution[j]);
      if (point_valid(solution.data()))
        goal_configurations.insert(goal_configurations.end(), solution.begin(), solution.end());
    }
  };

  problem_goals_.clear();
  long long attempts = 0, refused = 0, dropped_straight = 0, solved_straight = 0;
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
    // The goal's configurations (the drawn one and free IK solutions of its pose) serve both the
    // straight-motion test and the connection check. Their IK draws from a generator of their
    // own, so the problems drawn do not depend on whether either is on.
    const uint64_t key = seed * 0x9e3779b97f4a7c15ull + static_cast<uint64_t>(attempts);
    collect_goals(goal, key);
    lattice_.to_radians(start.data(), q.data());
    bool straight = false;
    for (std::size_t g = 0; g < goal_configurations.size() / n && !straight; ++g)
      straight = motion_valid(q.data(), goal_configurations.data() + g * n);
    if (straight && drop_straight) {
      ++dropped_straight;
      continue;
    }
    if (connect_samples > 0) {
      // A pair RRT-Connect cannot join within the samples is very likely unsolvable (a goal
      // configuration in a pocket of free space the start cannot reach): draw the pair again.
      if (connect(q.data(), goal_configurations, static_cast<uint32_t>(connect_samples), key) < 0) {
        ++refused;
        continue;
      }
    }
    mra::sdk::Problem p;
    p.start = start;
    p.goal_text = goal_text(goal);
    out.push_back(std::move(p));
    problem_goals_.push_back({goal});
    problem_goals_.back().straight = straight ? 1 : 0;
    solved_straight += straight;
  }
  refused_problems_ = refused;
  host_.log(
      MRA_LOG_INFO,
      "pr2arm: " + std::to_string(solved_straight) + " of " + std::to_string(out.size()) +
          " problems are solved by one straight joint motion from the start "
          "to a goal configuration" +
          (drop_straight ? " (" + std::to_string(dropped_straight) + " such drawn problems dropped)"
                         : ""));
  if (refused > 0)
    host_.log(MRA_LOG_INFO, "pr2arm: refused " + std::to_string(refused) +
                                " drawn problem(s) whose start RRT-Connect could not join to the "
                                "goal in " +
                                std::to_string(connect_samples) + " samples");
  return out;
}

std::vector<mra::sdk::Problem> ArmDomain::load_list(const Config& problems) {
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

}  // namespace mra::arm
