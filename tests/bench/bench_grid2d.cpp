// The 2D benchmark of the MRA* paper (Table 1, Fig. 4a), the cost of the C ABI, the raw
// expansion rate and the memory of a 10000x10000 run. Prints tables; asserts nothing.
//
//   bench_grid2d [--problems N] [--maps A,B] [--size S] [--time-limit T] [--abi-problems K]
#include "bench_options.hpp"

#include <grid2d.hpp>
#include <mra/loader/plugin_loader.hpp>
#include <mra/search/search.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

using mra::loader::AbiDomain;
using mra::loader::ConfigTree;
using mra::loader::HostServices;
using mra::loader::Plugin;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchLimits;
using mra::search::SearchResult;
using mra::search::SearchStatus;

namespace {

struct Options {
  int problems = 100;
  int abi_problems = 20;
  int rate_problems = 60;
  std::vector<std::string> maps = {"Expedition", "Octopus"};
  std::string size = "10000";
  double time_limit = 120.0;
  std::string data = MRA_SHARED_DATA_DIR;
};

struct Stats {
  std::vector<double> seconds, expansions, costs;
  std::vector<int> solved_problem;
  int trials = 0;
};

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
long peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

std::string map_path(const Options& o, const std::string& name) {
  return o.data + "/movingai/sc1/" + name + ".map";
}

// A configuration tree from YAML text, as the host builds it from an experiment file.
std::unique_ptr<ConfigTree> tree_of(const std::string& yaml) {
  auto tree = std::make_unique<ConfigTree>("bench_grid2d", "");
  ConfigTree::parse_into(*tree, yaml);
  return tree;
}

std::string domain_yaml(const Options& o, const std::string& name, bool upscaled) {
  return "{map: \"" + map_path(o, name) + "\", resolutions: [1, 7, 21]" +
         (upscaled ? ", size: [" + o.size + ", " + o.size + "]" : std::string()) + "}";
}

std::string random_problems_yaml(int count) {
  return "{kind: random, count: " + std::to_string(count) + ", seed: 1, lattice: coarsest}";
}

// The host services of every plugin instance: no log, no memory budget.
const HostServices& host_services() {
  static const HostServices services;
  return services;
}

struct PaperRow {
  double mra_time, high_time;
};

void section_paper(const Options& o, const Plugin& grid_plugin, const Plugin& rr_plugin,
                   long& peak_after) {
  std::printf(
      "\n== 2D planning, %sx%s upscaled sc1 maps, resolutions [1, 7, 21], w1 = w2 = 3, "
      "round-robin, %d problems per map on the coarsest lattice ==\n",
      o.size.c_str(), o.size.c_str(), o.problems);
  const std::vector<std::pair<std::string, PaperRow>> paper = {{"Map1", {0.61, 5.62}},
                                                               {"Map2", {4.14, 17.73}}};
  for (size_t m = 0; m < o.maps.size(); ++m) {
    const std::string& name = o.maps[m];
    AbiDomain domain(grid_plugin, *tree_of(domain_yaml(o, name, true)), host_services());
    uint32_t count = domain.load_problems(*tree_of(random_problems_yaml(o.problems)));
    const std::unique_ptr<ConfigTree> no_config = tree_of("");
    std::vector<std::string> labels = {"MRA*", "WA-High", "WA-Low", "WA-MR"};
    std::vector<PlannerSpec> specs = {
        PlannerSpec::mra({0, 1, 2}, 3.0, 3.0), PlannerSpec::weighted_a(0, 3.0),
        PlannerSpec::weighted_a(2, 3.0), PlannerSpec::weighted_a_mr({0, 1, 2}, 3.0)};
    std::map<std::string, Stats> stats;
    std::map<std::string, std::map<int, std::pair<double, double>>> by_problem;  // time, exp
    MultiResolutionSearch<AbiDomain> engine(domain);
    size_t max_engine_bytes = 0;
    SearchLimits limits;
    limits.time_limit_seconds = o.time_limit;
    for (uint32_t i = 0; i < count; ++i) {
      auto p = domain.problem(i);
      domain.set_problem(i);
      for (size_t k = 0; k < specs.size(); ++k) {
        std::unique_ptr<mra::loader::AbiScheduler> rr;
        if (k == 0)
          rr = std::make_unique<mra::loader::AbiScheduler>(rr_plugin, *no_config, host_services(),
                                                           i);
        SearchResult r = engine.solve(specs[k], p.start.data(), rr.get(), limits);
        max_engine_bytes = std::max(max_engine_bytes, r.memory_bytes);
        Stats& s = stats[labels[k]];
        ++s.trials;
        if (r.status == SearchStatus::kSolved) {
          s.seconds.push_back(r.seconds);
          s.expansions.push_back(double(r.total_expansions));
          s.costs.push_back(r.cost);
          by_problem[labels[k]][int(i)] = {r.seconds, double(r.total_expansions)};
        }
      }
      std::fprintf(stderr, "\r%s: problem %u/%u", name.c_str(), i + 1, count);
    }
    std::fprintf(stderr, "\n");
    std::string paper_name = m < paper.size() ? paper[m].first : "-";
    std::printf("\n%s (paper's %s)\n", name.c_str(), paper_name.c_str());
    std::printf("%-8s %8s %10s %10s %12s %12s %10s %11s %11s\n", "planner", "success", "mean t[s]",
                "median t", "mean exp", "median exp", "mean cost", "t ratio", "exp ratio");
    for (const std::string& label : labels) {
      const Stats& s = stats[label];
      // Ratios on the problems both this planner and MRA* solved: baseline mean / MRA* mean,
      // the paper's "improvement" (Fig. 4a).
      std::vector<double> bt, be, mt, me;
      for (const auto& [problem, te] : by_problem[label]) {
        auto it = by_problem["MRA*"].find(problem);
        if (it == by_problem["MRA*"].end()) continue;
        bt.push_back(te.first);
        be.push_back(te.second);
        mt.push_back(it->second.first);
        me.push_back(it->second.second);
      }
      std::printf("%-8s %7.1f%% %10.4f %10.4f %12.0f %12.0f %10.2f %10.2fx %10.2fx\n",
                  label.c_str(), 100.0 * double(s.seconds.size()) / double(s.trials),
                  mean(s.seconds), median(s.seconds), mean(s.expansions), median(s.expansions),
                  mean(s.costs), mean(mt) > 0 ? mean(bt) / mean(mt) : 0.0,
                  mean(me) > 0 ? mean(be) / mean(me) : 0.0);
    }
    if (m < paper.size())
      std::printf("paper (%s, i7-3770): MRA* %.2f s, WA-High %.2f s mean: WA-High/MRA* = %.1fx\n",
                  paper_name.c_str(), paper[m].second.mra_time, paper[m].second.high_time,
                  paper[m].second.high_time / paper[m].second.mra_time);
    std::printf("largest engine tables in one trial: %.1f MiB\n",
                double(max_engine_bytes) / (1024.0 * 1024.0));
  }
  peak_after = peak_rss_mib();
}

template <class Domain>
double time_wa_high(const Domain& domain, const std::vector<mra::sdk::Problem>& problems,
                    size_t index, uint64_t& expansions) {
  MultiResolutionSearch<Domain> engine(domain);
  SearchResult r =
      engine.solve(PlannerSpec::weighted_a(0, 3.0), problems[index].start.data(), nullptr);
  expansions = r.total_expansions;
  return r.seconds;
}

void section_abi(const Options& o, const Plugin& grid_plugin) {
  std::printf(
      "\n== ABI overhead: WA-High (w = 3) on the same %sx%s problems, grid2d through the "
      "C ABI vs compiled in ==\n",
      o.size.c_str(), o.size.c_str());
  std::printf("%-14s %10s %12s %12s %8s\n", "map", "problems", "ABI [s]", "native [s]", "ratio");
  for (const std::string& name : o.maps) {
    const std::unique_ptr<ConfigTree> config = tree_of(domain_yaml(o, name, true));
    const std::unique_ptr<ConfigTree> problem_config =
        tree_of(random_problems_yaml(o.abi_problems));
    AbiDomain abi(grid_plugin, *config, host_services());
    mra::grid2d::Grid2D native{mra::sdk::Config(config->view())};
    auto problems = native.load_problems(mra::sdk::Config(problem_config->view()));
    // The same seed draws the same problems in both.
    const uint32_t abi_count = abi.load_problems(*problem_config);
    double abi_total = 0, native_total = 0;
    for (size_t i = 0; i < problems.size() && i < abi_count; ++i) {
      if (abi.problem(uint32_t(i)).start != problems[i].start)
        std::printf("  MISMATCH: problem %zu differs between the ABI and the native domain\n", i);
      abi.set_problem(uint32_t(i));
      native.set_problem(problems[i]);
      uint64_t e1 = 0, e2 = 0;
      // Alternate the order so drift in machine load does not favour one side.
      if (i % 2) {
        abi_total += time_wa_high(abi, problems, i, e1);
        native_total += time_wa_high(native, problems, i, e2);
      } else {
        native_total += time_wa_high(native, problems, i, e2);
        abi_total += time_wa_high(abi, problems, i, e1);
      }
      if (e1 != e2)
        std::printf("  MISMATCH: problem %zu expansions %lu vs %lu\n", i, (unsigned long)e1,
                    (unsigned long)e2);
    }
    std::printf("%-14s %10zu %12.3f %12.3f %7.3fx\n", name.c_str(), problems.size(), abi_total,
                native_total, native_total > 0 ? abi_total / native_total : 0.0);
  }
}

void section_rate(const Options& o, const Plugin& grid_plugin) {
  std::printf(
      "\n== Expansion rate: A* (w = 1) on the unscaled maps, %d longest-bucket .scen "
      "problems each, through the ABI ==\n",
      o.rate_problems);
  std::printf("%-14s %10s %14s %10s %14s\n", "map", "problems", "expansions", "time [s]",
              "expansions/s");
  for (const std::string& name : o.maps) {
    AbiDomain domain(grid_plugin, *tree_of("{map: \"" + map_path(o, name) + "\"}"),
                     host_services());
    uint32_t all = domain.load_problems(
        *tree_of("{kind: scenario, file: \"" + map_path(o, name) + ".scen\"}"));
    uint32_t first = all > uint32_t(o.rate_problems) ? all - uint32_t(o.rate_problems) : 0;
    MultiResolutionSearch<AbiDomain> engine(domain);
    uint64_t expansions = 0;
    double seconds = 0;
    for (uint32_t i = first; i < all; ++i) {
      auto p = domain.problem(i);
      domain.set_problem(i);
      SearchResult r = engine.solve(PlannerSpec::weighted_a(0, 1.0), p.start.data(), nullptr);
      expansions += r.total_expansions;
      seconds += r.seconds;
    }
    std::printf("%-14s %10u %14lu %10.3f %14.0f\n", name.c_str(), all - first,
                (unsigned long)expansions, seconds, seconds > 0 ? double(expansions) / seconds : 0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  mra::bench::parse_options(
      argc, argv, "bench_grid2d",
      "[--problems N] [--maps A,B] [--size S] [--time-limit T] [--abi-problems K] "
      "[--rate-problems R] [--data DIR]",
      [&](const std::string& key, const std::string& value) {
        if (key == "--problems")
          o.problems = std::stoi(value);
        else if (key == "--abi-problems")
          o.abi_problems = std::stoi(value);
        else if (key == "--rate-problems")
          o.rate_problems = std::stoi(value);
        else if (key == "--size")
          o.size = value;
        else if (key == "--time-limit")
          o.time_limit = std::stod(value);
        else if (key == "--data")
          o.data = value;
        else if (key == "--maps") {
          o.maps.clear();
          for (size_t begin = 0; begin <= value.size();) {
            const size_t comma = std::min(value.find(',', begin), value.size());
            if (comma > begin) o.maps.push_back(value.substr(begin, comma - begin));
            begin = comma + 1;
          }
        } else {
          return false;
        }
        return true;
      });
  try {
    Plugin grid_plugin = Plugin::load(MRA_GRID2D_PLUGIN);
    Plugin rr_plugin = Plugin::load(MRA_ROUND_ROBIN_PLUGIN);
    long before = peak_rss_mib();
    {
      const std::unique_ptr<ConfigTree> config = tree_of(domain_yaml(o, o.maps[0], true));
      mra::grid2d::Grid2D map{mra::sdk::Config(config->view())};
      map.load_problems(mra::sdk::Config(tree_of(random_problems_yaml(1))->view()));
      std::printf(
          "== Memory ==\n%s at %sx%s: map %.3f MiB (bitset, upscaling tables, coarse "
          "levels); component labels for problem generation %.3f MiB\n",
          o.maps[0].c_str(), o.size.c_str(), o.size.c_str(),
          double(map.map_memory_bytes()) / (1024.0 * 1024.0),
          double(map.component_memory_bytes()) / (1024.0 * 1024.0));
    }
    long peak = 0;
    section_paper(o, grid_plugin, rr_plugin, peak);
    std::printf("\npeak resident memory of the whole %sx%s run: %ld MiB (before: %ld MiB)\n",
                o.size.c_str(), o.size.c_str(), peak, before);
    section_abi(o, grid_plugin);
    section_rate(o, grid_plugin);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_grid2d: %s\n", e.what());
    return 1;
  }
  return 0;
}
