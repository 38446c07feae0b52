// The arm robot models' speed, the PR2's and the Panda's. First the PR2: forward kinematics and
// full-arm state checks with the mesh and the sphere robot models on the shelf fixture, free and
// colliding configurations apart; then the bfs3d heuristic's setup per goal (the workspace
// Dijkstra) on the four experiment scenes, against the binary-heap reference it replaced,
// interleaved. Last, the arm plugin's Panda (MotionBenchMaker): microseconds per configuration
// and per edge, state checks of the spherized Panda against each scenario's first scene and
// lattice edges (one joint by 27 degrees, checked every degree) as one motion check, on the
// reference and the batched checker. Prints tables; not a test.
// Run: build/bin/bench_arm_model [--samples N] [--goals G] [--part all|panda]
#include "../arm/panda.hpp"
#include "bench_options.hpp"
#include "workspace_reference.hpp"

#include <arm_model.hpp>
#include <moveit_scene.hpp>
#include <srdf.hpp>
#include <workspace.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace mra::arm;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  double median = 0, p95 = 0;
  std::size_t n = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p95 = v[std::min(v.size() - 1, v.size() * 95 / 100)];
  return s;
}

// The spherized Panda against MotionBenchMaker's scenes: microseconds per state check (FK and
// every sphere against the scene and the arm) and per 27-degree lattice edge at 1-degree steps,
// for the reference checker (Bullet elements, one state at a time) and the batched one (SIMD over
// eight configurations), each state and edge timed on both one after the other.
void panda(int samples) {
  const std::string panda = mra::test::panda_dir();
  if (!std::filesystem::exists(panda + "/panda_spherized.urdf")) return;
  auto arm = ArmModel::load(mra::test::panda_spec(panda + "/panda_spherized.urdf"));
  CollisionSpec collision;
  collision.disabled_pairs = read_srdf(panda + "/panda.srdf").disabled_pairs;
  std::printf(
      "\n| Panda spheres, scene | checker | us/state (free) | us/state (colliding) | free | "
      "us/edge (27 deg at 1 deg, free) | us/config on free edges | us/config on all edges | "
      "ratio ref/batch (edge configs) |\n|---|---|---|---|---|---|---|---|---|\n");
  constexpr double kDegree = 3.14159265358979323846 / 180;
  std::size_t disagree = 0;
  for (const char* scenario :
       {"bookshelf_small", "bookshelf_tall", "box", "table_pick", "table_under_pick"}) {
    const Scene scene = scene_from_moveit(
        mra::moveit::read_scene(panda + "/problems/" + scenario + "/scene0001.yaml"), "panda_link0",
        {});
    CollisionSpec reference_spec = collision;
    reference_spec.batch = false;
    std::unique_ptr<CollisionChecker> checkers[2] = {
        CollisionChecker::create(*arm, scene, reference_spec),
        CollisionChecker::create(*arm, scene, collision)};
    if (!checkers[1]->batched())
      std::printf("(%s: the batched checker does not apply)\n", scenario);
    std::mt19937_64 rng(3);
    std::vector<double> q(7), b(7);
    std::vector<double> free_t[2], hit_t[2], edge_t[2];
    double edge_configs = 0, edge_sum[2] = {0, 0}, all_configs[2] = {0, 0}, all_sum[2] = {0, 0};
    for (int n = 0; n < samples; ++n) {
      for (std::size_t j = 0; j < 7; ++j)
        q[j] = std::uniform_real_distribution<double>(arm->joints()[j].lower,
                                                      arm->joints()[j].upper)(rng);
      bool free[2];
      for (int c = 0; c < 2; ++c) {
        const auto t0 = Clock::now();
        free[c] = checkers[c]->state_free(q.data());
        const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        (free[c] ? free_t[c] : hit_t[c]).push_back(us);
      }
      disagree += free[0] != free[1];
      if (!free[0]) continue;
      // A lattice edge from a free state: one joint by 27 degrees, every degree checked.
      b = q;
      const std::size_t joint = static_cast<std::size_t>(n) % 7;
      b[joint] = std::min(b[joint] + 27 * kDegree, arm->joints()[joint].upper);
      if (b[joint] <= q[joint]) continue;
      bool edge_free[2];
      for (int c = 0; c < 2; ++c) {
        const std::uint64_t before = checkers[c]->state_checks();
        const auto t1 = Clock::now();
        edge_free[c] = checkers[c]->motion_free(q.data(), b.data(), kDegree);
        const double us = std::chrono::duration<double, std::micro>(Clock::now() - t1).count();
        all_sum[c] += us;
        all_configs[c] += static_cast<double>(checkers[c]->state_checks() - before);
        if (edge_free[c]) edge_t[c].push_back(us), edge_sum[c] += us;
      }
      disagree += edge_free[0] != edge_free[1];
      if (edge_free[0] && edge_free[1])
        edge_configs += std::ceil((b[joint] - q[joint]) / kDegree - 1e-9) + 1;
    }
    for (int c = 0; c < 2; ++c) {
      const Stats f = stats(free_t[c]), h = stats(hit_t[c]), e = stats(edge_t[c]);
      std::printf("| %s | %s | %.3f | %.3f | %.0f%% | %.2f | %.4f | %.4f | %s |\n", scenario,
                  c ? "batch" : "reference", f.median, h.median, 100.0 * f.n / samples, e.median,
                  edge_configs > 0 ? edge_sum[c] / edge_configs : 0.0,
                  all_configs[c] > 0 ? all_sum[c] / all_configs[c] : 0.0,
                  c ? std::to_string(edge_sum[0] / edge_sum[1]).substr(0, 5).c_str() : "");
    }
  }
  std::printf(
      "(medians; edges: from free random states, the free ones for us/edge, every one for "
      "us/config on all edges (configurations each checker evaluated, ends included); states "
      "and edges where the two disagree: %zu)\n",
      disagree);
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 20000, goals = 3;  // random configurations; goals per scene for the Dijkstra
  bool panda_only = false;
  mra::bench::parse_options(argc, argv, "bench_arm_model",
                            "[--samples N] [--goals G] [--part all|panda]",
                            [&](const std::string& key, const std::string& value) {
                              if (key == "--samples")
                                samples = std::stoi(value);
                              else if (key == "--goals")
                                goals = std::stoi(value);
                              else if (key == "--part" && (value == "panda" || value == "all"))
                                panda_only = value == "panda";
                              else
                                return false;
                              if (samples <= 0 || goals <= 0) throw std::out_of_range(key);
                              return true;
                            });
  if (panda_only) {
    panda(samples);
    return 0;
  }
  const std::string data = MRA_SHARED_DATA_DIR;
  if (!std::filesystem::exists(data + "/pr2/pr2_description/urdf/robot.xml")) {
    std::printf("no PR2 description under %s\n", data.c_str());
    return 1;
  }
  auto arm = ArmModel::load(pr2_default_spec(data));
  const Scene shelf = load_scene(std::string(MRA_PR2ARM_FIXTURES) + "/shelf.yaml");
  std::mt19937_64 rng(42);
  std::vector<std::vector<double>> configs(samples);
  for (auto& q : configs)
    for (const JointInfo& j : arm->joints())
      q.push_back(std::uniform_real_distribution<double>(j.lower, j.upper)(rng));

  // FK: batches of 32 calls, since one call is near the clock's resolution.
  std::vector<double> fk_ns;
  double sink = 0;
  for (int round = 0; round < 5; ++round)
    for (std::size_t i = 0; i + 32 <= configs.size(); i += 32) {
      const auto t0 = Clock::now();
      for (std::size_t k = i; k < i + 32; ++k) sink += arm->tip_pose(configs[k].data())(0, 3);
      fk_ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / 32);
    }
  const Stats fk = stats(fk_ns);

  std::printf("pr2arm model, %d random in-limit configurations, scene: shelf fixture (%zu boxes)\n",
              samples, shelf.shapes.size());
  std::printf("\n| what | n | median | p95 | per second |\n|---|---|---|---|---|\n");
  std::printf("| FK tip_pose [ns] | %zu | %.0f | %.0f | %.2e |\n", fk.n, fk.median, fk.p95,
              1e9 / fk.median);
  for (auto model : {CollisionSpec::RobotModel::meshes, CollisionSpec::RobotModel::spheres}) {
    CollisionSpec spec;
    spec.robot_model = model;
    spec.spheres_path = data + "/pr2/sbpl_collision_models/smpl_collision_model_pr2.yaml";
    spec.batch = false;  // pr2arm's checker (the batched one is the Panda part's)
    const auto t0 = Clock::now();
    auto checker = CollisionChecker::create(*arm, shelf, spec);
    const double create_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const char* name = model == CollisionSpec::RobotModel::meshes ? "meshes" : "spheres";
    // Warm-up pass classifies; three timed passes.
    std::vector<char> free(configs.size());
    for (std::size_t i = 0; i < configs.size(); ++i)
      free[i] = checker->state_free(configs[i].data());
    std::vector<double> free_us, hit_us;
    double total_s = 0;
    std::size_t total_n = 0;
    for (int round = 0; round < 3; ++round)
      for (std::size_t i = 0; i < configs.size(); ++i) {
        const auto s0 = Clock::now();
        const bool f = checker->state_free(configs[i].data());
        const double us = std::chrono::duration<double, std::micro>(Clock::now() - s0).count();
        (f ? free_us : hit_us).push_back(us);
        total_s += us * 1e-6;
        ++total_n;
      }
    // The planner's pattern: the 14 lattice successors of a state (one joint +-0.07 rad), one
    // after another, for 2000 states drawn from the free ones.
    std::vector<double> nfree_us, nhit_us;
    std::vector<double> q;
    for (std::size_t i = 0, used = 0; i < configs.size() && used < 2000; ++i) {
      if (!free[i]) continue;
      ++used;
      for (std::size_t j = 0; j < 2 * arm->dof(); ++j) {
        q = configs[i];
        q[j / 2] += j % 2 ? 0.07 : -0.07;
        const auto s0 = Clock::now();
        const bool f = checker->state_free(q.data());
        (f ? nfree_us : nhit_us)
            .push_back(std::chrono::duration<double, std::micro>(Clock::now() - s0).count());
      }
    }
    const Stats fs = stats(free_us), hs = stats(hit_us), nfs = stats(nfree_us),
                nhs = stats(nhit_us);
    std::printf("| %s random state, free [us] | %zu | %.2f | %.2f | %.2e |\n", name, fs.n,
                fs.median, fs.p95, 1e6 / fs.median);
    std::printf("| %s random state, colliding [us] | %zu | %.2f | %.2f | %.2e |\n", name, hs.n,
                hs.median, hs.p95, 1e6 / hs.median);
    std::printf("| %s lattice successor, free [us] | %zu | %.2f | %.2f | %.2e |\n", name, nfs.n,
                nfs.median, nfs.p95, 1e6 / nfs.median);
    std::printf("| %s lattice successor, colliding [us] | %zu | %.2f | %.2f | %.2e |\n", name,
                nhs.n, nhs.median, nhs.p95, 1e6 / nhs.median);
    std::printf("| %s random state, all (checks/s) | %zu | | | %.2e |\n", name, total_n,
                static_cast<double>(total_n) / total_s);
    std::printf(
        "| %s create (sampling %zu disabled pairs, %zu pairs proven apart) [ms] | 1 | %.0f "
        "| | |\n",
        name, checker->disabled_pairs().size(), checker->separated_pairs(), create_ms);
    const std::vector<double>& sweep = checker->joint_sweep_radii();
    std::printf("| %s state checks counted, largest joint sweep radius %.3f m | %llu | | | |\n",
                name, *std::max_element(sweep.begin(), sweep.end()),
                static_cast<unsigned long long>(checker->state_checks()));
  }

  // The workspace Dijkstra per goal: goals at the tips of random configurations, on the domain's
  // default grid (2 cm cells in a cube of half-side max_tip_lever + 2 cells about the shoulder,
  // 4 cm inflation, the clear radius max(position tolerance, inflation) = 4 cm).
  std::printf(
      "\n| scene | cells | grid + inflation [ms] | goals | reference heap Dijkstra [ms] "
      "median / max | bucket queue [ms] median / max | ratio of medians | identical "
      "cells |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<double> q(arm->dof(), 0.0);
  std::vector<Eigen::Vector3d> origins;
  arm->link_origins(q.data(), origins);
  const double voxel = 0.02, reach = arm->max_tip_lever() + 2 * voxel;
  const Eigen::AlignedBox3d bounds(origins[1].array() - reach, origins[1].array() + reach);
  for (const char* scene_name : {"kitchen", "bookshelf", "industrial", "narrow_passage"}) {
    const Scene scene = load_scene(std::string(MRA_PR2ARM_SCENES) + "/" + scene_name + ".yaml");
    const auto g0 = Clock::now();
    WorkspaceDistance fast(VoxelGrid(scene, bounds, voxel, 0.04));
    const double grid_ms = std::chrono::duration<double, std::milli>(Clock::now() - g0).count();
    std::vector<double> ref_ms, fast_ms;
    std::size_t identical = 0, cells = 0;
    for (int n = 0; n < goals; ++n) {
      for (std::size_t j = 0; j < q.size(); ++j)
        q[j] = std::uniform_real_distribution<double>(arm->joints()[j].lower,
                                                      arm->joints()[j].upper)(rng);
      const Eigen::Vector3d goal = arm->tip_pose(q.data()).translation();
      double max_reached = 0;
      const auto r0 = Clock::now();
      const std::vector<float> ref =
          reference::workspace_distances(fast.grid(), goal, 0.04, max_reached);
      const auto r1 = Clock::now();
      fast.set_goal(goal, 0.04);
      const auto r2 = Clock::now();
      ref_ms.push_back(std::chrono::duration<double, std::milli>(r1 - r0).count());
      fast_ms.push_back(std::chrono::duration<double, std::milli>(r2 - r1).count());
      for (std::size_t i = 0; i < ref.size(); ++i) identical += fast.cell_distance(i) == ref[i];
      cells += ref.size();
    }
    const Stats rs = stats(ref_ms), fs = stats(fast_ms);
    std::printf("| %s | %zu | %.0f | %d | %.0f / %.0f | %.1f / %.1f | %.1f | %zu of %zu |\n",
                scene_name, fast.grid().cell_count(), grid_ms, goals, rs.median,
                *std::max_element(ref_ms.begin(), ref_ms.end()), fs.median,
                *std::max_element(fast_ms.begin(), fast_ms.end()), rs.median / fs.median, identical,
                cells);
  }
  std::printf("\n(fk checksum %.3f)\n", sink);
  panda(samples);
  return 0;
}
