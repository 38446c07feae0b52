#include "arm_domain.hpp"

#include "bisection.hpp"
#include "smoothing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace mra::arm {
namespace {

uint64_t mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

uint64_t hash_state(const int32_t* s, std::size_t n) {
  uint64_t h = 0x243f6a8885a308d3ull;
  for (std::size_t i = 0; i < n; ++i) h = mix(h ^ static_cast<uint32_t>(s[i]));
  return h;
}

}  // namespace

ArmDomain::ArmDomain(std::unique_ptr<ArmModel> arm, Scene scene,
                     std::unique_ptr<CollisionChecker> checker, Settings settings,
                     const mra::sdk::Host& host)
    : host_(host),
      arm_(std::move(arm)),
      scene_(std::move(scene)),
      checker_(std::move(checker)),
      settings_(std::move(settings)) {
  finish_setup();
}

ArmDomain::~ArmDomain() = default;

void ArmDomain::finish_setup() {
  if (!arm_ || !checker_) throw std::invalid_argument("pr2arm needs an arm model and a checker");
  evaluate_frames_.emplace(*arm_);
  std::vector<Lattice::Joint> joints;
  for (const JointInfo& info : arm_->joints()) {
    Lattice::Joint j;
    j.wraps = info.wraps;
    if (!info.wraps) {
      // Rounded inwards, so every lattice angle is within the URDF's limits.
      j.lower = static_cast<int32_t>(std::ceil(info.lower / kRadiansPerUnit - 1e-9));
      j.upper = static_cast<int32_t>(std::floor(info.upper / kRadiansPerUnit + 1e-9));
    }
    joints.push_back(j);
  }
  lattice_ = Lattice(std::move(joints), settings_.steps);
  resolution_names_.clear();
  for (int32_t step : settings_.steps) resolution_names_.push_back(degrees_name(step));
  heuristic_kinds_.clear();
  for (const std::string& name : settings_.heuristics) {
    const auto& names = known_heuristics();
    const auto found = std::find(names.begin(), names.end(), name);
    if (found == names.end())
      throw std::invalid_argument("unknown heuristic '" + name + "' (expected " +
                                  known_heuristics_text() + ")");
    heuristic_kinds_.push_back(static_cast<HeuristicKind>(found - names.begin()));
  }
  uses_elbow_ = std::any_of(heuristic_kinds_.begin(), heuristic_kinds_.end(), [](auto k) {
    return k == HeuristicKind::bfs3d_pose_elbow || k == HeuristicKind::bfs3d_pose_joints_elbow;
  });
  uses_goal_joints_ =
      uses_elbow_ || std::any_of(heuristic_kinds_.begin(), heuristic_kinds_.end(), [](auto k) {
        return k == HeuristicKind::goal_joints || k == HeuristicKind::bfs3d_pose_joints;
      });
  if (heuristic_kinds_.empty() || heuristic_kinds_.size() > MRA_MAX_HEURISTICS)
    throw std::invalid_argument("give 1 to " + std::to_string(MRA_MAX_HEURISTICS) + " heuristics");
  if (!(settings_.motion_step > 0)) throw std::invalid_argument("the motion step must be positive");
  lever_ = arm_->max_tip_lever();
  if (!(lever_ > 0) || !std::isfinite(lever_))
    throw std::invalid_argument("the arm model's max_tip_lever is not a positive number");

  const std::size_t dof = lattice_.dof();
  qa_.assign(dof, 0.0);
  qb_.assign(dof, 0.0);
  qc_.assign(dof, 0.0);
  qe_.assign(dof, 0.0);
  from_.assign(dof, 0.0);
  to_.assign(dof, 0.0);
  next_.assign(dof, 0);
  goal_scratch_.assign(dof, 0);
  // Sized once: find_goal_solutions and the snap then allocate nothing.
  goal_solutions_.reserve(static_cast<std::size_t>(settings_.snap_goal_solutions) * dof);
  nearest_goals_.reserve(static_cast<std::size_t>(settings_.snap_goal_solutions));
  snap_failed_states_.assign(kSnapCacheSlots * dof, 0);
  snap_failed_generation_.assign(kSnapCacheSlots, 0u);
  snap_generation_ = 0;
  host_.check_budget(kPointCacheSlots * (dof + 1) * sizeof(int32_t), "the collision-check cache",
                     mra::sdk::Config());
  point_cache_states_.assign(kPointCacheSlots * dof, 0);
  point_cache_tags_.assign(kPointCacheSlots, 0u);
  point_generation_ = 1;  // a tag of 0 (generation 0) is never valid
  sample_.assign(dof, 0);
  h_.assign(heuristic_kinds_.size(), 0.0);

  Eigen::AlignedBox3d bounds = settings_.bounds;
  if (!settings_.has_bounds) {
    std::vector<Eigen::Vector3d> origins;
    arm_->link_origins(qa_.data(), origins);
    // The first joint's origin is the shoulder; the tip stays within the lever of it.
    const Eigen::Vector3d centre = origins.size() > 1 ? origins[1] : origins.front();
    const double reach = lever_ + 2 * settings_.voxel_size;
    bounds = Eigen::AlignedBox3d(centre.array() - reach, centre.array() + reach);
  }
  if (!(settings_.voxel_size > 0)) throw std::invalid_argument("the voxel size must be positive");
  workspace_bounds_ = bounds;
  const Eigen::Vector3d cells = (bounds.sizes() / settings_.voxel_size).array().ceil();
  const double count = cells.prod();
  // A byte of occupancy, a float of distance and up to one heap entry per cell.
  const uint64_t bytes = count > 1e12 ? UINT64_MAX : static_cast<uint64_t>(count * 13);
  host_.check_budget(bytes, "the workspace voxel grid", mra::sdk::Config());
  workspace_ = std::make_unique<WorkspaceDistance>(
      VoxelGrid(scene_, bounds, settings_.voxel_size, settings_.inflation));
  elbow_workspace_.reset();
  if (uses_elbow_) {
    std::vector<Eigen::Vector3d> origins;
    arm_->link_origins(qa_.data(), origins);
    // elbow_frame is no YAML key: the PR2's elbow is frame 4, which a shorter chain lacks.
    if (settings_.elbow_frame < 0 || settings_.elbow_frame >= static_cast<int>(origins.size()))
      throw std::invalid_argument(
          "the elbow heuristics need the chain's frame " + std::to_string(settings_.elbow_frame) +
          " (the elbow), but it has " + std::to_string(origins.size()) + " frames");
    elbow_workspace_ = std::make_unique<WorkspaceDistance>(workspace_->grid());
    elbow_seeds_.reserve(static_cast<std::size_t>(settings_.snap_goal_solutions));
  }
  setup_continuous();
}

bool ArmDomain::state_free(const int32_t* s) const {
  lattice_.to_radians(s, qc_.data());
  return checker_->state_free(qc_.data());
}

bool ArmDomain::lattice_point_free(const int32_t* units) const {
  const std::size_t n = lattice_.dof();
  const std::size_t slot = hash_state(units, n) & (kPointCacheSlots - 1);
  int32_t* cached = point_cache_states_.data() + slot * n;
  const uint32_t tag = point_cache_tags_[slot];
  if ((tag >> 1) == point_generation_ && std::equal(units, units + n, cached)) {
    ++point_cache_hits_;
    return (tag & 1u) != 0;
  }
  lattice_.to_radians(units, qc_.data());
  const bool free = checker_->state_free(qc_.data());
  std::copy(units, units + n, cached);
  point_cache_tags_[slot] = point_generation_ << 1 | (free ? 1u : 0u);
  return free;
}

bool ArmDomain::motion_valid(const int32_t* a, const int32_t* b) const {
  const std::size_t n = lattice_.dof();
  int64_t manhattan = 0;
  std::size_t moving = n, moved = 0;  // the joint that moves, when only one does
  for (std::size_t j = 0; j < n; ++j) {
    const int32_t d = lattice_.difference(a, b, j);
    manhattan += std::abs(d);
    if (d != 0) moving = j, ++moved;
  }
  if (manhattan == 0) return true;
  // Samples at most motion_step apart in the sum of the joints' motions: no point of the arm
  // then moves more than max_tip_lever * motion_step between two samples, so a collision
  // padding of half that makes the sampled check cover the whole motion (docs/pr2arm.md).
  const int steps = std::max(
      1, static_cast<int>(std::ceil(manhattan * kRadiansPerUnit / settings_.motion_step - 1e-9)));
  // The end first: a blocked successor is found with one check more often than not.
  if (!lattice_point_free(b)) return false;
  if (checker_->batched()) {
    // Eight samples per check, spread over the motion: faster than the lattice points' cache.
    lattice_.to_radians(a, from_.data());
    lattice_.to_radians(b, to_.data());
    return checker_->samples_free(from_.data(), to_.data(), 1, steps - 1, steps, arm_->joints());
  }
  const int32_t d = moved == 1 ? lattice_.difference(a, b, moving) : 0;
  if (moved == 1 && d % steps == 0) {
    // One joint by a multiple of the step: every sample is a lattice point, checked exactly there
    // and remembered (lattice motions; the snap's go to an IK solution, usually in all joints).
    std::copy(a, a + n, sample_.data());
    return inner_samples_free(steps, [&](int i) {
      sample_[moving] = lattice_.along(a, moving, d / steps * i);
      return lattice_point_free(sample_.data());
    });
  }
  lattice_.to_radians(a, from_.data());
  lattice_.to_radians(b, to_.data());
  return inner_samples_free(steps, [&](int i) {
    interpolate_joints(arm_->joints(), from_.data(), to_.data(), static_cast<double>(i) / steps,
                       qc_.data());
    return checker_->state_free(qc_.data());
  });
}

double ArmDomain::tip_distance_heuristic(const Eigen::Vector3d& tip) const {
  const double d = (tip - goal_.pose.translation()).norm() - goal_.position_tolerance;
  return d > 0 ? d / lever_ : 0.0;
}

double ArmDomain::bfs_heuristic(const Eigen::Vector3d& tip) const {
  const double d = workspace_->distance(tip) - goal_.position_tolerance;
  return d > 0 ? d / lever_ : 0.0;
}

double ArmDomain::orientation_error(const Eigen::Isometry3d& pose) const {
  return std::abs(Eigen::AngleAxisd(goal_.pose.linear().transpose() * pose.linear()).angle());
}

double ArmDomain::orientation_heuristic(const Eigen::Isometry3d& pose) const {
  const double d = orientation_error(pose) - goal_.orientation_tolerance;
  return d > 0 ? d : 0.0;
}

double ArmDomain::goal_joints_heuristic(const int32_t* state) const {
  const std::size_t n = lattice_.dof();
  if (goal_.joint_goal()) {
    // Every goal state lies within goal_slack_ (the tolerances and the goal's rounding onto
    // units) of goal_units_, so this stays a lower bound, and is 0 at every goal state.
    const double d = lattice_.distance(state, goal_units_.data()) - goal_slack_;
    return settings_.goal_joints_weight * (d > 0 ? d : 0.0);
  }
  const std::size_t count = goal_solutions_.size() / n;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i)
    best = std::min(best, lattice_.distance(state, goal_solutions_.data() + i * n));
  return settings_.goal_joints_weight * best;
}

Eigen::Vector3d ArmDomain::elbow_position(const int32_t* state) const {
  lattice_.to_radians(state, qe_.data());
  // In evaluate the cache already holds this state's frames: no second forward kinematics.
  evaluate_frames_->update(qe_.data());
  const auto frame = static_cast<std::size_t>(settings_.elbow_frame);  // < link_origins' size
  if (frame <= lattice_.dof()) return evaluate_frames_->frame(frame).translation();
  return evaluate_frames_->tip().translation();
}

double ArmDomain::elbow_heuristic(const int32_t* state) const {
  if (!uses_elbow_ || goal_solutions_.empty()) return 0.0;
  return elbow_workspace_->distance(elbow_position(state)) / lever_;
}

double ArmDomain::elbow_term(const Eigen::Vector3d& tip, const int32_t* state) const {
  // Far from the goal the elbow's pull misleads as the joint term's does (the tip must first get
  // round the obstacles): there the term is its cap, a constant, so bfs3d_pose alone orders the
  // states, and no state inside the radius looks worse than one outside it.
  if (!uses_elbow_ || goal_solutions_.empty()) return 0.0;  // bfs3d_pose, as without solutions
  const double cap = settings_.elbow_cap / lever_;
  if ((tip - goal_.pose.translation()).norm() > settings_.elbow_radius) return cap;
  return std::min(cap, elbow_heuristic(state));
}

const std::vector<int32_t>& ArmDomain::goal_solutions() const {
  if (!goal_solutions_ready_) find_goal_solutions();
  return goal_solutions_;
}

void ArmDomain::heuristics_at(const int32_t* state, const Eigen::Isometry3d& pose,
                              double* h) const {
  const Eigen::Vector3d tip = pose.translation();
  // Most heuristics add bfs3d_pose, pose_distance takes the orientation term, and both elbow
  // heuristics the elbow term: each piece is computed once per state, not once per heuristic
  // that uses it (the same sums, so the same values).
  double orientation = -1, bfs_pose = -1, elbow = -1;
  const auto orientation_h = [&] {
    if (orientation < 0) orientation = orientation_heuristic(pose);
    return orientation;
  };
  // bfs3d_pose: bfs3d plus orientation_weight x orientation_heuristic.
  const auto bfs_pose_h = [&] {
    if (bfs_pose < 0)
      bfs_pose = bfs_heuristic(tip) + settings_.orientation_weight * orientation_h();
    return bfs_pose;
  };
  // bfs3d_pose_joints: bfs3d_pose plus goal_joints (bfs3d_pose alone without goal solutions).
  const auto bfs_pose_joints_h = [&] {
    return bfs_pose_h() + (goal_solutions_.empty() ? 0.0 : goal_joints_heuristic(state));
  };
  const auto elbow_h = [&] {
    if (elbow < 0) elbow = settings_.elbow_weight * elbow_term(tip, state);
    return elbow;
  };
  for (std::size_t k = 0; k < heuristic_kinds_.size(); ++k) {
    switch (heuristic_kinds_[k]) {
      case HeuristicKind::tip_distance: h[k] = tip_distance_heuristic(tip); break;
      case HeuristicKind::bfs3d: h[k] = bfs_heuristic(tip); break;
      case HeuristicKind::pose_distance:
        h[k] = std::max(tip_distance_heuristic(tip), orientation_h());
        break;
      case HeuristicKind::bfs3d_pose: h[k] = bfs_pose_h(); break;
      case HeuristicKind::goal_joints:
        // Without any goal solution, bfs3d_pose.
        h[k] = goal_solutions_.empty() ? bfs_pose_h() : goal_joints_heuristic(state);
        break;
      case HeuristicKind::bfs3d_pose_joints: h[k] = bfs_pose_joints_h(); break;
      case HeuristicKind::bfs3d_pose_elbow: h[k] = bfs_pose_h() + elbow_h(); break;
      case HeuristicKind::bfs3d_pose_joints_elbow: h[k] = bfs_pose_joints_h() + elbow_h(); break;
    }
  }
}

const std::vector<std::string>& ArmDomain::known_heuristics() {
  // In HeuristicKind's order.
  static const std::vector<std::string> names{"tip_distance",     "bfs3d",
                                              "pose_distance",    "bfs3d_pose",
                                              "goal_joints",      "bfs3d_pose_joints",
                                              "bfs3d_pose_elbow", "bfs3d_pose_joints_elbow"};
  return names;
}

std::string ArmDomain::known_heuristics_text() {
  std::string text;
  for (const std::string& name : known_heuristics()) text += (text.empty() ? "" : ", ") + name;
  return text;
}

bool ArmDomain::pose_satisfies_goal(const Eigen::Isometry3d& pose) const {
  if (!has_goal_) return false;
  if ((pose.translation() - goal_.pose.translation()).norm() > goal_.position_tolerance)
    return false;
  return orientation_error(pose) <= goal_.orientation_tolerance;
}

void ArmDomain::heuristics(const int32_t* state, double* h) const {
  if (uses_goal_joints_ && has_goal_) goal_solutions();
  lattice_.to_radians(state, qb_.data());
  evaluate_frames_->update(qb_.data());
  heuristics_at(state, evaluate_frames_->tip(), h);
}

bool ArmDomain::satisfies_goal(const int32_t* state) const {
  if (has_goal_ && goal_.joint_goal()) return joint_goal_reached(state);
  lattice_.to_radians(state, qb_.data());
  return pose_satisfies_goal(arm_->tip_pose(qb_.data()));
}

void ArmDomain::evaluate(const int32_t* state, double* h, uint32_t* space_mask,
                         uint32_t* flags) const {
  // The goal's IK solutions first (they use the scratch below), at the first evaluation of a goal.
  if (uses_goal_joints_ && has_goal_) goal_solutions();
  // One forward kinematics for the heuristics and the goal test.
  lattice_.to_radians(state, qb_.data());
  evaluate_frames_->update(qb_.data());
  const Eigen::Isometry3d pose = evaluate_frames_->tip();
  heuristics_at(state, pose, h);
  *space_mask = lattice_.space_mask(state);
  // A start on no lattice (a MoveIt request's, as a rule) enters every queue; expand moves it
  // onto each lattice.
  if (*space_mask == 0 && !start_units_.empty() &&
      std::equal(state, state + lattice_.dof(), start_units_.begin()))
    *space_mask = (1u << lattice_.resolution_count()) - 1u;
  const bool goal = goal_.joint_goal() ? joint_goal_reached(state) : pose_satisfies_goal(pose);
  *flags = goal ? MRA_STATE_FLAG_GOAL : 0u;
  if (has_goal_)
    closest_goal_ = std::min(closest_goal_, (pose.translation() - goal_.pose.translation()).norm());
}

bool ArmDomain::joint_goal_reached(const int32_t* state) const {
  for (std::size_t j = 0; j < lattice_.dof(); ++j) {
    const double d = std::abs(
        joint_difference(goal_.joints[j], arm::to_radians(state[j]), lattice_.joint(j).wraps));
    if (!(d <= goal_.joint_tolerance[j])) return false;
  }
  return true;
}

bool ArmDomain::snap(const int32_t* state, int32_t* out) const {
  if (!has_goal_) return false;
  const std::size_t n = lattice_.dof();
  if (goal_.joint_goal()) {
    // The goal configuration itself, by one straight motion, when it is near (its space mask is
    // that of its angles, usually 0: it is the end of a path, not a state to expand).
    const double d = lattice_.distance(state, goal_units_.data());
    if (d == 0 || d > settings_.snap_joint_distance) return false;
    ++snaps_tried_;
    // Lazily only the goal configuration (cached): the motion is left to the search.
    if (!(settings_.lazy_edges ? lattice_point_free(goal_units_.data())
                               : motion_valid(state, goal_units_.data()))) {
      ++snap_blocked_;
      return false;
    }
    std::copy(goal_units_.begin(), goal_units_.end(), out);
    ++snaps_made_;
    return true;
  }
  lattice_.to_radians(state, qa_.data());
  const Eigen::Vector3d tip = arm_->tip_pose(qa_.data()).translation();
  if ((tip - goal_.pose.translation()).norm() > settings_.snap_distance) return false;
  // MRA* expands a state once in every queue whose space holds it, and the snap does not depend
  // on the resolution: a state that failed to snap for this goal fails again, without IK.
  const uint64_t hash = hash_state(state, n);
  const std::size_t slot = hash & (kSnapCacheSlots - 1);
  int32_t* cached = snap_failed_states_.data() + slot * n;
  if (snap_failed_generation_[slot] == snap_generation_ && std::equal(state, state + n, cached))
    return false;
  auto failed = [&] {
    std::copy(state, state + n, cached);
    snap_failed_generation_[slot] = snap_generation_;
    return false;
  };
  ++snaps_tried_;
  // Every attempt starts at the state (the first exactly, the others a little off it), never at
  // a configuration drawn over the whole joint range: the snap is one straight joint motion, and
  // an IK solution far from the state is a motion through the scene that is nearly always
  // blocked. Seeded by the state and the problem, so the same state always snaps the same way.
  std::mt19937_64 rng(hash ^ problem_seed_);
  const bool jittered = settings_.snap_jitter > 0;
  std::normal_distribution<double> jitter(0.0, jittered ? settings_.snap_jitter : 1.0);
  ArmModel::IkOptions options = settings_.snap_ik;
  options.restarts = 0;
  bool solved = false, reached = false;
  for (int attempt = 0; attempt <= settings_.snap_ik.restarts && (attempt == 0 || jittered);
       ++attempt) {
    for (std::size_t j = 0; j < n; ++j)
      qc_[j] = to_radians(state[j]) + (attempt && jittered ? jitter(rng) : 0.0);
    if (!arm_->ik(goal_.pose, qc_.data(), options, rng, qb_.data())) continue;
    solved = true;
    lattice_.from_radians(qb_.data(), out);
    // IK may stop on a joint limit, which rounding to units can push past the lattice's limit
    // (rounded inwards): clamp, the goal test below decides.
    lattice_.clamp(out);
    if (std::equal(state, state + n, out) || !satisfies_goal(out)) continue;
    reached = true;
    // A blocked motion ends the snap: the other seeds lie near the first and converge to
    // solutions near its one, so their motions are blocked too, and IK is the snap's cost.
    if (!motion_valid(state, out)) break;
    ++snaps_made_;
    return true;
  }
  if (settings_.snap_goal_candidates > 0) {
    // IK from the state finds the solution of its own branch (elbow, wrist) or none; another
    // branch's solution may still be a short free motion away.
    const std::size_t count = goal_solutions().size() / n;
    nearest_goals_.clear();
    for (std::size_t i = 0; i < count; ++i)
      nearest_goals_.push_back({lattice_.distance(state, goal_solutions_.data() + i * n), i});
    const std::size_t tries =
        std::min(count, static_cast<std::size_t>(settings_.snap_goal_candidates));
    std::partial_sort(nearest_goals_.begin(), nearest_goals_.begin() + tries, nearest_goals_.end());
    for (std::size_t k = 0; k < tries; ++k) {
      const int32_t* g = goal_solutions_.data() + nearest_goals_[k].second * n;
      if (nearest_goals_[k].first == 0 || !motion_valid(state, g)) continue;
      std::copy(g, g + n, out);
      ++snaps_made_;
      ++snaps_to_goal_set_;
      return true;
    }
  }
  ++(!solved ? snap_no_ik_ : !reached ? snap_not_goal_ : snap_blocked_);
  return failed();
}

void ArmDomain::find_goal_solutions() const {
  const std::size_t n = lattice_.dof();
  goal_solutions_.clear();
  if (goal_.joint_goal()) {
    // The goal configuration is the one solution: goal_joints is the Manhattan distance to it.
    goal_solutions_ = goal_units_;
    goal_solutions_ready_ = true;
    if (uses_elbow_) {
      elbow_seeds_.assign(1, elbow_position(goal_units_.data()));
      elbow_workspace_->set_goals(elbow_seeds_.data(), 1, settings_.inflation);
    }
    return;
  }
  std::mt19937_64 rng(problem_seed_ ^ 0x676f616c736f6cull);
  ArmModel::IkOptions options = settings_.snap_ik;
  options.restarts = 0;
  for (int k = 0; k < settings_.snap_goal_solutions; ++k) {
    for (std::size_t j = 0; j < n; ++j)
      qc_[j] =
          std::uniform_real_distribution<double>(continuous_.lower[j], continuous_.upper[j])(rng);
    if (!arm_->ik(goal_.pose, qc_.data(), options, rng, qb_.data())) continue;
    int32_t* s = goal_scratch_.data();
    lattice_.from_radians(qb_.data(), s);
    lattice_.clamp(s);
    if (satisfies_goal(s) && state_free(s)) goal_solutions_.insert(goal_solutions_.end(), s, s + n);
  }
  goal_solutions_ready_ = true;
  if (uses_elbow_) {
    // SMPL's multi-frame idea: a second Dijkstra, for the elbow, from every goal solution's elbow
    // at once, so the queue is pulled toward postures whose elbow sits where a goal posture's
    // does. Runs here, at the goal's first evaluation, in the trial's time.
    const auto t0 = std::chrono::steady_clock::now();
    elbow_seeds_.clear();
    for (std::size_t i = 0; i < goal_solutions_.size() / n; ++i)
      elbow_seeds_.push_back(elbow_position(goal_solutions_.data() + i * n));
    elbow_workspace_->set_goals(elbow_seeds_.data(), elbow_seeds_.size(), settings_.inflation);
    elbow_setup_seconds_ =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
}

void ArmDomain::expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const {
  if (resolution >= lattice_.resolution_count()) return;
  mra::sdk::SuccessorSink sink(out, state_words());
  int32_t* next = next_.data();
  uint32_t mask, flags;
  if (!((lattice_.space_mask(state) >> resolution) & 1u)) {
    // Only the start lies in a space whose lattice does not hold it: its successors are the
    // nearest states of that lattice (every joint rounded to the nearest multiple of the step,
    // then each joint rounded the other way in turn, when that motion is blocked).
    const std::size_t n = lattice_.dof();
    if (start_units_.empty() || !std::equal(state, state + n, start_units_.begin())) return;
    const int32_t step = lattice_.step(resolution);
    for (std::size_t flip = 0; flip <= n; ++flip) {
      // A joint already on the lattice is not flipped (that would move it a whole step).
      if (flip > 0 && state[flip - 1] % step == 0) continue;
      for (std::size_t j = 0; j < n; ++j) {
        const double exact = static_cast<double>(state[j]) / step;
        int32_t k = static_cast<int32_t>(std::lround(exact));
        if (flip == j + 1) k += exact >= k ? 1 : -1;
        next[j] = lattice_.joint(j).wraps ? wrap_units(k * step) : k * step;
      }
      // Rounded past a limit: another rounding may be inside.
      if (!lattice_.within_limits(next) || !motion_valid(state, next)) continue;
      evaluate(next, h_.data(), &mask, &flags);
      sink.push(next, lattice_.distance(state, next), h_.data(), mask, flags);
      if (flip == 0) break;
    }
    return;
  }
  for (uint32_t k = 0; k < lattice_.primitive_count(); ++k) {
    if (!lattice_.apply(state, resolution, k, next)) continue;
    if (!(settings_.lazy_edges ? lattice_point_free(next) : motion_valid(state, next))) continue;
    evaluate(next, h_.data(), &mask, &flags);
    sink.push(next, lattice_.distance(state, next), h_.data(), mask, flags);
  }
  if (snap(state, next)) {
    evaluate(next, h_.data(), &mask, &flags);
    sink.push(next, lattice_.distance(state, next), h_.data(), mask, flags);
  }
}

void ArmDomain::use_scene(int index) {
  if (index == current_scene_) return;
  if (!make_checker_)
    throw mra::sdk::Error(
        "pr2arm: a problem with its own scene needs a domain built from a config");
  const auto t0 = std::chrono::steady_clock::now();
  scene_ = index < 0 ? own_scene_ : problem_scenes_.at(static_cast<std::size_t>(index));
  checker_ = make_checker_(scene_);
  workspace_ = std::make_unique<WorkspaceDistance>(
      VoxelGrid(scene_, workspace_bounds_, settings_.voxel_size, settings_.inflation));
  if (uses_elbow_) elbow_workspace_ = std::make_unique<WorkspaceDistance>(workspace_->grid());
  current_scene_ = index;
  scene_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ArmDomain::set_goal(const GoalPose& goal) {
  goal_ = goal;
  has_goal_ = true;
  goal_point_ready_ = false;
  goal_solutions_ready_ = false;
  elbow_setup_seconds_ = 0;
  // A new goal: the snap failures of the last one say nothing.
  if (++snap_generation_ == 0) {
    std::fill(snap_failed_generation_.begin(), snap_failed_generation_.end(), 0u);
    snap_generation_ = 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  workspace_->set_goal(goal.pose.translation(),
                       std::max(goal.position_tolerance, settings_.inflation));
  setup_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ArmDomain::set_problem(const mra::sdk::Problem& problem) {
  if (problem.index >= problem_goals_.size())
    throw mra::sdk::Error("pr2arm: no problem " + std::to_string(problem.index));
  use_scene(problem_goals_[problem.index].scene);
  if (problem.start.size() != lattice_.dof() || !lattice_.within_limits(problem.start.data()))
    throw mra::sdk::Error("problem " + std::to_string(problem.index) +
                          ": the start is not a configuration within the joint limits");
  if (!state_free(problem.start.data()))
    throw mra::sdk::Error("problem " + std::to_string(problem.index) +
                          ": the start is in collision");
  problem_seed_ = mix(0x7072326172ull ^ problem.index);
  start_units_ = problem.start;
  const GoalPose& goal = problem_goals_[problem.index].goal;
  straight_ = problem_goals_[problem.index].straight;
  goal_units_.clear();
  if (goal.joint_goal()) {
    goal_units_.resize(lattice_.dof());
    lattice_.from_radians(goal.joints.data(), goal_units_.data());
    lattice_.clamp(goal_units_.data());
    goal_slack_ = 0;
    for (std::size_t j = 0; j < lattice_.dof(); ++j)
      goal_slack_ += goal.joint_tolerance[j] +
                     std::abs(joint_difference(goal.joints[j], arm::to_radians(goal_units_[j]),
                                               lattice_.joint(j).wraps));
  }
  set_goal(goal);
  checks_at_set_ = checker_->state_checks();
  snaps_tried_ = snaps_made_ = snaps_to_goal_set_ = snap_no_ik_ = snap_not_goal_ = snap_blocked_ =
      0;
  // Each trial starts with an empty collision-check cache: its time must not depend on the
  // trials before it.
  if (++point_generation_ == (1u << 31)) {
    std::fill(point_cache_tags_.begin(), point_cache_tags_.end(), 0u);
    point_generation_ = 1;
  }
  point_cache_hits_ = 0;
  closest_goal_ = std::numeric_limits<double>::infinity();
}

std::string ArmDomain::goal_text(const GoalPose& goal) const {
  const Eigen::Vector3d p = goal.pose.translation();
  const Eigen::Vector3d rpy = rpy_from_rotation(goal.pose.linear());
  char text[160];
  std::snprintf(text, sizeof text,
                "tip (%.4f, %.4f, %.4f) rpy (%.4f, %.4f, %.4f) +/- %.4g m, %.4g rad", p.x(), p.y(),
                p.z(), rpy[0], rpy[1], rpy[2], goal.position_tolerance, goal.orientation_tolerance);
  return text;
}

std::string ArmDomain::state_to_text(const int32_t* state) const {
  std::string text;
  char word[32];
  for (std::size_t j = 0; j < lattice_.dof(); ++j) {
    std::snprintf(word, sizeof word, "%s%.6f", j ? " " : "", to_radians(state[j]));
    text += word;
  }
  return text;
}

std::vector<uint32_t> ArmDomain::smooth(const int32_t* states, uint32_t count,
                                        uint64_t seed) const {
  const std::size_t n = lattice_.dof();
  auto at = [&](uint32_t i) { return states + static_cast<std::size_t>(i) * n; };
  std::mt19937_64 rng(seed);
  return shortcut(
      count, [&](uint32_t i, uint32_t j) { return lattice_.distance(at(i), at(j)); },
      [&](uint32_t i, uint32_t j) { return motion_valid(at(i), at(j)); },
      settings_.smoothing_attempts, rng);
}

std::vector<int32_t> ArmDomain::smooth_states(const int32_t* states, uint32_t count,
                                              uint64_t seed) const {
  const std::size_t n = lattice_.dof();
  auto at = [&](uint32_t i) { return states + static_cast<std::size_t>(i) * n; };
  const std::vector<uint32_t> kept = smooth(states, count, seed);
  std::vector<int32_t> path;
  for (uint32_t i : kept) path.insert(path.end(), at(i), at(i) + n);
  if (settings_.smoothing_partial_attempts == 0 || kept.size() < 2) return path;
  // The shortcut path's few straight segments cut into waypoints again (no more than the raw
  // path had), so single joints can be straightened across them, then whole waypoints dropped
  // where that became cheaper.
  auto valid = [&](const int32_t* a, const int32_t* b) { return motion_valid(a, b); };
  std::mt19937_64 rng(mix(seed ^ 0x7061727469616cull));
  path = densify(lattice_, path, count, valid);
  partial_shortcut(lattice_, path, valid, settings_.smoothing_partial_attempts, rng);
  const uint32_t m = static_cast<uint32_t>(path.size() / n);
  auto pat = [&](uint32_t i) { return path.data() + static_cast<std::size_t>(i) * n; };
  const std::vector<uint32_t> again = shortcut(
      m, [&](uint32_t i, uint32_t j) { return lattice_.distance(pat(i), pat(j)); },
      [&](uint32_t i, uint32_t j) { return motion_valid(pat(i), pat(j)); }, 0, rng);
  std::vector<int32_t> out;
  for (uint32_t i : again) out.insert(out.end(), pat(i), pat(i) + n);
  return out;
}

void ArmDomain::post_process(mra_post_process_request& request) const {
  const std::size_t n = lattice_.dof();
  const std::vector<int32_t> path =
      smooth_states(request.path_states, request.path_count, request.seed);
  double cost = 0;
  const std::size_t count = path.size() / n;
  for (std::size_t i = 0; i < count; ++i) {
    std::copy(path.data() + i * n, path.data() + (i + 1) * n, request.processed_states + i * n);
    if (i) cost += lattice_.distance(path.data() + (i - 1) * n, path.data() + i * n);
  }
  request.processed_count = static_cast<uint32_t>(count);
  request.processed_cost = cost;
}

const std::vector<const char*>& ArmDomain::trial_stat_names() {
  static const std::vector<const char*> names{
      "collision_checks",  "heuristic_setup_s", "snap_attempts", "snaps",
      "snap_no_ik",        "snap_not_goal",     "snap_blocked",  "closest_goal_m",
      "snaps_to_goal_set", "goal_solutions",    "elbow_setup_s", "check_cache_hits",
      "straight_solvable"};
  return names;
}

void ArmDomain::trial_stats(double* values) const {
  values[0] = static_cast<double>(checker_->state_checks() - checks_at_set_);
  values[1] = setup_seconds_;
  values[2] = static_cast<double>(snaps_tried_);
  values[3] = static_cast<double>(snaps_made_);
  values[4] = static_cast<double>(snap_no_ik_);
  values[5] = static_cast<double>(snap_not_goal_);
  values[6] = static_cast<double>(snap_blocked_);
  values[7] = std::isfinite(closest_goal_) ? closest_goal_ : -1.0;
  values[8] = static_cast<double>(snaps_to_goal_set_);
  values[9] =
      goal_solutions_ready_ ? static_cast<double>(goal_solutions_.size() / lattice_.dof()) : -1.0;
  values[10] = elbow_setup_seconds_;
  values[11] = static_cast<double>(point_cache_hits_);
  values[12] = static_cast<double>(straight_);
}

}  // namespace mra::arm
