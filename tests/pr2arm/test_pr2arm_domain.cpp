// The pr2arm domain's logic with the real PR2 kinematics (model/) and a collision checker of
// this test's own (points along the arm's links against the scene's shapes), so the lattice,
// heuristics, snap, problems and smoothing are tested apart from the Bullet checker.
#include <catch2/catch.hpp>

#include <arm_domain.hpp>
#include <lattice.hpp>
#include <mra/loader/config_tree.hpp>
#include <smoothing.hpp>
#include <support/png_rgb.hpp>
#include <support/png_text.hpp>
#include <support/pr2_data.hpp>
#include <support/shared_data.hpp>
#include <workspace.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>

#include <unistd.h>

using namespace mra::arm;
namespace fs = std::filesystem;

namespace {

using mra::test::have_pr2;

// Points every 2 cm along the chain's links from the shoulder on, each a ball of `radius_`,
// against the scene's shapes; limits from the model. Simple and independent of model/'s
// Bullet checker.
class PointChecker : public CollisionChecker {
 public:
  PointChecker(const ArmModel& arm, const Scene& scene, double radius = 0.04)
      : arm_(arm), scene_(scene), radius_(radius) {}
  bool state_free(const double* q) override {
    ++checks_;
    for (std::size_t j = 0; j < arm_.dof(); ++j) {
      const JointInfo& info = arm_.joints()[j];
      if (!info.wraps && (q[j] < info.lower - 1e-9 || q[j] > info.upper + 1e-9)) return false;
    }
    arm_.link_origins(q, origins_);
    for (std::size_t i = 1; i + 1 < origins_.size(); ++i) {
      const Eigen::Vector3d a = origins_[i], b = origins_[i + 1];
      const int n = std::max(1, static_cast<int>((b - a).norm() / 0.02));
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector3d p = a + (b - a) * (double(k) / n);
        for (const Shape& s : scene_.shapes)
          if (distance_to_shape(s, p) < radius_) return false;
      }
    }
    return true;
  }
  bool motion_free(const double* a, const double* b, double max_step) override {
    const std::size_t n = arm_.dof();
    double largest = 0;
    std::vector<double> d(n), q(n);
    for (std::size_t j = 0; j < n; ++j) {
      d[j] = arm_.joints()[j].wraps ? wrap_radians(b[j] - a[j]) : b[j] - a[j];
      largest = std::max(largest, std::abs(d[j]));
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(largest / max_step)));
    for (int i = 0; i <= steps; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        q[j] = a[j] + d[j] * i / steps;
        if (arm_.joints()[j].wraps) q[j] = wrap_radians(q[j]);
      }
      if (!state_free(q.data())) return false;
    }
    return true;
  }
  std::vector<std::pair<std::string, std::string>> disabled_pairs() const override { return {}; }
  std::uint64_t state_checks() const override { return checks_; }
  std::vector<std::pair<std::string, std::string>> contacts(const double*) override { return {}; }

 private:
  const ArmModel& arm_;
  const Scene& scene_;
  double radius_;
  std::uint64_t checks_ = 0;
  std::vector<Eigen::Vector3d> origins_;
};

Shape box(const std::string& name, Eigen::Vector3d size, Eigen::Vector3d position) {
  Shape s;
  s.kind = Shape::Kind::box;
  s.name = name;
  s.size = size;
  s.pose = Eigen::Isometry3d(Eigen::Translation3d(position));
  return s;
}

// A table in front of the robot and a post beside it.
Scene table_scene() {
  Scene scene;
  scene.name = "table";
  scene.shapes.push_back(box("table", {0.6, 1.2, 0.05}, {0.75, -0.2, 0.55}));
  Shape post;
  post.kind = Shape::Kind::cylinder;
  post.name = "post";
  post.radius = 0.05;
  post.length = 1.0;
  post.pose = Eigen::Isometry3d(Eigen::Translation3d(0.6, -0.6, 1.0));
  scene.shapes.push_back(post);
  return scene;
}

// The checker holds references to the arm and the scene: the holder keeps the scene where the
// checker can see it (the domain keeps its own copy).
struct Holder {
  std::unique_ptr<Scene> scene;
  std::unique_ptr<ArmDomain> domain;
};

// PointChecker, and every configuration with the shoulder pan within 0.1 rad of -0.8 is blocked:
// the free space falls apart into two pieces no motion joins (pan below -0.9, pan above -0.7).
class BandChecker : public PointChecker {
 public:
  using PointChecker::PointChecker;
  bool state_free(const double* q) override {
    return std::abs(q[0] + 0.8) >= 0.1 && PointChecker::state_free(q);
  }
};

// The domain's problems from a `problems` mapping written as YAML.
std::vector<mra::sdk::Problem> load_problems(ArmDomain& d, const std::string& yaml) {
  mra::loader::ConfigTree tree("problems.yaml", "");
  mra::loader::ConfigTree::parse_into(tree, yaml);
  const mra_config view = tree.view();
  return d.load_problems(mra::sdk::Config(view));
}

Holder build(Scene scene, Settings settings = Settings(), bool band = false) {
  Holder h;
  h.scene = std::make_unique<Scene>(std::move(scene));
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const ArmModel& arm_ref = *arm;
  std::unique_ptr<CollisionChecker> checker =
      band ? std::make_unique<BandChecker>(arm_ref, *h.scene)
           : std::make_unique<PointChecker>(arm_ref, *h.scene);
  h.domain = std::make_unique<ArmDomain>(std::move(arm), *h.scene, std::move(checker), settings);
  return h;
}

std::vector<int32_t> random_lattice_state(const Lattice& lattice, std::size_t r,
                                          std::mt19937_64& rng) {
  std::vector<int32_t> s(lattice.dof());
  const int32_t step = lattice.step(r);
  for (std::size_t j = 0; j < lattice.dof(); ++j) {
    const Lattice::Joint& joint = lattice.joint(j);
    const int32_t lo = joint.wraps ? -kHalfTurn : joint.lower;
    const int32_t hi = joint.wraps ? kHalfTurn - 1 : joint.upper;
    s[j] = step * std::uniform_int_distribution<int32_t>(
                      static_cast<int32_t>(std::ceil(double(lo) / step)),
                      static_cast<int32_t>(std::floor(double(hi) / step)))(rng);
  }
  return s;
}

// When the lattice state g is collision-free, sets the goal to its tip pose (written to `goal`)
// and returns true.
bool set_goal_at_free_state(ArmDomain& d, const std::vector<int32_t>& g, GoalPose& goal) {
  std::vector<double> q(7);
  d.lattice().to_radians(g.data(), q.data());
  if (!d.checker().state_free(q.data())) return false;
  goal.pose = d.arm().tip_pose(q.data());
  d.set_goal(goal);
  return true;
}

// Sets a goal pose out of the arm's reach (IK finds no solution for it) and writes the domain's
// heuristics at the all-zero state to h.
void heuristics_with_goal_out_of_reach(ArmDomain& d, double* h) {
  GoalPose far;
  far.pose = Eigen::Isometry3d(Eigen::Translation3d(2.5, -0.2, 0.9));
  d.set_goal(far);
  const std::vector<int32_t> zero(7, 0);
  d.heuristics(zero.data(), h);
  CHECK(d.goal_solutions().empty());
}

}  // namespace

TEST_CASE("lattice: 14 primitives per resolution, one joint by one step each", "[pr2arm]") {
  std::vector<Lattice::Joint> joints(7);
  for (auto& j : joints) j = {-9000, 9000, false};
  joints[4].wraps = true;
  Lattice lattice(joints, {300, 900, 2700});
  REQUIRE(lattice.primitive_count() == 14);
  const std::vector<int32_t> s{0, 2700, -2700, 5400, 0, 0, 8100};
  std::vector<int32_t> out(7);
  for (std::size_t r = 0; r < 3; ++r)
    for (uint32_t k = 0; k < 14; ++k) {
      const bool ok = lattice.apply(s.data(), r, k, out.data());
      const std::size_t j = k / 2;
      // Only joint 6 at +27 degrees (8100 + 2700 = 10800) leaves its limit of 90 degrees.
      if (j == 6 && (k & 1) && r == 2) {
        CHECK_FALSE(ok);
        continue;
      }
      REQUIRE(ok);
      for (std::size_t i = 0; i < 7; ++i)
        CHECK(out[i] == (i == j ? s[i] + ((k & 1) ? 1 : -1) * lattice.step(r) : s[i]));
      CHECK(lattice.distance(s.data(), out.data()) == Approx(lattice.step(r) * kRadiansPerUnit));
    }
}

TEST_CASE("lattice: states of the coarse lattices are the same words on the finer ones",
          "[pr2arm]") {
  std::vector<Lattice::Joint> joints(7, Lattice::Joint{-18000, 18000, false});
  Lattice lattice(joints, {300, 900, 2700});
  const std::vector<int32_t> coarse{2700, -5400, 0, 8100, 2700, 0, -2700};
  CHECK(lattice.space_mask(coarse.data()) == 0b111u);
  const std::vector<int32_t> middle{900, -5400, 0, 8100, 2700, 0, -2700};
  CHECK(lattice.space_mask(middle.data()) == 0b011u);
  const std::vector<int32_t> fine{300, -5400, 0, 8100, 2700, 0, -2700};
  CHECK(lattice.space_mask(fine.data()) == 0b001u);
  const std::vector<int32_t> off{301, -5400, 0, 8100, 2700, 0, -2700};
  CHECK(lattice.space_mask(off.data()) == 0u);
  // Three 9-degree moves and nine 3-degree moves reach the same state as one 27-degree move.
  std::vector<int32_t> a = coarse, b = coarse, c(7), tmp(7);
  REQUIRE(lattice.apply(coarse.data(), 2, 1, c.data()));
  for (int i = 0; i < 3; ++i) {
    REQUIRE(lattice.apply(a.data(), 1, 1, tmp.data()));
    a = tmp;
  }
  for (int i = 0; i < 9; ++i) {
    REQUIRE(lattice.apply(b.data(), 0, 1, tmp.data()));
    b = tmp;
  }
  CHECK(a == c);
  CHECK(b == c);
  CHECK(lattice.space_mask(c.data()) == 0b111u);
  // Misnested resolutions are refused.
  CHECK_THROWS_AS(Lattice(joints, {300, 800}), std::invalid_argument);
}

TEST_CASE("lattice: joint_difference is exactly std::remainder(b - a, 2 pi) when it wraps",
          "[pr2arm]") {
  // Its fast path replaces glibc's remainder for differences within +-2 pi; the doubles must be
  // the same, so every search is.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi), wide(-20.0, 20.0);
  const auto same = [](double a, double b) {
    const double ours = joint_difference(a, b, true), reference = std::remainder(b - a, 2 * kPi);
    return std::memcmp(&ours, &reference, sizeof ours) == 0;
  };
  int checked = 0;
  for (int n = 0; n < 200000; ++n) checked += same(angle(rng), angle(rng));
  for (int n = 0; n < 20000; ++n) checked += same(wide(rng), wide(rng));
  // The edges: differences of exactly +-pi and +-2 pi, and their neighbours.
  for (double d : {kPi, -kPi, 2 * kPi, -2 * kPi})
    for (double e : {d, std::nextafter(d, 0.0), std::nextafter(d, 2 * d)}) {
      checked += same(0.0, e);
      checked += same(-e, 0.0);
    }
  CHECK(checked == 220000 + 24);
  CHECK(joint_difference(3.0, -3.0, false) == -6.0);
}

TEST_CASE("lattice: continuous joints wrap and move the short way round", "[pr2arm]") {
  std::vector<Lattice::Joint> joints(2);
  joints[0] = {-9000, 9000, false};
  joints[1].wraps = true;
  Lattice lattice(joints, {300, 900, 2700});
  const std::vector<int32_t> s{0, 17700};
  std::vector<int32_t> out(2);
  REQUIRE(lattice.apply(s.data(), 0, 3, out.data()));  // joint 1, +3 degrees
  CHECK(out[1] == -18000);
  REQUIRE(lattice.apply(s.data(), 1, 3, out.data()));  // +9 degrees: 186 -> -174
  CHECK(out[1] == -17400);
  CHECK(lattice.distance(s.data(), out.data()) == Approx(900 * kRadiansPerUnit));
  // 360 is not a multiple of 27: across the seam a 27-degree state moves to the next state of the
  // 27-degree lattice (162 -> -162, 36 degrees), so it stays in that lattice's space.
  const std::vector<int32_t> seam{0, 16200};
  REQUIRE(lattice.apply(seam.data(), 2, 3, out.data()));
  CHECK(out[1] == -16200);
  CHECK((lattice.space_mask(out.data()) & 0b100u) != 0);
  CHECK(lattice.distance(seam.data(), out.data()) == Approx(3600 * kRadiansPerUnit));
  const std::vector<int32_t> back{0, -16200};
  REQUIRE(lattice.apply(back.data(), 2, 2, out.data()));  // joint 1, -27 degrees
  CHECK(out[1] == 16200);
  // 9 divides 360: the seam step is an ordinary one (171 -> -180).
  const std::vector<int32_t> nine{0, 17100};
  REQUIRE(lattice.apply(nine.data(), 1, 3, out.data()));
  CHECK(out[1] == -18000);
  CHECK(wrap_units(36000 + 100) == 100);
  CHECK(wrap_units(-18001) == 17999);
  CHECK(wrap_radians(kPi + 0.1) == Approx(-kPi + 0.1));
  std::vector<int32_t> from_q(2);
  const double q[2] = {0.5, 2 * kPi + 0.25};
  REQUIRE(lattice.from_radians(q, from_q.data()));
  CHECK(from_q[1] == to_units(0.25));
  // A non-wrapping joint past its limit is refused, not wrapped.
  const std::vector<int32_t> edge{9000, 0};
  CHECK_FALSE(lattice.apply(edge.data(), 0, 1, out.data()));
  CHECK(degrees_name(2700) == "27");
  CHECK(degrees_name(250) == "2.5");
}

TEST_CASE("pr2arm: heuristic 0 is admissible and consistent on random edges", "[pr2arm]") {
  if (!have_pr2()) return;
  // Both admissible heuristics as heuristic 0: tip_distance, and pose_distance with its
  // orientation term; the inadmissible one beside it only has to be non-negative.
  Settings settings;
  const bool with_orientation = GENERATE(false, true);
  if (with_orientation) settings.heuristics = {"pose_distance", "bfs3d_pose"};
  INFO("heuristics " << settings.heuristics[0] << ", " << settings.heuristics[1]);
  Holder h = build(table_scene(), settings);
  ArmDomain& d = *h.domain;
  const Lattice& lattice = d.lattice();
  std::mt19937_64 rng(5);
  std::vector<double> q(7);
  std::size_t edges = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // A goal at the tip pose of a random configuration g: h0(s) <= Manhattan(s, g) for every s.
    const std::vector<int32_t> g = random_lattice_state(lattice, 0, rng);
    lattice.to_radians(g.data(), q.data());
    GoalPose goal;
    goal.pose = d.arm().tip_pose(q.data());
    d.set_goal(goal);
    double hg[2];
    d.heuristics(g.data(), hg);
    CHECK(hg[0] == 0.0);
    CHECK(d.satisfies_goal(g.data()));
    for (int e = 0; e < 200; ++e) {
      const std::size_t r = static_cast<std::size_t>(rng() % 3);
      const std::vector<int32_t> s = random_lattice_state(lattice, r, rng);
      std::vector<int32_t> t(7);
      if (!lattice.apply(s.data(), r, static_cast<uint32_t>(rng() % 14), t.data())) continue;
      double hs[2], ht[2];
      d.heuristics(s.data(), hs);
      d.heuristics(t.data(), ht);
      const double c = lattice.distance(s.data(), t.data());
      CHECK(hs[0] <= c + ht[0] + 1e-12);
      CHECK(ht[0] <= c + hs[0] + 1e-12);
      CHECK(hs[0] <= lattice.distance(s.data(), g.data()) + 1e-12);
      CHECK(hs[1] >= 0);
      ++edges;
    }
  }
  CHECK(edges > 2000);
}

TEST_CASE("pr2arm: the orientation term sees a wrist turned the wrong way", "[pr2arm]") {
  if (!have_pr2()) return;
  Settings settings;
  settings.heuristics = {"pose_distance", "bfs3d_pose", "tip_distance", "bfs3d"};
  Holder h = build(table_scene(), settings);
  ArmDomain& d = *h.domain;
  const std::vector<int32_t> g = {-5400, 0, 0, -5400, 0, -2700, 0};
  std::vector<double> q(7);
  d.lattice().to_radians(g.data(), q.data());
  GoalPose goal;
  goal.pose = d.arm().tip_pose(q.data());
  d.set_goal(goal);
  // The wrist roll turned by 90 degrees: the tip's origin stays, its frame turns.
  std::vector<int32_t> s = g;
  s[6] = 9000;
  double hs[4], hg[4];
  d.heuristics(s.data(), hs);
  d.heuristics(g.data(), hg);
  for (double v : hg) CHECK(v == 0.0);
  CHECK(hs[2] == 0.0);  // tip_distance: blind to it
  CHECK(hs[0] == Approx(kPi / 2 - goal.orientation_tolerance).margin(1e-9));
  CHECK(hs[1] ==
        Approx(hs[3] + d.settings().orientation_weight * (kPi / 2 - goal.orientation_tolerance))
            .margin(1e-9));
  CHECK_FALSE(d.satisfies_goal(s.data()));
}

TEST_CASE("pr2arm: goal_joints is the weighted distance to the nearest free goal solution",
          "[pr2arm]") {
  if (!have_pr2()) return;
  Settings settings;
  settings.heuristics = {"pose_distance", "goal_joints", "bfs3d_pose", "bfs3d_pose_joints"};
  settings.goal_joints_weight = 0.5;
  Holder h = build(table_scene(), settings);
  Holder twin = build(table_scene(), settings);
  ArmDomain& d = *h.domain;
  const Lattice& lattice = d.lattice();
  std::mt19937_64 rng(17);
  std::vector<double> q(7);
  int goals = 0;
  std::size_t edges = 0;
  for (int trial = 0; trial < 40 && goals < 4; ++trial) {
    const std::vector<int32_t> g = random_lattice_state(lattice, 0, rng);
    GoalPose goal;
    if (!set_goal_at_free_state(d, g, goal)) continue;
    twin.domain->set_goal(goal);
    double hg[4];
    d.heuristics(g.data(), hg);  // finds the goal's solutions, in the evaluation
    const std::vector<int32_t>& solutions = d.goal_solutions();
    const std::size_t count = solutions.size() / 7;
    if (count == 0) continue;
    ++goals;
    // Every solution satisfies the goal and is free; the heuristic is 0 there.
    for (std::size_t i = 0; i < count; ++i) {
      const int32_t* sol = solutions.data() + i * 7;
      CHECK(d.satisfies_goal(sol));
      lattice.to_radians(sol, q.data());
      CHECK(d.checker().state_free(q.data()));
      double hs[4];
      d.heuristics(sol, hs);
      CHECK(hs[1] == 0.0);
      CHECK(hs[3] == hs[2]);
    }
    // The same goal, the same solutions (seeded); the same values.
    CHECK(twin.domain->goal_solutions() == solutions);
    for (int e = 0; e < 200; ++e) {
      const std::size_t r = static_cast<std::size_t>(rng() % 3);
      const std::vector<int32_t> s = random_lattice_state(lattice, r, rng);
      std::vector<int32_t> t(7);
      if (!lattice.apply(s.data(), r, static_cast<uint32_t>(rng() % 14), t.data())) continue;
      double hs[4], ht[4], hw[4];
      d.heuristics(s.data(), hs);
      d.heuristics(t.data(), ht);
      twin.domain->heuristics(s.data(), hw);
      // The nearest solution, by the sum of the joints' differences the short way round.
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < count; ++i) {
        double sum = 0;
        for (std::size_t j = 0; j < 7; ++j) {
          double diff = to_radians(s[j]) - to_radians(solutions[i * 7 + j]);
          if (lattice.joint(j).wraps) diff = wrap_radians(diff);
          sum += std::abs(diff);
        }
        nearest = std::min(nearest, sum);
      }
      CHECK(hs[1] == Approx(0.5 * nearest).margin(1e-9));
      CHECK(hs[3] == Approx(hs[2] + 0.5 * nearest).margin(1e-9));
      CHECK(hw[1] == hs[1]);
      CHECK(hw[3] == hs[3]);
      // Consistent for the Manhattan edge cost, though not admissible.
      const double c = lattice.distance(s.data(), t.data());
      CHECK(std::abs(hs[1] - ht[1]) <= 0.5 * c + 1e-9);
      ++edges;
    }
  }
  CHECK(goals >= 3);
  CHECK(edges > 400);
  // A pose out of reach has no solution: goal_joints falls back on bfs3d_pose.
  double hz[4];
  heuristics_with_goal_out_of_reach(d, hz);
  CHECK(hz[1] == hz[2]);
  CHECK(hz[3] == hz[2]);
  CHECK(hz[1] > 0);
}

TEST_CASE("workspace Dijkstra equals a brute-force relaxation on a small scene", "[pr2arm]") {
  Scene scene;
  scene.shapes.push_back(box("wall", {0.05, 0.8, 0.6}, {0.5, 0.3, 0.3}));
  Shape ball;
  ball.kind = Shape::Kind::sphere;
  ball.name = "ball";
  ball.radius = 0.12;
  ball.pose = Eigen::Isometry3d(Eigen::Translation3d(0.25, 0.7, 0.4));
  scene.shapes.push_back(ball);
  Shape pipe;
  pipe.kind = Shape::Kind::cylinder;
  pipe.name = "pipe";
  pipe.radius = 0.04;
  pipe.length = 1.0;
  pipe.pose =
      Eigen::Translation3d(0.75, 0.5, 0.3) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX());
  scene.shapes.push_back(pipe);
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.6));
  VoxelGrid grid(scene, bounds, 0.05, 0.03);
  REQUIRE(grid.nx() == 20);
  REQUIRE(grid.nz() == 12);
  // A cell at the wall's centre is blocked, one far from every shape is free.
  int x, y, z;
  REQUIRE(grid.cell_of({0.5, 0.3, 0.3}, x, y, z));
  CHECK(grid.blocked(x, y, z));
  REQUIRE(grid.cell_of({0.1, 0.1, 0.1}, x, y, z));
  CHECK_FALSE(grid.blocked(x, y, z));

  WorkspaceDistance dist(grid);
  const Eigen::Vector3d goal(0.8, 0.2, 0.1);
  dist.set_goal(goal, 0.0);
  // Bellman-Ford over the same 26-connected graph of free cells.
  const std::size_t n = grid.cell_count();
  std::vector<double> ref(n, std::numeric_limits<double>::infinity());
  int gx, gy, gz;
  REQUIRE(grid.cell_of(goal, gx, gy, gz));
  ref[grid.index(gx, gy, gz)] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int cz = 0; cz < grid.nz(); ++cz)
      for (int cy = 0; cy < grid.ny(); ++cy)
        for (int cx = 0; cx < grid.nx(); ++cx) {
          const std::size_t i = grid.index(cx, cy, cz);
          if (grid.blocked(i) || !std::isfinite(ref[i])) continue;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const int ax = cx + dx, ay = cy + dy, az = cz + dz;
                if ((!dx && !dy && !dz) || ax < 0 || ay < 0 || az < 0 || ax >= grid.nx() ||
                    ay >= grid.ny() || az >= grid.nz())
                  continue;
                const std::size_t j = grid.index(ax, ay, az);
                if (grid.blocked(j)) continue;
                const double nd = ref[i] + 0.05 * std::sqrt(double(dx * dx + dy * dy + dz * dz));
                if (nd < ref[j] - 1e-12) {
                  ref[j] = nd;
                  changed = true;
                }
              }
        }
  }
  std::size_t reached = 0, blocked_seen = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(ref[i])) {
      CHECK(dist.cell_distance(i) == WorkspaceDistance::kUnreached);
      blocked_seen += grid.blocked(i);
      continue;
    }
    ++reached;
    CHECK(dist.cell_distance(i) == Approx(ref[i]).epsilon(1e-5));
  }
  CHECK(reached > n / 2);
  CHECK(blocked_seen > 50);
  // Around the wall is longer than through it.
  const Eigen::Vector3d behind(0.2, 0.2, 0.1);
  CHECK(dist.distance(behind) >= (behind - goal).norm());
}

TEST_CASE("workspace Dijkstra from several seeds gives each cell its nearest seed's distance",
          "[pr2arm]") {
  Scene scene;
  scene.shapes.push_back(box("wall", {0.05, 0.8, 0.6}, {0.5, 0.3, 0.3}));
  const Eigen::AlignedBox3d bounds(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.6));
  const VoxelGrid grid(scene, bounds, 0.05, 0.03);
  // Seeds at free cell centres on both sides of the wall: with clear radius 0 a seed frees only
  // its own cell, so the several-seed search sees the same graph as each one-seed search.
  const std::vector<Eigen::Vector3d> seeds{grid.centre(16, 4, 2), grid.centre(2, 3, 8),
                                           grid.centre(12, 18, 5)};
  std::vector<WorkspaceDistance> single;
  for (const Eigen::Vector3d& seed : seeds) {
    int x, y, z;
    REQUIRE(grid.cell_of(seed, x, y, z));
    REQUIRE_FALSE(grid.blocked(x, y, z));
    single.emplace_back(grid);
    single.back().set_goal(seed, 0.0);
  }
  WorkspaceDistance multi(grid);
  multi.set_goals(seeds.data(), seeds.size(), 0.0);
  std::size_t reached = 0, nearer_than_first = 0;
  for (std::size_t i = 0; i < grid.cell_count(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const WorkspaceDistance& d : single)
      if (d.cell_distance(i) != WorkspaceDistance::kUnreached)
        best = std::min(best, static_cast<double>(d.cell_distance(i)));
    if (!std::isfinite(best)) {
      CHECK(multi.cell_distance(i) == WorkspaceDistance::kUnreached);
      continue;
    }
    ++reached;
    CHECK(multi.cell_distance(i) == Approx(best).epsilon(1e-5));
    nearer_than_first += best < single[0].cell_distance(i) - 1e-6;
  }
  CHECK(reached > grid.cell_count() / 2);
  CHECK(nearer_than_first > reached / 4);  // the other seeds matter
  // 0 at every seed; elsewhere at least the straight distance to the nearest seed.
  for (const Eigen::Vector3d& seed : seeds) CHECK(multi.distance(seed) == 0.0);
  const Eigen::Vector3d p(0.9, 0.9, 0.55);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& seed : seeds) nearest = std::min(nearest, (p - seed).norm());
  CHECK(multi.distance(p) >= nearest);
  CHECK(multi.distance(p) < single[0].distance(p));
}

TEST_CASE("pr2arm: bfs3d_pose_elbow adds the elbow's distance to the goal solutions' elbows",
          "[pr2arm]") {
  if (!have_pr2()) return;
  Settings settings;
  settings.heuristics = {"pose_distance", "bfs3d_pose", "bfs3d_pose_elbow"};
  settings.elbow_weight = 2.0;
  settings.elbow_radius = 0.5;
  Holder h = build(table_scene(), settings);
  ArmDomain& d = *h.domain;
  const Lattice& lattice = d.lattice();
  REQUIRE(d.elbow_workspace() != nullptr);
  const double lever = d.arm().max_tip_lever();
  std::mt19937_64 rng(23);
  std::vector<double> q(7), stats(ArmDomain::trial_stat_names().size());
  int goals = 0, free_states = 0, near_states = 0;
  for (int trial = 0; trial < 40 && goals < 3; ++trial) {
    const std::vector<int32_t> g = random_lattice_state(lattice, 0, rng);
    GoalPose goal;
    if (!set_goal_at_free_state(d, g, goal)) continue;
    double hg[3];
    d.heuristics(g.data(), hg);  // finds the goal's solutions and runs the elbow Dijkstra
    const std::vector<int32_t>& solutions = d.goal_solutions();
    const std::size_t count = solutions.size() / 7;
    if (count == 0) continue;
    ++goals;
    d.trial_stats(stats.data());
    CHECK(stats[10] > 0);  // elbow_setup_s: the elbow Dijkstra ran, and took time
    for (std::size_t i = 0; i < count; ++i) {
      const int32_t* sol = solutions.data() + i * 7;
      CHECK(d.elbow_heuristic(sol) == 0.0);
      double hs[3];
      d.heuristics(sol, hs);
      CHECK(hs[2] == hs[1]);
      // The elbow (the elbow-flex link's origin) moves with the shoulder joints only: the wrist
      // and forearm turned, the tip elsewhere, the elbow term is still 0.
      std::vector<int32_t> bent(sol, sol + 7);
      for (std::size_t j = 3; j < 7; ++j) bent[j] = lattice.joint(j).wraps ? bent[j] + 2700 : 0;
      lattice.clamp(bent.data());
      CHECK(d.elbow_heuristic(bent.data()) == 0.0);
    }
    // Free states: finite, the sum of the two terms, and at least the elbow's straight distance
    // to the nearest goal elbow (it grows as the elbow leaves them).
    for (int e = 0; e < 300; ++e) {
      const std::vector<int32_t> s = random_lattice_state(lattice, 0, rng);
      lattice.to_radians(s.data(), q.data());
      if (!d.checker().state_free(q.data())) continue;
      ++free_states;
      double hs[3];
      d.heuristics(s.data(), hs);
      const double elbow = d.elbow_heuristic(s.data());
      CHECK(std::isfinite(hs[2]));
      // Within elbow_radius of the goal the capped elbow term, beyond it the cap.
      const double cap = d.settings().elbow_cap / lever;
      const bool near =
          (d.arm().tip_pose(q.data()).translation() - goal.pose.translation()).norm() <=
          d.settings().elbow_radius;
      near_states += near;
      CHECK(hs[2] == Approx(hs[1] + 2.0 * (near ? std::min(cap, elbow) : cap)).margin(1e-12));
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < count; ++i)
        nearest = std::min(
            nearest,
            (d.elbow_position(s.data()) - d.elbow_position(solutions.data() + i * 7)).norm());
      CHECK(elbow >= nearest / lever - 1e-9);
    }
  }
  CHECK(goals >= 2);
  CHECK(free_states > 100);
  CHECK(near_states > 5);
  // A pose out of reach has no solution: bfs3d_pose_elbow is bfs3d_pose.
  double hz[3];
  heuristics_with_goal_out_of_reach(d, hz);
  CHECK(hz[2] == hz[1]);
}

TEST_CASE("pr2arm: the snap successor reaches the goal pose within tolerance", "[pr2arm]") {
  if (!have_pr2()) return;
  Holder h = build(table_scene());
  ArmDomain& d = *h.domain;
  const Lattice& lattice = d.lattice();
  std::mt19937_64 rng(11);
  std::vector<double> q(7);
  int snapped = 0;
  for (int trial = 0; trial < 40 && snapped < 5; ++trial) {
    // A free goal configuration, and the nearest coarse lattice state to it as the expanded one.
    std::vector<int32_t> g = random_lattice_state(lattice, 0, rng);
    lattice.to_radians(g.data(), q.data());
    if (!d.checker().state_free(q.data())) continue;
    GoalPose goal;
    goal.pose = d.arm().tip_pose(q.data());
    d.set_goal(goal);
    std::vector<int32_t> s = g;
    s[3] += s[3] - 300 >= lattice.joint(3).lower ? -300 : 300;  // one 3-degree step away
    s[5] += s[5] - 300 >= lattice.joint(5).lower ? -300 : 300;
    lattice.to_radians(s.data(), q.data());
    if (!d.checker().state_free(q.data())) continue;
    std::vector<int32_t> out(7);
    if (!d.snap(s.data(), out.data())) continue;
    ++snapped;
    lattice.to_radians(out.data(), q.data());
    const Eigen::Isometry3d pose = d.arm().tip_pose(q.data());
    CHECK((pose.translation() - goal.pose.translation()).norm() <= goal.position_tolerance);
    CHECK(Eigen::AngleAxisd(goal.pose.linear().transpose() * pose.linear()).angle() <=
          goal.orientation_tolerance);
    CHECK(d.satisfies_goal(out.data()));
    CHECK(d.checker().state_free(q.data()));
    // As a successor: flagged, with its Manhattan cost, and the same batch every time.
    std::vector<int32_t> states(15 * 7);
    std::vector<double> costs(15), hs(30);
    std::vector<uint32_t> masks(15), flags(15);
    mra_successor_batch batch{sizeof(batch), 15,           0,         2,
                              states.data(), costs.data(), hs.data(), masks.data(),
                              flags.data()};
    // s is on the finest lattice only when g was; expand at resolution 0.
    d.expand(s.data(), 0, batch);
    bool found = false;
    for (uint32_t i = 0; i < batch.count; ++i)
      if (std::equal(out.begin(), out.end(), states.begin() + i * 7)) {
        found = true;
        CHECK((flags[i] & MRA_STATE_FLAG_GOAL));
        CHECK(costs[i] == Approx(lattice.distance(s.data(), out.data())));
      }
    CHECK(found);
    std::vector<int32_t> again(7);
    REQUIRE(d.snap(s.data(), again.data()));
    CHECK(again == out);
  }
  CHECK(snapped >= 3);
  // Too far from the goal position: no snap.
  GoalPose far;
  far.pose = Eigen::Isometry3d(Eigen::Translation3d(0.6, -0.2, 1.6));
  d.set_goal(far);
  const std::vector<int32_t> zero(7, 0);
  std::vector<int32_t> out(7);
  lattice.to_radians(zero.data(), q.data());
  REQUIRE((d.arm().tip_pose(q.data()).translation() - far.pose.translation()).norm() >
          d.settings().snap_distance);
  CHECK_FALSE(d.snap(zero.data(), out.data()));
}

TEST_CASE("pr2arm: a state whose snap failed is not snapped again for the same goal", "[pr2arm]") {
  if (!have_pr2()) return;
  Settings settings;
  settings.snap_goal_candidates = 0;  // IK from the state only, which fails here often
  Holder h = build(table_scene(), settings);
  ArmDomain& d = *h.domain;
  const Lattice& lattice = d.lattice();
  std::mt19937_64 rng(4);
  std::vector<double> q(7);
  std::vector<int32_t> out(7);
  std::vector<double> stats(ArmDomain::trial_stat_names().size());
  int failures = 0;
  for (int trial = 0; trial < 200 && failures < 5; ++trial) {
    const std::vector<int32_t> s = random_lattice_state(lattice, 0, rng);
    lattice.to_radians(s.data(), q.data());
    if (!d.checker().state_free(q.data())) continue;
    // The goal at the state's tip, the gripper turned half round: often no snap.
    GoalPose goal;
    goal.pose = d.arm().tip_pose(q.data());
    goal.pose.linear() = goal.pose.linear() * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX());
    d.set_goal(goal);
    d.trial_stats(stats.data());
    const double attempts_before = stats[2];
    if (d.snap(s.data(), out.data())) continue;
    ++failures;
    d.trial_stats(stats.data());
    CHECK(stats[2] == attempts_before + 1);
    CHECK_FALSE(d.snap(s.data(), out.data()));
    d.trial_stats(stats.data());
    CHECK(stats[2] == attempts_before + 1);  // not tried again
    // A new goal forgets: the same state is tried again.
    d.set_goal(goal);
    CHECK_FALSE(d.snap(s.data(), out.data()));
    d.trial_stats(stats.data());
    CHECK(stats[2] == attempts_before + 2);
  }
  CHECK(failures == 5);
}

TEST_CASE(
    "pr2arm: the snap to the goal's IK solutions reaches the goal where IK from the state "
    "does not",
    "[pr2arm]") {
  if (!have_pr2()) return;
  Settings local, with_set;
  local.snap_goal_candidates = 0;
  Holder a = build(table_scene(), local), b = build(table_scene(), with_set);
  std::mt19937_64 rng(4);
  std::vector<double> q(7), p(7);
  std::vector<int32_t> out(7);
  std::vector<double> stats(ArmDomain::trial_stat_names().size());
  int tried = 0, local_snaps = 0, set_snaps = 0;
  for (int trial = 0; trial < 300 && tried < 20; ++trial) {
    const std::vector<int32_t> s = random_lattice_state(a.domain->lattice(), 0, rng);
    a.domain->lattice().to_radians(s.data(), q.data());
    if (!a.domain->checker().state_free(q.data())) continue;
    // The goal at the state's tip, the gripper turned half round (as above).
    GoalPose goal;
    goal.pose = a.domain->arm().tip_pose(q.data());
    goal.pose.linear() = goal.pose.linear() * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX());
    a.domain->set_goal(goal);
    b.domain->set_goal(goal);
    ++tried;
    if (a.domain->snap(s.data(), out.data())) ++local_snaps;
    if (!b.domain->snap(s.data(), out.data())) continue;
    ++set_snaps;
    // Whatever found it, the snap reaches the goal by a valid motion.
    CHECK(b.domain->satisfies_goal(out.data()));
    CHECK(b.domain->motion_valid(s.data(), out.data()));
    b.domain->lattice().to_radians(out.data(), p.data());
    CHECK(b.domain->checker().state_free(p.data()));
  }
  REQUIRE(tried == 20);
  CHECK(set_snaps > local_snaps);
  b.domain->trial_stats(stats.data());
  CHECK(stats[8] > 0);  // snaps_to_goal_set counts them
  // goal_solutions counts the current goal's set, -1 until it is needed.
  const double found = static_cast<double>(b.domain->goal_solutions().size() / 7);
  CHECK((stats[9] == -1.0 || stats[9] == found));
  b.domain->trial_stats(stats.data());
  CHECK(stats[9] == found);
}

TEST_CASE(
    "shortcut smoothing keeps only valid, cheaper segments, and a fixed seed gives the same result",
    "[pr2arm]") {
  // Waypoints zig-zag in 2D around a forbidden square: shortcuts may cut the zig-zags but not
  // cross the square.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back({double(i), (i % 2) ? 1.0 : 0.0});
  auto cost = [&](uint32_t a, uint32_t b) { return (pts[a] - pts[b]).lpNorm<1>(); };
  auto valid = [&](uint32_t a, uint32_t b) {
    for (int k = 0; k <= 100; ++k) {
      const Eigen::Vector2d p = pts[a] + (pts[b] - pts[a]) * (k / 100.0);
      if (p.x() > 8 && p.x() < 12 && p.y() > 0.4 && p.y() < 0.6) return false;
    }
    return true;
  };
  std::mt19937_64 rng1(3), rng2(3);
  const std::vector<uint32_t> kept = shortcut(21, cost, valid, 200, rng1);
  CHECK(kept == shortcut(21, cost, valid, 200, rng2));
  REQUIRE(kept.front() == 0);
  REQUIRE(kept.back() == 20);
  double before = 0, after = 0;
  for (uint32_t i = 0; i < 20; ++i) before += cost(i, i + 1);
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    CHECK(kept[i] < kept[i + 1]);
    CHECK(valid(kept[i], kept[i + 1]));
    after += cost(kept[i], kept[i + 1]);
  }
  CHECK(after < before);
  CHECK(kept.size() < 21);
  // Nothing valid to shortcut: the path stays.
  std::mt19937_64 rng3(3);
  CHECK(shortcut(
            21, cost, [](uint32_t, uint32_t) { return false; }, 100, rng3)
            .size() == 21);
}

TEST_CASE("partial shortcuts straighten one joint at a time and keep every segment valid",
          "[pr2arm]") {
  // Two joints on a 3-degree lattice: joint 0 climbs, joint 1 zig-zags. A whole-waypoint
  // shortcut cannot help where the straight segment is blocked; straightening joint 1 alone can.
  Lattice lattice({Lattice::Joint{-18000, 18000, false}, Lattice::Joint{-18000, 18000, false}},
                  {300});
  std::vector<int32_t> path;
  for (int i = 0; i <= 8; ++i) path.insert(path.end(), {i * 600, (i % 2) ? 900 : 0});
  auto cost = [&](const std::vector<int32_t>& p) {
    double sum = 0;
    for (std::size_t i = 2; i < p.size(); i += 2) sum += lattice.distance(&p[i - 2], &p[i]);
    return sum;
  };
  // Blocked: joint 0 in (1500, 2100) with joint 1 below 300 (a hole the zig-zag steps over).
  auto free_at = [](double a, double b) { return !(a > 1500 && a < 2100 && b < 300); };
  auto valid = [&](const int32_t* a, const int32_t* b) {
    for (int k = 0; k <= 200; ++k)
      if (!free_at(a[0] + (b[0] - a[0]) * k / 200.0, a[1] + (b[1] - a[1]) * k / 200.0))
        return false;
    return true;
  };
  for (std::size_t i = 2; i < path.size(); i += 2) REQUIRE(valid(&path[i - 2], &path[i]));
  const double before = cost(path);

  const std::vector<int32_t> dense = densify(lattice, path, 30, valid);
  CHECK(dense.size() / 2 <= 30);
  CHECK(dense.size() > path.size());
  CHECK(std::equal(path.begin(), path.begin() + 2, dense.begin()));
  CHECK(std::equal(path.end() - 2, path.end(), dense.end() - 2));
  CHECK(cost(dense) == Approx(before));             // the same segments, cut into pieces
  CHECK(densify(lattice, path, 3, valid) == path);  // no room: unchanged

  std::vector<int32_t> a = dense, b = dense;
  std::mt19937_64 rng1(7), rng2(7);
  partial_shortcut(lattice, a, valid, 500, rng1);
  partial_shortcut(lattice, b, valid, 500, rng2);
  CHECK(a == b);  // seeded
  CHECK(a.size() == dense.size());
  CHECK(std::equal(path.begin(), path.begin() + 2, a.begin()));
  CHECK(std::equal(path.end() - 2, path.end(), a.end() - 2));
  for (std::size_t i = 2; i < a.size(); i += 2) CHECK(valid(&a[i - 2], &a[i]));
  CHECK(cost(a) < 0.7 * before);
  // Joint 0 never moved back, and joint 1 still climbs over the hole.
  for (std::size_t i = 2; i < a.size(); i += 2) CHECK(a[i] >= a[i - 2]);
  // Nothing is valid: nothing changes.
  std::vector<int32_t> c = dense;
  partial_shortcut(
      lattice, c, [](const int32_t*, const int32_t*) { return false; }, 500, rng1);
  CHECK(c == dense);
}

TEST_CASE("pr2arm: random problems are seeded, free, on the coarsest lattice", "[pr2arm]") {
  if (!have_pr2()) return;
  Holder h = build(table_scene());
  ArmDomain& d = *h.domain;
  const auto a = load_problems(d, "{kind: random, count: 6, seed: 4, min_distance: 0.3}");
  const auto b = load_problems(d, "{kind: random, count: 6, seed: 4, min_distance: 0.3}");
  const auto c = load_problems(d, "{kind: random, count: 6, seed: 5, min_distance: 0.3}");
  REQUIRE(a.size() == 6);
  std::vector<double> q(7);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].start == b[i].start);
    CHECK(a[i].goal_text == b[i].goal_text);
    CHECK(d.lattice().space_mask(a[i].start.data()) == 0b111u);
    d.lattice().to_radians(a[i].start.data(), q.data());
    CHECK(d.checker().state_free(q.data()));
    CHECK(a[i].goal_text.rfind("tip (", 0) == 0);
  }
  CHECK(a[0].start != c[0].start);
  // Errors name the key.
  CHECK_THROWS_WITH(load_problems(d, "{kind: random}"), Catch::Contains("count"));
  CHECK_THROWS_WITH(load_problems(d, "{kind: maze, count: 2}"), Catch::Contains("kind"));
  CHECK_THROWS_WITH(load_problems(d, "{kind: random, count: 2, colour: red}"),
                    Catch::Contains("unknown key 'colour'"));
}

TEST_CASE("pr2arm: random problems whose start RRT-Connect cannot join to the goal are refused",
          "[pr2arm]") {
  if (!have_pr2()) return;
  Holder free_world = build(Scene());
  Holder band_world = build(Scene(), Settings(), true);
  // Across the band no motion exists; on one side of it one does.
  std::vector<double> start{-1.5, 0.3, -1.0, -1.0, 0.5, -1.0, 0.0};
  std::vector<double> across{0.0, 0.3, -1.0, -1.0, 0.5, -1.0, 0.0};
  std::vector<double> same_side{-1.9, 0.0, -0.5, -0.6, 0.0, -0.5, 1.0};
  CHECK(band_world.domain->connect(start.data(), across, 3000, 1) == -1);
  CHECK(band_world.domain->connect(start.data(), same_side, 3000, 1) > 0);
  CHECK(free_world.domain->connect(start.data(), across, 3000, 1) > 0);
  // Several goal configurations: joined when one of them is reachable.
  std::vector<double> both = across;
  both.insert(both.end(), same_side.begin(), same_side.end());
  CHECK(band_world.domain->connect(start.data(), both, 3000, 1) > 0);

  const std::string problems = "{kind: random, count: 8, seed: 2, min_distance: 0.3";
  const auto unchecked = load_problems(*band_world.domain, problems + ", connect_samples: 0}");
  CHECK(band_world.domain->refused_problems() == 0);
  const auto checked = load_problems(*band_world.domain, problems + ", connect_samples: 2000}");
  // Some drawn pairs have their start and every goal configuration on opposite sides.
  CHECK(band_world.domain->refused_problems() > 0);
  CHECK(checked.size() == 8);
  CHECK(checked[0].goal_text != unchecked[0].goal_text);
  // Where the free space is one piece, nothing is refused and the problems are the same.
  const auto free_checked =
      load_problems(*free_world.domain, problems + ", connect_samples: 2000}");
  const auto free_unchecked = load_problems(*free_world.domain, problems + ", connect_samples: 0}");
  CHECK(free_world.domain->refused_problems() == 0);
  for (std::size_t i = 0; i < free_checked.size(); ++i)
    CHECK(free_checked[i].goal_text == free_unchecked[i].goal_text);
  CHECK_THROWS_WITH(load_problems(*free_world.domain, problems + ", connect_samples: -1}"),
                    Catch::Contains("connect_samples"));
}

// Each problem's straight_solvable counter (mra.trial_stats/1), read after set_problem.
std::vector<double> straight_flags(ArmDomain& d, std::vector<mra::sdk::Problem> problems) {
  const auto& names = ArmDomain::trial_stat_names();
  const std::size_t at = static_cast<std::size_t>(
      std::find_if(names.begin(), names.end(),
                   [](const char* n) { return std::string(n) == "straight_solvable"; }) -
      names.begin());
  REQUIRE(at < names.size());
  std::vector<double> stats(names.size()), flags;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    problems[i].index = static_cast<uint32_t>(i);
    d.set_problem(problems[i]);
    d.trial_stats(stats.data());
    flags.push_back(stats[at]);
  }
  return flags;
}

TEST_CASE("pr2arm: drop_straight leaves out exactly the problems one straight motion solves",
          "[pr2arm]") {
  if (!have_pr2()) return;
  Holder h = build(table_scene());
  ArmDomain& d = *h.domain;
  const std::string base = "{kind: random, seed: 3, min_distance: 0.3, connect_samples: 0, ";
  const auto kept = load_problems(d, base + "count: 16}");
  const std::vector<double> kept_flags = straight_flags(d, kept);
  std::vector<std::size_t> hard;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    CHECK((kept_flags[i] == 0 || kept_flags[i] == 1));
    if (kept_flags[i] == 0) hard.push_back(i);
  }
  // Beside a table, many drawn problems are one straight motion; some are not.
  REQUIRE(hard.size() >= 2);
  REQUIRE(hard.size() < kept.size());
  // The problem draws do not depend on the test, so dropping the straight ones leaves the others
  // in the same order.
  const auto dropped =
      load_problems(d, base + "count: " + std::to_string(hard.size()) + ", drop_straight: true}");
  REQUIRE(dropped.size() == hard.size());
  const std::vector<double> dropped_flags = straight_flags(d, dropped);
  for (std::size_t i = 0; i < dropped.size(); ++i) {
    CHECK(dropped[i].start == kept[hard[i]].start);
    CHECK(dropped[i].goal_text == kept[hard[i]].goal_text);
    CHECK(dropped_flags[i] == 0);
  }
  // The check itself: a kept straight problem's start sees its goal pose along one free
  // straight motion to an IK solution, found here independently of the generator.
  std::vector<double> q(7), seed_q(7), solution(7);
  std::mt19937_64 rng(7);
  ArmModel::IkOptions options;
  options.position_tolerance = 0.005;
  options.orientation_tolerance = 0.02;
  int confirmed = 0, straight = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (kept_flags[i] != 1) continue;
    ++straight;
    double x, y, z, roll, pitch, yaw;
    REQUIRE(std::sscanf(kept[i].goal_text.c_str(), "tip (%lf, %lf, %lf) rpy (%lf, %lf, %lf)", &x,
                        &y, &z, &roll, &pitch, &yaw) == 6);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, z);
    pose.linear() = rotation_from_rpy(Eigen::Vector3d(roll, pitch, yaw));
    d.lattice().to_radians(kept[i].start.data(), q.data());
    bool found = false;
    for (int attempt = 0; attempt < 40 && !found; ++attempt) {
      for (std::size_t j = 0; j < 7; ++j)
        seed_q[j] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
      if (!d.arm().ik(pose, seed_q.data(), options, rng, solution.data())) continue;
      for (std::size_t j = 0; j < 7; ++j)
        if (d.lattice().joint(j).wraps) solution[j] = wrap_radians(solution[j]);
      found = d.motion_valid(q.data(), solution.data());
    }
    confirmed += found;
  }
  // IK from random seeds finds other branches too: most, not all, are confirmed.
  CHECK(confirmed * 2 >= straight);
}

TEST_CASE("pr2arm: a list of goal regions is taken in turn, one box per problem", "[pr2arm]") {
  if (!have_pr2()) return;
  Holder h = build(table_scene());
  ArmDomain& d = *h.domain;
  const Eigen::AlignedBox3d boxes[2] = {
      Eigen::AlignedBox3d(Eigen::Vector3d(0.3, -0.6, 0.7), Eigen::Vector3d(0.7, 0.0, 1.0)),
      Eigen::AlignedBox3d(Eigen::Vector3d(0.0, -0.9, 1.0), Eigen::Vector3d(0.4, -0.4, 1.3))};
  const auto problems = load_problems(
      d,
      "{kind: random, count: 6, seed: 1, min_distance: 0.2, connect_samples: 0, goal_region: "
      "[{min: [0.3, -0.6, 0.7], max: [0.7, 0.0, 1.0]}, {min: [0.0, -0.9, 1.0], max: [0.4, -0.4, "
      "1.3]}]}");
  REQUIRE(problems.size() == 6);
  for (std::size_t i = 0; i < problems.size(); ++i) {
    double x, y, z;
    REQUIRE(std::sscanf(problems[i].goal_text.c_str(), "tip (%lf, %lf, %lf)", &x, &y, &z) == 3);
    INFO("problem " << i << ": " << problems[i].goal_text);
    // The goal text rounds to 0.1 mm.
    CHECK(boxes[i % 2].exteriorDistance(Eigen::Vector3d(x, y, z)) < 1e-4);
    CHECK(boxes[(i + 1) % 2].exteriorDistance(Eigen::Vector3d(x, y, z)) > 1e-4);
  }
  CHECK_THROWS_WITH(load_problems(d, "{kind: random, count: 2, goal_region: []}"),
                    Catch::Contains("goal_region"));
  CHECK_THROWS_WITH(
      load_problems(d, "{kind: random, count: 2, goal_region: [{min: [0, 0, 0], max: [1, 1]}]}"),
      Catch::Contains("max"));
}

TEST_CASE("pr2arm: list problems refuse a start in collision and an unreachable goal pose",
          "[pr2arm]") {
  if (!have_pr2()) return;
  Holder h = build(table_scene());
  ArmDomain& d = *h.domain;
  // A free start, a start in collision and a reachable goal pose, found with the test's checker.
  std::mt19937_64 rng(2);
  std::vector<double> q(7);
  std::vector<int32_t> free_start, hit_start, goal_state;
  while (free_start.empty() || hit_start.empty() || goal_state.empty()) {
    const std::vector<int32_t> s = random_lattice_state(d.lattice(), 2, rng);
    d.lattice().to_radians(s.data(), q.data());
    const bool free = d.checker().state_free(q.data());
    if (free && free_start.empty())
      free_start = s;
    else if (free && goal_state.empty())
      goal_state = s;
    else if (!free && hit_start.empty())
      hit_start = s;
  }
  auto degrees = [](const std::vector<int32_t>& s) {
    std::string text = "[";
    for (std::size_t j = 0; j < s.size(); ++j)
      text += (j ? ", " : "") + std::to_string(s[j] / kUnitsPerDegree);
    return text + "]";
  };
  d.lattice().to_radians(goal_state.data(), q.data());
  const Eigen::Isometry3d pose = d.arm().tip_pose(q.data());
  const Eigen::Vector3d ypr = pose.linear().eulerAngles(2, 1, 0);
  char goal_text[200];
  std::snprintf(goal_text, sizeof goal_text,
                "{position: [%.6f, %.6f, %.6f], rpy: [%.6f, %.6f, %.6f]}", pose.translation().x(),
                pose.translation().y(), pose.translation().z(), ypr[2], ypr[1], ypr[0]);
  const std::string reachable_goal = goal_text;
  const auto ok = load_problems(d, "{kind: list, problems: [{start: " + degrees(free_start) +
                                       ", goal: " + reachable_goal + "}]}");
  REQUIRE(ok.size() == 1);
  CHECK(ok[0].start == free_start);
  CHECK_THROWS_WITH(load_problems(d, "{kind: list, problems: [{start: " + degrees(hit_start) +
                                         ", goal: " + reachable_goal + "}]}"),
                    Catch::Contains("problems[0].start") && Catch::Contains("in collision"));
  CHECK_THROWS_WITH(load_problems(d, "{kind: list, problems: [{start: " + degrees(free_start) +
                                         ", goal: {position: [2.5, 0, 1.0]}}]}"),
                    Catch::Contains("problems[0].goal") && Catch::Contains("unreachable"));
  CHECK_THROWS_WITH(
      load_problems(d, "{kind: list, problems: [{start: [1, 0, 0, 0, 0, 0, 0], goal: " +
                           std::string(reachable_goal) + "}]}"),
      Catch::Contains("finest lattice"));
  CHECK_THROWS_WITH(load_problems(d, "{kind: list, problems: [{start: [0, 0, 0], goal: " +
                                         std::string(reachable_goal) + "}]}"),
                    Catch::Contains("expected 7 joint angles"));
}

TEST_CASE("pr2arm: lattice motions' samples are checked at lattice points, once per problem",
          "[pr2arm]") {
  // A primitive turns one joint by a multiple of the motion step, so its samples are points of
  // the finest lattice: motion_valid checks each there and remembers it until the next problem.
  if (!have_pr2()) return;
  Holder h = build(table_scene());
  ArmDomain& d = *h.domain;
  const Lattice& lattice = d.lattice();
  const auto problems = load_problems(d, "{kind: random, count: 2, seed: 4, min_distance: 0.3}");
  d.set_problem(problems[0]);
  std::mt19937_64 rng(31);
  std::vector<double> q(7), stats(ArmDomain::trial_stat_names().size());
  std::vector<int32_t> b(7), sample(7);
  int free_motions = 0, blocked_motions = 0, remembered = 0;
  std::vector<std::pair<std::vector<int32_t>, std::vector<int32_t>>> motions;
  for (int trial = 0; trial < 400; ++trial) {
    const std::vector<int32_t> a = random_lattice_state(lattice, 2, rng);
    const uint32_t k = std::uniform_int_distribution<uint32_t>(0, 13)(rng);
    if (!lattice.apply(a.data(), 2, k, b.data())) continue;  // 27 degrees: 9 samples
    // The plain walk over the lattice points, with the checker itself.
    const std::size_t j = k / 2;
    const int32_t step = lattice.difference(a.data(), b.data(), j) / 9;
    bool expected = true;
    for (int i = 1; i <= 9 && expected; ++i) {
      sample = a;
      sample[j] = lattice.along(a.data(), j, step * i);
      lattice.to_radians(sample.data(), q.data());
      expected = d.checker().state_free(q.data());
    }
    INFO("trial " << trial);
    const std::uint64_t before = d.checker().state_checks();
    CHECK(d.motion_valid(a.data(), b.data()) == expected);
    ++(expected ? free_motions : blocked_motions);
    // Asked again, every sample it checked is remembered: no check at all.
    const std::uint64_t first = d.checker().state_checks() - before;
    CHECK(d.motion_valid(a.data(), b.data()) == expected);
    CHECK(d.checker().state_checks() - before == first);
    remembered += first > 0;
    motions.emplace_back(a, b);
  }
  CHECK(free_motions > 30);
  CHECK(blocked_motions > 30);
  d.trial_stats(stats.data());
  CHECK(stats[11] >= remembered);  // check_cache_hits
  // A new problem forgets: the same motions are checked again.
  d.set_problem(problems[1]);
  const std::uint64_t before = d.checker().state_checks();
  for (const auto& [a, m] : motions) d.motion_valid(a.data(), m.data());
  CHECK(d.checker().state_checks() - before >= motions.size());
  d.trial_stats(stats.data());
  CHECK(stats[11] < static_cast<double>(remembered));
}

TEST_CASE("pr2arm: motion_valid checks each sample of a motion once and agrees with a plain walk",
          "[pr2arm]") {
  if (!have_pr2()) return;
  Holder h = build(table_scene());
  ArmDomain& d = *h.domain;
  const Lattice& lattice = d.lattice();
  const std::vector<JointInfo>& joints = d.arm().joints();
  std::mt19937_64 rng(21);
  std::vector<double> qa(7), qb(7), q(7);
  int free_motions = 0, blocked_motions = 0, long_motions = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const std::vector<int32_t> a = random_lattice_state(lattice, 0, rng);
    lattice.to_radians(a.data(), qa.data());
    if (!d.checker().state_free(qa.data())) continue;
    // b: up to 30 degrees per joint away (short edges to long, snap-like motions), in limits.
    std::vector<int32_t> b = a;
    for (std::size_t j = 0; j < 7; ++j) {
      b[j] += 300 * std::uniform_int_distribution<int32_t>(-10, 10)(rng);
      b[j] = lattice.joint(j).wraps
                 ? wrap_units(b[j])
                 : std::clamp(b[j], lattice.joint(j).lower, lattice.joint(j).upper);
    }
    if (!lattice.within_limits(b.data())) continue;
    lattice.to_radians(b.data(), qb.data());
    // The samples the domain documents: steps = ceil(Manhattan / motion_step), b exactly last.
    double manhattan = 0;
    for (std::size_t j = 0; j < 7; ++j)
      manhattan += std::abs(lattice.difference(a.data(), b.data(), j)) * kRadiansPerUnit;
    const int steps =
        std::max(1, static_cast<int>(std::ceil(manhattan / d.settings().motion_step - 1e-9)));
    bool expected = d.checker().state_free(qb.data());
    for (int i = 1; i < steps && expected; ++i) {
      interpolate_joints(joints, qa.data(), qb.data(), static_cast<double>(i) / steps, q.data());
      expected = d.checker().state_free(q.data());
    }
    const std::uint64_t before = d.checker().state_checks();
    const bool valid = d.motion_valid(a.data(), b.data());
    const std::uint64_t checks = d.checker().state_checks() - before;
    INFO("trial " << trial << ", " << steps << " samples");
    CHECK(valid == expected);
    if (manhattan == 0) continue;
    CHECK(checks >= 1);
    CHECK(checks <= static_cast<std::uint64_t>(steps));
    if (valid) {
      CHECK(checks == static_cast<std::uint64_t>(steps));  // every sample, none twice
      ++free_motions;
    } else {
      ++blocked_motions;
    }
    if (steps >= 8) ++long_motions;
  }
  CHECK(free_motions > 30);
  CHECK(blocked_motions > 30);
  CHECK(long_motions > 30);
}

TEST_CASE("pr2arm: a picture has a strip below its views with the title and a legend",
          "[pr2arm][render]") {
  if (!have_pr2()) return;
  Settings settings;
  settings.picture_size = 200;
  Holder h = build(table_scene(), settings);
  ArmDomain& d = *h.domain;
  GoalPose goal;
  goal.pose = Eigen::Isometry3d(Eigen::Translation3d(0.6, -0.2, 0.9));
  d.set_goal(goal);
  const std::vector<int32_t> zero(7, 0);
  std::vector<int32_t> bent = zero;
  bent[3] = -3000;
  std::vector<int32_t> expanded = zero;
  expanded.insert(expanded.end(), bent.begin(), bent.end());
  expanded.insert(expanded.end(), bent.begin(), bent.end());
  const std::vector<uint32_t> queues = {0, 1, 2};
  std::vector<int32_t> path = zero;
  path.insert(path.end(), bent.begin(), bent.end());
  const fs::path dir =
      fs::temp_directory_path() / ("mra_arm_picture_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "MRA_-problem2.png").string();
  mra_render_request request{};
  request.struct_size = sizeof request;
  request.path = out.c_str();
  request.expanded_states = expanded.data();
  request.expanded_queue = queues.data();
  request.expanded_count = 3;
  request.queue_count = 3;
  request.path_states = path.data();
  request.path_count = 2;
  request.label = "MRA* (bfs3d)";
  d.render_png(request);
  CHECK(mra::test::png_text(out, "Title") ==
        std::optional<std::string>("MRA* (bfs3d), problem 2: 3 expansions, path of 2 states"));

  const std::optional<mra::test::RgbImage> image = mra::test::read_png_rgb(out);
  REQUIRE(image);
  const uint32_t w = image->width, height = image->height;
  fs::remove_all(dir);
  auto at = [&](uint32_t x, uint32_t y) { return image->at(x, y); };
  // The strip starts at a grey rule across the whole picture; the views have white margins.
  uint32_t rule = height;
  for (uint32_t y = 0; y < height && rule == height; ++y) {
    bool grey = true;
    for (uint32_t x = 0; x < w && grey; ++x) grey = at(x, y)[0] == 153 && at(x, y)[1] == 153;
    if (grey) rule = y;
  }
  REQUIRE(rule < height);
  REQUIRE(height - rule >= 40);  // a title line and a legend line
  auto count = [&](int r, int g, int b) {
    long n = 0;
    for (uint32_t y = rule; y < height; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        const uint8_t* p = at(x, y);
        n += std::abs(p[0] - r) <= 1 && std::abs(p[1] - g) <= 1 && std::abs(p[2] - b) <= 1;
      }
    return n;
  };
  CHECK(count(26, 26, 26) >= 50);   // the anchor queue 0
  CHECK(count(0, 153, 77) >= 50);   // queue 1
  CHECK(count(230, 140, 0) >= 50);  // queue 2
  CHECK(count(140, 51, 191) == 0);  // no queue 3 in this search
  CHECK(count(0, 51, 255) >= 15);   // the arm at the start
  CHECK(count(255, 51, 0) >= 15);   // the arm at the goal
  CHECK(count(26, 153, 26) >= 15);  // the tip's path
  CHECK(count(217, 0, 0) >= 10);    // the goal position's cross
}
