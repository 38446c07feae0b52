// QDTree (Garcia, Kapadia & Badler, ICRA 2014) as a planner plugin: weighted A* over the free
// leaves of a quadtree of the domain's mra.grid_occupancy/1, between leaf centres, its path a
// polyline in the domain's mra.continuous_space/1 (edges only across shared sides: a segment
// between the centres of two leaves sharing a side stays inside them, so every edge is valid on
// the fine grid), from the start's leaf to the goal's.
#include "quadtree.hpp"

#include <mra/sdk/ext/continuous_space_view.hpp>
#include <mra/sdk/ext/grid_occupancy_view.hpp>
#include <mra/sdk/planner.hpp>
#include <mra/sdk/plugin.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

class QdTreePlanner {
 public:
  QdTreePlanner(const mra::sdk::Config& config, const mra::sdk::DomainView& domain,
                const mra::sdk::Host& host)
      : grid_(domain, "algorithm 'qdtree'"), space_(domain, "algorithm 'qdtree'") {
    config.reject_unknown_keys({"weight"});
    const mra::sdk::Config weight = config.get("weight");
    if (!weight.is_null()) {
      weight_ = weight.as_double();
      if (weight_ < 1.0) weight.fail("must be >= 1, got " + weight.as_string());
    }
    if (space_.dimension() != 2)
      throw mra::sdk::Error("algorithm 'qdtree' plans on 2D grids; the domain has a " +
                            std::to_string(space_.dimension()) + "-dimensional continuous space");
    // The build keeps the whole grid as bits (rows padded to words), fixed memory the budget
    // covers; the leaves come on top.
    const uint64_t bits_bytes =
        mra::sdk::saturating_mul((uint64_t{grid_.width()} + 63) / 64 * 8, grid_.height());
    if (bits_bytes > host.memory_budget())
      throw mra::sdk::Error("algorithm 'qdtree' would hold the " + std::to_string(grid_.width()) +
                                "x" + std::to_string(grid_.height()) + " occupancy grid in " +
                                std::to_string(bits_bytes) + " bytes, over the memory budget of " +
                                std::to_string(host.memory_budget()) + " bytes",
                            nullptr, MRA_ERROR_OUT_OF_MEMORY);
  }

  mra_planner_info info() const { return {sizeof(mra_planner_info), MRA_PATH_POINTS, 0, 1}; }

  void solve(const int32_t* start, const mra::sdk::Termination& termination,
             mra::sdk::Output& output) {
    const auto t0 = std::chrono::steady_clock::now();
    Result out;
    try {
      // The precompute: the map read row by row and decomposed. Reported as the setup phase;
      // the time limit covers it as well as the search.
      mra::qdtree::QuadTree tree(
          grid_.width(), grid_.height(),
          [&](uint32_t y, uint8_t* row) { grid_.read_row(y, 0, grid_.width(), row); },
          [&] { return termination.expired(); });
      const double setup = seconds_since(t0);
      const auto t1 = std::chrono::steady_clock::now();
      search(tree, start, termination, out);
      out.memory_bytes += tree.memory_bytes();
      output.add_stat("leaves", double(tree.leaves().size()));
      output.set_seconds(setup, seconds_since(t1), 0);
    } catch (const mra::qdtree::QuadTree::Cancelled&) {
      out.outcome = termination.stop_requested() ? MRA_SOLVE_STOPPED : MRA_SOLVE_TIMEOUT;
      output.set_seconds(seconds_since(t0), 0, 0);
    }
    output.set_expansions(out.expansions, {out.expansions}, {"open"});
    output.set_generated(out.generated);
    output.set_memory_bytes(out.memory_bytes);
    output.set_outcome(out.outcome);
    if (out.outcome == MRA_SOLVE_SOLVED) {
      const uint32_t count = uint32_t(out.points.size() / 2);
      output.set_points(out.points.data(), count, space_.path_cost(out.points.data(), count));
    }
  }

 private:
  struct Result {
    uint32_t outcome = MRA_SOLVE_NO_PATH;
    uint64_t expansions = 0, generated = 0, memory_bytes = 0;
    std::vector<double> points;
  };

  void search(const mra::qdtree::QuadTree& tree, const int32_t* start,
              const mra::sdk::Termination& termination, Result& out) const {
    const mra::sdk::ContinuousSpaceView& cs = space_;
    const std::vector<double> start_point = cs.point_of(start);
    const mra::sdk::ContinuousSpaceView::Goal goal = cs.goal();
    if (goal.kind != MRA_CONTINUOUS_GOAL_STATE)
      throw mra::sdk::Error("qdtree needs a goal state; the domain's goal is a region");
    uint32_t sx, sy;
    grid_.state_to_cell(start, &sx, &sy);
    const double gx = goal.point[0], gy = goal.point[1];
    if (!(gx >= 0 && gy >= 0 && gx < grid_.width() && gy < grid_.height()))
      throw mra::sdk::Error("the goal point lies off the grid");
    const uint32_t start_leaf = tree.leaf_of(sx, sy);
    const uint32_t goal_leaf = tree.leaf_of(uint32_t(gx), uint32_t(gy));
    const std::vector<mra::qdtree::Leaf>& leaves = tree.leaves();
    auto centre = [&](uint32_t i, double* p) {
      p[0] = leaves[i].x + 0.5 * double(leaves[i].side());
      p[1] = leaves[i].y + 0.5 * double(leaves[i].side());
    };
    auto push_point = [&](const double* p) {
      const size_t n = out.points.size();
      if (n >= 2 && out.points[n - 2] == p[0] && out.points[n - 1] == p[1]) return;
      out.points.insert(out.points.end(), {p[0], p[1]});
    };
    if (!leaves[start_leaf].free || !leaves[goal_leaf].free)
      throw mra::sdk::Error("the start or the goal lies in a blocked leaf");
    if (start_leaf == goal_leaf) {  // one free square: the straight line stays inside it
      push_point(start_point.data());
      push_point(goal.point.data());
      out.outcome = MRA_SOLVE_SOLVED;
      return;
    }
    const double w = weight_;
    const size_t n = leaves.size();
    std::vector<double> g(n, std::numeric_limits<double>::infinity());
    std::vector<uint32_t> parent(n, UINT32_MAX);
    std::vector<uint8_t> closed(n, 0);
    using Entry = std::pair<double, uint32_t>;
    std::vector<Entry> heap_storage;
    heap_storage.reserve(1024);
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open(
        std::greater<Entry>(), std::move(heap_storage));
    std::vector<uint32_t> adjacent;
    adjacent.reserve(64);
    out.memory_bytes = n * (sizeof(double) + sizeof(uint32_t) + 1);
    auto h = [&](const double* p) { return std::hypot(p[0] - gx, p[1] - gy); };
    double c[2], d[2];
    centre(start_leaf, c);
    g[start_leaf] = cs.motion_cost(start_point.data(), c);
    open.push({g[start_leaf] + w * h(c), start_leaf});
    uint64_t expansions = 0;
    bool found = false, stopped = false;
    while (!open.empty()) {
      const uint32_t i = open.top().second;
      open.pop();
      if (closed[i]) continue;
      if (i == goal_leaf) {
        found = true;
        break;
      }
      closed[i] = 1;
      if (termination.over_budget(++expansions)) {
        out.outcome = MRA_SOLVE_EXPANSION_LIMIT;
        stopped = true;
        break;
      }
      if ((expansions & 1023) == 0 && termination.expired()) {
        out.outcome = termination.stop_requested() ? MRA_SOLVE_STOPPED : MRA_SOLVE_TIMEOUT;
        stopped = true;
        break;
      }
      centre(i, c);
      adjacent.clear();
      tree.neighbours(i, adjacent);
      out.generated += adjacent.size();
      for (uint32_t j : adjacent) {
        if (!leaves[j].free || closed[j]) continue;
        centre(j, d);
        const double cost = g[i] + std::hypot(d[0] - c[0], d[1] - c[1]);
        if (cost < g[j]) {
          g[j] = cost;
          parent[j] = i;
          open.push({cost + w * h(d), j});
        }
      }
    }
    out.expansions = expansions;
    if (!found) {
      if (!stopped) out.outcome = MRA_SOLVE_NO_PATH;  // the start's region is exhausted
      return;
    }
    std::vector<uint32_t> chain;
    for (uint32_t i = goal_leaf; i != UINT32_MAX; i = parent[i]) chain.push_back(i);
    push_point(start_point.data());
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      centre(*it, c);
      push_point(c);
    }
    push_point(goal.point.data());
    out.outcome = MRA_SOLVE_SOLVED;
  }

  mra::sdk::GridOccupancyView grid_;
  mra::sdk::ContinuousSpaceView space_;
  double weight_ = 3.0;
};

}  // namespace

MRA_SDK_PLUGINS(mra::sdk::planner<QdTreePlanner>(
    {"qdtree",
     "QDTree",
     "0.2.0",
     "Weighted A* over a quadtree of the domain's 2D occupancy grid, between leaf centres",
     {{MRA_PARAM_NUMBER, "weight", "3", "heuristic weight (>= 1)", true}}}))
