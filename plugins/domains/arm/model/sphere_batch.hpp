// Forward kinematics and a robot made of spheres against spheres, boxes and cylinders, for
// kLanes configurations at once: one SIMD lane per configuration (structure of arrays), in
// float, stopping at the first lane in collision. Internal to the model library; the Bullet
// checker builds it from its own elements when every arm element is a sphere and every static
// one a sphere, box or cylinder, and answers state and motion checks with it.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <utility>
#include <vector>

namespace mra::arm {

class SphereBatch {
 public:
  static constexpr int kLanes = 8;
  static constexpr int kMaxGroups = 64;
  // Added to every reach (sum of radii): float FK and the float tests are within a few
  // micrometres of the double reference, so with this margin no configuration the reference
  // finds in collision is free here; one free for the reference may collide here only if it is
  // within kSlack of contact.
  static constexpr float kSlack = 1e-5f;

  struct Joint {
    Eigen::Isometry3d origin;  // previous chain frame -> joint frame at q = 0
    Eigen::Vector3d axis;      // unit
    bool prismatic = false;
  };
  // A static body in the base frame.
  struct Obstacle {
    enum class Kind { sphere, box, cylinder };
    Kind kind = Kind::box;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box: half extents; cylinder (axis z):
                                                     // radius, radius, half length
    double radius = 0;                               // sphere
  };
  // An arm sphere on chain frame `frame` (>= 1) of link `link` (consecutive spheres of one link
  // and frame are bounded by one ball); radius includes any padding.
  struct Sphere {
    int frame = 1;
    int link = 0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
  };

  // spheres sorted by frame, at most kMaxGroups groups. Every sphere is checked against every scene
  // obstacle; against the robot's static body only in body_pairs (sphere, body index), against
  // itself only in self_pairs (sphere, sphere).
  SphereBatch(const Eigen::Isometry3d& root, const std::vector<Joint>& joints,
              const std::vector<Sphere>& spheres, const std::vector<Obstacle>& scene,
              const std::vector<Obstacle>& body, const std::vector<std::pair<int, int>>& body_pairs,
              const std::vector<std::pair<int, int>>& self_pairs);

  // Whether q = a + t * d is free for t = first/steps .. last/steps (every step, ends included),
  // checked kLanes at a time, the lanes spread over the range so that a blocked motion is found
  // early. Joint limits are not looked at. `checked` grows by the configurations evaluated.
  bool segment_free(const double* a, const double* d, int first, int last, int steps,
                    std::uint64_t& checked) const;
  bool state_free(const double* q) const;
  // Off: every batch of a motion tests every group, pair and obstacle (the same verdicts, slower;
  // for tests and benchmarks).
  void set_culling(bool on) { cull_ = on; }

  // The layout the kernel reads (public for it, not for users).
  struct Data {
    int dof = 0;
    float root[12];  // rotation row-major, then translation
    // Per joint: the origin's rotation O (row-major) and translation, O K and O K^2 (K the
    // axis' cross-product matrix: O * turn(q) = O + sin q O K + (1 - cos q) O K^2), O axis,
    // and 1 for a prismatic joint: 9 + 3 + 9 + 9 + 3 + 1 floats.
    std::vector<float> joints;
    std::vector<float> spheres;  // x, y, z, radius
    // Per link group of spheres: frame, sphere range, bounding ball (frame coordinates).
    struct Group {
      int frame = 0, begin = 0, end = 0;
      float centre[3] = {0, 0, 0};
      float radius = 0;
    };
    std::vector<Group> groups;
    // Obstacles: kind, world->obstacle rotation (row-major), centre, half, radius, bound.
    struct Box {
      int kind = 0;
      float inv[9];
      float centre[3];
      float half[3];
      float radius = 0;
      float bound = 0;  // radius of a ball about the centre that holds it
    };
    std::vector<Box> scene, body;
    // Body pairs and self pairs, grouped: (group, body) with its pairs, and (group, group) with
    // its runs, each a sphere of the first group and its partners in the second.
    struct PairRange {
      int a = 0, b = 0;
      std::size_t begin = 0, end = 0;
    };
    std::vector<PairRange> body_ranges, self_ranges;
    std::vector<std::pair<int, int>> body_pairs;
    struct Run {
      int sphere = 0;
      std::size_t begin = 0, end = 0;  // self_partners
    };
    std::vector<Run> self_runs;
    std::vector<int> self_partners;
    // Per group and chain joint (group * kMaxDof + joint): how far the group's ball centre moves
    // at most per unit of the joint's motion.
    std::vector<float> levers;
  };
  // Scratch of one check, sized once.
  struct Work {
    std::vector<float> spheres;  // per sphere: x, y, z lanes
    // What a motion's first batch found may come within reach in its later ones: (group,
    // scene obstacle), body ranges, self ranges; and the self ranges' margins.
    std::vector<int> scene, body, self;
    std::vector<float> grow_pairs;
  };

 private:
  Data data_;
  bool cull_ = true;
  mutable Work work_;
};

}  // namespace mra::arm
