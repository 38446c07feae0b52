// The batched sphere checker (sphere_batch.hpp). GCC vector extensions of 8 floats: the kernel
// is compiled twice (target_clones), for x86-64-v3 (AVX2, FMA: one instruction per operation) and
// for baseline x86-64 (SSE2: two), and the loader picks one for the CPU, so the binary runs on
// any x86-64.
#include "sphere_batch.hpp"

#include "arm_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

namespace mra::arm {

namespace {

// Every function taking or returning a vector is inlined into the kernel, so the ABI that
// -Wpsabi warns about (vectors passed in registers without AVX) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

using vf = float __attribute__((vector_size(32)));
using vi = std::int32_t __attribute__((vector_size(32)));
constexpr int kL = SphereBatch::kLanes;
static_assert(sizeof(vf) == kL * sizeof(float), "one lane per configuration");

#define MRA_INLINE inline __attribute__((always_inline))
#define MRA_INLINE_LAMBDA __attribute__((always_inline))

MRA_INLINE vf splat(float x) { return vf{} + x; }
MRA_INLINE vf vmax(vf a, vf b) { return a > b ? a : b; }
MRA_INLINE vf vabs(vf a) { return a < 0 ? -a : a; }
// Whether some lane is set: halves folded with shuffles (a few instructions, no lane loop).
MRA_INLINE bool any(vi m) {
  using v4 = std::int32_t __attribute__((vector_size(16)));
  const v4 h =
      __builtin_shufflevector(m, m, 0, 1, 2, 3) | __builtin_shufflevector(m, m, 4, 5, 6, 7);
  const v4 q = h | __builtin_shufflevector(h, h, 2, 3, 0, 1);
  return (q[0] | q[1]) != 0;
}
MRA_INLINE vf load(const float* p) {
  vf v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
MRA_INLINE void store(float* p, vf v) { std::memcpy(p, &v, sizeof v); }

// sin and cos of every lane: x = r + j pi/2 with |r| <= pi/4 (pi/2 in two floats), Taylor
// polynomials there (errors below 3e-9), then the quadrant's swap and signs. |x| below 1e6.
MRA_INLINE void sincos(vf x, vf& s, vf& c) {
  const vf biased = x * 0.636619772367581343f + (0.5f + 1048576.0f);
  const vi j = __builtin_convertvector(biased, vi) - 1048576;  // round to nearest
  const vf jf = __builtin_convertvector(j, vf);
  const vf r = (x - jf * 1.57079637050628662109375f) - jf * -4.37113900018624283e-8f;
  const vf r2 = r * r;
  const vf sr =
      r + r * r2 * (-1.0f / 6 + r2 * (1.0f / 120 + r2 * (-1.0f / 5040 + r2 * (1.0f / 362880))));
  const vf cr =
      1.0f + r2 * (-0.5f + r2 * (1.0f / 24 + r2 * (-1.0f / 720 +
                                                   r2 * (1.0f / 40320 + r2 * (-1.0f / 3628800)))));
  const vi swap = (j & 1) != 0;
  const vf s0 = swap ? cr : sr, c0 = swap ? sr : cr;
  s = ((j & 2) != 0) ? -s0 : s0;
  c = (((j + 1) & 2) != 0) ? -c0 : c0;
}

// Lanes whose point (x, y, z) is within `reach` of the obstacle (reach: the sphere's radius and
// the slack; a sphere obstacle adds its own).
MRA_INLINE vi touches(const SphereBatch::Data::Box& o, vf x, vf y, vf z, float reach) {
  const vf dx = x - o.centre[0], dy = y - o.centre[1], dz = z - o.centre[2];
  if (o.kind == 0) {  // sphere
    const float rr = reach + o.radius;
    return dx * dx + dy * dy + dz * dz < rr * rr;
  }
  const vf lx = o.inv[0] * dx + o.inv[1] * dy + o.inv[2] * dz;
  const vf ly = o.inv[3] * dx + o.inv[4] * dy + o.inv[5] * dz;
  const vf lz = o.inv[6] * dx + o.inv[7] * dy + o.inv[8] * dz;
  const vf ez = vmax(vabs(lz) - o.half[2], vf{});
  if (o.kind == 1) {  // box: the distance from the point to the box, squared
    const vf ex = vmax(vabs(lx) - o.half[0], vf{}), ey = vmax(vabs(ly) - o.half[1], vf{});
    return ex * ex + ey * ey + ez * ez < reach * reach;
  }
  // Cylinder of radius R about z: with rho the distance from the axis, the point is within
  // reach when (max(rho - R, 0))^2 + ez^2 < reach^2. For rho > R, with
  // k = rho^2 + R^2 + ez^2 - reach^2 that is k < 2 rho R: k < 0, or k^2 < 4 rho^2 R^2 (no root).
  const float big_r = o.half[0];
  const vf rho2 = lx * lx + ly * ly;
  const vi inside = rho2 <= big_r * big_r;
  const vi hit_inside = ez * ez < reach * reach;
  const vf k = rho2 + (big_r * big_r - reach * reach) + ez * ez;
  const vi hit_outside = (k < 0) | (k * k < rho2 * (4 * big_r * big_r));
  return inside ? hit_inside : hit_outside;
}

constexpr int kJointFloats = 34;

struct Frames {
  vf r[kMaxDof + 1][9];
  vf t[kMaxDof + 1][3];
};

// Frames from + 1 .. to for the lanes' parameters t. A joint in `still` (its d is 0) takes its
// turn from there: the same in every lane, computed once per motion.
MRA_INLINE void chain(const SphereBatch::Data& d, const float* a, const float* dq, vf t, int from,
                      int to, const bool* still, const float (*still_turn)[9], Frames& f) {
  for (int j = from; j < to; ++j) {
    const float* J = &d.joints[static_cast<std::size_t>(j) * kJointFloats];
    const vf q = a[j] + t * dq[j];
    const vf* pr = f.r[j];
    const vf* pt = f.t[j];
    vf m[9];
    vf* cr = f.r[j + 1];
    vf* ct = f.t[j + 1];
    for (int row = 0; row < 3; ++row)
      ct[row] = pt[row] + pr[3 * row] * J[9] + pr[3 * row + 1] * J[10] + pr[3 * row + 2] * J[11];
    if (J[33] != 0) {  // prismatic: the origin's rotation, shifted along O axis
      for (int k = 0; k < 9; ++k) m[k] = splat(J[k]);
      for (int row = 0; row < 3; ++row)
        ct[row] += q * (pr[3 * row] * J[30] + pr[3 * row + 1] * J[31] + pr[3 * row + 2] * J[32]);
    } else if (still[j]) {
      for (int k = 0; k < 9; ++k) m[k] = splat(still_turn[j][k]);
    } else {
      vf s, c;
      sincos(q, s, c);
      const vf one_c = 1.0f - c;
      for (int k = 0; k < 9; ++k) m[k] = J[k] + s * J[12 + k] + one_c * J[21 + k];
    }
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col)
        cr[3 * row + col] =
            pr[3 * row] * m[col] + pr[3 * row + 1] * m[3 + col] + pr[3 * row + 2] * m[6 + col];
  }
}

// Places group g's spheres (world centres, lane by lane) into scratch.
MRA_INLINE void place_group(const SphereBatch::Data& d, const Frames& f, int g, float* scratch) {
  const SphereBatch::Data::Group& group = d.groups[static_cast<std::size_t>(g)];
  const vf* r = f.r[group.frame];
  const vf* t = f.t[group.frame];
  for (int s = group.begin; s < group.end; ++s) {
    const float* c = &d.spheres[static_cast<std::size_t>(s) * 4];
    float* out = scratch + static_cast<std::size_t>(s) * 3 * kL;
    store(out, r[0] * c[0] + r[1] * c[1] + r[2] * c[2] + t[0]);
    store(out + kL, r[3] * c[0] + r[4] * c[1] + r[5] * c[2] + t[1]);
    store(out + 2 * kL, r[6] * c[0] + r[7] * c[1] + r[8] * c[2] + t[2]);
  }
}

// Whether placed sphere s touches the obstacle in some lane.
MRA_INLINE bool sphere_hits(const SphereBatch::Data& d, const float* scratch, int s,
                            const SphereBatch::Data::Box& o) {
  const float* p = scratch + static_cast<std::size_t>(s) * 3 * kL;
  return any(touches(o, load(p), load(p + kL), load(p + 2 * kL),
                     d.spheres[static_cast<std::size_t>(s) * 4 + 3] + SphereBatch::kSlack));
}

// One batch of lanes after the frames are placed: the groups' balls, then the scene, the body and
// the self pairs. The first batch of a motion tests everything and, when `grow` is given, lists
// in `keep` what may come within reach in the later batches (where a ball may be up to grow
// further on); a later batch (`keep.later`) tests only what is listed.
struct Keep {
  bool later = false;
  int* scene = nullptr;  // group * scene size + obstacle
  int* body = nullptr;   // body range
  int* self = nullptr;   // self range
  int scenes = 0, bodies = 0, selves = 0;
};

// Whether hit(r) holds for some range r: on a later batch the `count` kept ones, else every one of
// the `all`.
template <class Hit>
MRA_INLINE bool any_range(bool later, const int* kept, int count, int all, const Hit& hit) {
  if (later) {
    for (int k = 0; k < count; ++k)
      if (hit(kept[k])) return true;
  } else {
    for (int r = 0; r < all; ++r)
      if (hit(r)) return true;
  }
  return false;
}

MRA_INLINE bool batch_free(const SphereBatch::Data& d, const Frames& f, const float* grow,
                           const float* grow_pairs, Keep& keep, float* scratch) {
  // Each group's bounding ball, in the world.
  const int groups = static_cast<int>(d.groups.size());
  vf gx[SphereBatch::kMaxGroups], gy[SphereBatch::kMaxGroups], gz[SphereBatch::kMaxGroups];
  bool placed[SphereBatch::kMaxGroups];
  for (int g = 0; g < groups; ++g) {
    const SphereBatch::Data::Group& group = d.groups[static_cast<std::size_t>(g)];
    const vf* r = f.r[group.frame];
    const vf* tt = f.t[group.frame];
    const float* c = group.centre;
    gx[g] = r[0] * c[0] + r[1] * c[1] + r[2] * c[2] + tt[0];
    gy[g] = r[3] * c[0] + r[4] * c[1] + r[5] * c[2] + tt[1];
    gz[g] = r[6] * c[0] + r[7] * c[1] + r[8] * c[2] + tt[2];
    placed[g] = false;
  }

  // The scene: a group against an obstacle, its spheres only where its ball touches.
  const int obstacles = static_cast<int>(d.scene.size());
  const auto scene_hits = [&](int g, int oi) MRA_INLINE_LAMBDA {
    const SphereBatch::Data::Group& group = d.groups[static_cast<std::size_t>(g)];
    const SphereBatch::Data::Box& o = d.scene[static_cast<std::size_t>(oi)];
    // Ball against the obstacle's bounding ball first (cheaper than the exact test).
    const vf bx = gx[g] - o.centre[0], by = gy[g] - o.centre[1], bz = gz[g] - o.centre[2];
    const vf d2 = bx * bx + by * by + bz * bz;
    const float bound = group.radius + o.bound + SphereBatch::kSlack;
    if (grow) {
      const float far = bound + grow[g];
      if (!any(d2 < far * far)) return false;
      keep.scene[keep.scenes++] = g * obstacles + oi;
    }
    if (!any(d2 < bound * bound)) return false;
    if (!any(touches(o, gx[g], gy[g], gz[g], group.radius + SphereBatch::kSlack))) return false;
    if (!placed[g]) place_group(d, f, g, scratch), placed[g] = true;
    for (int s = group.begin; s < group.end; ++s)
      if (sphere_hits(d, scratch, s, o)) return true;
    return false;
  };
  if (keep.later) {
    for (int k = 0; k < keep.scenes; ++k)
      if (scene_hits(keep.scene[k] / obstacles, keep.scene[k] % obstacles)) return false;
  } else {
    for (int g = 0; g < groups; ++g)
      for (int oi = 0; oi < obstacles; ++oi)
        if (scene_hits(g, oi)) return false;
  }

  // The robot's static body: the pairs of one group and one body element together.
  const auto body_hits = [&](int ri) MRA_INLINE_LAMBDA {
    const SphereBatch::Data::PairRange& range = d.body_ranges[static_cast<std::size_t>(ri)];
    const SphereBatch::Data::Box& o = d.body[static_cast<std::size_t>(range.b)];
    const float ball = d.groups[static_cast<std::size_t>(range.a)].radius + SphereBatch::kSlack;
    if (grow) {
      if (!any(touches(o, gx[range.a], gy[range.a], gz[range.a], ball + grow[range.a])))
        return false;
      keep.body[keep.bodies++] = ri;
    }
    if (!any(touches(o, gx[range.a], gy[range.a], gz[range.a], ball))) return false;
    if (!placed[range.a]) place_group(d, f, range.a, scratch), placed[range.a] = true;
    for (std::size_t p = range.begin; p < range.end; ++p)
      if (sphere_hits(d, scratch, d.body_pairs[p].first, o)) return true;
    return false;
  };
  if (any_range(keep.later, keep.body, keep.bodies, static_cast<int>(d.body_ranges.size()),
                body_hits))
    return false;

  // Self pairs, grouped by their two groups: nothing of two groups whose balls are apart. Their
  // distance changes only with the joints between the two frames (grow: from the later group's
  // levers about those joints).
  const auto self_hits = [&](int ri) MRA_INLINE_LAMBDA {
    const SphereBatch::Data::PairRange& range = d.self_ranges[static_cast<std::size_t>(ri)];
    const float balls = d.groups[static_cast<std::size_t>(range.a)].radius +
                        d.groups[static_cast<std::size_t>(range.b)].radius + SphereBatch::kSlack;
    const vf bx = gx[range.a] - gx[range.b], by = gy[range.a] - gy[range.b],
             bz = gz[range.a] - gz[range.b];
    const vf d2 = bx * bx + by * by + bz * bz;
    if (grow) {
      const float far = balls + grow_pairs[ri];
      if (!any(d2 < far * far)) return false;
      keep.self[keep.selves++] = ri;
    }
    if (!any(d2 < balls * balls)) return false;
    if (!placed[range.a]) place_group(d, f, range.a, scratch), placed[range.a] = true;
    if (!placed[range.b]) place_group(d, f, range.b, scratch), placed[range.b] = true;
    const SphereBatch::Data::Group& other = d.groups[static_cast<std::size_t>(range.b)];
    for (std::size_t r = range.begin; r < range.end; ++r) {
      const SphereBatch::Data::Run& run = d.self_runs[r];
      const float* pa = scratch + static_cast<std::size_t>(run.sphere) * 3 * kL;
      const vf xa = load(pa), ya = load(pa + kL), za = load(pa + 2 * kL);
      const float ra = d.spheres[static_cast<std::size_t>(run.sphere) * 4 + 3];
      // A sphere clear of the other group's ball is clear of all its spheres.
      const vf x = xa - gx[range.b], y = ya - gy[range.b], z = za - gz[range.b];
      const float reach = ra + other.radius + SphereBatch::kSlack;
      if (!any(x * x + y * y + z * z < reach * reach)) continue;
      for (std::size_t p = run.begin; p < run.end; ++p) {
        const int sb = d.self_partners[p];
        const float* pb = scratch + static_cast<std::size_t>(sb) * 3 * kL;
        const vf bx = xa - load(pb), by = ya - load(pb + kL), bz = za - load(pb + 2 * kL);
        const float pair_reach =
            ra + d.spheres[static_cast<std::size_t>(sb) * 4 + 3] + SphereBatch::kSlack;
        if (any(bx * bx + by * by + bz * bz < pair_reach * pair_reach)) return true;
      }
    }
    return false;
  };
  return !any_range(keep.later, keep.self, keep.selves, static_cast<int>(d.self_ranges.size()),
                    self_hits);
}

// Samples first..last of q = a + t dq (t = sample / steps), kLanes at a time: batch b holds
// samples first + lane * batches + b, so the first batch already spans the range and every later
// sample lies fewer than `batches` steps after its lane's first. What stays clear by more than a
// ball moves in those steps (levers times joint motion, with a margin for float) in the first
// batch is not tested again. The frames before the first moving joint are placed once.
__attribute__((target_clones("arch=x86-64-v3", "default"))) bool segment_kernel(
    const SphereBatch::Data& d, const float* a, const float* dq, int first, int last, int steps,
    bool cull, SphereBatch::Work& w, std::uint64_t& checked) {
  const int n = last - first + 1;
  if (n <= 0) return true;
  const int batches = (n + kL - 1) / kL;
  Frames f;
  for (int k = 0; k < 9; ++k) f.r[0][k] = splat(d.root[k]);
  for (int k = 0; k < 3; ++k) f.t[0][k] = splat(d.root[9 + k]);
  bool still[kMaxDof];
  float still_turn[kMaxDof][9];
  int moving = d.dof;
  for (int j = d.dof - 1; j >= 0; --j) {
    still[j] = dq[j] == 0;
    if (!still[j]) {
      moving = j;
      continue;
    }
    const float* J = &d.joints[static_cast<std::size_t>(j) * kJointFloats];
    vf s, c;
    sincos(splat(a[j]), s, c);
    const vf one_c = 1.0f - c;
    for (int k = 0; k < 9; ++k) still_turn[j][k] = (J[k] + s * J[12 + k] + one_c * J[21 + k])[0];
  }
  chain(d, a, dq, vf{}, 0, moving, still, still_turn, f);

  float grow[SphereBatch::kMaxGroups];
  const bool culling = cull && batches > 1;
  if (culling) {
    const float spread = static_cast<float>(batches - 1) / static_cast<float>(steps);
    const auto reach = [&](int g, int from,
                           int to) MRA_INLINE_LAMBDA {  // ball g's move for joints from..to-1
      float sum = 0;
      for (int j = from; j < to; ++j)
        sum += std::abs(dq[j]) * d.levers[static_cast<std::size_t>(g) * kMaxDof + j];
      return sum * spread * 1.001f + 1e-4f;
    };
    for (std::size_t g = 0; g < d.groups.size(); ++g)
      grow[g] = reach(static_cast<int>(g), 0, d.groups[g].frame);
    for (std::size_t r = 0; r < d.self_ranges.size(); ++r) {
      const SphereBatch::Data::PairRange& range = d.self_ranges[r];
      w.grow_pairs[r] = reach(range.b, d.groups[static_cast<std::size_t>(range.a)].frame,
                              d.groups[static_cast<std::size_t>(range.b)].frame);
    }
  }
  Keep keep;
  keep.scene = w.scene.data();
  keep.body = w.body.data();
  keep.self = w.self.data();
  float t[kL];
  for (int b = 0; b < batches; ++b) {
    int used = 0;
    for (int lane = 0; lane < kL; ++lane) {
      const int i = std::min(lane * batches + b, n - 1);
      used += lane * batches + b < n;
      t[lane] = static_cast<float>(first + i) / static_cast<float>(steps);
    }
    checked += static_cast<std::uint64_t>(used);
    chain(d, a, dq, load(t), moving, d.dof, still, still_turn, f);
    keep.later = culling && b > 0;
    const bool listing = culling && b == 0;
    if (!batch_free(d, f, listing ? grow : nullptr, listing ? w.grow_pairs.data() : nullptr, keep,
                    w.spheres.data()))
      return false;
  }
  return true;
}

void put_rotation(const Eigen::Matrix3d& r, float* out) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[3 * i + j] = static_cast<float>(r(i, j));
}

SphereBatch::Data::Box to_box(const SphereBatch::Obstacle& o) {
  SphereBatch::Data::Box b;
  b.kind = o.kind == SphereBatch::Obstacle::Kind::sphere ? 0
           : o.kind == SphereBatch::Obstacle::Kind::box  ? 1
                                                         : 2;
  put_rotation(o.pose.linear().transpose(), b.inv);
  for (int k = 0; k < 3; ++k) {
    b.centre[k] = static_cast<float>(o.pose.translation()[k]);
    b.half[k] = static_cast<float>(o.half[k]);
  }
  b.radius = static_cast<float>(o.radius);
  const double bound = o.kind == SphereBatch::Obstacle::Kind::sphere ? o.radius
                       : o.kind == SphereBatch::Obstacle::Kind::box
                           ? o.half.norm()
                           : std::hypot(o.half.x(), o.half.z());
  b.bound = static_cast<float>(bound * (1 + 1e-6) + 1e-6);
  return b;
}

}  // namespace

SphereBatch::SphereBatch(const Eigen::Isometry3d& root, const std::vector<Joint>& joints,
                         const std::vector<Sphere>& spheres, const std::vector<Obstacle>& scene,
                         const std::vector<Obstacle>& body,
                         const std::vector<std::pair<int, int>>& body_pairs,
                         const std::vector<std::pair<int, int>>& self_pairs) {
  if (joints.size() > kMaxDof) throw ModelError("robot", "too many joints for the batch checker");
  data_.dof = static_cast<int>(joints.size());
  put_rotation(root.linear(), data_.root);
  for (int k = 0; k < 3; ++k) data_.root[9 + k] = static_cast<float>(root.translation()[k]);
  for (const Joint& j : joints) {
    float block[kJointFloats] = {};
    const Eigen::Matrix3d o = j.origin.linear();
    Eigen::Matrix3d k;
    k << 0, -j.axis.z(), j.axis.y(), j.axis.z(), 0, -j.axis.x(), -j.axis.y(), j.axis.x(), 0;
    put_rotation(o, block);
    for (int i = 0; i < 3; ++i) block[9 + i] = static_cast<float>(j.origin.translation()[i]);
    put_rotation(o * k, block + 12);
    put_rotation(o * k * k, block + 21);
    const Eigen::Vector3d oa = o * j.axis;
    for (int i = 0; i < 3; ++i) block[30 + i] = static_cast<float>(oa[i]);
    block[33] = j.prismatic ? 1.0f : 0.0f;
    data_.joints.insert(data_.joints.end(), block, block + kJointFloats);
  }
  std::vector<int> group_of(spheres.size());
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    const Sphere& sp = spheres[s];
    if (sp.frame < 1 || sp.frame > data_.dof || (s > 0 && sp.frame < spheres[s - 1].frame))
      throw ModelError("robot", "batch checker: spheres must be sorted by chain frame");
    for (int k = 0; k < 3; ++k) data_.spheres.push_back(static_cast<float>(sp.centre[k]));
    data_.spheres.push_back(static_cast<float>(sp.radius));
    if (data_.groups.empty() || data_.groups.back().frame != sp.frame ||
        spheres[s - 1].link != sp.link) {
      data_.groups.emplace_back();
      data_.groups.back().frame = sp.frame;
      data_.groups.back().begin = static_cast<int>(s);
    }
    data_.groups.back().end = static_cast<int>(s) + 1;
    group_of[s] = static_cast<int>(data_.groups.size()) - 1;
  }
  if (data_.groups.size() > static_cast<std::size_t>(kMaxGroups))
    throw ModelError(
        "robot", "batch checker: more than " + std::to_string(kMaxGroups) + " links with spheres");
  for (Data::Group& g : data_.groups) {
    // The ball: about the middle of the centres' box, reaching every sphere's far side; rounded
    // up so float keeps it a bound.
    Eigen::AlignedBox3d box;
    for (int s = g.begin; s < g.end; ++s) box.extend(spheres[static_cast<std::size_t>(s)].centre);
    const Eigen::Vector3d centre = box.center();
    double radius = 0;
    for (int s = g.begin; s < g.end; ++s)
      radius = std::max(radius, (spheres[static_cast<std::size_t>(s)].centre - centre).norm() +
                                    spheres[static_cast<std::size_t>(s)].radius);
    for (int k = 0; k < 3; ++k) g.centre[k] = static_cast<float>(centre[k]);
    g.radius = static_cast<float>(radius * (1 + 1e-6) + 1e-6);
  }
  for (const Obstacle& o : scene) data_.scene.push_back(to_box(o));
  for (const Obstacle& o : body) data_.body.push_back(to_box(o));
  // Pairs sorted by what they share, so one ball test covers a range of them.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> by_body, by_groups;
  for (const auto& [s, b] : body_pairs)
    by_body[{group_of[static_cast<std::size_t>(s)], b}].push_back({s, b});
  for (auto [s, u] : self_pairs) {
    if (group_of[static_cast<std::size_t>(s)] > group_of[static_cast<std::size_t>(u)])
      std::swap(s, u);
    by_groups[{group_of[static_cast<std::size_t>(s)], group_of[static_cast<std::size_t>(u)]}]
        .push_back({s, u});
  }
  for (const auto& [key, pairs] : by_body) {
    data_.body_ranges.push_back(
        {key.first, key.second, data_.body_pairs.size(), data_.body_pairs.size() + pairs.size()});
    data_.body_pairs.insert(data_.body_pairs.end(), pairs.begin(), pairs.end());
  }
  // Self pairs in runs of one sphere of the first group and its partners in the second.
  for (auto& [key, pairs] : by_groups) {
    std::sort(pairs.begin(), pairs.end());
    data_.self_ranges.push_back({key.first, key.second, data_.self_runs.size(), 0});
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      if (p == 0 || pairs[p].first != pairs[p - 1].first)
        data_.self_runs.push_back(
            {pairs[p].first, data_.self_partners.size(), data_.self_partners.size()});
      data_.self_partners.push_back(pairs[p].second);
      data_.self_runs.back().end = data_.self_partners.size();
    }
    data_.self_ranges.back().end = data_.self_runs.size();
  }
  // A group's levers: a bound on the distance from joint j's axis to its ball's centre, for any
  // joint values, so that the centre moves at most lever * |dq_j| when joint j turns by dq_j.
  // From the frame after joint j on the chain's offsets add up (the triangle inequality); a
  // prismatic joint j moves it by |dq_j|, and one between joint j and the group makes the bound
  // unknown here (no culling through it).
  data_.levers.assign(data_.groups.size() * kMaxDof, 0.0f);
  for (std::size_t g = 0; g < data_.groups.size(); ++g) {
    const Data::Group& group = data_.groups[g];
    double lever = Eigen::Vector3d(group.centre[0], group.centre[1], group.centre[2]).norm();
    bool slides = false;
    for (int j = group.frame - 1; j >= 0; --j) {
      const Joint& joint = joints[static_cast<std::size_t>(j)];
      data_.levers[g * kMaxDof + static_cast<std::size_t>(j)] =
          joint.prismatic ? 1.0f
          : slides        ? 1e6f
                          : static_cast<float>(lever * (1 + 1e-6));
      slides = slides || joint.prismatic;
      lever += joint.origin.translation().norm();
    }
  }
  work_.spheres.assign(spheres.size() * 3 * kLanes, 0.0f);
  work_.scene.assign(data_.groups.size() * data_.scene.size(), 0);
  work_.body.assign(data_.body_ranges.size(), 0);
  work_.self.assign(data_.self_ranges.size(), 0);
  work_.grow_pairs.assign(data_.self_ranges.size(), 0.0f);
}

bool SphereBatch::segment_free(const double* a, const double* d, int first, int last, int steps,
                               std::uint64_t& checked) const {
  float af[kMaxDof], df[kMaxDof];
  for (int j = 0; j < data_.dof; ++j) {
    af[j] = static_cast<float>(a[j]);
    df[j] = static_cast<float>(d[j]);
  }
  return segment_kernel(data_, af, df, first, last, steps, cull_, work_, checked);
}

bool SphereBatch::state_free(const double* q) const {
  float qf[kMaxDof], zero[kMaxDof] = {};
  for (int j = 0; j < data_.dof; ++j) qf[j] = static_cast<float>(q[j]);
  std::uint64_t checked = 0;
  return segment_kernel(data_, qf, zero, 0, 0, 1, false, work_, checked);
}

}  // namespace mra::arm
