#include "report/anytime.hpp"

#include "experiment.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace mra::host::report {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr size_t kCurvePoints = 80;

// A planner's solutions on one problem as a step function: (time, cost), times rising.
using Steps = std::vector<std::pair<double, double>>;

Steps steps_of(const TrialRecord& r) {
  Steps s;
  // A solution's time runs from the start of the solve; time_s from the trial's, and it counts
  // set_problem (heuristic tables) for a lattice planner. Both on the trial's clock, so that an
  // anytime planner is not ahead of a one-shot one by the domain's setup alone.
  const double phases = r.setup_seconds + r.search_seconds + r.post_seconds;
  const bool problem_counted =
      r.problem_seconds > 0 && std::abs(r.seconds - (r.problem_seconds + phases)) <= 1e-9;
  const double offset = problem_counted ? r.problem_seconds : 0.0;
  for (const TrialRecord::Solution& x : r.solutions) s.push_back({offset + x.seconds, x.cost});
  // A planner without improving solutions: its one path, at its time.
  if (s.empty() && r.status == TrialStatus::kSolved && r.cost >= 0)
    s.push_back({r.seconds, r.cost});
  return s;
}

// The cost reached by `t` (infinite before the first solution).
double cost_at(const Steps& s, double t) {
  double c = kInf;
  for (const auto& [time, cost] : s)
    if (time <= t) c = std::min(c, cost);
  return c;
}

// Quantile q of `v` (sorted, infinities last) by linear interpolation; infinite when it touches
// an infinite value, NaN for none.
double quantile(const std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double at = q * double(v.size() - 1);
  const size_t lo = size_t(std::floor(at)), hi = size_t(std::ceil(at));
  if (!std::isfinite(v[lo]) || !std::isfinite(v[hi])) return kInf;
  return v[lo] + (at - double(lo)) * (v[hi] - v[lo]);
}

std::string num(double v) {
  if (std::isnan(v)) return "";
  if (!std::isfinite(v)) return "inf";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}
std::string fixed(double v, int precision) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}
std::string md_cell(const std::string& s) { return markdown_text(s); }
std::string file_id(const std::string& name) {
  std::string id;
  for (char c : name) id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return id.empty() ? "experiment" : id;
}

struct Curve {
  std::string planner;
  std::vector<double> median, q25, q75;
};

// An SVG picture of the curves: log time against relative cost, a band per planner.
std::string svg(const std::string& title, const std::vector<double>& times,
                const std::vector<Curve>& curves) {
  const double w = 760, h = 460, left = 70, right = 190, top = 40, bottom = 50;
  const double pw = w - left - right, ph = h - top - bottom;
  double y_max = 1.0;
  for (const Curve& c : curves)
    for (double v : c.q75)
      if (std::isfinite(v)) y_max = std::max(y_max, v);
  y_max = std::min(y_max, 3.0);
  if (y_max <= 1.0) y_max = 1.05;
  const double lx0 = std::log10(times.front()), lx1 = std::log10(times.back());
  auto x = [&](double t) { return left + pw * (std::log10(t) - lx0) / std::max(lx1 - lx0, 1e-9); };
  auto y = [&](double v) { return top + ph * (1.0 - (std::min(v, y_max) - 1.0) / (y_max - 1.0)); };
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                  "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  std::ostringstream s;
  s << std::fixed << std::setprecision(1);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"22\" font-size=\"14\">" << xml_text(title) << "</text>\n"
    << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int e = int(std::ceil(lx0)); e <= int(std::floor(lx1)); ++e) {
    const double t = std::pow(10.0, e);
    s << "<line x1=\"" << x(t) << "\" y1=\"" << top << "\" x2=\"" << x(t) << "\" y2=\"" << top + ph
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << x(t) << "\" y=\"" << top + ph + 16
      << "\" text-anchor=\"middle\">1e" << e << "</text>\n";
  }
  for (int k = 0; k <= 4; ++k) {
    const double v = 1.0 + (y_max - 1.0) * k / 4.0;
    s << "<line x1=\"" << left << "\" y1=\"" << y(v) << "\" x2=\"" << left + pw << "\" y2=\""
      << y(v) << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 6 << "\" y=\"" << y(v) + 4
      << "\" text-anchor=\"end\">" << std::setprecision(3) << v << std::setprecision(1)
      << "</text>\n";
  }
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << h - 12
    << "\" text-anchor=\"middle\">time [s] (log)</text>\n"
    << "<text x=\"16\" y=\"" << top + ph / 2 << "\" transform=\"rotate(-90 16 " << top + ph / 2
    << ")\" text-anchor=\"middle\">cost / reference</text>\n";
  for (size_t c = 0; c < curves.size(); ++c) {
    const char* color = kColors[c % 8];
    const Curve& cv = curves[c];
    // Contiguous runs where the band is finite: a polygon each, then the median as a line.
    size_t i = 0;
    while (i < times.size()) {
      if (!std::isfinite(cv.q75[i]) || !std::isfinite(cv.q25[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < times.size() && std::isfinite(cv.q75[j]) && std::isfinite(cv.q25[j])) ++j;
      s << "<polygon fill=\"" << color << "\" fill-opacity=\"0.18\" stroke=\"none\" points=\"";
      for (size_t k = i; k < j; ++k) s << x(times[k]) << "," << y(cv.q75[k]) << " ";
      for (size_t k = j; k-- > i;) s << x(times[k]) << "," << y(cv.q25[k]) << " ";
      s << "\"/>\n";
      i = j;
    }
    i = 0;
    while (i < times.size()) {
      if (!std::isfinite(cv.median[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      s << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"2\" points=\"";
      for (; j < times.size() && std::isfinite(cv.median[j]); ++j)
        s << x(times[j]) << "," << y(cv.median[j]) << " ";
      s << "\"/>\n";
      i = j;
    }
    const double ly = top + 14 + 18 * double(c);
    s << "<line x1=\"" << left + pw + 12 << "\" y1=\"" << ly << "\" x2=\"" << left + pw + 32
      << "\" y2=\"" << ly << "\" stroke=\"" << color << "\" stroke-width=\"3\"/>\n<text x=\""
      << left + pw + 38 << "\" y=\"" << ly + 4 << "\">";
    s << xml_text(cv.planner);
    s << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace

AnytimeReport::AnytimeReport(const fs::path& report_dir) : dir_(report_dir) {
  curves_.open(dir_ / "anytime.csv");
  table_.open(dir_ / "anytime_table.csv");
  if (!curves_ || !table_)
    throw InputError((dir_ / "anytime.csv").string() + ": cannot write the anytime tables");
  curves_ << "experiment,planner,time_s,problems,median_relative_cost,q25_relative_cost,"
             "q75_relative_cost\n";
  table_ << "experiment,planner,problems,reference";
  for (double t : kAnytimeTimes)
    table_ << ",median_relative_cost_at_" << num(t) << "s,solved_at_" << num(t) << "s";
  table_ << ",median_time_to_1pct_s,reached_1pct\n";
}

std::string AnytimeReport::add(const std::string& experiment,
                               const std::vector<TrialRecord>& records) {
  bool anytime = false;
  for (const TrialRecord& r : records) anytime |= !r.solutions.empty();
  if (!anytime) return "";

  // The reference per problem: the optimum where known (A*'s cost, or a solution proven optimal),
  // else the best cost any planner reached.
  std::map<uint32_t, double> optimum, best;
  for (const TrialRecord& r : records) {
    for (const auto& [t, c] : steps_of(r)) {
      (void)t;
      auto [it, fresh] = best.emplace(r.problem, c);
      if (!fresh) it->second = std::min(it->second, c);
    }
    const bool exact = (r.algorithm == "astar" && r.status == TrialStatus::kSolved && r.cost >= 0);
    if (exact || r.proven_optimal()) {
      const double c = exact ? r.cost : r.solutions.back().cost;
      auto [it, fresh] = optimum.emplace(r.problem, c);
      if (!fresh) it->second = std::min(it->second, c);
    }
  }
  std::map<uint32_t, double> reference = best;
  for (const auto& [p, c] : optimum) reference[p] = c;
  const bool all_optimal = optimum.size() == best.size();

  // Planners in order of first appearance; per planner its step function on every problem it
  // ran (a problem with no reference, unsolved by everyone, is left out).
  std::vector<std::string> order;
  std::map<std::string, std::map<uint32_t, Steps>> steps;
  double t_lo = kInf, t_hi = 0;
  for (const TrialRecord& r : records) {
    if (!steps.count(r.planner)) order.push_back(r.planner);
    if (!reference.count(r.problem)) {
      steps[r.planner];
      continue;
    }
    Steps s = steps_of(r);
    for (const auto& [t, c] : s) {
      (void)c;
      t_lo = std::min(t_lo, t);
      t_hi = std::max(t_hi, t);
    }
    t_hi = std::max(t_hi, r.seconds);
    steps[r.planner][r.problem] = std::move(s);
  }
  if (!std::isfinite(t_lo)) return "";
  t_lo = std::max(t_lo * 0.8, 1e-6);
  t_hi = std::max(t_hi * 1.25, t_lo * 10);
  std::vector<double> times;
  for (size_t i = 0; i < kCurvePoints; ++i)
    times.push_back(t_lo * std::pow(t_hi / t_lo, double(i) / double(kCurvePoints - 1)));

  auto relative = [&](const std::map<uint32_t, Steps>& by_problem, double t) {
    std::vector<double> v;
    for (const auto& [p, s] : by_problem) v.push_back(cost_at(s, t) / reference.at(p));
    std::sort(v.begin(), v.end());
    return v;
  };
  std::vector<Curve> curves;
  std::ostringstream md;
  md << "Anytime: cost over the reference against time, median over the problems each planner "
        "ran (a problem counts as unsolved until its first solution), reference the "
     << (all_optimal ? "optimum (A*'s cost or a solution proven optimal)"
                     : "optimum where known (A*'s cost or a solution proven optimal), else the "
                       "best cost any planner reached")
     << "; curves with their interquartile band in `anytime_" << file_id(experiment)
     << ".svg` (`anytime.csv`). A cell is the median relative cost reached by that time and, in "
        "brackets, the problems solved by then.\n\n| planner |";
  for (double t : kAnytimeTimes) md << " " << num(t) << " s |";
  md << " time to within 1% (median) | reached 1% |\n|---|";
  for (size_t i = 0; i < kAnytimeTimes.size(); ++i) md << "---|";
  md << "---|---|\n";
  for (const std::string& planner : order) {
    const auto& by_problem = steps[planner];
    if (by_problem.empty()) continue;
    Curve c;
    c.planner = planner;
    for (double t : times) {
      const std::vector<double> v = relative(by_problem, t);
      c.median.push_back(quantile(v, 0.5));
      c.q25.push_back(quantile(v, 0.25));
      c.q75.push_back(quantile(v, 0.75));
      curves_ << csv_field(experiment) << "," << csv_field(planner) << "," << num(t) << ","
              << v.size() << "," << num(c.median.back()) << "," << num(c.q25.back()) << ","
              << num(c.q75.back()) << "\n";
    }
    curves.push_back(c);
    table_ << csv_field(experiment) << "," << csv_field(planner) << "," << by_problem.size() << ","
           << (all_optimal ? "optimum" : "best_known");
    md << "| " << md_cell(planner) << " |";
    for (double t : kAnytimeTimes) {
      const std::vector<double> v = relative(by_problem, t);
      const size_t solved =
          size_t(std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
      const double m = quantile(v, 0.5);
      table_ << "," << num(m) << "," << solved;
      md << " " << fixed(m, 4) << " (" << solved << "/" << v.size() << ") |";
    }
    // Time to within 1% of the reference, per problem (infinite when never).
    std::vector<double> reach;
    for (const auto& [p, s] : by_problem) {
      double first = kInf;
      for (const auto& [t, cost] : s)
        if (cost <= kNearOptimal * reference.at(p)) {
          first = std::min(first, t);
        }
      reach.push_back(first);
    }
    std::sort(reach.begin(), reach.end());
    const size_t reached = size_t(
        std::count_if(reach.begin(), reach.end(), [](double x) { return std::isfinite(x); }));
    const double median_reach = quantile(reach, 0.5);
    table_ << "," << num(median_reach) << "," << reached << "\n";
    md << " " << (std::isfinite(median_reach) ? format_seconds(median_reach) : std::string("-"))
       << " | " << reached << "/" << reach.size() << " |\n";
  }
  md << "\n";
  std::ofstream picture(dir_ / ("anytime_" + file_id(experiment) + ".svg"));
  picture << svg("Anytime: " + file_id(experiment), times, curves);
  if (!picture)
    throw InputError((dir_ / ("anytime_" + file_id(experiment) + ".svg")).string() +
                     ": cannot write");
  return md.str();
}

}  // namespace mra::host::report
