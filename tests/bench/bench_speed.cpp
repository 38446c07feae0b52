// Search speed at scale (issue 8). Prints tables; asserts nothing.
//
//   bench_speed [--problems N] [--maps A,B] [--size S] [--min-distance D] [--time-limit T]
//               [--growth-sizes 1024,3000,10000] [--growth-problems K] [--paper-problems P]
//               [--astar-cap E] [--sections 1,2a,2b,3] [--planners "A*,WA-High hash"]
//               [--only-problems 3,7] [--per-problem 1]
//
// 1. Trial independence: MRA* and WA-Low on each problem alone (fresh engine) and right after an
//    A* trial on the same engine; time and engine memory both ways.
// 2. Long problems (start and goal >= D finest cells apart on an SxS upscale) and the paper's
//    configuration (random problems on the coarsest lattice): A*, the monolithic A* (dense
//    arrays, grid2d compiled in, no plugin, no hash), MRA* with round-robin (Alg. 1) and with
//    passing_round_robin, WA-High, WA-Low, WA-MR; planners interleaved per problem. A label
//    ending in " hash" is the same planner on an engine that ignores the domain's dense index
//    (mra.dense_index/1) and numbers states by its hash table: old and new in one run.
// 3. Growth: A* and MRA* microseconds per expansion at several map sides.
#include "bench_options.hpp"

#include <grid2d.hpp>
#include <mra/loader/plugin_loader.hpp>
#include <mra/search/search.hpp>

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

using mra::loader::AbiDomain;
using mra::loader::AbiScheduler;
using mra::loader::ConfigTree;
using mra::loader::HostServices;
using mra::loader::Plugin;
using mra::search::MraVariant;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchLimits;
using mra::search::SearchResult;
using mra::search::SearchStatus;

namespace {

struct Options {
  int problems = 5;
  int paper_problems = 20;
  int growth_problems = 5;
  // A* and the monolithic A* stop here on long problems (each trial stays within seconds); the
  // expansion rate counts every trial, solved or not.
  uint64_t astar_cap = 3000000;
  std::vector<std::string> maps = {"TheFrozenSea", "Expedition"};
  std::vector<std::string> growth_sizes = {"1024", "3000", "10000"};
  std::string size = "10000";
  double min_distance = 2000;
  double time_limit = 30.0;
  std::string data = MRA_SHARED_DATA_DIR;
  std::vector<std::string> sections = {"1", "2a", "2b", "3"};
  std::vector<std::string> planners;  // empty: every planner of each section
  std::vector<int> only_problems;     // empty: every problem drawn; else these indices
  bool per_problem = false;           // a line per trial: time, expansions per queue
  // Every planner solves every problem once, untimed, before the timed pass: each engine then
  // holds the pages of its largest search, and no trial's time has first-touch faults in it.
  bool warm_up = false;
  bool runs(const std::string& section) const {
    return std::find(sections.begin(), sections.end(), section) != sections.end();
  }
  bool runs_problem(uint32_t i) const {
    return only_problems.empty() ||
           std::find(only_problems.begin(), only_problems.end(), int(i)) != only_problems.end();
  }
};

std::vector<std::string> split(const std::string& value) {
  std::vector<std::string> out;
  for (size_t begin = 0; begin <= value.size();) {
    const size_t comma = std::min(value.find(',', begin), value.size());
    if (comma > begin) out.push_back(value.substr(begin, comma - begin));
    begin = comma + 1;
  }
  return out;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::unique_ptr<ConfigTree> tree_of(const std::string& yaml) {
  auto tree = std::make_unique<ConfigTree>("bench_speed", "");
  ConfigTree::parse_into(*tree, yaml);
  return tree;
}
const HostServices& host_services() {
  static const HostServices services;
  return services;
}
std::string map_path(const Options& o, const std::string& name) {
  return o.data + "/movingai/sc1/" + name + ".map";
}
std::string domain_yaml(const Options& o, const std::string& name, const std::string& size) {
  return "{map: \"" + map_path(o, name) + "\", resolutions: [1, 7, 21], size: [" + size + ", " +
         size + "]}";
}
std::string problems_yaml(int count, const std::string& lattice, double min_distance) {
  return "{kind: random, count: " + std::to_string(count) + ", seed: 1, lattice: " + lattice +
         ", min_distance: " + std::to_string(min_distance) + "}";
}

// The reference A*: the grid2d class compiled in for successors, and per-cell arrays indexed by
// y * width + x in place of the engine's hash table. The arrays come from calloc, so only the
// pages a search touches are ever backed by memory. Same tie-breaking as the engine (smaller h).
class MonolithicAStar {
 public:
  struct Result {
    bool solved = false;
    double cost = 0;
    uint64_t expansions = 0;
    double seconds = 0;
  };

  // Stops before expanding a state with f >= f_stop (then `solved` stays false).
  Result solve(const mra::grid2d::Grid2D& grid, const int32_t* start, const int32_t* goal,
               uint64_t max_expansions, double f_stop = std::numeric_limits<double>::infinity()) {
    const auto t0 = std::chrono::steady_clock::now();
    const size_t width = size_t(grid.width()), cells = width * size_t(grid.height());
    // g = 0 in calloc'd memory means "never reached"; g is stored plus one so the start's 0 fits.
    double* g = static_cast<double*>(std::calloc(cells, sizeof(double)));
    uint32_t* where = static_cast<uint32_t*>(std::calloc(cells, sizeof(uint32_t)));  // heap pos+1
    if (g == nullptr || where == nullptr) throw std::bad_alloc();
    constexpr uint32_t kClosed = 0xffffffffu;
    heap_.clear();
    Result result;
    int32_t succ[16];
    double costs[8], h[8];
    uint32_t masks[8], flags[8];
    mra_successor_batch batch{sizeof(mra_successor_batch), 8, 0, 1, succ, costs, h, masks, flags};
    const size_t start_cell = size_t(start[1]) * width + size_t(start[0]);
    const size_t goal_cell = size_t(goal[1]) * width + size_t(goal[0]);
    g[start_cell] = 1.0;
    push(where, Node{Grid2D_h(grid, start), Grid2D_h(grid, start), uint32_t(start_cell)});
    while (!heap_.empty()) {
      const Node top = pop(where);
      if (top.f >= f_stop) break;
      const uint32_t cell = top.cell;
      where[cell] = kClosed;
      if (cell == goal_cell) {
        result.solved = true;
        result.cost = g[cell] - 1.0;
        break;
      }
      if (result.expansions == max_expansions) break;
      ++result.expansions;
      const int32_t state[2] = {int32_t(cell % width), int32_t(cell / width)};
      batch.count = 0;
      grid.expand(state, 0, batch);
      const double gp = g[cell];
      for (uint32_t i = 0; i < batch.count; ++i) {
        const size_t c = size_t(succ[2 * i + 1]) * width + size_t(succ[2 * i]);
        if (where[c] == kClosed) continue;  // consistent h: a closed cell is final
        const double gn = gp + costs[i];
        if (g[c] != 0.0 && !(gn < g[c])) continue;
        g[c] = gn;
        const Node n{gn - 1.0 + h[i], h[i], uint32_t(c)};
        if (where[c] == 0)
          push(where, n);
        else
          decrease(where, where[c] - 1, n);
      }
    }
    std::free(g);
    std::free(where);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }

 private:
  struct Node {
    double f, h;
    uint32_t cell;
  };
  static double Grid2D_h(const mra::grid2d::Grid2D& grid, const int32_t* s) {
    return grid.heuristic(s[0], s[1]);
  }
  static bool less(const Node& a, const Node& b) { return a.f < b.f || (a.f == b.f && a.h < b.h); }
  void put(uint32_t* where, size_t at, const Node& n) {
    heap_[at] = n;
    where[n.cell] = uint32_t(at + 1);
  }
  void up(uint32_t* where, size_t at, Node n) {
    while (at > 0 && less(n, heap_[(at - 1) / 2])) {
      put(where, at, heap_[(at - 1) / 2]);
      at = (at - 1) / 2;
    }
    put(where, at, n);
  }
  void push(uint32_t* where, const Node& n) {
    heap_.push_back(n);
    up(where, heap_.size() - 1, n);
  }
  void decrease(uint32_t* where, size_t at, const Node& n) { up(where, at, n); }
  Node pop(uint32_t* where) {
    const Node top = heap_[0];
    const Node last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      size_t at = 0;
      const size_t n = heap_.size();
      while (true) {
        size_t child = 2 * at + 1;
        if (child >= n) break;
        if (child + 1 < n && less(heap_[child + 1], heap_[child])) ++child;
        if (!less(heap_[child], last)) break;
        put(where, at, heap_[child]);
        at = child;
      }
      put(where, at, last);
    }
    return top;
  }
  std::vector<Node> heap_;
};

struct Row {
  std::vector<double> seconds, expansions;     // solved trials
  double all_seconds = 0, all_expansions = 0;  // every trial
  std::vector<int> solved;                     // problem indices
  std::map<int, double> time_of;
  std::map<int, double> cost_of;  // solved trials: the returned path's cost
  size_t peak_bytes = 0;
  double all_bytes = 0, all_generated = 0;  // engine memory and generated states, every trial
  // Thread CPU seconds, every trial: not inflated by preemption on a loaded machine.
  double all_cpu = 0;
  int trials = 0;
};

void print_rows(const std::vector<std::string>& labels, std::map<std::string, Row>& rows,
                const std::string& reference) {
  std::printf("%-18s %8s %10s %10s %12s %9s %9s %9s %7s %10s %10s %7s\n", "planner", "success",
              "mean t[s]", "median t", "mean exp", "us/exp", "cpu us/e", "peak MiB", "B/gen",
              "speed-up", "mean cost", "cost/r");
  std::printf(
      "  (speed-up: %s mean time / planner mean time; cost/r: planner mean cost / %s mean cost;"
      " both on problems both solved)\n",
      reference.c_str(), reference.c_str());
  for (const std::string& label : labels) {
    Row& r = rows[label];
    double total_t = 0, total_e = 0;
    for (size_t i = 0; i < r.seconds.size(); ++i)
      total_t += r.seconds[i], total_e += r.expansions[i];
    std::vector<double> mine, theirs, my_costs, their_costs, costs;
    for (const auto& [problem, t] : r.time_of) {
      auto it = rows[reference].time_of.find(problem);
      if (it == rows[reference].time_of.end()) continue;
      mine.push_back(t);
      theirs.push_back(it->second);
      my_costs.push_back(r.cost_of[problem]);
      their_costs.push_back(rows[reference].cost_of[problem]);
    }
    for (const auto& [problem, c] : r.cost_of) costs.push_back(c);
    // The monolithic A* has no engine tables (its calloc'd arrays are backed only where touched).
    char peak[32] = "-", per_state[32] = "-";
    if (label != "monolithic A*") {
      std::snprintf(peak, sizeof peak, "%.1f", double(r.peak_bytes) / (1024.0 * 1024.0));
      if (r.all_generated > 0)
        std::snprintf(per_state, sizeof per_state, "%.0f", r.all_bytes / r.all_generated);
    }
    std::printf("%-18s %7.0f%% %10.4f %10.4f %12.0f %9.3f %9.3f %9s %7s %9.2fx %10.1f %7.3f\n",
                label.c_str(), r.trials ? 100.0 * double(r.seconds.size()) / double(r.trials) : 0.0,
                mean(r.seconds), median(r.seconds), mean(r.expansions),
                total_e > 0 ? 1e6 * total_t / total_e : 0.0,
                r.all_expansions > 0 ? 1e6 * r.all_cpu / r.all_expansions : 0.0, peak, per_state,
                mean(mine) > 0 ? mean(theirs) / mean(mine) : 0.0, mean(costs),
                mean(their_costs) > 0 ? mean(my_costs) / mean(their_costs) : 0.0);
  }
}

struct Plugins {
  Plugin grid, rr, passing;
};

std::unique_ptr<AbiScheduler> scheduler(const Plugin& plugin, uint32_t seed) {
  static const std::unique_ptr<ConfigTree> empty = tree_of("");
  return std::make_unique<AbiScheduler>(plugin, *empty, host_services(), seed);
}

// Every planner on every problem, interleaved per problem so that load drift hits all alike.
void section_problems(const Options& o, const Plugins& p, const std::string& name,
                      const std::string& size, const std::string& lattice, double min_distance,
                      int count_wanted, const std::vector<std::string>& only, bool capped) {
  const auto config = tree_of(domain_yaml(o, name, size));
  AbiDomain domain(p.grid, *config, host_services());
  mra::grid2d::Grid2D native{mra::sdk::Config(config->view())};
  const auto problem_config = tree_of(problems_yaml(count_wanted, lattice, min_distance));
  const uint32_t count = domain.load_problems(*problem_config);
  auto native_problems = native.load_problems(mra::sdk::Config(problem_config->view()));
  std::vector<std::string> labels = {"A*",
                                     "A* hash",
                                     "monolithic A*",
                                     "MRA* (Alg. 1)",
                                     "MRA* (Alg. 1) hash",
                                     "MRA* passing",
                                     "MRA* shared",
                                     "MRA* shared passing",
                                     "MRA* optimistic",
                                     "WA-High",
                                     "WA-High hash",
                                     "WA-Low",
                                     "WA-MR"};
  if (!only.empty()) labels = only;
  if (!o.planners.empty()) {
    std::vector<std::string> kept;
    for (const std::string& label : labels)
      if (std::find(o.planners.begin(), o.planners.end(), label) != o.planners.end())
        kept.push_back(label);
    labels = kept;
  }
  const std::map<std::string, PlannerSpec> specs = {
      {"A*", PlannerSpec::weighted_a(0, 1.0)},
      {"MRA* (Alg. 1)", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0)},
      {"MRA* passing", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0)},
      {"MRA* shared", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kSharedActions)},
      {"MRA* shared passing", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kSharedActions)},
      {"MRA* optimistic", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0, 0, MraVariant::kOptimistic)},
      {"WA-High", PlannerSpec::weighted_a(0, 3.0)},
      {"WA-Low", PlannerSpec::weighted_a(2, 3.0)},
      {"WA-MR", PlannerSpec::weighted_a_mr({0, 1, 2}, 3.0)}};
  std::map<std::string, Row> rows;
  // The planner of a label: " hash" at its end names the same planner on the hash table.
  const auto planner_of = [](const std::string& label) {
    const bool hash = label.size() > 5 && label.compare(label.size() - 5, 5, " hash") == 0;
    return hash ? label.substr(0, label.size() - 5) : label;
  };
  // An engine per planner, as in the host (each planner instance owns one), so that no trial runs
  // on pages another planner's trial faulted in: the first trial to reach a size pays for its
  // pages, whichever planner ran before it on the problem.
  std::map<std::string, std::unique_ptr<MultiResolutionSearch<AbiDomain>>> engines;
  for (const std::string& label : labels) {
    if (label == "monolithic A*") continue;  // it has tables of its own
    auto& engine = engines[label] = std::make_unique<MultiResolutionSearch<AbiDomain>>(domain);
    if (planner_of(label) != label) engine->set_use_dense_index(false);
    // As the host does before a worker's first trial: the first trial runs on warm pages.
    engine->prefault();
  }
  const auto scheduler_for = [&](const std::string& planner, uint32_t i) {
    std::unique_ptr<AbiScheduler> sched;
    if (planner == "MRA* (Alg. 1)" || planner == "MRA* shared" || planner == "MRA* optimistic")
      sched = scheduler(p.rr, i);
    if (planner == "MRA* passing" || planner == "MRA* shared passing")
      sched = scheduler(p.passing, i);
    return sched;
  };
  const auto limits_for = [&](const std::string& planner) {
    SearchLimits limits;
    limits.time_limit_seconds = o.time_limit;
    if (planner == "A*" && capped) limits.max_expansions = o.astar_cap;
    return limits;
  };
  MonolithicAStar mono;
  for (uint32_t i = 0; o.warm_up && i < count; ++i) {
    if (!o.runs_problem(i)) continue;
    domain.set_problem(i);
    for (const auto& [label, engine] : engines) {
      const std::string planner = planner_of(label);
      const std::unique_ptr<AbiScheduler> sched = scheduler_for(planner, i);
      engine->solve(specs.at(planner), domain.problem(i).start.data(), sched.get(),
                    limits_for(planner));
    }
  }
  for (uint32_t i = 0; i < count; ++i) {
    if (!o.runs_problem(i)) continue;
    const auto problem = domain.problem(i);
    domain.set_problem(i);
    native.set_problem(native_problems[i]);
    for (size_t k = 0; k < labels.size(); ++k) {
      // Rotate the order per problem so no planner always runs first.
      const std::string& label = labels[(k + i) % labels.size()];
      Row& row = rows[label];
      ++row.trials;
      double cpu0 = thread_cpu_seconds();
      if (label == "monolithic A*") {
        auto r = mono.solve(native, native_problems[i].start.data(), native_problems[i].goal.data(),
                            capped ? o.astar_cap : ~0ull);
        row.all_cpu += thread_cpu_seconds() - cpu0;
        row.all_seconds += r.seconds;
        row.all_expansions += double(r.expansions);
        if (r.solved) {
          row.seconds.push_back(r.seconds);
          row.expansions.push_back(double(r.expansions));
          row.time_of[int(i)] = r.seconds;
          row.cost_of[int(i)] = r.cost;
        }
        continue;
      }
      const std::string planner = planner_of(label);
      std::unique_ptr<AbiScheduler> sched = scheduler_for(planner, i);
      cpu0 = thread_cpu_seconds();  // the scheduler's creation is not the search's
      SearchResult r = engines.at(label)->solve(specs.at(planner), problem.start.data(),
                                                sched.get(), limits_for(planner));
      row.all_cpu += thread_cpu_seconds() - cpu0;
      row.all_bytes += double(r.memory_bytes);
      row.all_generated += double(r.generated);
      row.all_seconds += r.seconds;
      row.all_expansions += double(r.total_expansions);
      row.peak_bytes = std::max(row.peak_bytes, r.memory_bytes);
      if (o.per_problem) {
        std::string queues;
        for (uint64_t e : r.expansions) queues += " " + std::to_string(e);
        std::fprintf(stderr,
                     "\n  problem %u %-18s %-8s t %.4f s cpu %.4f s cost %.1f exp%s repeat %llu "
                     "dropped %llu",
                     i, label.c_str(), mra::search::to_string(r.status), r.seconds,
                     thread_cpu_seconds() - cpu0, r.cost, queues.c_str(),
                     (unsigned long long)r.repeat_expansions, (unsigned long long)r.dropped);
      }
      if (r.status == SearchStatus::kSolved) {
        row.seconds.push_back(r.seconds);
        row.expansions.push_back(double(r.total_expansions));
        row.time_of[int(i)] = r.seconds;
        row.cost_of[int(i)] = r.cost;
      }
    }
    std::fprintf(stderr, "\r%s %s: problem %u/%u   ", name.c_str(), size.c_str(), i + 1, count);
  }
  std::fprintf(stderr, "\n");
  if (labels.empty()) return;
  const std::string reference = only.empty() || only[0] != "A*" ? "WA-High" : "A*";
  const bool listed = std::find(labels.begin(), labels.end(), reference) != labels.end();
  print_rows(labels, rows, listed ? reference : labels[0]);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("process peak resident so far: %.0f MiB\n", double(usage.ru_maxrss) / 1024.0);
}

// How many anchor expansions a w2-bounded search that certifies with OPEN_0.MinKey needs. Its
// anchor is an A* (consistent h) and a solution of cost c may be returned only once
// c <= w2 * OPEN_0.MinKey, so the anchor has expanded every state with f < c / w2 (the count of a
// plain A* stopped there, up to ties). With c = MRA*'s own cost that bounds only searches
// certifying that solution; every solution costs c >= C* (the A* optimum), so the floor at
// C* / w2 bounds any anchor-certified search, whatever it returns. C* comes from the monolithic
// A* capped at --astar-cap expansions ("-" when the cap is reached: then C* is unknown and the
// floor at MRA*'s cost stands as the only count).
void section_floor(const Options& o, const Plugins& p, const std::string& name) {
  const auto config = tree_of(domain_yaml(o, name, o.size));
  AbiDomain domain(p.grid, *config, host_services());
  mra::grid2d::Grid2D native{mra::sdk::Config(config->view())};
  const auto problem_config = tree_of(problems_yaml(o.paper_problems, "coarsest", 0.0));
  const uint32_t count = domain.load_problems(*problem_config);
  auto native_problems = native.load_problems(mra::sdk::Config(problem_config->view()));
  MultiResolutionSearch<AbiDomain> engine(domain);
  MonolithicAStar mono;
  std::printf("%-8s %9s %9s %9s %7s %7s %12s %12s %12s %12s %12s\n", "problem", "h(start)", "C*",
              "MRA* cost", "ratio", "C*/h", "MRA* anchor", "floor@cost", "floor@C*", "MRA* total",
              "WA-High");
  double sum_floor = 0, sum_floor_star = 0, sum_high = 0, sum_mra = 0;
  for (uint32_t i = 0; i < count; ++i) {
    if (!o.runs_problem(i)) continue;
    const auto problem = domain.problem(i);
    domain.set_problem(i);
    native.set_problem(native_problems[i]);
    auto rr = scheduler(p.rr, i);
    SearchResult mra =
        engine.solve(PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), problem.start.data(), rr.get());
    SearchResult high =
        engine.solve(PlannerSpec::weighted_a(0, 3.0), problem.start.data(), nullptr);
    if (mra.status != SearchStatus::kSolved || high.status != SearchStatus::kSolved) continue;
    const int32_t* start = native_problems[i].start.data();
    const int32_t* goal = native_problems[i].goal.data();
    const auto floor = mono.solve(native, start, goal, ~0ull, mra.goal_g / 3.0);
    const auto optimum = mono.solve(native, start, goal, o.astar_cap);
    uint64_t floor_star = floor.expansions;
    char c_star[32] = "-", ratio_star[32] = "-";
    if (optimum.solved) {
      floor_star = mono.solve(native, start, goal, ~0ull, optimum.cost / 3.0).expansions;
      std::snprintf(c_star, sizeof c_star, "%.1f", optimum.cost);
    }
    const double h0 = native.heuristic(start[0], start[1]);
    if (optimum.solved) std::snprintf(ratio_star, sizeof ratio_star, "%.2f", optimum.cost / h0);
    std::printf("%-8u %9.1f %9s %9.1f %7.2f %7s %12llu %12llu %12llu %12llu %12llu\n", i, h0,
                c_star, mra.cost, mra.cost / h0, ratio_star, (unsigned long long)mra.expansions[0],
                (unsigned long long)floor.expansions, (unsigned long long)floor_star,
                (unsigned long long)mra.total_expansions,
                (unsigned long long)high.total_expansions);
    sum_floor += double(floor.expansions);
    sum_floor_star += double(floor_star);
    sum_high += double(high.total_expansions);
    sum_mra += double(mra.total_expansions);
  }
  std::printf(
      "sum: floor@cost %.0f, floor@C* %.0f, MRA* %.0f, WA-High %.0f expansions; WA-High / "
      "floor@C* %.2fx\n",
      sum_floor, sum_floor_star, sum_mra, sum_high,
      sum_floor_star > 0 ? sum_high / sum_floor_star : 0.0);
}

void section_independence(const Options& o, const Plugins& p, const std::string& name) {
  const auto config = tree_of(domain_yaml(o, name, o.size));
  AbiDomain domain(p.grid, *config, host_services());
  const uint32_t count = domain.load_problems(*tree_of(problems_yaml(o.problems, "coarsest", 0.0)));
  std::printf(
      "\n%s %sx%s, %u paper problems; 'after' = the same engine right after A* (at most %llu "
      "expansions) on that problem\n",
      name.c_str(), o.size.c_str(), o.size.c_str(), count, (unsigned long long)o.astar_cap);
  std::printf("%-14s %12s %12s %14s %14s %10s\n", "planner", "alone t[s]", "after t[s]",
              "alone MiB", "after MiB", "exp equal");
  const std::vector<std::pair<std::string, PlannerSpec>> planners = {
      {"MRA* (Alg. 1)", PlannerSpec::mra({0, 1, 2}, 3.0, 3.0)},
      {"WA-Low", PlannerSpec::weighted_a(2, 3.0)}};
  for (const auto& [label, spec] : planners) {
    double alone_t = 0, after_t = 0, alone_m = 0, after_m = 0;
    int equal = 0;
    for (uint32_t i = 0; i < count; ++i) {
      const auto problem = domain.problem(i);
      domain.set_problem(i);
      const bool mra = spec.anchored;
      MultiResolutionSearch<AbiDomain> fresh(domain);
      auto s1 = mra ? scheduler(p.rr, i) : nullptr;
      SearchResult alone = fresh.solve(spec, problem.start.data(), s1.get());
      MultiResolutionSearch<AbiDomain> reused(domain);
      SearchLimits limits;
      limits.time_limit_seconds = o.time_limit;
      limits.max_expansions = o.astar_cap;
      reused.solve(PlannerSpec::weighted_a(0, 1.0), problem.start.data(), nullptr, limits);
      auto s2 = mra ? scheduler(p.rr, i) : nullptr;
      SearchResult after = reused.solve(spec, problem.start.data(), s2.get());
      alone_t += alone.seconds;
      after_t += after.seconds;
      alone_m += double(alone.memory_bytes);
      after_m += double(after.memory_bytes);
      equal += alone.expansions == after.expansions && alone.memory_bytes == after.memory_bytes;
    }
    const double n = count ? double(count) : 1.0;
    std::printf("%-14s %12.4f %12.4f %14.3f %14.3f %6d/%u\n", label.c_str(), alone_t / n,
                after_t / n, alone_m / n / 1048576.0, after_m / n / 1048576.0, equal, count);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // tables appear as they are made, also in a pipe
  mra::bench::parse_options(
      argc, argv, "bench_speed",
      "[--problems N] [--maps A,B] [--size S] [--min-distance D] [--time-limit T] "
      "[--growth-sizes 1024,3000,10000] [--growth-problems K] [--paper-problems P] "
      "[--astar-cap E] [--sections 1,2a,2b,3,floor] [--planners \"A*,WA-High hash\"] "
      "[--only-problems 3,7] [--per-problem 1] [--warm-up 1] [--data DIR]",
      [&](const std::string& key, const std::string& value) {
        if (key == "--problems")
          o.problems = std::stoi(value);
        else if (key == "--paper-problems")
          o.paper_problems = std::stoi(value);
        else if (key == "--growth-problems")
          o.growth_problems = std::stoi(value);
        else if (key == "--astar-cap")
          o.astar_cap = std::stoull(value);
        else if (key == "--size")
          o.size = value;
        else if (key == "--min-distance")
          o.min_distance = std::stod(value);
        else if (key == "--time-limit")
          o.time_limit = std::stod(value);
        else if (key == "--data")
          o.data = value;
        else if (key == "--maps")
          o.maps = split(value);
        else if (key == "--sections")
          o.sections = split(value);
        else if (key == "--planners")
          o.planners = split(value);
        else if (key == "--only-problems") {
          for (const std::string& index : split(value)) o.only_problems.push_back(std::stoi(index));
        } else if (key == "--per-problem")
          o.per_problem = value != "0";
        else if (key == "--warm-up")
          o.warm_up = value != "0";
        else if (key == "--growth-sizes")
          o.growth_sizes = split(value);
        else
          return false;
        return true;
      });
  try {
    Plugins p{Plugin::load(MRA_GRID2D_PLUGIN), Plugin::load(MRA_ROUND_ROBIN_PLUGIN),
              Plugin::load(MRA_PASSING_ROUND_ROBIN_PLUGIN)};
    if (o.runs("1")) {
      std::printf("== 1. Trial independence ==\n");
      section_independence(o, p, o.maps.back());
    }
    for (const std::string& name : o.maps) {
      if (!o.runs("floor")) break;
      std::printf(
          "\n== floor: %s %sx%s, %d paper problems: anchor expansions a w2 = 3 certificate "
          "needs ==\n",
          name.c_str(), o.size.c_str(), o.size.c_str(), o.paper_problems);
      section_floor(o, p, name);
    }
    for (const std::string& name : o.maps) {
      if (!o.runs("2a")) break;
      std::printf(
          "\n== 2a. Long problems: %s %sx%s, %d problems >= %.0f cells apart, resolutions "
          "[1, 7, 21], w = w1 = w2 = 3 ==\n",
          name.c_str(), o.size.c_str(), o.size.c_str(), o.problems, o.min_distance);
      section_problems(o, p, name, o.size, "finest", o.min_distance, o.problems, {}, true);
    }
    for (const std::string& name : o.maps) {
      if (!o.runs("2b")) break;
      std::printf(
          "\n== 2b. The paper's configuration: %s %sx%s, %d random problems on the coarsest "
          "lattice ==\n",
          name.c_str(), o.size.c_str(), o.size.c_str(), o.paper_problems);
      section_problems(
          o, p, name, o.size, "coarsest", 0.0, o.paper_problems,
          {"MRA* (Alg. 1)", "MRA* (Alg. 1) hash", "MRA* passing", "MRA* shared",
           "MRA* shared passing", "MRA* optimistic", "WA-High", "WA-High hash", "WA-Low", "WA-MR"},
          false);
    }
    if (o.runs("3"))
      std::printf("\n== 3. Growth: %s, %d problems >= a fifth of the side apart ==\n",
                  o.maps[0].c_str(), o.growth_problems);
    for (const std::string& size : o.growth_sizes) {
      if (!o.runs("3")) break;
      std::printf("\nside %s\n", size.c_str());
      section_problems(o, p, o.maps[0], size, "finest", std::stod(size) / 5.0, o.growth_problems,
                       {"A*", "A* hash", "monolithic A*", "MRA* passing", "MRA* passing hash"},
                       true);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_speed: %s\n", e.what());
    return 1;
  }
  return 0;
}
