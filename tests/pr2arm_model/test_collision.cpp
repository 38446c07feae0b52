// Collision checking of the PR2 arm with both robot models: the shelf fixture, self-collision,
// agreement of meshes and spheres on clear cases, motion checks, disabled pairs, bad input.
#include <catch2/catch.hpp>

#include <arm_model.hpp>
#include <mesh.hpp>
#include <support/allocations.hpp>
#include <support/pr2_data.hpp>
#include <support/shared_data.hpp>
#include <support/temp_dir.hpp>
#include <urdf_arm.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

using namespace mra::arm;

namespace {

const std::string kFixtures = MRA_PR2ARM_FIXTURES;

using mra::test::have_pr2;

CollisionSpec model_spec(CollisionSpec::RobotModel model) {
  CollisionSpec spec;
  spec.robot_model = model;
  spec.spheres_path =
      mra::test::shared_data_file("pr2/sbpl_collision_models", "smpl_collision_model_pr2.yaml");
  return spec;
}

const CollisionSpec::RobotModel kModels[] = {CollisionSpec::RobotModel::meshes,
                                             CollisionSpec::RobotModel::spheres};
const char* name_of(CollisionSpec::RobotModel m) {
  return m == CollisionSpec::RobotModel::meshes ? "meshes" : "spheres";
}

Shape box(const std::string& name, const Eigen::Vector3d& center, double side) {
  Shape s;
  s.name = name;
  s.kind = Shape::Kind::box;
  s.size = Eigen::Vector3d::Constant(side);
  s.pose.translation() = center;
  return s;
}

// Where random scene objects go: x, y, z of a point, r of a size.
struct Draws {
  std::uniform_real_distribution<double> x, y, z, r;
};

// A cube of random side at a random point, turned about a random axis.
Shape turned_box(const std::string& name, Draws& d, std::mt19937_64& rng) {
  Shape s = box(name, Eigen::Vector3d(d.x(rng), d.y(rng), d.z(rng)), d.r(rng));
  s.pose.linear() =
      Eigen::AngleAxisd(d.x(rng) * 4, Eigen::Vector3d(d.x(rng), d.y(rng), d.z(rng)).normalized())
          .toRotationMatrix();
  return s;
}

// Every vertex of every moving link's collision mesh, as (chain frame, point in that frame): the
// arm's real geometry, read independently of the checker's hulls.
std::vector<std::pair<int, Eigen::Vector3d>> moving_mesh_vertices(const UrdfArm& arm) {
  std::vector<std::pair<int, Eigen::Vector3d>> points;
  for (const RobotLink& link : arm.links()) {
    if (link.frame == 0) continue;
    for (const Shape& g : link.collision) {
      if (g.kind != Shape::Kind::mesh) continue;
      for (const Eigen::Vector3d& v : read_mesh(g.mesh_path, g.mesh_scale, g.mesh_path).vertices)
        points.emplace_back(link.frame, link.pose * g.pose * v);
    }
  }
  return points;
}

// The arm straight ahead, level with board_mid's top: the gripper rests in the board.
const std::vector<double> kIntoBoard = {-0.3, 0, 0, -0.15, 0, -0.1, 0};
// Raised 0.1 rad: the gripper between board_mid and board_high.
const std::vector<double> kBetweenBoards = {-0.3, -0.1, 0, -0.15, 0, -0.1, 0};
// Elbow and wrist folded all the way: the gripper on the upper arm.
const std::vector<double> kFolded = {-0.5, 0, 0, -2.12, 0, -2.0, 0};
// Arm straight out to the right side.
const std::vector<double> kSide = {-1.5, -0.1, 0, -0.15, 0, -0.1, 0};

}  // namespace

TEST_CASE("collision: the shelf fixture, into a board and between boards", "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const Scene shelf = load_scene(kFixtures + "/shelf.yaml", "base_footprint");
  for (auto model : kModels) {
    INFO(name_of(model));
    auto empty = CollisionChecker::create(*arm, Scene{}, model_spec(model));
    auto checker = CollisionChecker::create(*arm, shelf, model_spec(model));
    CHECK(empty->state_free(kIntoBoard.data()));
    CHECK_FALSE(checker->state_free(kIntoBoard.data()));
    bool board = false;
    for (const auto& [a, b] : checker->contacts(kIntoBoard.data()))
      board = board || b == "scene:board_mid";
    CHECK(board);
    CHECK(checker->state_free(kBetweenBoards.data()));
    CHECK(checker->state_free(kSide.data()));
    CHECK(checker->state_checks() == 3);
  }
}

TEST_CASE("collision: padding inflates the arm", "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const Scene shelf = load_scene(kFixtures + "/shelf.yaml");
  for (auto model : kModels) {
    INFO(name_of(model));
    CollisionSpec spec = model_spec(model);
    CHECK(CollisionChecker::create(*arm, shelf, spec)->state_free(kBetweenBoards.data()));
    // The gripper is about 6 cm above board_mid.
    spec.padding = 0.1;
    auto padded = CollisionChecker::create(*arm, shelf, spec);
    CHECK_FALSE(padded->state_free(kBetweenBoards.data()));
    bool board = false;
    for (const auto& [a, b] : padded->contacts(kBetweenBoards.data()))
      board = board || b == "scene:board_mid";
    CHECK(board);
  }
}

TEST_CASE("collision: self-collision of a folded arm", "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  for (auto model : kModels) {
    INFO(name_of(model));
    auto checker = CollisionChecker::create(*arm, Scene{}, model_spec(model));
    CHECK_FALSE(checker->state_free(kFolded.data()));
    const auto contacts = checker->contacts(kFolded.data());
    REQUIRE_FALSE(contacts.empty());
    for (const auto& [a, b] : contacts) {
      INFO(a << " - " << b);
      CHECK(a.rfind("r_", 0) == 0);
      CHECK(b.rfind("r_", 0) == 0);  // arm against arm, not body or scene
    }
  }
}

TEST_CASE("collision: outside the joint limits is never free", "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  auto checker = CollisionChecker::create(*arm, Scene{}, model_spec(kModels[1]));
  std::vector<double> q = kSide;
  REQUIRE(checker->state_free(q.data()));
  q[3] = 0.1;  // elbow past its soft limit
  CHECK_FALSE(checker->state_free(q.data()));
  q = kSide;
  q[4] = 9.0;  // a wrapping joint has no limit
  CHECK(checker->state_free(q.data()));
}

TEST_CASE("collision: meshes and spheres agree on clear cases", "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  auto mesh_self = CollisionChecker::create(*arm, Scene{}, model_spec(kModels[0]));
  auto sphere_self = CollisionChecker::create(*arm, Scene{}, model_spec(kModels[1]));
  std::mt19937_64 rng(5);
  int compared = 0;
  for (int n = 0; n < 400 && compared < 40; ++n) {
    std::vector<double> q;
    for (const JointInfo& j : arm->joints())
      q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
    if (!mesh_self->state_free(q.data()) || !sphere_self->state_free(q.data())) continue;
    ++compared;
    const Eigen::Vector3d wrist = arm->tip_pose(q.data()).translation();
    Scene far, deep;
    far.shapes = {box("far", Eigen::Vector3d(3, 3, 0.5), 0.5)};
    deep.shapes = {box("around_wrist", wrist, 0.5)};
    for (auto model : kModels) {
      INFO(name_of(model) << " config " << n);
      // The pairs sampled once, so 160 checkers cost no sampling.
      CollisionSpec spec = model_spec(model);
      spec.disabled_pairs = (model == kModels[0] ? mesh_self : sphere_self)->disabled_pairs();
      CHECK(CollisionChecker::create(*arm, far, spec)->state_free(q.data()));
      CHECK_FALSE(CollisionChecker::create(*arm, deep, spec)->state_free(q.data()));
    }
  }
  CHECK(compared == 40);
}

TEST_CASE("collision: the sphere model's closed-form tests agree with Bullet's GJK",
          "[pr2arm_model]") {
  // state_free takes sphere-sphere and sphere-box pairs in closed form; contacts() runs GJK on
  // every pair. On random states against boxes and spheres around the arm they must agree.
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  Scene scene;
  std::mt19937_64 rng(9);
  using U = std::uniform_real_distribution<double>;
  Draws d{U(0.1, 0.8), U(-0.8, 0.4), U(0.3, 1.3), U(0.03, 0.15)};
  for (int i = 0; i < 12; ++i) {
    scene.shapes.push_back(turned_box("box" + std::to_string(i), d, rng));
    Shape ball;
    ball.name = "ball" + std::to_string(i);
    ball.kind = Shape::Kind::sphere;
    ball.radius = d.r(rng);
    ball.pose.translation() = Eigen::Vector3d(d.x(rng), d.y(rng), d.z(rng));
    scene.shapes.push_back(ball);
  }
  CollisionSpec spec = model_spec(CollisionSpec::RobotModel::spheres);
  spec.padding = 0.02;
  auto checker = CollisionChecker::create(*arm, scene, spec);
  int free = 0, blocked = 0;
  for (int n = 0; n < 3000; ++n) {
    std::vector<double> q;
    for (const JointInfo& j : arm->joints())
      q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
    const bool is_free = checker->state_free(q.data());
    INFO("config " << n);
    CHECK(is_free == checker->contacts(q.data()).empty());
    ++(is_free ? free : blocked);
  }
  // Both outcomes occur often, so the agreement says something.
  CHECK(free > 50);
  CHECK(blocked > 300);
}

TEST_CASE("collision: state_free agrees with plain GJK on every pair, both models",
          "[pr2arm_model]") {
  // state_free screens pairs (trees, boxes, separating axes, closed forms, a boolean GJK with
  // cached axes) and skips the pairs proven apart over the joint range; contacts() runs Bullet's
  // GJK distance on every enabled pair with none of that. On random states and on states within
  // micrometres of contact (bisected between a free and a colliding one) they must agree, except
  // that at the contact threshold itself float rounding may tip either way: a disagreement must
  // vanish when the reference's padding moves 0.1 mm the fast path's way.
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  Scene scene = load_scene(kFixtures + "/shelf.yaml");
  std::mt19937_64 rng(17);
  using U = std::uniform_real_distribution<double>;
  Draws d{U(0.2, 0.8), U(-0.8, 0.3), U(0.3, 1.3), U(0.03, 0.12)};
  for (int i = 0; i < 4; ++i) {
    scene.shapes.push_back(turned_box("box" + std::to_string(i), d, rng));
    Shape post;
    post.name = "post" + std::to_string(i);
    post.kind = Shape::Kind::cylinder;
    post.radius = d.r(rng) / 2;
    post.length = 0.4;
    post.pose.translation() = Eigen::Vector3d(d.x(rng), d.y(rng), d.z(rng));
    scene.shapes.push_back(post);
  }
  const double kPadding = 0.01, kTolerance = 1e-4;
  for (auto model : kModels) {
    INFO(name_of(model));
    CollisionSpec spec = model_spec(model);
    spec.padding = kPadding;
    auto fast = CollisionChecker::create(*arm, scene, spec);
    CHECK(fast->separated_pairs() > 0);  // the skipped pairs are part of what is compared
    spec.disabled_pairs = fast->disabled_pairs();
    spec.padding = kPadding - kTolerance;
    auto thinner = CollisionChecker::create(*arm, scene, spec);
    spec.padding = kPadding + kTolerance;
    auto thicker = CollisionChecker::create(*arm, scene, spec);
    int compared = 0, agreed = 0, free = 0;
    const auto compare = [&](const std::vector<double>& q) {
      const bool is_free = fast->state_free(q.data());
      const bool reference = fast->contacts(q.data()).empty();
      ++compared;
      free += is_free;
      if (is_free == reference) {
        ++agreed;
        return;
      }
      if (is_free)
        CHECK(thinner->contacts(q.data()).empty());
      else
        CHECK_FALSE(thicker->contacts(q.data()).empty());
    };
    const auto random_state = [&] {
      std::vector<double> q;
      for (const JointInfo& j : arm->joints())
        q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
      return q;
    };
    for (int n = 0; n < 400; ++n) compare(random_state());
    CHECK(agreed == compared);  // random states are not at a threshold
    const int random_free = free;
    CHECK(random_free > 40);
    CHECK(random_free < 360);
    int near = 0;
    std::vector<double> q(arm->dof());
    while (near < 100) {
      std::vector<double> open = random_state(), blocked = random_state();
      if (!fast->state_free(open.data()) || fast->state_free(blocked.data())) continue;
      for (int step = 0; step < 24; ++step) {
        interpolate_joints(arm->joints(), open.data(), blocked.data(), 0.5, q.data());
        (fast->state_free(q.data()) ? open : blocked) = q;
      }
      // Within micrometres of each other, so both within the tolerance of contact.
      CHECK(thinner->contacts(open.data()).empty());
      CHECK_FALSE(thicker->contacts(blocked.data()).empty());
      compare(open);
      compare(blocked);
      ++near;
    }
    // Near contact, exact agreement is up to float rounding (about half here); what must hold is
    // checked above.
    UNSCOPED_INFO(name_of(model) << ": " << agreed << " of " << compared << " agree exactly");
  }
}

TEST_CASE("collision: joint sweep radii bound how fast the whole geometry moves",
          "[pr2arm_model]") {
  // Independently of the checker: every vertex of every moving link's collision mesh, placed by
  // the chain's frames, moved by a small step of one joint at random configurations. Its speed
  // never exceeds the joint's sweep radius, and the bound is not loose. The fingertips reach
  // beyond the tip frame, so the largest radius exceeds max_tip_lever.
  if (!have_pr2()) return;
  auto model = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const auto& arm = dynamic_cast<const UrdfArm&>(*model);
  auto checker = CollisionChecker::create(arm, Scene{}, model_spec(kModels[0]));
  const std::vector<double>& radii = checker->joint_sweep_radii();
  REQUIRE(radii.size() == arm.dof());
  const std::vector<std::pair<int, Eigen::Vector3d>> points = moving_mesh_vertices(arm);
  REQUIRE(points.size() > 1000);
  std::mt19937_64 rng(4);
  std::vector<double> fastest(arm.dof(), 0.0);
  Eigen::Isometry3d before[kMaxDof + 1], after[kMaxDof + 1];
  const double kStep = 1e-6;
  for (int n = 0; n < 200; ++n) {
    std::vector<double> q;
    for (const JointInfo& j : arm.joints())
      q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
    arm.frames(q.data(), before);
    for (std::size_t j = 0; j < arm.dof(); ++j) {
      std::vector<double> moved = q;
      moved[j] += kStep;
      arm.frames(moved.data(), after);
      for (const auto& [frame, p] : points)
        fastest[j] = std::max(fastest[j], (after[frame] * p - before[frame] * p).norm() / kStep);
    }
  }
  for (std::size_t j = 0; j < arm.dof(); ++j) {
    INFO("joint " << j << ": sweep radius " << radii[j] << " m, fastest sampled " << fastest[j]);
    CHECK(fastest[j] <= radii[j] + 1e-6);
    CHECK(radii[j] <= 1.05 * fastest[j] + 0.01);
  }
  const double largest = *std::max_element(radii.begin(), radii.end());
  CHECK(largest > arm.max_tip_lever() + 0.1);
  // The sphere model covers about the same geometry.
  auto spheres = CollisionChecker::create(arm, Scene{}, model_spec(kModels[1]));
  const double sphere_largest =
      *std::max_element(spheres->joint_sweep_radii().begin(), spheres->joint_sweep_radii().end());
  CHECK(sphere_largest > arm.max_tip_lever() + 0.1);
  CHECK(std::abs(sphere_largest - largest) < 0.1);
}

TEST_CASE("collision: the mesh model is conservative against the scene", "[pr2arm_model]") {
  // Independently of the checker: every vertex of every moving link's collision mesh, placed by
  // the chain's frames, tested against each scene box in the box's own frame. A state the mesh
  // model calls free (with no padding) has no vertex inside a box. The simplified hulls alone lie
  // up to 37 mm inside the meshes; the shortfall inflation must make up for it. States within
  // micrometres of contact (bisected) are where a shortfall would show.
  if (!have_pr2()) return;
  auto model = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const auto& arm = dynamic_cast<const UrdfArm&>(*model);
  const std::vector<std::pair<int, Eigen::Vector3d>> points = moving_mesh_vertices(arm);
  REQUIRE(points.size() > 1000);
  std::mt19937_64 rng(23);
  using U = std::uniform_real_distribution<double>;
  Draws d{U(0.3, 0.8), U(-0.9, 0.2), U(0.4, 1.3), U(0.08, 0.2)};
  Scene scene;
  for (int i = 0; i < 8; ++i) scene.shapes.push_back(turned_box("box" + std::to_string(i), d, rng));
  CollisionSpec spec = model_spec(CollisionSpec::RobotModel::meshes);
  spec.padding = 0;
  auto checker = CollisionChecker::create(arm, scene, spec);
  // How deep the mesh's deepest vertex lies inside any box at q (0 when none is inside).
  const auto deepest_vertex = [&](const std::vector<double>& q) {
    Eigen::Isometry3d frames[kMaxDof + 1];
    arm.frames(q.data(), frames);
    double depth = 0;
    for (const auto& [frame, p] : points) {
      const Eigen::Vector3d world = frames[frame] * p;
      for (const Shape& b : scene.shapes) {
        const Eigen::Vector3d local = b.pose.inverse() * world;
        const Eigen::Vector3d inside = b.size / 2 - local.cwiseAbs();
        depth = std::max(depth, inside.minCoeff());
      }
    }
    return depth;
  };
  const auto random_state = [&] {
    std::vector<double> q;
    for (const JointInfo& j : arm.joints()) q.push_back(U(j.lower, j.upper)(rng));
    return q;
  };
  int near = 0;
  double worst = 0;
  std::vector<double> q(arm.dof());
  while (near < 150) {
    std::vector<double> open = random_state(), blocked = random_state();
    if (!checker->state_free(open.data()) || checker->state_free(blocked.data())) continue;
    for (int step = 0; step < 24; ++step) {
      interpolate_joints(arm.joints(), open.data(), blocked.data(), 0.5, q.data());
      (checker->state_free(q.data()) ? open : blocked) = q;
    }
    worst = std::max(worst, deepest_vertex(open));
    ++near;
  }
  INFO("deepest vertex inside a box in a state called free: " << worst << " m");
  CHECK(worst < 1e-4);
}

TEST_CASE("collision: a check that keeps the last state's frames agrees with one from scratch",
          "[pr2arm_model]") {
  // state_free recomputes the chain frames from the first joint that changed since the last
  // check and keeps the elements placed on the frames before it. A walk that turns one joint at
  // a time (as lattice motions do) must get the answers of checks that each start afresh (a
  // state with the first joint changed in between moves every frame).
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const Scene scene = load_scene(kFixtures + "/shelf.yaml");
  for (auto model : kModels) {
    INFO(name_of(model));
    auto walker = CollisionChecker::create(*arm, scene, model_spec(model));
    auto fresh = CollisionChecker::create(*arm, scene, model_spec(model));
    std::mt19937_64 rng(23);
    std::vector<double> q = kSide, other(arm->dof());
    int free = 0, blocked = 0;
    for (int n = 0; n < 3000; ++n) {
      const std::size_t j = std::uniform_int_distribution<std::size_t>(0, arm->dof() - 1)(rng);
      const JointInfo& joint = arm->joints()[j];
      q[j] = std::clamp(q[j] + std::uniform_real_distribution<double>(-0.5, 0.5)(rng), joint.lower,
                        joint.upper);
      const bool walked = walker->state_free(q.data());
      other = q;
      other[0] += 0.5;
      fresh->state_free(other.data());
      INFO("step " << n << ", joint " << j);
      REQUIRE(walked == fresh->state_free(q.data()));
      ++(walked ? free : blocked);
    }
    CHECK(free > 300);
    CHECK(blocked > 300);
  }
}

TEST_CASE("collision: a lattice walk that comes back to joint values agrees with plain GJK",
          "[pr2arm_model]") {
  // state_free keeps what it found for each arm frame (against the scene and the body) and for
  // each pair of frames, by the values of the joints before them, and serves a state that comes
  // back to those values from there. A lattice-like search (successors one joint step from a
  // parent, the next parent among them) comes back to them all the time; contacts() tests every
  // pair afresh. With the PR2's shoulder housing spheres, on the shelf among boxes.
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  Scene scene = load_scene(kFixtures + "/shelf.yaml");
  std::mt19937_64 rng(29);
  using U = std::uniform_real_distribution<double>;
  Draws d{U(0.2, 0.8), U(-0.9, 0.2), U(0.1, 1.3), U(0.1, 0.3)};
  for (int i = 0; i < 12; ++i)
    scene.shapes.push_back(turned_box("box" + std::to_string(i), d, rng));
  CollisionSpec spec = model_spec(CollisionSpec::RobotModel::spheres);
  spec.extra_spheres = pr2_shoulder_housing_spheres();
  spec.padding = 0.01;
  spec.batch = false;  // the reference checker, pr2arm's, keeps the verdicts
  auto checker = CollisionChecker::create(*arm, scene, spec);
  REQUIRE_FALSE(checker->batched());
  constexpr double kStep = 9 * 3.14159265358979323846 / 180;  // the middle lattice's
  std::vector<double> parent = kSide, q(arm->dof());
  int compared = 0, agreed = 0, free = 0;
  for (int expansion = 0; expansion < 400; ++expansion) {
    std::vector<std::vector<double>> successors;
    for (std::size_t j = 0; j < arm->dof(); ++j) {
      for (const double sign : {-1.0, 1.0}) {
        q = parent;
        q[j] = std::clamp(parent[j] + sign * kStep, arm->joints()[j].lower, arm->joints()[j].upper);
        const bool is_free = checker->state_free(q.data());
        const bool reference = checker->contacts(q.data()).empty();
        ++compared;
        agreed += is_free == reference;
        free += is_free;
        if (is_free || expansion % 4 == 0) successors.push_back(q);
      }
    }
    // The next parent: a free successor (every fourth time any one, so the walk gets into the
    // scene's boxes), or a fresh random state when there is none and now and then.
    if (!successors.empty() && expansion % 50 != 49) {
      parent =
          successors[std::uniform_int_distribution<std::size_t>(0, successors.size() - 1)(rng)];
    } else {
      for (std::size_t j = 0; j < arm->dof(); ++j)
        parent[j] = U(arm->joints()[j].lower, arm->joints()[j].upper)(rng);
    }
  }
  INFO(agreed << " of " << compared << " agree, " << free << " free");
  CHECK(agreed == compared);
  CHECK(free > compared / 10);
  CHECK(free < compared * 9 / 10);
}

TEST_CASE("collision: motion_free catches an obstacle between two free ends", "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const std::vector<double> a = kSide, b = kBetweenBoards;
  std::vector<double> mid = a;
  for (std::size_t i = 0; i < mid.size(); ++i) mid[i] = (a[i] + b[i]) / 2;
  Scene post;
  post.shapes = {box("post", arm->tip_pose(mid.data()).translation(), 0.1)};
  for (auto model : kModels) {
    INFO(name_of(model));
    auto checker = CollisionChecker::create(*arm, post, model_spec(model));
    REQUIRE(checker->state_free(a.data()));
    REQUIRE(checker->state_free(b.data()));
    CHECK_FALSE(checker->state_free(mid.data()));
    CHECK_FALSE(checker->motion_free(a.data(), b.data(), 0.02));
    auto clear = CollisionChecker::create(*arm, Scene{}, model_spec(model));
    // 1.2 rad of shoulder pan at 0.02 rad a step: 60 steps, 61 states with both ends.
    CHECK(clear->motion_free(a.data(), b.data(), 0.02));
    CHECK(clear->state_checks() == 61);
  }
  SECTION("a wrapping joint moves the short way round") {
    auto checker = CollisionChecker::create(*arm, Scene{}, model_spec(kModels[1]));
    std::vector<double> from = kSide, to = kSide;
    from[4] = 3.0;
    to[4] = -3.0;  // 0.283 rad apart across +-pi, not 6 rad
    CHECK(checker->motion_free(from.data(), to.data(), 0.1));
    CHECK(checker->state_checks() == 4);  // ceil(0.283 / 0.1) = 3 steps, 4 states
  }
}

TEST_CASE("collision: disabled pairs are sampled, deterministic, and can be given back",
          "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const Scene shelf = load_scene(kFixtures + "/shelf.yaml");
  for (auto model : kModels) {
    INFO(name_of(model));
    auto checker = CollisionChecker::create(*arm, shelf, model_spec(model));
    const auto pairs = checker->disabled_pairs();
    CHECK(pairs == CollisionChecker::create(*arm, shelf, model_spec(model))->disabled_pairs());
    // Adjacent: the shoulder pan link and the torso it is mounted on.
    CHECK(std::find(pairs.begin(), pairs.end(),
                    std::make_pair(std::string("r_shoulder_pan_link"),
                                   std::string("torso_lift_link"))) != pairs.end());
    // Far apart links are checked.
    CHECK(std::find(pairs.begin(), pairs.end(),
                    std::make_pair(std::string("base_link"), std::string("r_wrist_roll_link"))) ==
          pairs.end());
    CollisionSpec given = model_spec(model);
    given.disabled_pairs = pairs;
    auto cached = CollisionChecker::create(*arm, shelf, given);
    CHECK(cached->disabled_pairs() == pairs);
    std::mt19937_64 rng(9);
    for (int n = 0; n < 200; ++n) {
      std::vector<double> q;
      for (const JointInfo& j : arm->joints())
        q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
      REQUIRE(cached->state_free(q.data()) == checker->state_free(q.data()));
    }
  }
}

// Whether `where` is FILE:LINE, with or without the column the YAML parser gives (":COL").
inline bool at_line(const std::string& where, const std::string& file, int line) {
  const std::string head = file + ":" + std::to_string(line);
  if (where.compare(0, head.size(), head) != 0) return false;
  if (where.size() == head.size()) return true;
  return where[head.size()] == ':' && where.size() > head.size() + 1 &&
         where.find_first_not_of("0123456789", head.size() + 1) == std::string::npos;
}

TEST_CASE("collision: bad input is a ModelError naming the file or key", "[pr2arm_model]") {
  mra::test::TempDir dir("pr2arm_collision_");
  SECTION("unreadable mesh") {
    dir.write("garbage.stl", "this is not a mesh");
    RobotSpec spec;
    spec.base_link = "base";
    spec.chain_root = "base";
    spec.tip_link = "arm";
    spec.urdf_path =
        dir.write("r.urdf",
                  "<robot name='r'><link name='base'/><link name='arm'><collision><geometry>"
                  "<mesh filename='garbage.stl'/></geometry></collision></link>"
                  "<joint name='j' type='continuous'><parent link='base'/><child link='arm'/>"
                  "<axis xyz='0 0 1'/></joint></robot>");
    auto arm = ArmModel::load(spec);
    try {
      CollisionChecker::create(*arm, Scene{}, CollisionSpec{});
      FAIL("no error");
    } catch (const ModelError& e) {
      CHECK(e.where() == dir.file("garbage.stl"));
      CHECK_THAT(e.what(), Catch::Contains("link 'arm'") && Catch::Contains("cannot read mesh"));
    }
  }
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  SECTION("scene in another frame") {
    const std::string path = dir.write("s.yaml", "name: s\nframe: odom_combined\nobjects: []\n");
    try {
      CollisionChecker::create(*arm, load_scene(path), CollisionSpec{});
      FAIL("no error");
    } catch (const ModelError& e) {
      CHECK(at_line(e.where(), path, 2));
    }
  }
  SECTION("missing sphere model") {
    CollisionSpec spec = model_spec(kModels[1]);
    spec.spheres_path = dir.file("none.yaml");
    try {
      CollisionChecker::create(*arm, Scene{}, spec);
      FAIL("no error");
    } catch (const ModelError& e) {
      CHECK(e.where() == spec.spheres_path);
    }
  }
  SECTION("malformed sphere model") {
    CollisionSpec spec = model_spec(kModels[1]);
    spec.spheres_path = dir.write("spheres.yaml",
                                  "robot_collision_model:\n  spheres_models:\n"
                                  "    - link_name: r_shoulder_pan_link\n      spheres:\n"
                                  "        - { name: s0, x: 0.1, y: 0, z: 0 }\n");
    try {
      CollisionChecker::create(*arm, Scene{}, spec);
      FAIL("no error");
    } catch (const ModelError& e) {
      CHECK(at_line(e.where(), spec.spheres_path, 5));
      CHECK_THAT(e.what(), Catch::Contains("radius"));
    }
  }
  SECTION("unknown link in disabled_pairs") {
    CollisionSpec spec;
    spec.disabled_pairs = {{"r_shoulder_pan_link", "no_such_link"}};
    try {
      CollisionChecker::create(*arm, Scene{}, spec);
      FAIL("no error");
    } catch (const ModelError& e) {
      CHECK(e.where() == "disabled_pairs");
      CHECK_THAT(e.what(), Catch::Contains("no_such_link"));
    }
  }
}

TEST_CASE("collision: state, motion, FK and IK calls allocate nothing once warm",
          "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const Scene shelf = load_scene(kFixtures + "/shelf.yaml");
  std::mt19937_64 rng(2);
  std::vector<std::vector<double>> configs;
  for (int n = 0; n < 300; ++n) {
    std::vector<double> q;
    for (const JointInfo& j : arm->joints())
      q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));
    configs.push_back(q);
  }
  std::vector<double> out(7);
  for (auto model : kModels) {
    INFO(name_of(model));
    auto checker = CollisionChecker::create(*arm, shelf, model_spec(model));
    for (const auto& q : configs) checker->state_free(q.data());  // warm: the traversal stack
    mra::test::reset_largest_allocation();
    int free = 0;
    for (const auto& q : configs) free += checker->state_free(q.data());
    for (std::size_t i = 0; i + 1 < configs.size(); i += 2)
      checker->motion_free(configs[i].data(), configs[i + 1].data(), 0.05);
    double x = 0;
    for (const auto& q : configs) x += arm->tip_pose(q.data()).translation().x();
    ArmModel::IkOptions options;
    arm->ik(arm->tip_pose(configs[0].data()), configs[1].data(), options, rng, out.data());
    CHECK(mra::test::largest_allocation() == 0);
    CHECK(free > 0);
    CHECK(free < 300);
    CHECK(std::isfinite(x));
  }
}

TEST_CASE("collision: body outlines are the robot's static body, not the scene", "[pr2arm_model]") {
  if (!have_pr2()) return;
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  Scene far;
  far.shapes = {box("far", Eigen::Vector3d(3, 3, 0.5), 0.5)};
  for (auto model : kModels) {
    INFO(name_of(model));
    const auto outlines = CollisionChecker::create(*arm, far, model_spec(model))->body_outlines();
    REQUIRE_FALSE(outlines.empty());
    double lowest = 10, highest = -10;
    std::size_t hulls = 0;
    for (const CollisionChecker::Outline& outline : outlines) {
      REQUIRE_FALSE(outline.points.empty());
      // Hulls and boxes have no radius; the sphere model is spheres only. (The mesh model keeps
      // the URDF's few sphere primitives, so it is not hulls only.)
      hulls += outline.radius == 0;
      if (model == CollisionSpec::RobotModel::spheres) CHECK(outline.radius > 0);
      for (const Eigen::Vector3d& p : outline.points) {
        // The PR2's base is 0.67 m square; nothing of it reaches the far box at (3, 3).
        CHECK(std::abs(p.x()) < 0.8);
        CHECK(std::abs(p.y()) < 0.8);
        lowest = std::min(lowest, p.z());
        highest = std::max(highest, p.z());
      }
    }
    if (model == CollisionSpec::RobotModel::meshes) CHECK(hulls * 4 > outlines.size() * 3);
    // From the base near the floor to the head (the torso all the way down: about 1.2 m).
    CHECK(lowest < 0.2);
    CHECK(highest > 1.0);
  }
}

TEST_CASE("collision: pr2arm's extra spheres hold the shoulder housing below the shoulder",
          "[pr2arm_model]") {
  if (!have_pr2()) return;
  const std::vector<CollisionSpec::ExtraSphere> housing = pr2_shoulder_housing_spheres();
  // Every vertex of the pan link's collision mesh more than 0.2 m under the joint lies in one of
  // them (the model's own sphere of the link ends 0.2 m under it).
  const TriangleMesh mesh =
      read_mesh(mra::test::shared_data_file("pr2/pr2_description/urdf/meshes/shoulder_v0",
                                            "shoulder_pan.stl"),
                Eigen::Vector3d::Ones(), "shoulder_pan.stl");
  std::size_t below = 0;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (v.z() > -0.2) continue;
    ++below;
    bool inside = false;
    for (const CollisionSpec::ExtraSphere& s : housing)
      inside = inside || (s.link == "r_shoulder_pan_link" && (v - s.center).norm() <= s.radius);
    INFO("vertex " << v.transpose());
    CHECK(inside);
  }
  CHECK(below > 100);

  // And they stay close to it: no sphere reaches more than 4.5 cm past the housing's flat front,
  // its side or its bottom (the vertices' extremes below z = -0.2 m).
  double front = -1, side = 0, bottom = 0;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (v.z() > -0.2) continue;
    front = std::max(front, v.x());
    side = std::max(side, v.head<2>().norm());
    bottom = std::min(bottom, v.z());
  }
  for (const CollisionSpec::ExtraSphere& s : housing) {
    INFO("sphere at " << s.center.transpose() << ", radius " << s.radius);
    CHECK(s.center.x() + s.radius <= front + 0.045);
    CHECK(s.center.head<2>().norm() + s.radius <= side + 0.045);
    CHECK(s.center.z() - s.radius >= bottom - 0.045);
  }

  // The checker uses them: a 2 cm box inside the housing, 0.35 m under the shoulder and 0.1 m
  // beside its axis, collides with the arm at every shoulder pan (the housing turns about its
  // own axis), and not without them.
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  std::vector<double> q = {0.0, 0.0, 0.0, -0.3, 0.0, -0.3, 0.0};
  std::vector<Eigen::Isometry3d> frames(arm->dof() + 1);
  arm->frames(q.data(), frames.data());
  Scene probe;
  probe.shapes.push_back(box("probe", frames[1] * Eigen::Vector3d(0.0, 0.1, -0.35), 0.02));
  CollisionSpec with = model_spec(CollisionSpec::RobotModel::spheres), without = with;
  with.extra_spheres = housing;
  auto checker = CollisionChecker::create(*arm, probe, with);
  auto bare = CollisionChecker::create(*arm, probe, without);
  // (The right pan's upper limit is 0.56 rad.)
  for (const double pan : {-0.6, -0.3, 0.0, 0.5}) {
    INFO("shoulder pan " << pan);
    q[0] = pan;
    CHECK_FALSE(checker->state_free(q.data()));
    CHECK(bare->state_free(q.data()));
  }
}

TEST_CASE("collision: the housing spheres leave the forearm room where the meshes do",
          "[pr2arm_model]") {
  if (!have_pr2()) return;
  // The start of bookshelf problem 38: the forearm hangs in front of the housing, its hull 8 cm
  // from the housing's mesh. The sphere model with the housing and pr2arm's padding (2.8 cm on
  // each side) must find it free, as the meshes do.
  const std::vector<double> q = {-0.942478, 0.471239,  -3.298672, -1.884956,
                                 2.827433,  -1.884956, 2.827433};
  auto arm = ArmModel::load(pr2_default_spec(mra::test::shared_data_dir()));
  const Scene shelf = load_scene(std::string(MRA_PR2ARM_SCENES) + "/bookshelf.yaml");
  CollisionSpec spheres = model_spec(CollisionSpec::RobotModel::spheres);
  spheres.extra_spheres = pr2_shoulder_housing_spheres();
  spheres.padding = 0.028;
  CollisionSpec meshes = model_spec(CollisionSpec::RobotModel::meshes);
  meshes.padding = 0.028;
  for (const CollisionSpec& spec : {meshes, spheres}) {
    INFO(name_of(spec.robot_model));
    auto checker = CollisionChecker::create(*arm, shelf, spec);
    for (const auto& [a, b] : checker->contacts(q.data())) {
      INFO(a << " - " << b);
      CHECK(a != "r_shoulder_pan_link");
      CHECK(b != "r_shoulder_pan_link");
    }
  }
  CHECK(CollisionChecker::create(*arm, shelf, spheres)->state_free(q.data()));
}
