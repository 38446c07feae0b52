// Collision checking with Bullet's GJK on convex elements: the arm's links (URDF collision
// meshes as simplified convex hulls and primitives, or the SMPL sphere model) against the scene
// and the rest of the robot (static), and against each other.
//
// Why not btCollisionWorld: a full performDiscreteCollisionDetection per state rebuilds pair
// caches and reports near misses as contacts; here one check is per-element AABB queries of a
// btDbvt over the static world, an AABB test per enabled self pair, and GJK distance (no EPA)
// on what overlaps, stopping at the first penetration, with no allocation.
#include "input_file.hpp"
#include "mesh.hpp"
#include "sphere_batch.hpp"
#include "urdf_arm.hpp"

#include <mra/loader/config_tree.hpp>
#include <mra/sdk/config.hpp>

#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btShapeHull.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btTriangleShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace mra::arm {

namespace {

// Samples for the disabled pairs, and the share of them a pair must collide in to count as
// always colliding (MoveIt's setup assistant uses 95 %).
constexpr int kPairSamples = 2000;
constexpr double kAlwaysFraction = 0.95;
// Samples that spare the separation proofs the pairs that collide, when the pairs were given.
constexpr int kTouchSamples = 300;

btTransform to_bullet(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return btTransform(btMatrix3x3(static_cast<btScalar>(r(0, 0)), static_cast<btScalar>(r(0, 1)),
                                 static_cast<btScalar>(r(0, 2)), static_cast<btScalar>(r(1, 0)),
                                 static_cast<btScalar>(r(1, 1)), static_cast<btScalar>(r(1, 2)),
                                 static_cast<btScalar>(r(2, 0)), static_cast<btScalar>(r(2, 1)),
                                 static_cast<btScalar>(r(2, 2))),
                     btVector3(static_cast<btScalar>(t.translation().x()),
                               static_cast<btScalar>(t.translation().y()),
                               static_cast<btScalar>(t.translation().z())));
}

// One convex piece. Its margin is kept at 0 except for spheres (a point core with the radius as
// margin); `inflate` is the margin plus any padding, so two elements collide when their cores
// are closer than the sum of their inflations.
struct Element {
  // sphere: a point core at the origin of `local` (the SMPL model is all spheres); box: a box of
  // half extents `half` about that origin, no margin; cylinder: about local z, box_half = radius,
  // radius, half length. A sphere against these has an exact closed-form test.
  enum class Form { convex, sphere, box, cylinder };
  Form form = Form::convex;
  btVector3 box_half{0, 0, 0};  // box, cylinder: the core's half extents (without any padding)
  const btConvexShape* shape = nullptr;
  btTransform local;  // arm: in its chain frame; static: in the base frame
  btScalar inflate = 0;
  // Arm meshes: how far the mesh reaches outside the simplified hull, added to `inflate` against
  // the scene (see hull_of); `half` includes it.
  btScalar scene_extra = 0;
  btVector3 center, half;  // AABB of the inflated element in its own frame
  int link = -1;           // arm elements: arm link; static: body link, -1 for the scene
  int object = -1;         // scene elements: index of the scene object
  int frame = 0;
  bool extra = false;  // arm: one of CollisionSpec::extra_spheres
};

// What Bullet's GJK distance says: the cores closer than the two inflations.
bool penetrates_by_distance(const Element& a, const btTransform& ta, const Element& b,
                            const btTransform& tb) {
  btGjkEpaSolver2::sResults r;
  const btVector3 guess = tb.getOrigin() - ta.getOrigin();
  if (btGjkEpaSolver2::Distance(a.shape, ta, b.shape, tb, guess, r))
    return r.distance < a.inflate + b.inflate;
  if (r.status == btGjkEpaSolver2::sResults::Penetrating) return true;
  // GJK failed, which happens when the cores just touch: EPA decides.
  return btGjkEpaSolver2::Penetration(a.shape, ta, b.shape, tb, guess, r, false) &&
         r.distance < a.inflate + b.inflate;
}

// Support point of the inflated element in world direction d (not zero), from Bullet's support
// mapping of its core.
inline btVector3 support(const Element& e, const btTransform& t, const btVector3& d) {
  btVector3 p = t(e.shape->localGetSupportVertexWithoutMarginNonVirtual(d * t.getBasis()));
  if (e.inflate > 0) p += d * (e.inflate / d.length());
  return p;
}

enum class Gjk { separated, intersecting, unsure };

// The simplex step of a boolean GJK: reduces `s` (newest point last) to the feature nearest the
// origin and sets the next search direction. Face normals are oriented by the opposite vertex,
// so no winding bookkeeping is needed.
Gjk reduce(btVector3* s, int& n, btVector3& d) {
  constexpr btScalar kTiny = btScalar(1e-14);
  for (;;) {
    const btVector3 a = s[n - 1], ao = -a;
    if (n == 2) {
      const btVector3 ab = s[0] - a;
      if (ab.dot(ao) > 0) {
        d = ab.cross(ao).cross(ab);
        if (d.length2() < kTiny) return Gjk::unsure;  // origin on the segment
      } else {
        s[0] = a;
        n = 1;
        d = ao;
      }
      return Gjk::separated;  // "keep searching"
    }
    if (n == 3) {
      const btVector3 b = s[1], c = s[0];
      const btVector3 ab = b - a, ac = c - a, normal = ab.cross(ac);
      if (ab.cross(normal).dot(ao) > 0) {
        s[0] = b;
        s[1] = a;
        n = 2;
        continue;
      }
      if (normal.cross(ac).dot(ao) > 0) {
        s[0] = c;
        s[1] = a;
        n = 2;
        continue;
      }
      const btScalar side = normal.dot(ao);
      if (std::abs(side) < kTiny) return Gjk::unsure;  // origin in the triangle
      d = side > 0 ? normal : -normal;
      return Gjk::separated;
    }
    // Tetrahedron: the faces through the newest point, each against its opposite vertex.
    const btVector3 b = s[2], c = s[1], dd = s[0];
    const btVector3 faces[3][3] = {{b, c, dd}, {c, dd, b}, {dd, b, c}};
    bool outside = false;
    for (const auto& f : faces) {
      btVector3 normal = (f[0] - a).cross(f[1] - a);
      if (normal.dot(f[2] - a) > 0) normal = -normal;
      if (normal.dot(ao) > 0) {
        s[0] = f[1];
        s[1] = f[0];
        s[2] = a;
        n = 3;
        outside = true;
        break;
      }
    }
    if (!outside) return Gjk::intersecting;
  }
}

// Boolean GJK on the inflated elements. Its "separated" is a certificate (a support point w with
// w.d < 0: the whole Minkowski difference lies on one side of a plane through the origin), found
// after a few support calls, which is what makes a free state cheap. Its "intersecting" (in float,
// a flat tetrahedron can seem to enclose the origin) and every undecided case go to Bullet's GJK
// distance, which alone decides a collision. `axis`, when given, holds the pair's last separating
// direction: the planner checks neighbouring states one after another, and there the old axis
// usually still separates, after one support call.
bool penetrates(const Element& a, const btTransform& ta, const Element& b, const btTransform& tb,
                btVector3* axis = nullptr) {
  btVector3 d = axis && axis->length2() > 0 ? *axis : tb(b.center) - ta(a.center);
  if (d.length2() < btScalar(1e-12)) d = btVector3(1, 0, 0);
  btVector3 s[4];
  int n = 0;
  s[n++] = support(a, ta, d) - support(b, tb, -d);
  if (s[0].dot(d) < 0) {  // the first direction already separates
    if (axis) *axis = d;
    return false;
  }
  d = -s[0];
  for (int iteration = 0; iteration < 48; ++iteration) {
    if (d.length2() < btScalar(1e-14)) break;  // the origin is a support point: touching
    const btVector3 w = support(a, ta, d) - support(b, tb, -d);
    if (w.dot(d) < 0) {  // a plane through the origin separates
      if (axis) *axis = d;
      return false;
    }
    s[n++] = w;
    if (reduce(s, n, d) != Gjk::separated) break;
  }
  return penetrates_by_distance(a, ta, b, tb);
}

// The sphere-sphere, sphere-box and sphere-cylinder pairs (every pair the sphere model makes
// against a scene of primitives and itself) in closed form, exactly: 1 or 0, and -1 for a pair
// that needs GJK. `a` is the arm's element. (GJK's distance has a tolerance: it let a padded
// sphere sink up to 0.36 mm into a cylinder.)
inline int penetrates_exactly(const Element& a, const btTransform& ta, const Element& b,
                              const btTransform& tb) {
  if (a.form != Element::Form::sphere || b.form == Element::Form::convex) return -1;
  const btScalar reach = a.inflate + b.inflate;
  const btVector3& centre = ta.getOrigin();
  if (b.form == Element::Form::sphere) return (tb.getOrigin() - centre).length2() < reach * reach;
  const btVector3 local = tb.invXform(centre);
  if (b.form == Element::Form::cylinder) {
    const btScalar radial = std::max(
        std::sqrt(local.x() * local.x() + local.y() * local.y()) - b.box_half.x(), btScalar(0));
    const btScalar axial = std::max(std::abs(local.z()) - b.box_half.z(), btScalar(0));
    return radial * radial + axial * axial < reach * reach;
  }
  const btVector3 outside(std::max(std::abs(local.x()) - b.box_half.x(), btScalar(0)),
                          std::max(std::abs(local.y()) - b.box_half.y(), btScalar(0)),
                          std::max(std::abs(local.z()) - b.box_half.z(), btScalar(0)));
  return outside.length2() < reach * reach;
}

void world_aabb(const Element& e, const btTransform& t, btVector3& lo, btVector3& hi) {
  const btVector3 c = t(e.center);
  const btVector3 h = t.getBasis().absolute() * e.half;
  lo = c - h;
  hi = c + h;
}

// Points whose convex hull is the element's core (for a cylinder, its bounding box's corners,
// which contain it), in the element's frame (`local` applied).
std::vector<btVector3> core_points(const Element& e) {
  std::vector<btVector3> out;
  if (const auto* hull = dynamic_cast<const btConvexHullShape*>(e.shape)) {
    for (int i = 0; i < hull->getNumPoints(); ++i) out.push_back(hull->getUnscaledPoints()[i]);
  } else if (e.form == Element::Form::sphere) {
    out.emplace_back(0, 0, 0);
  } else if (const auto* tri = dynamic_cast<const btTriangleShape*>(e.shape)) {
    for (int i = 0; i < 3; ++i) out.push_back(tri->m_vertices1[i]);
  } else {
    btTransform id;
    id.setIdentity();
    btVector3 lo, hi;
    e.shape->getAabb(id, lo, hi);  // box, cylinder: margin 0, so their own extents
    for (int k = 0; k < 8; ++k)
      out.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  }
  for (btVector3& p : out) p = e.local(p);
  return out;
}

// Separating axis test of the two elements' oriented boxes (their own-frame AABBs placed by
// their transforms; Gottschalk's 15 axes). Far cheaper than GJK and much tighter than world
// AABBs for long links at an angle, so it screens pairs before GJK.
bool boxes_overlap(const Element& a, const btTransform& ta, const Element& b,
                   const btTransform& tb) {
  const btMatrix3x3& ra = ta.getBasis();
  const btMatrix3x3& rb = tb.getBasis();
  const btMatrix3x3 r = ra.transposeTimes(rb);  // b's axes in a's frame
  const btVector3 t = ra.transpose() * (tb(b.center) - ta(a.center));
  const btVector3& ea = a.half;
  const btVector3& eb = b.half;
  btScalar abs_r[3][3];
  const btScalar eps = btScalar(1e-6);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) abs_r[i][j] = std::abs(r[i][j]) + eps;
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ea[i] + eb[0] * abs_r[i][0] + eb[1] * abs_r[i][1] + eb[2] * abs_r[i][2])
      return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t[0] * r[0][j] + t[1] * r[1][j] + t[2] * r[2][j]) >
        eb[j] + ea[0] * abs_r[0][j] + ea[1] * abs_r[1][j] + ea[2] * abs_r[2][j])
      return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const btScalar ra_ = ea[i1] * abs_r[i2][j] + ea[i2] * abs_r[i1][j];
      const btScalar rb_ = eb[j1] * abs_r[i][j2] + eb[j2] * abs_r[i][j1];
      if (std::abs(t[i2] * r[i1][j] - t[i1] * r[i2][j]) > ra_ + rb_) return false;
    }
  }
  return true;
}

bool overlap(const btVector3& alo, const btVector3& ahi, const btVector3& blo,
             const btVector3& bhi) {
  return alo.x() <= bhi.x() && blo.x() <= ahi.x() && alo.y() <= bhi.y() && blo.y() <= ahi.y() &&
         alo.z() <= bhi.z() && blo.z() <= ahi.z();
}

// One sphere of the SMPL model, in its link's frame.
struct Sphere {
  Eigen::Vector3d center;
  double radius;
};

// robot_collision_model.spheres_models of an SMPL collision model file: link -> spheres.
std::map<std::string, std::vector<Sphere>> read_spheres(const std::string& path,
                                                        const UrdfArm& arm) {
  if (path.empty()) throw ModelError("spheres_path", "cannot read the sphere model: no file named");
  const std::string text = read_input_file(path, "sphere model", kMaxYamlFileBytes);
  mra::loader::ConfigTree tree(path, "");
  std::map<std::string, std::vector<Sphere>> out;
  try {
    mra::loader::ConfigTree::parse_into(tree, text);
    const mra::sdk::Config root(tree.root(), "");
    const mra::sdk::Config models = root.require("robot_collision_model").require("spheres_models");
    for (const mra::sdk::Config& m : models.items()) {
      const mra::sdk::Config name = m.require("link_name");
      const std::string link = name.as_string();
      bool known = false;
      for (const RobotLink& l : arm.links()) known = known || l.name == link;
      if (!known) name.fail("no link '" + link + "' in the URDF");
      for (const mra::sdk::Config& s : m.require("spheres").items()) {
        Sphere sphere{
            {s.require("x").as_double(), s.require("y").as_double(), s.require("z").as_double()},
            s.require("radius").as_double()};
        if (!(sphere.radius > 0)) s.get("radius").fail("must be positive");
        out[link].push_back(sphere);
      }
    }
  } catch (const mra::loader::ConfigError& e) {
    throw ModelError(path, e.what());
  } catch (const mra::sdk::Error& e) {
    throw ModelError(e.node() ? mra::loader::ConfigTree::where(e.node()) : path, e.what());
  }
  return out;
}

}  // namespace

std::vector<CollisionSpec::ExtraSphere> pr2_shoulder_housing_spheres() {
  // Two rows of three small spheres, one behind the axis and two beside it: one column would need
  // spheres large enough to bulge 5 cm past the flat front and 11 cm under the bottom, where the
  // forearm passes with the mesh 8 cm away.
  std::vector<CollisionSpec::ExtraSphere> out;
  for (const double z : {-0.255, -0.41})
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(-0.04, 0.0), Eigen::Vector2d(-0.01, 0.045),
                                      Eigen::Vector2d(-0.01, -0.045)})
      out.push_back({"r_shoulder_pan_link", {xy.x(), xy.y(), z}, 0.123});
  return out;
}

namespace {

class BulletChecker : public CollisionChecker {
 public:
  BulletChecker(const UrdfArm& arm, const Scene& scene, const CollisionSpec& spec);
  ~BulletChecker() override {
    world_tree_.clear();
    body_tree_.clear();
  }

  bool state_free(const double* q) override;
  bool motion_free(const double* a, const double* b, double max_step) override;
  bool samples_free(const double* a, const double* b, int first, int last, int steps,
                    const std::vector<JointInfo>& joints) override;
  bool batched() const override { return batch_ != nullptr; }
  std::vector<std::pair<std::string, std::string>> disabled_pairs() const override;
  std::uint64_t state_checks() const override { return checks_; }
  std::vector<std::pair<std::string, std::string>> contacts(const double* q) override;
  const std::vector<double>& joint_sweep_radii() const override { return sweep_radii_; }
  std::size_t separated_pairs() const override { return separated_; }
  std::vector<Outline> body_outlines() const override;

 private:
  // A link that has collision elements: arm links move, body links are static.
  struct LinkEntry {
    std::string name;
    bool arm = false;
    int index = 0;  // within the arm or the body list
  };

  const btConvexShape* own(btConvexShape* s) {
    shapes_.emplace_back(s);
    return s;
  }
  const btConvexShape* hull_of(const std::string& path, const Eigen::Vector3d& scale,
                               const std::string& link);
  void add_element(const Shape& g, const Eigen::Isometry3d& pose, int link, int frame, bool arm,
                   double padding, const std::string& link_name);
  void add_scene(const Scene& scene);
  void add_triangles(const Shape& s, int object, int link, const std::string& owner);
  void finish_elements();
  // Places every arm element for q (what the pair sampling and contacts need).
  void place(const double* q);
  // The chain frames for q and each group's box; no element is placed yet.
  void place_frames(const double* q);
  void place_group(std::size_t g);
  // Whether group g's elements hit the scene or the robot's body, placing them only if the
  // group's box touches a static element's.
  bool group_hits_world(std::size_t g);
  // Whether group pair group_pairs_[i]'s self pairs collide, for groups whose boxes touch (the
  // caller tests that first: it decides most pairs without a cache lookup).
  bool group_pair_hits(std::size_t i);
  bool hits_static(std::size_t a, std::size_t index);
  // Arm element a as it is checked against static element s: against the scene with its hull's
  // shortfall added (arm_scene_elems_), against the robot's body as it is.
  const Element& arm_against(std::size_t a, const Element& s) const {
    return s.link < 0 ? arm_scene_elems_[a] : arm_elems_[a];
  }
  // Whether hit(index) holds for a static element of `tree` whose box overlaps lo..hi.
  template <class Hit>
  bool any_near(const btDbvt& tree, const btVector3& lo, const btVector3& hi, Hit hit);
  // Orders self_pairs_ by the groups of their elements and fills group_pairs_.
  void group_self_pairs();
  // Every colliding link pair of q (no early exit), for sampling the disabled pairs; `hits` has a
  // slot per arm x (arm + body) link pair.
  void colliding_pairs(const double* q, std::vector<char>& hits);
  void compute_disabled_pairs(std::uint64_t seed);
  // Adds to count[pair_slot] the colliding link pairs of `samples` uniform random configurations.
  void count_sampled_hits(std::uint64_t seed, int samples, std::vector<int>& count);
  void disable(const std::string& a, const std::string& b);
  int pair_slot(int arm_link, bool other_arm, int other) const {
    return arm_link * (n_arm_ + n_body_) + (other_arm ? other : n_arm_ + other);
  }
  void build_pair_tables();
  // Per arm element and chain joint, point_lever's bound over the element's core points.
  void compute_levers();
  // Whether the inflated elements can touch for some joints within limits (b is an arm element;
  // a is one too when a_arm, else a static one).
  bool may_touch(const Element& a, bool a_arm, std::size_t b);
  // Drops the self pairs and the arm-body pairs that may_touch rules out from the state check.
  void prove_separated_pairs();
  // What prove_separated_pairs found, which depends on the robot, its collision model, the padding
  // and the disabled pairs, not on the scene: checkers of one robot share it (key: all of those).
  struct Separation {
    std::vector<std::pair<int, int>> self_pairs;
    std::vector<std::vector<int>> body_checks;
    std::size_t separated = 0;
  };
  std::string separation_key(const CollisionSpec& spec) const;
  // The batched sphere checker of the same elements and pairs, when every arm element is a
  // sphere and every static one a sphere, box or cylinder; else null. Culling:
  // SphereBatch::set_culling.
  void build_batch(bool culling);
  bool reference_state_free(const double* q);
  std::unique_ptr<SphereBatch> batch_;
  std::vector<double> motion_d_;

  const UrdfArm& arm_;
  std::vector<std::string> object_names_;
  std::vector<std::unique_ptr<btConvexShape>> shapes_;
  std::map<std::pair<std::string, std::string>, const btConvexShape*> hulls_;
  std::vector<std::string> arm_names_, body_names_;
  std::vector<int> arm_parent_frame_;
  int n_arm_ = 0, n_body_ = 0;
  std::vector<Element> arm_elems_, static_elems_;
  btDbvt world_tree_;  // the scene's elements
  btDbvt body_tree_;   // the robot's static elements
  std::set<std::pair<std::string, std::string>> disabled_;
  std::vector<char> pair_enabled_;                 // pair_slot -> checked
  std::vector<std::pair<int, int>> self_pairs_;    // arm element pairs of enabled link pairs
  std::vector<btVector3> self_axis_, world_axis_;  // last separating directions
  // Per-check scratch, sized once.
  std::vector<btTransform> frames_bt_, arm_world_;
  // The chain frames of the last placed state: the groups on the frames before the first joint
  // that changed stay placed (place_frames).
  FrameCache fk_;
  bool frames_placed_ = false;
  std::vector<btVector3> arm_lo_, arm_hi_;
  std::vector<btVector3> static_lo_, static_hi_;  // world AABBs of the static elements
  std::vector<const btDbvtNode*> stack_;
  std::vector<double> motion_q_;
  std::uint64_t checks_ = 0;
  std::vector<double> levers_;  // arm element * dof + joint
  std::vector<double> sweep_radii_;
  std::vector<std::vector<int>> body_checks_;  // per arm element: static body elements to check
  // The same as a table (arm element * static element); a group whose elements' lists are long
  // takes the body tree instead (Group::body_by_tree, the sphere model's).
  std::vector<char> body_checked_;
  // The arm elements of one chain frame (a range: arm_elems_ is sorted by frame) and a ball in
  // that frame that holds their inflated boxes. A state check tests the ball's world box against
  // the static trees once per group and places and tests the elements only where it touches
  // something: the SMPL model has 23 arm spheres in 4 frames, most of them far from everything.
  struct Group {
    int frame = 0;
    std::size_t begin = 0, end = 0;
    btVector3 centre{0, 0, 0};
    btScalar radius = 0;
    bool body_by_tree = false;  // some element's list of body elements is long (see state_free)
  };
  std::vector<Group> groups_;
  std::vector<btVector3> group_lo_, group_hi_;
  std::vector<btVector3> group_centre_;  // the balls' centres in the world
  std::vector<char> group_placed_;
  // What the last check found for a group against the scene and the body, and for a group
  // pair's self pairs (Verdict): they depend on the groups' frames only, so
  // they hold while those frames stay where they were (place_frames forgets them when a frame
  // moves). A lattice edge mostly turns joints beyond the shoulder: the shoulder frame's spheres
  // (the PR2's shoulder housing among them) are checked once for the edge, not per sample.
  enum Verdict : char { unknown, free, hits };
  std::vector<char> group_world_;
  std::vector<char> pair_verdict_;  // per group_pairs_ entry
  // Verdicts by the joint values they depend on (those before the frame), for the checks that
  // return to a prefix of joints after others: a lattice expansion turns one joint at a time, so
  // its successors alternate between the parent's values and a changed one (on the PR2's
  // bookshelf 70 % of the shoulder frame's checks and 35 % of the forearm's come back to values
  // seen). Not for a frame after the last joint, whose values a search hardly repeats. Direct-
  // mapped, sized once; a slot holds its verdict and then its key, one cache line for 7 joints.
  class VerdictCache {
   public:
    void reset(std::size_t length, bool on) {
      length_ = on ? length : 0;
      slots_.assign(on ? kSlots * (length + 1) : 0, 0.0);
    }
    // q's verdict if stored, else unknown (always when off).
    char find(const double* q) {
      if (length_ == 0) return unknown;
      slot_ = slots_.data() + slot_of(q) * (length_ + 1);
      return slot_[0] != unknown && std::equal(q, q + length_, slot_ + 1)
                 ? static_cast<char>(slot_[0])
                 : static_cast<char>(unknown);
    }
    // Stores q's verdict in the slot the last find looked at (q's).
    void store(const double* q, char verdict) {
      if (length_ == 0) return;
      slot_[0] = verdict;
      std::copy(q, q + length_, slot_ + 1);
    }

   private:
    static constexpr std::size_t kBits = 10, kSlots = std::size_t{1} << kBits;
    std::size_t slot_of(const double* q) const {
      std::uint64_t h = 0;
      for (std::size_t j = 0; j < length_; ++j) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, q + j, sizeof bits);
        h = (h ^ bits) * 0x9E3779B97F4A7C15ull;
      }
      return static_cast<std::size_t>(h >> (64 - kBits));
    }
    std::size_t length_ = 0;
    double* slot_ = nullptr;
    std::vector<double> slots_;
  };
  std::vector<VerdictCache> group_cache_, pair_cache_;
  std::vector<int> group_of_;  // per arm element
  // self_pairs_[begin, end) are the pairs between the elements of groups a and b: when those two
  // groups' boxes are apart, none of the pairs is tested.
  struct GroupPair {
    int a = 0, b = 0;
    std::size_t begin = 0, end = 0;
    // Balls whose centres are this far apart, squared, hold nothing that touches (the radii's
    // sum and a margin for float).
    btScalar apart2 = 0;
  };
  std::vector<GroupPair> group_pairs_;
  std::size_t separated_ = 0;
  // pair_slot -> collided in a sampled configuration (so may_touch need not be asked).
  std::vector<char> sampled_hit_;
  // Every vertex of a simplified hull's mesh (the hull lies inside their hull), for the sweep
  // radii.
  std::map<const btConvexShape*, std::vector<btVector3>> mesh_points_;
  std::map<const btConvexShape*, btScalar> hull_shortfall_;  // arm meshes' only, computed once
  // arm_elems_ with scene_extra added to inflate: what is checked against the scene.
  std::vector<Element> arm_scene_elems_;
};

// The largest distance from a point of `points` to `hull` (0 for points inside it): the hull
// inflated by it contains them all, as the distance to a convex set is convex along segments.
btScalar farthest_outside(const btConvexShape& hull, const std::vector<btVector3>& points) {
  btSphereShape point(0);  // a sphere of radius 0 has no margin either
  btTransform at, identity;
  identity.setIdentity();
  at.setIdentity();
  btScalar farthest = 0;
  for (const btVector3& p : points) {
    at.setOrigin(p);
    btGjkEpaSolver2::sResults r;
    if (btGjkEpaSolver2::Distance(&point, at, &hull, identity, p, r))
      farthest = std::max(farthest, r.distance);
  }
  return farthest;
}

const btConvexShape* BulletChecker::hull_of(const std::string& path, const Eigen::Vector3d& scale,
                                            const std::string& link) {
  std::ostringstream key;
  key << scale.x() << ' ' << scale.y() << ' ' << scale.z();
  auto found = hulls_.find({path, key.str()});
  if (found != hulls_.end()) return found->second;
  TriangleMesh mesh;
  try {
    mesh = read_mesh(path, scale, path);
  } catch (const ModelError& e) {
    throw ModelError(e.where(), "link '" + link + "': " + e.what());
  }
  btConvexHullShape full;
  for (const Eigen::Vector3d& v : mesh.vertices)
    full.addPoint(btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                            static_cast<btScalar>(v.z())),
                  false);
  full.recalcLocalAabb();
  full.setMargin(0);
  // btShapeHull keeps the mesh's support points in 42 directions, so the hull lies inside the
  // mesh's own convex hull (PR2: up to 37 mm short for upper_arm.stl, 2 to 11 mm for the rest).
  // Its 256-direction set is within 2.6 mm but made a check 2 to 2.6 times slower; see
  // docs/pr2arm-model.md. Against the scene the shortfall is added back (hull_shortfall_).
  btShapeHull simple(&full);
  // A flat or degenerate mesh can defeat the simplification; the full point set is still a hull.
  auto* hull = simple.buildHull(0) && simple.numVertices() > 0
                   ? new btConvexHullShape(&simple.getVertexPointer()->getX(), simple.numVertices())
                   : new btConvexHullShape(&full.getUnscaledPoints()->getX(), full.getNumPoints());
  hull->setMargin(0);
  const btConvexShape* out = own(hull);
  std::vector<btVector3>& points = mesh_points_[out];
  for (int i = 0; i < full.getNumPoints(); ++i) points.push_back(full.getUnscaledPoints()[i]);
  hulls_[{path, key.str()}] = out;
  return out;
}

void BulletChecker::add_element(const Shape& g, const Eigen::Isometry3d& pose, int link, int frame,
                                bool arm, double padding, const std::string& link_name) {
  Element e;
  e.link = link;
  e.frame = frame;
  e.local = to_bullet(pose * g.pose);
  switch (g.kind) {
    case Shape::Kind::box: {
      auto* s = new btBoxShape(btVector3(static_cast<btScalar>(g.size.x() / 2),
                                         static_cast<btScalar>(g.size.y() / 2),
                                         static_cast<btScalar>(g.size.z() / 2)));
      s->setMargin(0);
      e.shape = own(s);
      e.form = Element::Form::box;
      e.box_half = s->getHalfExtentsWithoutMargin();
      break;
    }
    case Shape::Kind::cylinder: {
      auto* s = new btCylinderShapeZ(btVector3(static_cast<btScalar>(g.radius),
                                               static_cast<btScalar>(g.radius),
                                               static_cast<btScalar>(g.length / 2)));
      s->setMargin(0);
      e.shape = own(s);
      e.form = Element::Form::cylinder;
      e.box_half = btVector3(static_cast<btScalar>(g.radius), static_cast<btScalar>(g.radius),
                             static_cast<btScalar>(g.length / 2));
      break;
    }
    case Shape::Kind::sphere:
      e.shape = own(new btSphereShape(static_cast<btScalar>(g.radius)));
      e.form = Element::Form::sphere;
      break;
    case Shape::Kind::mesh: e.shape = hull_of(g.mesh_path, g.mesh_scale, link_name); break;
  }
  e.inflate = e.shape->getMargin() + static_cast<btScalar>(arm ? padding : 0.0);
  if (arm && g.kind == Shape::Kind::mesh) {
    // Only arm elements are inflated against the scene, so only their hulls are measured.
    auto shortfall = hull_shortfall_.find(e.shape);
    if (shortfall == hull_shortfall_.end())
      shortfall =
          hull_shortfall_.emplace(e.shape, farthest_outside(*e.shape, mesh_points_.at(e.shape)))
              .first;
    e.scene_extra = shortfall->second;
  }
  btTransform id;
  id.setIdentity();
  btVector3 lo, hi;
  e.shape->getAabb(id, lo, hi);  // includes the margin
  const btScalar grow = e.inflate + e.scene_extra - e.shape->getMargin();
  const btVector3 pad(grow, grow, grow);
  e.center = (lo + hi) * btScalar(0.5);
  e.half = (hi - lo) * btScalar(0.5) + pad;
  (arm ? arm_elems_ : static_elems_).push_back(e);
}

void BulletChecker::add_scene(const Scene& scene) {
  for (const Shape& s : scene.shapes) {
    const int object = static_cast<int>(object_names_.size());
    object_names_.push_back(s.name);
    if (s.kind != Shape::Kind::mesh) {
      add_element(s, Eigen::Isometry3d::Identity(), -1, 0, false, 0, s.name);
      static_elems_.back().object = object;
    } else {
      // A scene mesh need not be convex (a shelf, a kitchen): every triangle is an element.
      add_triangles(s, object, -1, s.name);
    }
  }
}

void BulletChecker::add_triangles(const Shape& s, int object, int link, const std::string& owner) {
  TriangleMesh mesh;
  try {
    mesh = read_mesh(s.mesh_path, s.mesh_scale, s.mesh_path);
  } catch (const ModelError& e) {
    throw ModelError(e.where(), (link >= 0 ? "link '" : "object '") + owner + "': " + e.what());
  }
  for (const auto& t : mesh.triangles) {
    btVector3 v[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = s.pose * mesh.vertices[t[k]];
      v[k] = btVector3(static_cast<btScalar>(p.x()), static_cast<btScalar>(p.y()),
                       static_cast<btScalar>(p.z()));
    }
    if ((v[1] - v[0]).cross(v[2] - v[0]).length2() <= 0) continue;  // degenerate
    auto* tri = new btTriangleShape(v[0], v[1], v[2]);
    tri->setMargin(0);
    Element e;
    e.object = object;
    e.link = link;
    e.shape = own(tri);
    e.local.setIdentity();
    btVector3 lo, hi;
    tri->getAabb(e.local, lo, hi);
    e.center = (lo + hi) * btScalar(0.5);
    e.half = (hi - lo) * btScalar(0.5);
    static_elems_.push_back(e);
  }
}

void BulletChecker::finish_elements() {
  // The robot's own static links are checked from per-element lists (prove_separated_pairs); the
  // tree holds the scene.
  static_lo_.resize(static_elems_.size());
  static_hi_.resize(static_elems_.size());
  for (std::size_t i = 0; i < static_elems_.size(); ++i) {
    btVector3& lo = static_lo_[i];
    btVector3& hi = static_hi_[i];
    world_aabb(static_elems_[i], static_elems_[i].local, lo, hi);
    (static_elems_[i].link >= 0 ? body_tree_ : world_tree_)
        .insert(btDbvtVolume::FromMM(lo, hi), reinterpret_cast<void*>(i));
  }
  world_tree_.optimizeTopDown();
  body_tree_.optimizeTopDown();
  frames_bt_.resize(arm_.dof() + 1);
  arm_world_.resize(arm_elems_.size());
  arm_lo_.resize(arm_elems_.size());
  arm_hi_.resize(arm_elems_.size());
  stack_.reserve(256);
  // Separating axes per (arm element, static element), unless a huge scene mesh makes the table
  // too big (64 MiB).
  if (arm_elems_.size() * static_elems_.size() <= (std::size_t{1} << 22))
    world_axis_.assign(arm_elems_.size() * static_elems_.size(), btVector3(0, 0, 0));
  motion_q_.resize(arm_.dof());
  arm_scene_elems_ = arm_elems_;
  for (Element& e : arm_scene_elems_) e.inflate += e.scene_extra;
  group_of_.assign(arm_elems_.size(), 0);
  for (std::size_t a = 0; a < arm_elems_.size(); ++a) {
    // A frame's extra spheres (the PR2's shoulder housing) are a group of their own: a ball
    // about them alone is small, and most self pairs with them end at its test.
    if (groups_.empty() || groups_.back().frame != arm_elems_[a].frame ||
        arm_elems_[a - 1].extra != arm_elems_[a].extra) {
      groups_.emplace_back();
      groups_.back().frame = arm_elems_[a].frame;
      groups_.back().begin = a;
    }
    groups_.back().end = a + 1;
    group_of_[a] = static_cast<int>(groups_.size() - 1);
  }
  for (Group& g : groups_) {
    // The ball's centre: the middle of the elements' box centres; its radius reaches every
    // corner of every element's own-frame box (`half` includes the hull shortfall), or for a
    // sphere its centre plus its inflation.
    btVector3 sum(0, 0, 0);
    for (std::size_t a = g.begin; a < g.end; ++a) sum += arm_elems_[a].local(arm_elems_[a].center);
    g.centre = sum / btScalar(g.end - g.begin);
    for (std::size_t a = g.begin; a < g.end; ++a) {
      const Element& e = arm_elems_[a];
      if (e.form == Element::Form::sphere) {
        g.radius = std::max(g.radius, (e.local(e.center) - g.centre).length() + e.half.x());
        continue;
      }
      for (int k = 0; k < 8; ++k) {
        const btVector3 corner(k & 1 ? e.half.x() : -e.half.x(), k & 2 ? e.half.y() : -e.half.y(),
                               k & 4 ? e.half.z() : -e.half.z());
        g.radius = std::max(g.radius, (e.local(e.center + corner) - g.centre).length());
      }
    }
  }
  group_lo_.resize(groups_.size());
  group_centre_.resize(groups_.size());
  group_hi_.resize(groups_.size());
  group_placed_.assign(groups_.size(), 0);
  group_world_.assign(groups_.size(), unknown);
  group_cache_.resize(groups_.size());
  for (std::size_t g = 0; g < groups_.size(); ++g)
    group_cache_[g].reset(static_cast<std::size_t>(groups_[g].frame),
                          static_cast<std::size_t>(groups_[g].frame) < arm_.dof());
}

void BulletChecker::group_self_pairs() {
  std::stable_sort(self_pairs_.begin(), self_pairs_.end(),
                   [&](const std::pair<int, int>& x, const std::pair<int, int>& y) {
                     return std::pair(group_of_[x.first], group_of_[x.second]) <
                            std::pair(group_of_[y.first], group_of_[y.second]);
                   });
  self_axis_.assign(self_pairs_.size(), btVector3(0, 0, 0));
  group_pairs_.clear();
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    const int a = group_of_[self_pairs_[p].first], b = group_of_[self_pairs_[p].second];
    if (group_pairs_.empty() || group_pairs_.back().a != a || group_pairs_.back().b != b)
      group_pairs_.push_back(GroupPair{a, b, p, p});
    group_pairs_.back().end = p + 1;
  }
  for (GroupPair& gp : group_pairs_) {
    const btScalar reach = groups_[gp.a].radius + groups_[gp.b].radius + btScalar(1e-4);
    gp.apart2 = reach * reach;
  }
  pair_verdict_.assign(group_pairs_.size(), unknown);
  pair_cache_.resize(group_pairs_.size());
  for (std::size_t p = 0; p < group_pairs_.size(); ++p) {
    const std::size_t later = static_cast<std::size_t>(
        std::max(groups_[group_pairs_[p].a].frame, groups_[group_pairs_[p].b].frame));
    pair_cache_[p].reset(later, later < arm_.dof());
  }
}

BulletChecker::BulletChecker(const UrdfArm& arm, const Scene& scene, const CollisionSpec& spec)
    : arm_(arm), fk_(arm) {
  if (!(spec.padding >= 0)) throw ModelError("padding", "must be 0 or more");
  std::map<std::string, std::vector<Sphere>> spheres;
  if (spec.robot_model == CollisionSpec::RobotModel::spheres)
    spheres = read_spheres(spec.spheres_path, arm);
  std::map<std::string, std::size_t> extras;  // per link: its last ones are the extra spheres
  for (const CollisionSpec::ExtraSphere& extra : spec.extra_spheres) {
    ++extras[extra.link];
    bool known = false;
    for (const RobotLink& l : arm.links()) known = known || l.name == extra.link;
    if (!known) throw ModelError("extra_spheres", "no link '" + extra.link + "' in the URDF");
    if (!(extra.radius > 0)) throw ModelError("extra_spheres", "a radius must be positive");
    spheres[extra.link].push_back(Sphere{extra.center, extra.radius});
  }
  const std::vector<RobotLink>& links = arm.links();
  std::vector<int> link_slot(links.size(), -1);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const RobotLink& l = links[i];
    std::vector<Shape> geometry;
    if (spec.robot_model == CollisionSpec::RobotModel::meshes) {
      geometry = l.collision;
    } else if (spheres.count(l.name)) {
      for (const Sphere& s : spheres.at(l.name)) {
        Shape g;
        g.kind = Shape::Kind::sphere;
        g.radius = s.radius;
        g.pose.translation() = s.center;
        geometry.push_back(g);
      }
    }
    if (geometry.empty()) continue;
    const bool moving = l.frame > 0;
    const int index = moving ? n_arm_++ : n_body_++;
    (moving ? arm_names_ : body_names_).push_back(l.name);
    if (moving) arm_parent_frame_.push_back(l.frame);
    link_slot[i] = index;
    const std::size_t extra_from =
        spec.robot_model == CollisionSpec::RobotModel::spheres && extras.count(l.name)
            ? geometry.size() - extras.at(l.name)
            : geometry.size();
    for (std::size_t k = 0; k < geometry.size(); ++k) {
      add_element(geometry[k], l.pose, index, l.frame, moving, spec.padding, l.name);
      if (moving) arm_elems_.back().extra = k >= extra_from;
    }
  }
  add_scene(scene);
  // The arm's elements in chain order, so the shoulder's come first; a frame's extra spheres
  // after its own.
  std::stable_sort(arm_elems_.begin(), arm_elems_.end(), [](const Element& a, const Element& b) {
    return std::pair(a.frame, a.extra) < std::pair(b.frame, b.extra);
  });
  finish_elements();

  if (spec.disabled_pairs.empty()) {
    // Adjacent links (the nearest ancestor that has geometry, as MoveIt does) are never checked.
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (link_slot[i] < 0) continue;
      int up = links[i].parent;
      while (up >= 0 && link_slot[up] < 0) up = links[up].parent;
      if (up >= 0 && (links[i].frame > 0 || links[up].frame > 0))
        disable(links[i].name, links[up].name);
    }
    compute_disabled_pairs(spec.sampling_seed);
  } else {
    for (const auto& [a, b] : spec.disabled_pairs) {
      for (const std::string& name : {a, b}) {
        bool known = false;
        for (const RobotLink& l : links) known = known || l.name == name;
        if (!known) throw ModelError("disabled_pairs", "no link '" + name + "' in the URDF");
      }
      disable(a, b);
    }
    build_pair_tables();
  }
  compute_levers();
  // Proofs of a mesh model take about a second; a process makes many checkers of one robot.
  static std::mutex cache_mutex;
  static std::map<std::string, Separation> cache;
  const std::string key = separation_key(spec);
  {
    std::lock_guard<std::mutex> lock(cache_mutex);
    const auto found = cache.find(key);
    if (found != cache.end()) {
      self_pairs_ = found->second.self_pairs;
      self_axis_.assign(self_pairs_.size(), btVector3(0, 0, 0));
      body_checks_ = found->second.body_checks;
      separated_ = found->second.separated;
    }
  }
  if (body_checks_.empty()) {
    prove_separated_pairs();
    std::lock_guard<std::mutex> lock(cache_mutex);
    cache[key] = Separation{self_pairs_, body_checks_, separated_};
  }
  // An element checks the robot's body from its list of body elements, or from the body tree
  // when the list is long (the sphere model's).
  constexpr std::size_t kLongList = 6;
  body_checked_.assign(arm_elems_.size() * static_elems_.size(), 0);
  for (std::size_t a = 0; a < arm_elems_.size(); ++a) {
    for (const int index : body_checks_[a]) body_checked_[a * static_elems_.size() + index] = 1;
    if (body_checks_[a].size() > kLongList) groups_[group_of_[a]].body_by_tree = true;
  }
  group_self_pairs();
  if (spec.batch) build_batch(spec.batch_culling);
}

void BulletChecker::build_batch(bool culling) {
  for (const Element& e : arm_elems_)
    if (e.form != Element::Form::sphere) return;
  for (const Element& e : static_elems_)
    if (e.form == Element::Form::convex) return;
  std::vector<SphereBatch::Joint> joints(arm_.dof());
  for (std::size_t j = 0; j < joints.size(); ++j)
    arm_.chain_joint(j, joints[j].origin, joints[j].axis, joints[j].prismatic);
  std::vector<SphereBatch::Sphere> spheres;
  for (const Element& e : arm_elems_) {
    const btVector3& c = e.local.getOrigin();
    spheres.push_back({e.frame, e.link, Eigen::Vector3d(c.x(), c.y(), c.z()), double(e.inflate)});
  }
  const auto obstacle = [](const Element& e) {
    SphereBatch::Obstacle o;
    o.kind = e.form == Element::Form::sphere ? SphereBatch::Obstacle::Kind::sphere
             : e.form == Element::Form::box  ? SphereBatch::Obstacle::Kind::box
                                             : SphereBatch::Obstacle::Kind::cylinder;
    const btMatrix3x3& r = e.local.getBasis();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) o.pose.linear()(i, j) = double(r[i][j]);
      o.pose.translation()[i] = double(e.local.getOrigin()[i]);
      o.half[i] = double(e.box_half[i]);
    }
    o.radius = double(e.inflate);  // static elements carry no padding: a sphere's radius
    return o;
  };
  std::vector<SphereBatch::Obstacle> scene, body;
  std::vector<int> body_index(static_elems_.size(), -1);
  for (std::size_t s = 0; s < static_elems_.size(); ++s) {
    if (static_elems_[s].link < 0) {
      scene.push_back(obstacle(static_elems_[s]));
    } else {
      body_index[s] = static_cast<int>(body.size());
      body.push_back(obstacle(static_elems_[s]));
    }
  }
  std::vector<std::pair<int, int>> body_pairs;
  for (std::size_t a = 0; a < arm_elems_.size(); ++a)
    for (const int s : body_checks_[a])
      body_pairs.emplace_back(static_cast<int>(a), body_index[static_cast<std::size_t>(s)]);
  batch_ = std::make_unique<SphereBatch>(arm_.root_frame(), joints, spheres, scene, body,
                                         body_pairs, self_pairs_);
  batch_->set_culling(culling);
  motion_d_.resize(arm_.dof());
}

std::string BulletChecker::separation_key(const CollisionSpec& spec) const {
  const RobotSpec& robot = arm_.spec();
  std::ostringstream key;
  key.precision(17);
  key << robot.urdf_path << '\n'
      << robot.base_link << '\n'
      << robot.chain_root << '\n'
      << robot.tip_link << '\n'
      << robot.collision_urdf << '\n'
      << robot.soft_limits << '\n';
  for (const auto& [package, folder] : robot.packages) key << package << '=' << folder << '\n';
  for (const auto& [joint, value] : robot.fixed_joints) key << joint << '=' << value << '\n';
  key << (spec.robot_model == CollisionSpec::RobotModel::meshes ? "meshes" : spec.spheres_path)
      << '\n'
      << spec.padding << '\n';
  for (const CollisionSpec::ExtraSphere& s : spec.extra_spheres)
    key << s.link << ' ' << s.center.transpose() << ' ' << s.radius << '\n';
  for (const auto& [a, b] : disabled_) key << a << ' ' << b << '\n';
  return key.str();
}

void BulletChecker::compute_levers() {
  const std::size_t dof = arm_.dof();
  levers_.assign(arm_elems_.size() * dof, 0.0);
  sweep_radii_.assign(dof, 0.0);
  for (std::size_t a = 0; a < arm_elems_.size(); ++a) {
    const Element& e = arm_elems_[a];
    const std::vector<btVector3> points = core_points(e);
    for (std::size_t j = 0; j < static_cast<std::size_t>(e.frame); ++j) {
      double lever = 0;
      for (const btVector3& p : points)
        lever = std::max(lever, arm_.point_lever(j, e.frame, Eigen::Vector3d(p.x(), p.y(), p.z())));
      levers_[a * dof + j] = lever;
    }
    // The sweep radii cover the whole mesh, not just its simplified hull, and a sphere's surface
    // (its margin); the padding is not geometry.
    const auto mesh = mesh_points_.find(e.shape);
    std::vector<btVector3> geometry = points;
    if (mesh != mesh_points_.end()) {
      geometry = mesh->second;
      for (btVector3& p : geometry) p = e.local(p);
    }
    for (std::size_t j = 0; j < static_cast<std::size_t>(e.frame); ++j)
      for (const btVector3& p : geometry)
        sweep_radii_[j] = std::max(
            sweep_radii_[j], arm_.point_lever(j, e.frame, Eigen::Vector3d(p.x(), p.y(), p.z())) +
                                 static_cast<double>(e.shape->getMargin()));
  }
}

bool BulletChecker::may_touch(const Element& a, bool a_arm, std::size_t b_index) {
  // Branch and bound over the joints that move b against a (those between their frames): at a
  // cell's centre the cores' GJK distance minus the inflations is the clearance, and no point of b
  // moves more than sum_j lever_j * half-width_j inside the cell, so a clearance above that (and a
  // slack for float GJK) clears the whole cell; otherwise the cell is halved along its widest
  // joint, lowest bound first. A centre in contact, or the budget spent, means "may touch".
  constexpr int kBudget = 3000;
  constexpr double kSlack = 1e-3;
  const Element& b = arm_elems_[b_index];
  const std::size_t dof = arm_.dof();
  const std::size_t first = a_arm ? static_cast<std::size_t>(a.frame) : 0;
  const std::size_t last = static_cast<std::size_t>(b.frame);  // joints first..last-1
  if (first >= last) return true;
  std::vector<double> q(dof, 0.0);
  arm_.project(q.data());
  struct Cell {
    double bound;
    std::array<double, kMaxDof> lo, hi;
  };
  Eigen::Isometry3d f[kMaxDof + 1];
  const double inflation = static_cast<double>(a.inflate + b.inflate);
  const auto evaluate = [&](Cell& c) {  // false: in contact at the centre
    double spread = 0;
    for (std::size_t j = first; j < last; ++j) {
      q[j] = (c.lo[j] + c.hi[j]) / 2;
      spread += levers_[b_index * dof + j] * (c.hi[j] - c.lo[j]) / 2;
    }
    arm_.frames(q.data(), f);
    const btTransform ta = a_arm ? to_bullet(f[a.frame]) * a.local : a.local;
    const btTransform tb = to_bullet(f[b.frame]) * b.local;
    btGjkEpaSolver2::sResults r;
    if (!btGjkEpaSolver2::Distance(a.shape, ta, b.shape, tb, tb.getOrigin() - ta.getOrigin(), r))
      return false;
    const double clearance = static_cast<double>(r.distance) - inflation;
    if (clearance <= 0) return false;
    c.bound = clearance - spread;
    return true;
  };
  const auto later = [](const Cell& x, const Cell& y) { return x.bound > y.bound; };
  std::vector<Cell> heap(1);
  for (std::size_t j = first; j < last; ++j) {
    heap[0].lo[j] = arm_.joints()[j].lower;
    heap[0].hi[j] = arm_.joints()[j].upper;
  }
  if (!evaluate(heap[0])) return true;
  for (int spent = 1; spent < kBudget;) {
    if (heap.front().bound > kSlack) return false;  // the lowest bound clears: every cell does
    std::pop_heap(heap.begin(), heap.end(), later);
    Cell cell = heap.back();
    heap.pop_back();
    std::size_t widest = first;
    for (std::size_t j = first; j < last; ++j)
      if (levers_[b_index * dof + j] * (cell.hi[j] - cell.lo[j]) >
          levers_[b_index * dof + widest] * (cell.hi[widest] - cell.lo[widest]))
        widest = j;
    const double mid = (cell.lo[widest] + cell.hi[widest]) / 2;
    Cell low = cell, high = cell;
    low.hi[widest] = mid;
    high.lo[widest] = mid;
    for (Cell* half : {&low, &high}) {
      ++spent;
      if (!evaluate(*half)) return true;
      heap.push_back(*half);
      std::push_heap(heap.begin(), heap.end(), later);
    }
  }
  return true;
}

void BulletChecker::prove_separated_pairs() {
  separated_ = 0;
  if (sampled_hit_.size() != pair_enabled_.size()) {
    // The pairs were given: a shorter sampling, only to spare may_touch the pairs that collide.
    std::vector<int> count(pair_enabled_.size(), 0);
    count_sampled_hits(1, kTouchSamples, count);
    sampled_hit_.assign(count.size(), 0);
    for (std::size_t s = 0; s < count.size(); ++s) sampled_hit_[s] = count[s] > 0;
  }
  std::vector<std::pair<int, int>> kept;
  for (std::size_t p = 0; p < self_pairs_.size(); ++p) {
    const auto [a, b] = self_pairs_[p];
    // Chain order: b's frame is a's or further out.
    if (sampled_hit_[pair_slot(arm_elems_[a].link, true, arm_elems_[b].link)] ||
        may_touch(arm_elems_[a], true, static_cast<std::size_t>(b)))
      kept.push_back(self_pairs_[p]);
    else
      ++separated_;
  }
  self_pairs_ = kept;
  self_axis_.assign(self_pairs_.size(), btVector3(0, 0, 0));
  body_checks_.assign(arm_elems_.size(), {});
  for (std::size_t a = 0; a < arm_elems_.size(); ++a)
    for (std::size_t s = 0; s < static_elems_.size(); ++s) {
      const Element& body = static_elems_[s];
      if (body.link < 0 || !pair_enabled_[pair_slot(arm_elems_[a].link, false, body.link)])
        continue;
      if (sampled_hit_[pair_slot(arm_elems_[a].link, false, body.link)] ||
          may_touch(body, false, a))
        body_checks_[a].push_back(static_cast<int>(s));
      else
        ++separated_;
    }
}

void BulletChecker::disable(const std::string& a, const std::string& b) {
  disabled_.insert(a < b ? std::make_pair(a, b) : std::make_pair(b, a));
}

void BulletChecker::build_pair_tables() {
  pair_enabled_.assign(static_cast<std::size_t>(n_arm_) * (n_arm_ + n_body_), 1);
  auto off = [&](const std::string& a, const std::string& b) {
    return disabled_.count(a < b ? std::make_pair(a, b) : std::make_pair(b, a)) > 0;
  };
  for (int i = 0; i < n_arm_; ++i) {
    for (int j = 0; j < n_arm_; ++j)
      pair_enabled_[pair_slot(i, true, j)] = i != j &&
                                             arm_parent_frame_[i] != arm_parent_frame_[j] &&
                                             !off(arm_names_[i], arm_names_[j]);
    for (int j = 0; j < n_body_; ++j)
      pair_enabled_[pair_slot(i, false, j)] = !off(arm_names_[i], body_names_[j]);
  }
  self_pairs_.clear();
  for (std::size_t a = 0; a < arm_elems_.size(); ++a)
    for (std::size_t b = a + 1; b < arm_elems_.size(); ++b)
      if (pair_enabled_[pair_slot(arm_elems_[a].link, true, arm_elems_[b].link)])
        self_pairs_.emplace_back(static_cast<int>(a), static_cast<int>(b));
  self_axis_.assign(self_pairs_.size(), btVector3(0, 0, 0));
}

void BulletChecker::compute_disabled_pairs(std::uint64_t seed) {
  // Links on one rigid body never move against each other: nothing to learn from checking them.
  for (int i = 0; i < n_arm_; ++i)
    for (int j = i + 1; j < n_arm_; ++j)
      if (arm_parent_frame_[i] == arm_parent_frame_[j]) disable(arm_names_[i], arm_names_[j]);
  build_pair_tables();
  const std::size_t slots = pair_enabled_.size();
  std::vector<char> hits(slots);
  // In collision at the default configuration (0, or the nearest limit).
  std::vector<double> q(arm_.dof(), 0.0);
  arm_.project(q.data());
  colliding_pairs(q.data(), hits);
  std::vector<int> count(slots, 0);
  for (std::size_t s = 0; s < slots; ++s) count[s] = hits[s] ? kPairSamples : 0;
  count_sampled_hits(seed, kPairSamples, count);
  sampled_hit_.assign(slots, 0);
  for (std::size_t s = 0; s < slots; ++s) sampled_hit_[s] = count[s] > 0;
  for (int i = 0; i < n_arm_; ++i) {
    for (int j = 0; j < n_arm_ + n_body_; ++j) {
      const bool other_arm = j < n_arm_;
      const int slot = pair_slot(i, other_arm, other_arm ? j : j - n_arm_);
      if (pair_enabled_[slot] && count[slot] >= kAlwaysFraction * kPairSamples)
        disable(arm_names_[i], other_arm ? arm_names_[j] : body_names_[j - n_arm_]);
    }
  }
  build_pair_tables();
}

void BulletChecker::count_sampled_hits(std::uint64_t seed, int samples, std::vector<int>& count) {
  std::vector<char> hits(count.size());
  std::vector<double> q(arm_.dof());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < samples; ++n) {
    for (std::size_t i = 0; i < q.size(); ++i) {
      const JointInfo& j = arm_.joints()[i];
      q[i] = j.lower + unit(rng) * (j.upper - j.lower);
    }
    colliding_pairs(q.data(), hits);
    for (std::size_t s = 0; s < count.size(); ++s) count[s] += hits[s];
  }
}

void BulletChecker::colliding_pairs(const double* q, std::vector<char>& hits) {
  std::fill(hits.begin(), hits.end(), 0);
  place(q);
  for (std::size_t a = 0; a < arm_elems_.size(); ++a) {
    const Element& e = arm_elems_[a];
    for (const Element& s : static_elems_) {
      if (s.link < 0) continue;  // the scene is not part of the robot's own pairs
      const int slot = pair_slot(e.link, false, s.link);
      if (!pair_enabled_[slot] || hits[slot]) continue;
      btVector3 lo, hi;
      world_aabb(s, s.local, lo, hi);
      if (overlap(arm_lo_[a], arm_hi_[a], lo, hi) && boxes_overlap(e, arm_world_[a], s, s.local) &&
          penetrates(e, arm_world_[a], s, s.local))
        hits[slot] = 1;
    }
    for (std::size_t b = a + 1; b < arm_elems_.size(); ++b) {
      const int slot = pair_slot(e.link, true, arm_elems_[b].link);
      if (!pair_enabled_[slot] || hits[slot]) continue;
      if (overlap(arm_lo_[a], arm_hi_[a], arm_lo_[b], arm_hi_[b]) &&
          boxes_overlap(e, arm_world_[a], arm_elems_[b], arm_world_[b]) &&
          penetrates(e, arm_world_[a], arm_elems_[b], arm_world_[b])) {
        hits[slot] = 1;
        hits[pair_slot(arm_elems_[b].link, true, e.link)] = 1;
      }
    }
  }
}

void BulletChecker::place_frames(const double* q) {
  const std::size_t dof = arm_.dof();
  const bool kept = frames_placed_;
  // Frames 0..first are those of the last state: joint `first` is the first that changed.
  const std::size_t first = fk_.update(q);
  if (kept && first == dof) return;  // the same state: everything placed stays placed
  frames_placed_ = true;
  for (std::size_t k = kept ? first + 1 : 0; k <= dof; ++k) frames_bt_[k] = to_bullet(fk_.frame(k));
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    // A group on a frame that did not move keeps its box, its elements if placed, and its
    // verdict.
    if (kept && static_cast<std::size_t>(groups_[g].frame) <= first) continue;
    group_world_[g] = unknown;
    group_centre_[g] = frames_bt_[groups_[g].frame](groups_[g].centre);
    if (groups_[g].end - groups_[g].begin == 1) {
      // One element: its own box is tighter than the ball's, and placing it costs no more.
      place_group(g);
      group_lo_[g] = arm_lo_[groups_[g].begin];
      group_hi_[g] = arm_hi_[groups_[g].begin];
      continue;
    }
    const btVector3 reach(groups_[g].radius, groups_[g].radius, groups_[g].radius);
    group_lo_[g] = group_centre_[g] - reach;
    group_hi_[g] = group_centre_[g] + reach;
    group_placed_[g] = 0;
  }
  for (std::size_t p = 0; p < group_pairs_.size(); ++p) {
    const std::size_t later = static_cast<std::size_t>(
        std::max(groups_[group_pairs_[p].a].frame, groups_[group_pairs_[p].b].frame));
    if (!kept || later > first) pair_verdict_[p] = unknown;
  }
}

void BulletChecker::place_group(std::size_t g) {
  group_placed_[g] = 1;
  const btTransform& frame = frames_bt_[groups_[g].frame];
  for (std::size_t a = groups_[g].begin; a < groups_[g].end; ++a) {
    const Element& e = arm_elems_[a];
    if (e.form == Element::Form::sphere) {
      // A sphere needs its centre only: any rotation places it (its own-frame box is a cube about
      // the centre), so it takes its frame's, and its world box is the centre +- that cube.
      const btVector3 centre = frame(e.local.getOrigin());
      arm_world_[a].setBasis(frame.getBasis());
      arm_world_[a].setOrigin(centre);
      arm_lo_[a] = centre - e.half;
      arm_hi_[a] = centre + e.half;
      continue;
    }
    arm_world_[a] = frame * e.local;
    world_aabb(e, arm_world_[a], arm_lo_[a], arm_hi_[a]);
  }
}

void BulletChecker::place(const double* q) {
  place_frames(q);
  for (std::size_t g = 0; g < groups_.size(); ++g) place_group(g);
}

bool BulletChecker::hits_static(std::size_t a, std::size_t index) {
  const Element& s = static_elems_[index];
  const Element& e = arm_against(a, s);
  const int exact = penetrates_exactly(e, arm_world_[a], s, s.local);
  if (exact >= 0) return exact != 0;
  return boxes_overlap(e, arm_world_[a], s, s.local) &&
         penetrates(e, arm_world_[a], s, s.local,
                    world_axis_.empty() ? nullptr : &world_axis_[a * static_elems_.size() + index]);
}

template <class Hit>
bool BulletChecker::any_near(const btDbvt& tree, const btVector3& lo, const btVector3& hi,
                             Hit hit) {
  if (!tree.m_root) return false;
  const btDbvtVolume volume = btDbvtVolume::FromMM(lo, hi);
  stack_.clear();
  stack_.push_back(tree.m_root);
  while (!stack_.empty()) {
    const btDbvtNode* node = stack_.back();
    stack_.pop_back();
    if (!Intersect(node->volume, volume)) continue;
    if (node->isinternal()) {
      stack_.push_back(node->childs[0]);
      stack_.push_back(node->childs[1]);
      continue;
    }
    if (hit(static_cast<int>(reinterpret_cast<std::size_t>(node->data)))) return true;
  }
  return false;
}

bool BulletChecker::group_hits_world(std::size_t g) {
  // Every element's world box lies in the group's (the ball holds the element), so a static
  // element whose box misses the group's touches none of its elements, and the group is placed
  // only when one does not.
  const Group& group = groups_[g];
  const auto element_hits = [&](std::size_t a, int index) {
    return overlap(arm_lo_[a], arm_hi_[a], static_lo_[index], static_hi_[index]) &&
           hits_static(a, index);
  };
  const auto body_hit = [&](int index) {
    if (!group_placed_[g]) place_group(g);
    for (std::size_t a = group.begin; a < group.end; ++a)
      // Body pairs that are disabled or proven apart are not checked (prove_separated_pairs).
      if (body_checked_[a * static_elems_.size() + index] && element_hits(a, index)) return true;
    return false;
  };
  if (group.body_by_tree) {
    if (any_near(body_tree_, group_lo_[g], group_hi_[g], body_hit)) return true;
  } else {
    for (std::size_t a = group.begin; a < group.end; ++a)
      for (const int index : body_checks_[a]) {
        if (!overlap(group_lo_[g], group_hi_[g], static_lo_[index], static_hi_[index])) continue;
        if (!group_placed_[g]) place_group(g);
        if (element_hits(a, index)) return true;
      }
  }
  return any_near(world_tree_, group_lo_[g], group_hi_[g], [&](int index) {
    if (!group_placed_[g]) place_group(g);
    for (std::size_t a = group.begin; a < group.end; ++a)
      if (element_hits(a, index)) return true;
    return false;
  });
}

bool BulletChecker::state_free(const double* q) {
  if (!batch_) return reference_state_free(q);
  ++checks_;
  return arm_.within_limits(q) && batch_->state_free(q);
}

bool BulletChecker::samples_free(const double* a, const double* b, int first, int last, int steps,
                                 const std::vector<JointInfo>& joints) {
  if (!batch_) return CollisionChecker::samples_free(a, b, first, last, steps, joints);
  if (!arm_.within_limits(a) || !arm_.within_limits(b)) {
    ++checks_;
    return false;
  }
  for (std::size_t j = 0; j < arm_.dof(); ++j)
    motion_d_[j] = joints[j].wraps ? wrap_angle(b[j] - a[j]) : b[j] - a[j];
  return batch_->segment_free(a, motion_d_.data(), first, last, steps, checks_);
}

bool BulletChecker::reference_state_free(const double* q) {
  ++checks_;
  if (!arm_.within_limits(q)) return false;
  place_frames(q);
  // A verdict this state kept, else the cache's, else computed and stored.
  const auto hits_by = [&](char& verdict, VerdictCache& cache, auto compute) {
    if (verdict == unknown) {
      verdict = cache.find(q);
      if (verdict == unknown) {
        verdict = compute() ? hits : free;
        cache.store(q, verdict);
      }
    }
    return verdict == hits;
  };
  for (std::size_t g = 0; g < groups_.size(); ++g)
    if (hits_by(group_world_[g], group_cache_[g], [&] { return group_hits_world(g); }))
      return false;
  for (std::size_t i = 0; i < group_pairs_.size(); ++i) {
    // Two groups' boxes or balls apart (most pairs, the shoulder housing's nearly always) are
    // cheaper to test than to look up. A ball fills half its box: in the PR2 kitchen's searches
    // the balls are apart for 56-78 % of the pairs whose boxes overlap.
    const GroupPair& gp = group_pairs_[i];
    if (pair_verdict_[i] == unknown &&
        (!overlap(group_lo_[gp.a], group_hi_[gp.a], group_lo_[gp.b], group_hi_[gp.b]) ||
         (group_centre_[gp.a] - group_centre_[gp.b]).length2() >= gp.apart2))
      pair_verdict_[i] = free;
    if (hits_by(pair_verdict_[i], pair_cache_[i], [&] { return group_pair_hits(i); })) return false;
  }
  return true;
}

bool BulletChecker::group_pair_hits(std::size_t i) {
  const GroupPair& gp = group_pairs_[i];
  if (!group_placed_[gp.a]) place_group(gp.a);
  if (!group_placed_[gp.b]) place_group(gp.b);
  // The pairs come in runs of one element of group a: one whose box misses group b's misses every
  // element of it (their boxes lie in the group's), so its run is skipped.
  int run = -1;
  bool clear = false;
  for (std::size_t p = gp.begin; p < gp.end; ++p) {
    const auto [a, b] = self_pairs_[p];
    if (a != run) {
      run = a;
      clear = !overlap(arm_lo_[a], arm_hi_[a], group_lo_[gp.b], group_hi_[gp.b]);
    }
    if (clear || !overlap(arm_lo_[a], arm_hi_[a], arm_lo_[b], arm_hi_[b])) continue;
    const int exact =
        penetrates_exactly(arm_elems_[a], arm_world_[a], arm_elems_[b], arm_world_[b]);
    if (exact >= 0) {
      if (exact) return true;
      continue;
    }
    if (boxes_overlap(arm_elems_[a], arm_world_[a], arm_elems_[b], arm_world_[b]) &&
        penetrates(arm_elems_[a], arm_world_[a], arm_elems_[b], arm_world_[b], &self_axis_[p]))
      return true;
  }
  return false;
}

bool BulletChecker::motion_free(const double* a, const double* b, double max_step) {
  if (!(max_step > 0)) throw ModelError("max_step", "must be positive");
  const std::size_t n = arm_.dof();
  double longest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = arm_.joints()[i].wraps ? wrap_angle(b[i] - a[i]) : b[i] - a[i];
    longest = std::max(longest, std::abs(d));
  }
  const long steps = std::max(1L, static_cast<long>(std::ceil(longest / max_step)));
  if (batch_)
    return samples_free(a, b, 0, static_cast<int>(steps), static_cast<int>(steps), arm_.joints());
  if (!state_free(a) || !state_free(b)) return false;
  for (long s = 1; s < steps; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(steps);
    interpolate_joints(arm_.joints(), a, b, t, motion_q_.data());
    if (!state_free(motion_q_.data())) return false;
  }
  return true;
}

std::vector<std::pair<std::string, std::string>> BulletChecker::contacts(const double* q) {
  std::set<std::pair<std::string, std::string>> out;
  place(q);
  for (std::size_t a = 0; a < arm_elems_.size(); ++a) {
    const Element& e = arm_elems_[a];
    for (const Element& s : static_elems_) {
      if (s.link >= 0 && !pair_enabled_[pair_slot(e.link, false, s.link)]) continue;
      // The closed forms where they apply (GJK's distance has a tolerance against cylinders).
      const int exact = penetrates_exactly(arm_against(a, s), arm_world_[a], s, s.local);
      if (exact > 0 ||
          (exact < 0 && penetrates_by_distance(arm_against(a, s), arm_world_[a], s, s.local)))
        out.emplace(arm_names_[e.link],
                    s.link >= 0 ? body_names_[s.link] : "scene:" + object_names_[s.object]);
    }
    for (std::size_t b = a + 1; b < arm_elems_.size(); ++b)
      if (pair_enabled_[pair_slot(e.link, true, arm_elems_[b].link)] &&
          penetrates_by_distance(e, arm_world_[a], arm_elems_[b], arm_world_[b]))
        out.emplace(arm_names_[e.link], arm_names_[arm_elems_[b].link]);
  }
  return {out.begin(), out.end()};
}

std::vector<CollisionChecker::Outline> BulletChecker::body_outlines() const {
  std::vector<Outline> out;
  for (const Element& e : static_elems_) {
    if (e.link < 0) continue;  // the scene's, which the picture draws from the scene itself
    Outline outline;
    for (const btVector3& p : core_points(e)) outline.points.emplace_back(p.x(), p.y(), p.z());
    // Static elements carry no padding, so a sphere's inflation is its radius.
    outline.radius = e.form == Element::Form::sphere ? double(e.inflate) : 0.0;
    out.push_back(std::move(outline));
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> BulletChecker::disabled_pairs() const {
  return {disabled_.begin(), disabled_.end()};
}

}  // namespace

std::unique_ptr<CollisionChecker> CollisionChecker::create(const ArmModel& arm, const Scene& scene,
                                                           const CollisionSpec& spec) {
  const auto* urdf_arm = dynamic_cast<const UrdfArm*>(&arm);
  if (!urdf_arm) throw ModelError("robot", "the collision checker needs an ArmModel::load model");
  if (!scene.frame.empty() && scene.frame != urdf_arm->spec().base_link)
    throw ModelError(scene.frame_where.empty() ? scene.name : scene.frame_where,
                     "key 'frame': the scene is in '" + scene.frame +
                         "', the robot's base frame is '" + urdf_arm->spec().base_link + "'");
  return std::make_unique<BulletChecker>(*urdf_arm, scene, spec);
}

}  // namespace mra::arm
