#include "planners/qdtree.hpp"

#include "planners/continuous_space.hpp"
#include "planners/planner.hpp"
#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace mra::host {
namespace qdtree {
namespace {

constexpr uint64_t kXBits = 0x5555555555555555ull;  // the dilated x coordinate
constexpr uint64_t kYBits = 0xaaaaaaaaaaaaaaaaull;  // the dilated y coordinate

uint64_t dilate(uint32_t v) {
  uint64_t x = v;
  x = (x | (x << 16)) & 0x0000ffff0000ffffull;
  x = (x | (x << 8)) & 0x00ff00ff00ff00ffull;
  x = (x | (x << 4)) & 0x0f0f0f0f0f0f0f0full;
  x = (x | (x << 2)) & 0x3333333333333333ull;
  x = (x | (x << 1)) & 0x5555555555555555ull;
  return x;
}

}  // namespace

uint64_t morton(uint32_t x, uint32_t y) { return dilate(x) | (dilate(y) << 1); }

QuadTree::QuadTree(uint32_t width, uint32_t height,
                   const std::function<void(uint32_t, uint8_t*)>& read_row,
                   const std::function<bool()>& should_stop)
    : width_(width), height_(height) {
  while ((uint64_t{1} << depth_) < std::max(width, height)) ++depth_;
  words_per_row_ = (size_t{width} + 63) / 64;
  bits_.assign(words_per_row_ * height, 0);
  std::vector<uint8_t> row(width);
  for (uint32_t y = 0; y < height; ++y) {
    if ((y & 63) == 0 && should_stop && should_stop()) throw Cancelled();
    read_row(y, row.data());
    uint64_t* words = bits_.data() + size_t{y} * words_per_row_;
    for (uint32_t x = 0; x < width; ++x)
      if (row[x]) words[x >> 6] |= uint64_t{1} << (x & 63);
  }
  build(0, 0, depth_, should_stop);
  codes_.reserve(leaves_.size());
  for (const Leaf& leaf : leaves_) codes_.push_back(leaf.code);
}

uint64_t QuadTree::free_count(uint64_t x0, uint64_t y0, uint64_t side) const {
  const uint64_t x1 = std::min<uint64_t>(x0 + side, width_);
  const uint64_t y1 = std::min<uint64_t>(y0 + side, height_);
  if (x0 >= x1 || y0 >= y1) return 0;
  uint64_t count = 0;
  for (uint64_t y = y0; y < y1; ++y) {
    const uint64_t* words = bits_.data() + y * words_per_row_;
    for (uint64_t x = x0; x < x1;) {
      const uint64_t word = x >> 6, bit = x & 63;
      const uint64_t take = std::min<uint64_t>(64 - bit, x1 - x);
      const uint64_t mask = (take == 64 ? ~uint64_t{0} : ((uint64_t{1} << take) - 1)) << bit;
      count += static_cast<uint64_t>(__builtin_popcountll(words[word] & mask));
      x += take;
    }
  }
  return count;
}

void QuadTree::build(uint32_t x, uint32_t y, uint32_t level,
                     const std::function<bool()>& should_stop) {
  const uint64_t side = uint64_t{1} << level;
  const uint64_t free = free_count(x, y, side);
  const bool inside = x + side <= width_ && y + side <= height_;
  // A block partly off the grid holds blocked cells (the padding), so it is free only inside.
  if (free == 0 || (inside && free == side * side)) {
    leaves_.push_back(Leaf{morton(x, y), x, y, uint8_t(level), free != 0});
    return;
  }
  if (should_stop && level >= 8 && should_stop()) throw Cancelled();
  const uint32_t half = uint32_t(side / 2);
  // Children in Morton order, so the leaves come out sorted by code.
  build(x, y, level - 1, should_stop);
  build(x + half, y, level - 1, should_stop);
  build(x, y + half, level - 1, should_stop);
  build(x + half, y + half, level - 1, should_stop);
}

uint32_t QuadTree::leaf_of_code(uint64_t code) const {
  // The leaves partition the codes [0, 4^depth) in order: the last leaf starting at or before.
  return uint32_t(std::upper_bound(codes_.begin(), codes_.end(), code) - codes_.begin() - 1);
}

void QuadTree::edge_leaves(uint64_t code, uint32_t level, int side,
                           std::vector<uint32_t>& out) const {
  const uint32_t j = leaf_of_code(code);
  if (leaves_[j].level >= level) {
    out.push_back(j);
    return;
  }
  // The two children (quadrants q = x bit + 2 * y bit) along the side.
  static const int kChildren[4][2] = {{0, 2}, {1, 3}, {0, 1}, {2, 3}};
  const uint64_t quarter = uint64_t{1} << (2 * (level - 1));
  for (int q : kChildren[side]) edge_leaves(code + uint64_t(q) * quarter, level - 1, side, out);
}

void QuadTree::neighbours(uint32_t i, std::vector<uint32_t>& out) const {
  const Leaf& leaf = leaves_[i];
  const uint64_t step_x = dilate(uint32_t(leaf.side())), step_y = step_x << 1;
  const uint64_t limit = uint64_t{1} << (2 * depth_);
  const uint64_t xs = leaf.code & kXBits, ys = leaf.code & kYBits;
  // Equal-size neighbours by dilated addition (Li & Loew): carries cross the other coordinate's
  // bits because they are set to ones first; a code past 4^depth or a borrow is off the square.
  const uint64_t east = (((xs | kYBits) + step_x) & kXBits) | ys;
  if (leaf.x + leaf.side() < (uint64_t{1} << depth_) && east < limit)
    edge_leaves(east, leaf.level, 0, out);
  if (leaf.x >= leaf.side()) edge_leaves(((xs - step_x) & kXBits) | ys, leaf.level, 1, out);
  const uint64_t north = (((ys | kXBits) + step_y) & kYBits) | xs;
  if (leaf.y + leaf.side() < (uint64_t{1} << depth_) && north < limit)
    edge_leaves(north, leaf.level, 2, out);
  if (leaf.y >= leaf.side()) edge_leaves(((ys - step_y) & kYBits) | xs, leaf.level, 3, out);
}

uint64_t QuadTree::memory_bytes() const {
  return leaves_.capacity() * sizeof(Leaf) + codes_.capacity() * sizeof(uint64_t) +
         bits_.capacity() * sizeof(uint64_t);
}

}  // namespace qdtree

namespace {

// Weighted A* over the free leaves of the quadtree, between leaf centres (edges only across
// shared sides: a segment between the centres of two leaves sharing a side stays inside them,
// so every edge is valid on the fine grid), from the start's leaf to the goal's.
class QdTreePlanner : public Planner {
 public:
  QdTreePlanner(const PlannerConfig& config, std::unique_ptr<ContinuousSpace> space,
                std::unique_ptr<GridOccupancy> grid)
      : config_(config), space_(std::move(space)), grid_(std::move(grid)) {}

  PlannerResult solve(const int32_t* start, const TrialContext& context,
                      const Termination& termination) override {
    PlannerResult out;
    const auto t0 = Clock::now();
    // The time limit covers the precompute as well as the search.
    const Deadline deadline(termination, t0);
    try {
      // The precompute: the map read row by row and decomposed. Reported as the setup phase.
      const GridOccupancy& grid = *grid_;
      qdtree::QuadTree tree(
          grid.width(), grid.height(),
          [&](uint32_t y, uint8_t* row) { grid.read_row(y, 0, grid.width(), row); },
          [&] { return deadline.expired(); });
      out.setup_seconds = since(t0);
      const auto t1 = Clock::now();
      search(tree, start, deadline, out);
      out.search_seconds = since(t1);
      out.memory_bytes += tree.memory_bytes();
    } catch (const qdtree::QuadTree::Cancelled&) {
      out.status = TrialStatus::kTimeout;
      out.setup_seconds = since(t0);
    } catch (const std::bad_alloc&) {
      throw;  // ends the trial as out_of_memory
    } catch (const std::exception& ex) {
      out.status = TrialStatus::kError;
      out.error = ex.what();
      out.points.clear();
    }
    (void)context;
    return out;
  }

  uint32_t path_resolutions() const override { return 0; }
  const ContinuousSpace* continuous_space() const override { return space_.get(); }

 private:
  void search(const qdtree::QuadTree& tree, const int32_t* start, const Deadline& deadline,
              PlannerResult& out) const {
    const ContinuousSpace& cs = *space_;
    const std::vector<double> start_point = cs.point_of(start);
    const ContinuousSpace::Goal goal = cs.goal();
    if (goal.kind != MRA_CONTINUOUS_GOAL_STATE)
      throw std::runtime_error("qdtree needs a goal state; the domain's goal is a region");
    uint32_t sx, sy;
    grid_->state_to_cell(start, &sx, &sy);
    const double gx = goal.point[0], gy = goal.point[1];
    if (!(gx >= 0 && gy >= 0 && gx < grid_->width() && gy < grid_->height()))
      throw std::runtime_error("the goal point lies off the grid");
    const uint32_t start_leaf = tree.leaf_of(sx, sy);
    const uint32_t goal_leaf = tree.leaf_of(uint32_t(gx), uint32_t(gy));
    const std::vector<qdtree::Leaf>& leaves = tree.leaves();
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
      throw std::runtime_error("the start or the goal lies in a blocked leaf");
    if (start_leaf == goal_leaf) {  // one free square: the straight line stays inside it
      push_point(start_point.data());
      push_point(goal.point.data());
      fill_continuous_result(out, cs);
      return;
    }
    const double w = config_.weight;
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
      if (deadline.over_budget(++expansions)) {
        out.status = TrialStatus::kExpansionLimit;
        stopped = true;
        break;
      }
      if ((expansions & 1023) == 0 && deadline.expired()) {
        out.status = TrialStatus::kTimeout;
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
    out.total_expansions = expansions;
    out.expansions = {expansions};
    if (!found) {
      if (!stopped) out.status = TrialStatus::kNoPath;  // the start's region is exhausted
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
    fill_continuous_result(out, cs);
  }

  const PlannerConfig& config_;
  std::unique_ptr<ContinuousSpace> space_;
  std::unique_ptr<GridOccupancy> grid_;
};

void parse_qdtree(const Reader& r, PlannerConfig& p, const std::string&) {
  p.weight = r.number("weight", 3.0);
  if (p.weight < 1.0)
    r.fail(r.get("weight"),
           r.key_path("weight") + ": must be >= 1, got " + r.get("weight").Scalar());
}

std::unique_ptr<Planner> create_qdtree(const PlannerConfig& config, const PlannerEnv& env) {
  std::unique_ptr<GridOccupancy> grid =
      require_extension(config, env.domain, MRA_EXTENSION_GRID_OCCUPANCY, GridOccupancy::find);
  std::unique_ptr<ContinuousSpace> space =
      require_extension(config, env.domain, MRA_EXTENSION_CONTINUOUS_SPACE, ContinuousSpace::find);
  if (space->dimension() != 2)
    throw InputError(config.location.where() + ": planner '" + config.label +
                     "': algorithm 'qdtree' plans on 2D grids; domain '" +
                     env.domain.plugin().id() + "' has a " + std::to_string(space->dimension()) +
                     "-dimensional continuous space");
  // The build keeps the whole grid as bits (rows padded to words), fixed memory the budget
  // covers; the leaves come on top. 0: no budget.
  const uint64_t bits_bytes = (uint64_t{grid->width()} + 63) / 64 * 8 * grid->height();
  const uint64_t budget = env.host.memory_budget();
  if (budget != 0 && bits_bytes > budget)
    throw InputError(config.location.where() + ": planner '" + config.label +
                     "': algorithm 'qdtree' would hold the " + std::to_string(grid->width()) + "x" +
                     std::to_string(grid->height()) + " occupancy grid in " +
                     std::to_string(bits_bytes) + " bytes, over the memory budget of " +
                     std::to_string(budget) + " bytes");
  return std::make_unique<QdTreePlanner>(config, std::move(space), std::move(grid));
}

}  // namespace

std::vector<PlannerKind> qdtree_planner_kinds() {
  return {{"qdtree", "QDTree", {"weight"}, {"weight"}, parse_qdtree, create_qdtree}};
}

}  // namespace mra::host
