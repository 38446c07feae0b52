// The batched sphere checker (SIMD over configurations, float) against the reference sphere
// checker (Bullet elements, one configuration at a time, exact closed-form pair tests) on
// MotionBenchMaker's Panda: states and motions. And the closed-form sphere-cylinder test, which
// both use, at a fraction of a millimetre from contact.
#include <catch2/catch.hpp>

#include <arm_model.hpp>
#include <moveit_scene.hpp>
#include <srdf.hpp>
#include <urdf_arm.hpp>

#include "panda.hpp"

#include <sphere_batch.hpp>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using namespace mra::arm;

namespace {

const std::string kPanda = mra::test::panda_dir();

bool have_panda() { return std::filesystem::exists(kPanda + "/panda_spherized.urdf"); }

// SphereBatch::kSlack: the batched checker adds it to every sum of radii.
constexpr double kSlack = 1e-5;

std::vector<double> random_configuration(const ArmModel& arm, std::mt19937_64& rng) {
  std::vector<double> q(arm.dof());
  for (std::size_t j = 0; j < q.size(); ++j)
    q[j] =
        std::uniform_real_distribution<double>(arm.joints()[j].lower, arm.joints()[j].upper)(rng);
  return q;
}

}  // namespace

// Every configuration the reference finds in collision collides for the batched checker; one
// that collides only for the batched checker must collide for the reference padded by twice the
// slack (it is within the slack of contact). Uniform random states over the whole joint range
// (scene and self collisions both) and 27-degree lattice-like edges from the free ones.
TEST_CASE("arm batch: the batched sphere checker agrees with the reference on states and edges",
          "[arm]") {
  if (!have_panda()) return;
  auto arm = ArmModel::load(mra::test::panda_spec(kPanda + "/panda_spherized.urdf"));
  CollisionSpec spec;
  spec.disabled_pairs = read_srdf(kPanda + "/panda.srdf").disabled_pairs;
  constexpr int kStates = 3000;
  constexpr double kDegree = 3.14159265358979323846 / 180;
  for (const double padding : {0.0, 0.003}) {
    for (const char* scenario :
         {"bookshelf_small", "bookshelf_tall", "box", "table_pick", "table_under_pick"}) {
      INFO(scenario << ", padding " << padding);
      const Scene scene = scene_from_moveit(
          mra::moveit::read_scene(kPanda + "/problems/" + scenario + "/scene0002.yaml"),
          "panda_link0", {});
      spec.padding = padding;
      spec.batch = true;
      auto batch = CollisionChecker::create(*arm, scene, spec);
      spec.batch = false;
      auto reference = CollisionChecker::create(*arm, scene, spec);
      spec.padding = padding + 2 * kSlack;
      auto reference_slack = CollisionChecker::create(*arm, scene, spec);
      REQUIRE(batch->batched());
      REQUIRE_FALSE(reference->batched());
      std::mt19937_64 rng(11);
      int collisions = 0, missed = 0, beyond_slack = 0, edges = 0, blocked = 0;
      int edge_missed = 0, edge_beyond = 0;
      for (int n = 0; n < kStates; ++n) {
        const std::vector<double> q = random_configuration(*arm, rng);
        const bool ref = reference->state_free(q.data());
        const bool fast = batch->state_free(q.data());
        collisions += !ref;
        missed += !ref && fast;
        beyond_slack += ref && !fast && reference_slack->state_free(q.data());
        if (!ref) continue;
        std::vector<double> b = q;
        const std::size_t joint = static_cast<std::size_t>(n) % 7;
        b[joint] = std::min(q[joint] + 27 * kDegree, arm->joints()[joint].upper);
        const bool ref_edge = reference->motion_free(q.data(), b.data(), kDegree);
        const bool fast_edge = batch->motion_free(q.data(), b.data(), kDegree);
        ++edges;
        blocked += !ref_edge;
        edge_missed += !ref_edge && fast_edge;
        edge_beyond +=
            ref_edge && !fast_edge && reference_slack->motion_free(q.data(), b.data(), kDegree);
      }
      INFO("collisions " << collisions << ", missed " << missed << ", beyond the slack "
                         << beyond_slack << "; edges " << edges << ", blocked " << blocked
                         << ", missed " << edge_missed << ", beyond the slack " << edge_beyond);
      // Teeth: many states collide, and many edges from free states are blocked.
      CHECK(collisions > kStates / 10);
      CHECK(blocked > edges / 50);
      CHECK(missed == 0);
      CHECK(beyond_slack == 0);
      CHECK(edge_missed == 0);
      CHECK(edge_beyond == 0);
    }
  }
}

// Self-collision alone (an empty scene): the batched checker's self pairs are the reference's.
TEST_CASE("arm batch: self-collisions agree with the reference in an empty scene", "[arm]") {
  if (!have_panda()) return;
  auto arm = ArmModel::load(mra::test::panda_spec(kPanda + "/panda_spherized.urdf"));
  CollisionSpec spec;
  spec.disabled_pairs = read_srdf(kPanda + "/panda.srdf").disabled_pairs;
  auto batch = CollisionChecker::create(*arm, Scene{}, spec);
  spec.batch = false;
  auto reference = CollisionChecker::create(*arm, Scene{}, spec);
  REQUIRE(batch->batched());
  std::mt19937_64 rng(5);
  int collisions = 0, disagree = 0;
  for (int n = 0; n < 5000; ++n) {
    const std::vector<double> q = random_configuration(*arm, rng);
    const bool ref = reference->state_free(q.data());
    collisions += !ref;
    disagree += ref != batch->state_free(q.data());
  }
  INFO("self-collisions " << collisions << ", disagreements " << disagree);
  CHECK(collisions > 100);
  CHECK(disagree == 0);
}

// A padded arm sphere 0.2 mm into a cylinder (radially, and through an end cap) collides, and
// 0.2 mm clear of it is free, for both checkers. Bullet's GJK distance, which the reference
// used for spheres against cylinders, let such a sphere sink up to 0.36 mm in.
TEST_CASE("arm batch: a padded sphere against a cylinder is exact to a fraction of a millimetre",
          "[arm]") {
  if (!have_panda()) return;
  auto arm = ArmModel::load(mra::test::panda_spec(kPanda + "/panda_spherized.urdf"));
  const auto& links = static_cast<const UrdfArm&>(*arm).links();
  constexpr double kPadding = 0.01, kCylinder = 0.05, kGap = 0.0002;
  // The scene alone: padded by 1 cm, panda_link5 and panda_link7 nearly always touch.
  CollisionSpec spec;
  for (std::size_t a = 0; a < links.size(); ++a)
    for (std::size_t b = a + 1; b < links.size(); ++b)
      spec.disabled_pairs.emplace_back(links[a].name, links[b].name);
  spec.padding = kPadding;
  spec.batch = false;
  // A configuration free of the robot's static body at that padding.
  std::mt19937_64 rng(2);
  std::vector<double> q = random_configuration(*arm, rng);
  auto empty = CollisionChecker::create(*arm, Scene{}, spec);
  for (int tries = 0; tries < 1000 && !empty->state_free(q.data()); ++tries)
    q = random_configuration(*arm, rng);
  REQUIRE(empty->state_free(q.data()));
  Eigen::Isometry3d frames[kMaxDof + 1];
  arm->frames(q.data(), frames);
  // The sphere that reaches furthest along +x, and the one that reaches highest.
  Eigen::Vector3d far_x(-1e9, 0, 0), top(0, 0, -1e9);
  double far_x_radius = 0, top_radius = 0;
  for (const RobotLink& l : links) {
    if (l.frame == 0) continue;
    for (const Shape& s : l.collision) {
      const Eigen::Vector3d c = frames[l.frame] * l.pose * s.pose.translation();
      if (c.x() + s.radius > far_x.x() + far_x_radius) far_x = c, far_x_radius = s.radius;
      if (c.z() + s.radius > top.z() + top_radius) top = c, top_radius = s.radius;
    }
  }
  const auto scene_with = [](const Eigen::Vector3d& at, double length) {
    Scene scene;
    Shape cylinder;
    cylinder.kind = Shape::Kind::cylinder;
    cylinder.radius = kCylinder;
    cylinder.length = length;
    cylinder.pose.translation() = at;
    scene.shapes.push_back(cylinder);
    return scene;
  };
  for (const bool batched : {false, true}) {
    spec.batch = batched;
    for (const double gap : {-kGap, kGap}) {
      INFO((batched ? "batched" : "reference") << ", gap " << gap);
      // Radial: a short upright cylinder beside the sphere, its side gap from the padded sphere.
      const double reach = far_x_radius + kPadding + kCylinder + gap;
      auto side = CollisionChecker::create(
          *arm, scene_with(far_x + Eigen::Vector3d(reach, 0, 0), 0.01), spec);
      CHECK(batched == side->batched());
      CHECK(side->state_free(q.data()) == (gap > 0));
      // Axial: a wide flat cylinder above the highest sphere, its lower cap gap above it.
      const double lift = top_radius + kPadding + 0.005 + gap;
      auto cap =
          CollisionChecker::create(*arm, scene_with(top + Eigen::Vector3d(0, 0, lift), 0.01), spec);
      CHECK(cap->state_free(q.data()) == (gap > 0));
    }
  }
}

// A motion's later batches test only what its first batch found within reach of where the balls
// can move (CollisionSpec::batch_culling): the same verdicts and the same number of configurations
// evaluated as testing everything in every batch, on motions of one joint and of all joints, many
// of them blocked only after the first batch. Both checkers are built as every user's is.
TEST_CASE("arm batch: culling after a motion's first batch keeps every verdict", "[arm]") {
  if (!have_panda()) return;
  auto arm = ArmModel::load(mra::test::panda_spec(kPanda + "/panda_spherized.urdf"));
  CollisionSpec spec;
  spec.disabled_pairs = read_srdf(kPanda + "/panda.srdf").disabled_pairs;
  constexpr double kDegree = 3.14159265358979323846 / 180;
  const auto within = [&](std::size_t j, double x) {
    return x >= arm->joints()[j].lower && x <= arm->joints()[j].upper;
  };
  int edges = 0, blocked = 0, blocked_later = 0;
  for (const char* scenario : {"bookshelf_tall", "box", "table_under_pick"}) {
    INFO(scenario);
    const Scene scene = scene_from_moveit(
        mra::moveit::read_scene(kPanda + "/problems/" + scenario + "/scene0003.yaml"),
        "panda_link0", {});
    spec.batch_culling = true;
    auto culled = CollisionChecker::create(*arm, scene, spec);
    spec.batch_culling = false;
    auto plain = CollisionChecker::create(*arm, scene, spec);
    REQUIRE(culled->batched());
    REQUIRE(plain->batched());
    std::mt19937_64 rng(17);
    for (int n = 0; n < 4000; ++n) {
      const std::vector<double> a = random_configuration(*arm, rng);
      if (!plain->state_free(a.data())) continue;
      // One joint by 90 degrees at 1-degree steps, or every joint by up to 45 degrees at once in
      // 120 steps: long motions, whose lanes are far apart, so that many are blocked only between
      // the first batch's samples. A joint that would leave its limits turns the other way (the
      // checker rejects a motion whose end is outside them).
      std::vector<double> b = a;
      int steps = 90;
      if (n % 2) {
        const std::size_t j = static_cast<std::size_t>(n / 2) % b.size();
        b[j] = within(j, a[j] + 90 * kDegree) ? a[j] + 90 * kDegree : a[j] - 90 * kDegree;
        if (!within(j, b[j])) continue;
      } else {
        for (std::size_t j = 0; j < b.size(); ++j) {
          const double d = std::uniform_real_distribution<double>(-45, 45)(rng) * kDegree;
          b[j] = within(j, a[j] + d) ? a[j] + d : a[j] - d;
        }
        steps = 120;
      }
      const std::uint64_t culled_before = culled->state_checks();
      const std::uint64_t plain_before = plain->state_checks();
      const bool free_culled =
          culled->samples_free(a.data(), b.data(), 0, steps, steps, arm->joints());
      const bool free_plain =
          plain->samples_free(a.data(), b.data(), 0, steps, steps, arm->joints());
      const std::uint64_t checked_culled = culled->state_checks() - culled_before;
      const std::uint64_t checked_plain = plain->state_checks() - plain_before;
      ++edges;
      blocked += !free_plain;
      blocked_later += !free_plain && checked_plain > SphereBatch::kLanes;
      REQUIRE(free_culled == free_plain);
      REQUIRE(checked_culled == checked_plain);
    }
  }
  INFO("edges " << edges << ", blocked " << blocked << ", after the first batch " << blocked_later);
  CHECK(edges > 3000);
  CHECK(blocked_later > 100);
}
