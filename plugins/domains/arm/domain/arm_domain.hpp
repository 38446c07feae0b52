// The arm domain, behind both plugins (`arm` for any URDF chain, `pr2arm` with the PR2's
// defaults): a serial arm on the paper's multi-resolution joint lattice (27, 9 and 3 degree
// primitives by default), a 6-DoF end-effector goal pose with tolerances or a joint goal, an
// adaptive IK "snap" successor near the goal, heuristics (joint-space admissible ones and a
// workspace Dijkstra, each with or without an orientation term), seeded random problems,
// shortcut smoothing and pictures.
//
// The robot (kinematics, collision, scenes) is model/arm_model.hpp; this class sees it through
// that contract only. The (Config, Host) constructor loads it from the experiment's keys
// (config.cpp); the other one takes ready parts, so tests can use any ArmModel.
#pragma once

#include <mra/abi/domain.h>
#include <mra/abi/draft/trajectory_file.h>
#include <mra/abi/ext/post_process.h>
#include <mra/abi/ext/render_png.h>
#include <mra/sdk/config.hpp>
#include <mra/sdk/domain.hpp>
#include <mra/sdk/host.hpp>

#include "arm_model.hpp"
#include "lattice.hpp"
#include "workspace.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace mra::arm {

// What a goal is: the tip link's pose, within a position and an orientation tolerance.
// A joint-space goal (MoveIt's joint_constraints) also sets `joints`: the goal configuration
// (radians), each joint within its `joint_tolerance`; `pose` is then that configuration's tip
// pose, which the workspace heuristics aim at.
struct GoalPose {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double position_tolerance = 0.015;    // metres
  double orientation_tolerance = 0.05;  // radians
  std::vector<double> joints;
  std::vector<double> joint_tolerance;
  bool joint_goal() const { return !joints.empty(); }
};

// Everything the domain's keys set besides the robot and the scene.
struct Settings {
  std::vector<int32_t> steps{3 * kUnitsPerDegree, 9 * kUnitsPerDegree, 27 * kUnitsPerDegree};
  double motion_step = 3 * kPi / 180;  // radians between collision-checked configurations
  // The domain's heuristics in order (index 0 is the anchor's), of ArmDomain::known_heuristics():
  // "tip_distance", "bfs3d", "pose_distance" (max of tip_distance and the orientation term,
  // admissible), "bfs3d_pose" (bfs3d plus the orientation term) and "goal_joints" (the Manhattan
  // joint distance to the nearest collision-free IK solution of the goal pose, times
  // goal_joints_weight, inadmissible), "bfs3d_pose_joints" (bfs3d_pose plus goal_joints) and
  // "bfs3d_pose_elbow" (bfs3d_pose plus elbow_weight x the elbow's workspace Dijkstra distance to
  // the nearest goal solution's elbow / max_tip_lever, inadmissible).
  std::vector<std::string> heuristics{"tip_distance", "bfs3d"};
  // bfs3d_pose = bfs3d + orientation_weight x the orientation term (0.5: of 0.25, 0.5, 1 and 2
  // on 10 problems per scene, the fastest with every problem solved; docs/pr2arm.md).
  double orientation_weight = 0.5;
  // goal_joints = goal_joints_weight x the Manhattan distance to the nearest goal solution.
  double goal_joints_weight = 1.0;
  // bfs3d_pose_elbow = bfs3d_pose + elbow_weight x the elbow distance / max_tip_lever; the elbow
  // is link_origins()[elbow_frame] (4: the child link of the fourth chain joint, the PR2's
  // r_elbow_flex_link, whose origin is the elbow).
  double elbow_weight = 1.0;
  double elbow_radius = 0.3;  // metres of the tip from the goal position
  double elbow_cap = 1.0;     // metres
  int elbow_frame = 4;
  // Lazy edge evaluation (the draft mra.lazy_edges/1-draft): expand checks a lattice
  // successor's configuration only, and the search checks the motion to it (edge_valid) when it
  // expands the successor or returns a path through it. The joint goal's snap motion likewise;
  // a pose goal's snap checks its motion at once (which IK solution to take depends on it).
  // Default: on for arm, off for pr2arm.
  bool lazy_edges = false;
  // Workspace Dijkstra.
  double voxel_size = 0.02;
  double inflation = 0.04;
  bool has_bounds = false;
  Eigen::AlignedBox3d bounds;  // default: the arm's reach around its first chain link
  // Goal tolerances (problems may override).
  double position_tolerance = 0.015;
  double orientation_tolerance = 0.05;
  // Snap: IK toward the goal pose from states whose tip is this close to the goal position.
  double snap_distance = 0.15;
  // Joint goals: a state within this Manhattan joint distance (radians) of the goal configuration
  // tries the straight motion to it (the snap successor, which is the goal itself).
  double snap_joint_distance = 1.0;
  // IK options of the snap; its `restarts` are further attempts from the state jittered by
  // snap_jitter radians (standard deviation per joint), not from random configurations.
  ArmModel::IkOptions snap_ik{0.002, 0.01, 0, 100};
  double snap_jitter = 0.1;
  // When IK from the state gives no valid snap: straight motions to the snap_goal_candidates
  // nearest (Manhattan) of snap_goal_solutions collision-free IK solutions of the goal pose from
  // random seeds, found at the first snap attempt of a goal (in the trial's time).
  int snap_goal_solutions = 32;
  int snap_goal_candidates = 2;
  // Goal poses of list problems must have a collision-free IK solution; tries this many seeds.
  int goal_ik_attempts = 40;
  // Shortcut smoothing: random shortcuts of whole waypoints, then partial ones of single joints.
  uint32_t smoothing_attempts = 200;
  uint32_t smoothing_partial_attempts = 400;
  int picture_size = 640;  // pixels per view
};

class ArmDomain {
 public:
  // Which plugin: `pr2arm` (the PR2's right arm by default) or `arm` (any URDF chain; no robot
  // defaults, the scene may come from the problems).
  enum class Flavor { pr2, arm };
  // From the experiment's domain keys (config.cpp): loads the URDF and the scene, builds the
  // collision checker. Throws mra::sdk::Error naming the key or file.
  ArmDomain(const mra::sdk::Config& config, const mra::sdk::Host& host,
            Flavor flavor = Flavor::pr2);
  // From ready parts (tests, tools). The checker must check against `scene`.
  ArmDomain(std::unique_ptr<ArmModel> arm, Scene scene, std::unique_ptr<CollisionChecker> checker,
            Settings settings, const mra::sdk::Host& host = mra::sdk::Host());
  ~ArmDomain();

  // ---- The search engine's domain concept ------------------------------------------------
  uint32_t state_words() const { return static_cast<uint32_t>(lattice_.dof()); }
  uint32_t max_successors() const { return lattice_.primitive_count() + 1; }
  const std::vector<std::string>& resolution_names() const { return resolution_names_; }
  uint32_t heuristic_count() const { return static_cast<uint32_t>(heuristic_kinds_.size()); }
  void expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const;
  // Lazy edges (Settings::lazy_edges): the motion check expand left to the search.
  bool lazy_edges() const { return settings_.lazy_edges; }
  bool edge_valid(const int32_t* from, const int32_t* to) const { return motion_valid(from, to); }
  void evaluate(const int32_t* state, double* h, uint32_t* space_mask, uint32_t* flags) const;

  // ---- Host-facing -------------------------------------------------------------------------
  const std::vector<std::string>& heuristic_names() const { return settings_.heuristics; }
  std::vector<mra::sdk::Problem> load_problems(const mra::sdk::Config& problems);
  void set_problem(const mra::sdk::Problem& problem);
  std::string state_to_text(const int32_t* state) const;  // joint angles in radians
  void render_png(const mra_render_request& request) const;
  void post_process(mra_post_process_request& request) const;
  // The draft mra.trajectory_file/1-draft: STEM.yaml (the processed path where there is one, else
  // the raw one) and STEM-raw.yaml, MoveIt joint_trajectory YAML (moveit.cpp).
  void write_trajectory_file(const mra_trajectory_request& request) const;
  // Counters of the current problem (since set_problem), in post_process.h's order.
  void trial_stats(double* values) const;
  static const std::vector<const char*>& trial_stat_names();

  // ---- Queries (tests, tools) --------------------------------------------------------------
  const Lattice& lattice() const { return lattice_; }
  const ArmModel& arm() const { return *arm_; }
  CollisionChecker& checker() const { return *checker_; }
  const Scene& scene() const { return scene_; }
  const Settings& settings() const { return settings_; }
  const WorkspaceDistance& workspace() const { return *workspace_; }
  // The elbow's workspace Dijkstra, seeded at the goal solutions' elbows (multi-source), set up
  // with them; null unless a heuristic uses it.
  const WorkspaceDistance* elbow_workspace() const { return elbow_workspace_.get(); }
  const GoalPose& goal() const { return goal_; }
  // Makes `goal` current directly (tests); runs the workspace Dijkstra.
  void set_goal(const GoalPose& goal);
  bool satisfies_goal(const int32_t* state) const;
  // Heuristic values of `state`, in heuristic_names() order.
  void heuristics(const int32_t* state, double* h) const;
  // Joint-space admissible: max(0, |tip - goal| - position tolerance) / max_tip_lever.
  double tip_distance_heuristic(const Eigen::Vector3d& tip) const;
  double bfs_heuristic(const Eigen::Vector3d& tip) const;
  // max(0, orientation error - orientation tolerance), radians: a tip rotation by an angle a
  // needs joint motion of at least a (each revolute joint turns the tip frame by its own motion,
  // and the rotation angle is a metric), so it is admissible and consistent for the Manhattan cost.
  double orientation_heuristic(const Eigen::Isometry3d& tip_pose) const;
  // goal_joints: the Manhattan joint distance (radians, the edge cost's metric) from `state` to
  // the nearest of the goal pose's collision-free IK solutions (goal_solutions()), so it guides
  // the whole arm into a posture that reaches the goal, not only the tip. Not admissible (the
  // solutions are a sample of the goal's configurations) but consistent: a minimum of Manhattan
  // distances changes by at most an edge's cost along the edge. Needs goal solutions
  // (heuristics_at gives bfs3d_pose without any).
  double goal_joints_heuristic(const int32_t* state) const;
  // The elbow's position (link_origins()[elbow_frame]) at `state`.
  Eigen::Vector3d elbow_position(const int32_t* state) const;
  // The elbow term of bfs3d_pose_elbow, before its weight: the elbow's workspace Dijkstra
  // distance from `state`'s elbow to the nearest goal solution's elbow, divided by
  // max_tip_lever (the units of bfs3d). 0 without goal solutions or without an elbow heuristic.
  double elbow_heuristic(const int32_t* state) const;
  // What bfs3d_pose_elbow adds, before elbow_weight: elbow_heuristic capped at elbow_cap / L, and
  // that cap wherever the tip is further than elbow_radius from the goal position; 0 without
  // goal solutions (bfs3d_pose_elbow is then bfs3d_pose).
  double elbow_term(const Eigen::Vector3d& tip, const int32_t* state) const;
  // The goal pose's collision-free IK solutions on units (dof() words each, concatenated), found
  // on first use after set_goal (the first goal_joints evaluation or snap), in the trial's time.
  const std::vector<int32_t>& goal_solutions() const;
  // The heuristic names a config may list, and them as "a, b, c" for error messages.
  static const std::vector<std::string>& known_heuristics();
  static std::string known_heuristics_text();
  // The snap successor of `state` into `out`, or false when there is none (too far, no IK, not
  // free). Deterministic: its IK restarts are seeded from the state and the problem.
  bool snap(const int32_t* state, int32_t* out) const;
  // Whether the straight joint motion a -> b is free: b and the configurations between, at most
  // motion_step apart in the sum of the joint motions (a is a state the domain produced, free).
  bool motion_valid(const int32_t* a, const int32_t* b) const;
  // Indices of the smoothed path's waypoints among `count` states (start and goal kept).
  std::vector<uint32_t> smooth(const int32_t* states, uint32_t count, uint64_t seed) const;
  // The processed path (post_process): smooth(), then, with smoothing_partial_attempts, partial
  // shortcuts of single joints over the shortcut path cut into waypoints again (smoothing.hpp)
  // and a last greedy shortcut pass. At most `count` states, start and goal kept.
  std::vector<int32_t> smooth_states(const int32_t* states, uint32_t count, uint64_t seed) const;
  // Whether RRT-Connect joins `start` (radians) to one of the `goals` (radians, dof() each,
  // concatenated) within `samples` random samples, under the motion check of the continuous
  // space (continuous.cpp). Seeded. Returns the samples used, or -1 when it did not connect.
  long connect(const double* start, const std::vector<double>& goals, uint32_t samples,
               uint64_t seed) const;
  // How many drawn problems the last load_problems refused (connect failed).
  long long refused_problems() const { return refused_problems_; }
  double setup_seconds() const { return setup_seconds_; }

  // ---- mra.continuous_space/1 (continuous.cpp): the joint space, the lattice's checks -------
  const mra::sdk::ContinuousSpace& continuous_space() const { return continuous_; }
  void state_to_point(const int32_t* state, double* point) const;
  bool point_valid(const double* point) const;
  bool motion_valid(const double* from, const double* to) const;
  double motion_cost(const double* from, const double* to) const;
  mra::sdk::ContinuousGoal continuous_goal() const;
  double goal_distance(const double* point) const;
  bool sample_goal(uint64_t draw, double* point) const;
  void post_process_points(mra_post_process_points_request& request) const;

  // ---- mra.projection/1 (projection.cpp): the tip's cell of the workspace voxel grid --------
  mra::sdk::ProjectionInfo projection_info() const;
  void project(const int32_t* state, int32_t* low) const;
  uint32_t lift(const int32_t* low, uint32_t capacity, int32_t* states) const;
  uint32_t expand_low(const int32_t* low, uint32_t capacity, int32_t* states, double* costs) const;
  double low_heuristic(const int32_t* low) const;
  double low_distance(const int32_t* a, const int32_t* b) const;
  void goal_projection(int32_t* low) const;

 private:
  // In known_heuristics()' order.
  enum class HeuristicKind {
    tip_distance,
    bfs3d,
    pose_distance,
    bfs3d_pose,
    goal_joints,
    bfs3d_pose_joints,
    bfs3d_pose_elbow,
    bfs3d_pose_joints_elbow
  };
  struct ProblemGoal {
    GoalPose goal;
    int scene = -1;  // index into problem_scenes_, -1: the domain's own scene
    // Random problems: 1 when one straight joint motion joins the start to one of the goal's
    // configurations (the drawn one, free IK solutions of its pose), else 0; -1 not tested.
    int straight = -1;
  };

  void finish_setup();
  std::vector<mra::sdk::Problem> load_random(const mra::sdk::Config& problems);
  std::vector<mra::sdk::Problem> load_list(const mra::sdk::Config& problems);
  std::string goal_text(const GoalPose& goal) const;
  bool state_free(const int32_t* s) const;
  void heuristics_at(const int32_t* state, const Eigen::Isometry3d& tip_pose, double* h) const;
  double orientation_error(const Eigen::Isometry3d& tip_pose) const;  // radians to the goal's
  bool pose_satisfies_goal(const Eigen::Isometry3d& pose) const;
  void setup_continuous();  // continuous.cpp, from finish_setup

  // The continuous space (continuous.cpp): bounds, wraps; the current goal's valid point, found
  // on first use after set_goal.
  mra::sdk::ContinuousSpace continuous_;
  mutable std::vector<double> goal_point_, cq_;
  mutable bool goal_point_ready_ = false;

  mra::sdk::Host host_;
  std::unique_ptr<ArmModel> arm_;
  Scene scene_;
  std::unique_ptr<CollisionChecker> checker_;
  Settings settings_;
  Lattice lattice_;
  std::vector<std::string> resolution_names_;
  std::vector<HeuristicKind> heuristic_kinds_;
  bool uses_goal_joints_ = false;  // some heuristic needs the goal solutions
  bool uses_elbow_ = false;
  std::unique_ptr<WorkspaceDistance> workspace_;
  // A copy of workspace_'s grid, searched from the goal solutions' elbows when they are found.
  std::unique_ptr<WorkspaceDistance> elbow_workspace_;
  mutable std::vector<Eigen::Vector3d> elbow_seeds_;
  mutable double elbow_setup_seconds_ = 0;  // the current goal's elbow Dijkstra
  double lever_ = 1.0;

  std::vector<ProblemGoal> problem_goals_;
  // MoveIt problems (moveit.cpp): their scenes, and which one the checker and the workspace grid
  // were built for (-1: the domain's own). A new scene builds both again, with collision_spec_.
  std::vector<mra::sdk::Problem> load_moveit(const mra::sdk::Config& problems);
  void use_scene(int index);
  std::function<std::unique_ptr<CollisionChecker>(const Scene&)> make_checker_;
  // load_moveit, which lives with the plugin (it reads meshes through the model library).
  std::function<std::vector<mra::sdk::Problem>(const mra::sdk::Config&)> moveit_loader_;
  Scene own_scene_;
  std::vector<Scene> problem_scenes_;
  Eigen::AlignedBox3d workspace_bounds_;
  double scene_seconds_ = 0;  // the last scene switch's checker and voxel grid
  // What the config constructor loaded, for MoveIt problems: the SRDF group's name ("" when the
  // chain was given by links), the robot (rebuilt when a request holds the joints off the chain
  // elsewhere) and the packages for mesh URIs.
  std::string group_name_;
  RobotSpec robot_spec_;
  int current_scene_ = -1;
  // The goal configuration on units (joint goals), and the problem's start (whose space mask is
  // every resolution's, so an off-lattice start enters every queue; expand then moves it onto
  // the lattice).
  std::vector<int32_t> goal_units_, start_units_;
  double goal_slack_ = 0;  // radians: how far (Manhattan) a goal state may lie from goal_units_
  bool joint_goal_reached(const int32_t* state) const;
  long long refused_problems_ = 0;
  int straight_ = -1;  // the current problem's ProblemGoal::straight
  GoalPose goal_;
  bool has_goal_ = false;
  uint64_t problem_seed_ = 0;
  double setup_seconds_ = 0;  // the last set_problem's workspace Dijkstra
  uint64_t checks_at_set_ = 0;
  mutable uint64_t snaps_tried_ = 0, snaps_made_ = 0, snaps_to_goal_set_ = 0;
  // Why snaps failed: no IK solution, a solution off the limits or the goal, a blocked motion.
  mutable uint64_t snap_no_ik_ = 0, snap_not_goal_ = 0, snap_blocked_ = 0;
  mutable double closest_goal_ = 0;  // the least tip-to-goal distance of an evaluated state

  // The states whose snap failed for the current goal, direct-mapped by their hash (a slot is
  // valid when its generation is the goal's): a state expanded again is not snapped again.
  static constexpr std::size_t kSnapCacheSlots = std::size_t{1} << 15;
  mutable std::vector<int32_t> snap_failed_states_;
  mutable std::vector<uint32_t> snap_failed_generation_;
  uint32_t snap_generation_ = 0;

  // Whether the configuration `units` is free, remembered for the current problem. Every sample
  // of a lattice motion (one joint by a multiple of the motion step) is a point of the finest
  // lattice, and the same points come back as the ends and inner samples of many motions (a
  // state's neighbours all check it; a 27-degree motion passes eight 3-degree points). The cache
  // is direct-mapped by the configuration's hash, so its memory is fixed (2^16 slots, 2 MiB: as
  // fast as 2^20, 32 MiB, which remembered a quarter more); a slot holds the configuration and
  // generation << 1 | free, valid when the generation is the problem's.
  bool lattice_point_free(const int32_t* units) const;
  static constexpr std::size_t kPointCacheSlots = std::size_t{1} << 16;
  mutable std::vector<int32_t> point_cache_states_;
  mutable std::vector<uint32_t> point_cache_tags_;
  uint32_t point_generation_ = 0;
  mutable uint64_t point_cache_hits_ = 0;
  mutable std::vector<int32_t> sample_;

  // The goal pose's collision-free IK solutions on units (snap_goal_solutions seeds), found on
  // the first snap attempt after set_goal.
  void find_goal_solutions() const;
  mutable std::vector<int32_t> goal_solutions_, goal_scratch_;
  mutable bool goal_solutions_ready_ = false;
  mutable std::vector<std::pair<double, std::size_t>> nearest_goals_;

  // Scratch for the hot path, sized once: expand and evaluate allocate nothing.
  mutable std::vector<double> qa_, qb_, qc_, qe_, from_, to_;
  mutable std::vector<int32_t> next_;
  mutable std::vector<double> h_;
  // The forward kinematics of evaluate, heuristics and the elbow term (which reads the frames
  // evaluate computed): the successors of one state differ from it (and from each other) in one
  // joint, so each recomputes the frames from that joint on.
  mutable std::optional<FrameCache> evaluate_frames_;
};

}  // namespace mra::arm
