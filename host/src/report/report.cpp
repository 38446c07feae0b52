#include "report/report.hpp"

#include "experiment.hpp"
#include "report/anytime.hpp"
#include "report/planner_table.hpp"
#include "report/stats.hpp"
#include "results.hpp"
#include "text.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <type_traits>

extern char** environ;

namespace fs = std::filesystem;

namespace mra::host::report {
namespace {

constexpr size_t kPicturesPerGroup = 6;

struct PlannerInfo {
  std::string label, algorithm;
  std::optional<double> w1, w2, weight;
};

// One output folder of `mra run`: one experiment.
struct Group {
  std::string dir, name;
  std::vector<TrialRecord> records;
  std::vector<PlannerInfo> planners;  // in order of first appearance
  std::string reference;
  std::string domain, map;           // from the experiment file, when known
  std::optional<double> time_limit;  // idem
  std::optional<uint64_t> size;      // longest side of the finest grid, when known
  // From the campaign's manifest and experiment file, when the folder has them (for the OMPL
  // log): the experiment's seed, the workers' memory limit, the experiment file's text, the
  // machine that ran the trials and when the campaign started.
  std::optional<uint64_t> seed;
  std::optional<uint64_t> memory_limit;  // bytes; 0: none
  std::string experiment_text;
  std::string hostname, machine;
  std::optional<std::time_t> started;
  std::vector<std::string> planner_order;  // the experiment's planners, in its order
};

struct Improvement {
  std::string planner;
  size_t common = 0;
  double time = 0, expansions = 0, cost = 0;  // baseline mean / reference mean
};

std::string fmt(double v, int precision) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

// Seconds with at least 4 decimals and 3 significant digits (up to 8 decimals): a 50 us search
// must not print as 0.0000.
std::string secs(double v) {
  if (!std::isfinite(v)) return "";
  int decimals = 4;
  if (v > 0) decimals = std::clamp(2 - int(std::floor(std::log10(v))), 4, 8);
  return fmt(v, decimals);
}

std::string full(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

std::string csv(const std::string& s) { return csv_field(s); }

std::string md(const std::string& s) { return markdown_text(s); }

// The number after "KEY=" or "KEY:" (spaces allowed around the sign) in `text`, as in a label
// "MRA* w1=1.5". Scanned by hand: GCC 12 warns inside <regex> under the sanitizers.
std::optional<double> number_in(const std::string& text, const std::string& key) {
  for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    size_t i = at + key.size();
    while (i < text.size() && text[i] == ' ') ++i;
    if (i >= text.size() || (text[i] != '=' && text[i] != ':')) continue;
    ++i;
    while (i < text.size() && text[i] == ' ') ++i;
    const size_t begin = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    if (i == begin) continue;
    if (i + 1 < text.size() && text[i] == '.' &&
        std::isdigit(static_cast<unsigned char>(text[i + 1]))) {
      ++i;
      while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    }
    return std::stod(text.substr(begin, i - begin));
  }
  return std::nullopt;
}

// The larger side of a "WxH" in `text` (3 to 6 digits each), as in a folder "city-1000x1000".
std::optional<uint64_t> side_in(const std::string& text) {
  auto digits = [&](size_t from, bool forward) {
    size_t n = 0;
    while (forward
               ? from + n < text.size() && std::isdigit(static_cast<unsigned char>(text[from + n]))
               : from >= n + 1 && std::isdigit(static_cast<unsigned char>(text[from - n - 1])))
      ++n;
    return n;
  };
  for (size_t x = text.find('x'); x != std::string::npos; x = text.find('x', x + 1)) {
    const size_t left = digits(x, false), right = digits(x + 1, true);
    if (left < 3 || left > 6 || right < 3 || right > 6) continue;
    return std::max(std::stoull(text.substr(x - left, left)),
                    std::stoull(text.substr(x + 1, right)));
  }
  return std::nullopt;
}

// A manifest's campaign field ("7", "~", YAML text) as a number, when it is one.
std::optional<double> field_number(const nlohmann::ordered_json& campaign, const std::string& key) {
  const auto it = campaign.find(key);
  if (it == campaign.end() || !it->is_string()) return std::nullopt;
  try {
    const YAML::Node value = YAML::Load(it->get<std::string>());
    if (value.IsScalar()) return value.as<double>();
  } catch (const YAML::Exception&) {
  }
  return std::nullopt;
}

// The manifest, read as the JSON it is (a YAML reader refuses keys of 1,024 characters and more,
// as a long planner label makes); nullopt when the folder has none.
std::optional<nlohmann::ordered_json> manifest_json(const fs::path& m) {
  std::error_code ec;
  if (!fs::is_regular_file(m, ec)) return std::nullopt;
  std::ifstream in(m, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::ordered_json n;
  try {
    n = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& ex) {
    throw InputError(m.string() + ": cannot read the manifest: not JSON (at byte " +
                     std::to_string(ex.byte) + ")");
  }
  if (!n.is_object()) throw InputError(m.string() + ": cannot read the manifest: not an object");
  return n;
}

// What the campaign's manifest (runner.cpp write_manifest) says of the run: the planners' order
// (records are in completion order, which --jobs changes), seed, limits and machine.
void read_manifest(Group& g, const fs::path& dir) {
  const fs::path m = dir / "manifest.json";
  const std::optional<nlohmann::ordered_json> read = manifest_json(m);
  if (!read) return;
  const nlohmann::ordered_json& n = *read;
  struct stat st {};
  if (::stat(m.c_str(), &st) == 0) g.started = st.st_mtime;
  if (const auto campaign = n.find("campaign"); campaign != n.end() && campaign->is_object()) {
    for (const auto& item : campaign->items())
      if (item.key().rfind("planner ", 0) == 0) g.planner_order.push_back(item.key().substr(8));
    if (auto seed = field_number(*campaign, "seed"); seed && *seed >= 0) g.seed = uint64_t(*seed);
    if (auto limit = field_number(*campaign, "time_limit"); limit && *limit > 0)
      g.time_limit = *limit;
  }
  if (const auto limit = n.find("memory_limit_bytes");
      limit != n.end() && limit->is_number_unsigned())
    g.memory_limit = limit->get<uint64_t>();
  if (const auto machine = n.find("machine"); machine != n.end() && machine->is_object()) {
    auto text = [&](const char* key) -> std::string {
      const auto it = machine->find(key);
      if (it == machine->end()) return "";
      if (it->is_string()) return it->get<std::string>();
      return it->is_number() ? it->dump() : "";
    };
    g.hostname = text("hostname");
    for (const char* key : {"cpu", "cores", "os", "memory_bytes"})
      if (!text(key).empty()) g.machine += std::string(key) + ": " + text(key) + "\n";
  }
}

// The experiment file of a folder: named by the campaign manifest, or copied beside the records.
std::optional<fs::path> experiment_file(const fs::path& dir) {
  const fs::path m = dir / "manifest.json";
  if (const std::optional<nlohmann::ordered_json> n = manifest_json(m))
    for (const char* key : {"experiment_file", "experiment"}) {
      const auto it = n->find(key);
      if (it == n->end() || !it->is_string()) continue;
      fs::path p = it->get<std::string>();
      if (p.is_relative()) p = dir / p;
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return p;
    }
  const fs::path yaml = dir / "manifest.yaml";  // an older host's
  std::error_code ec;
  if (fs::is_regular_file(yaml, ec)) {
    try {
      const YAML::Node n = YAML::LoadFile(yaml.string());
      for (const char* key : {"experiment_file", "experiment"}) {
        if (!n[key] || !n[key].IsScalar()) continue;
        fs::path p = n[key].as<std::string>();
        if (p.is_relative()) p = dir / p;
        if (fs::is_regular_file(p, ec)) return p;
      }
    } catch (const YAML::Exception&) {
    }
  }
  if (fs::is_regular_file(dir / "experiment.yaml", ec)) return dir / "experiment.yaml";
  return std::nullopt;
}

// A scalar of the experiment file as T; an edited or unrelated file names the file, line and key.
template <class T>
T value_of(const YAML::Node& node, const fs::path& file, const std::string& key) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    const YAML::Mark mark = node.Mark();
    const std::string where =
        mark.is_null() ? file.string()
                       : SourceLocation{file.string(), mark.line + 1, mark.column + 1}.where();
    throw InputError(where + ": key '" + key + "': " +
                     (std::is_same_v<T, std::string> ? "expected a string"
                      : std::is_same_v<T, double>    ? "expected a number"
                                                     : "expected a non-negative integer") +
                     " (the experiment file the campaign's manifest names)");
  }
}

// The weights a planner mapping (or a record's settings) gives, where `info` has none yet. From
// the experiment file (`file` given) a weight that is no number is an error naming the key; in a
// record's settings it is skipped.
void take_weights(PlannerInfo& info, const YAML::Node& keys, const fs::path* file = nullptr) {
  auto number = [&](const char* key) -> std::optional<double> {
    if (!keys[key] || !keys[key].IsScalar()) return std::nullopt;
    if (file) return value_of<double>(keys[key], *file, std::string("planners[].") + key);
    try {
      return keys[key].as<double>();
    } catch (const YAML::Exception&) {
      return std::nullopt;
    }
  };
  if (!info.w1) info.w1 = number("w1");
  if (!info.w2) info.w2 = number("w2");
  if (!info.weight) info.weight = number("weight");
}

void read_experiment(Group& g, const fs::path& file) {
  YAML::Node e;
  try {
    e = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& ex) {
    throw InputError(SourceLocation{file.string(), ex.mark.line + 1, ex.mark.column + 1}.where() +
                     ": cannot read the experiment: " + ex.msg);
  }
  {
    std::ifstream in(file);
    g.experiment_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (e["name"] && e["name"].IsScalar()) g.name = value_of<std::string>(e["name"], file, "name");
  // The documented defaults (docs/experiment-yaml.md) stand where the file sets none.
  g.time_limit = e["time_limit"] && e["time_limit"].IsScalar()
                     ? value_of<double>(e["time_limit"], file, "time_limit")
                     : g.time_limit.value_or(120.0);
  if (!g.seed)
    g.seed = e["seed"] && e["seed"].IsScalar() ? value_of<uint64_t>(e["seed"], file, "seed") : 1;
  if (e["reference"] && e["reference"].IsScalar())
    g.reference = value_of<std::string>(e["reference"], file, "reference");
  if (const YAML::Node d = e["domain"]; d && d.IsMap()) {
    if (d["plugin"] && d["plugin"].IsScalar())
      g.domain = value_of<std::string>(d["plugin"], file, "domain.plugin");
    if (const YAML::Node c = d["config"]; c && c.IsMap()) {
      if (c["map"] && c["map"].IsScalar())
        g.map = fs::path(value_of<std::string>(c["map"], file, "domain.config.map")).filename();
      if (c["size"] && c["size"].IsSequence() && c["size"].size() >= 1) {
        uint64_t side = 0;
        for (const auto& s : c["size"])
          side = std::max(side, value_of<uint64_t>(s, file, "domain.config.size"));
        g.size = side;
      }
    }
  }
  if (const YAML::Node planners = e["planners"]; planners && planners.IsSequence())
    for (const auto& p : planners) {
      if (!p.IsMap() || !p["label"]) continue;
      const std::string label = value_of<std::string>(p["label"], file, "planners[].label");
      for (PlannerInfo& info : g.planners) {
        if (info.label != label) continue;
        take_weights(info, p, &file);
        if (info.algorithm == "mra") {  // the documented defaults
          if (!info.w1) info.w1 = 3.0;
          if (!info.w2) info.w2 = 3.0;
        }
      }
    }
}

Group load_group(const std::string& dir) {
  Group g;
  g.dir = dir;
  const fs::path path(dir);
  std::error_code ec;
  if (!fs::is_directory(path, ec))
    throw InputError(dir + ": not a directory" + (ec ? " (" + ec.message() + ")" : ""));
  g.name = fs::absolute(path).lexically_normal().filename().string();
  if (g.name.empty()) g.name = fs::absolute(path).lexically_normal().parent_path().filename();
  const fs::path trials = path / "trials.jsonl";
  const fs::file_status st = fs::status(trials, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw InputError(trials.string() + ": cannot read the trial records: " + ec.message());
  if (!fs::exists(st)) throw InputError(dir + ": no trial records (no trials.jsonl)");
  if (!fs::is_regular_file(st))
    throw InputError(trials.string() + ": cannot read the trial records: not a regular file");
  g.records = TrialLog::read(trials.string(), nullptr);
  if (g.records.empty()) throw InputError(trials.string() + ": no trial records");

  // One experiment per folder: one problem with two different start/goal pairs means records of
  // two experiments were put together. A (planner, problem) recorded twice is a trial run again
  // (--resume --retry-failed): its last record wins, as in the summary and in `mra merge`.
  std::map<std::pair<std::string, uint32_t>, size_t> seen;
  std::map<uint32_t, std::pair<std::string, std::string>> endpoints;
  std::map<std::string, size_t> planner_index;  // label -> g.planners: linear in the records
  for (size_t k = 0; k < g.planners.size(); ++k) planner_index.emplace(g.planners[k].label, k);
  std::vector<TrialRecord> last;
  for (size_t i = 0; i < g.records.size(); ++i) {
    const TrialRecord& r = g.records[i];
    const auto [at, first] = seen.emplace(std::make_pair(r.planner, r.problem), last.size());
    if (first)
      last.push_back(r);
    else
      last[at->second] = r;
    auto [it, fresh] = endpoints.emplace(r.problem, std::make_pair(r.start, r.goal));
    if (!fresh && it->second != std::make_pair(r.start, r.goal))
      throw InputError(trials.string() + ":" + std::to_string(i + 1) +
                       ": records of two different experiments: problem " +
                       std::to_string(r.problem) + " has two different start/goal pairs");
    if (planner_index.emplace(r.planner, g.planners.size()).second) {
      PlannerInfo info;
      info.label = r.planner;
      info.algorithm = r.algorithm;
      g.planners.push_back(info);
    }
  }
  g.records = std::move(last);
  // w1/w2: the records' settings (or their w1/w2 fields) first, then the experiment's planner
  // entries, then, for records older than settings, the label. A planner's settings are the
  // same in each of its records: the first is read.
  std::map<std::string, const TrialRecord*> last_of;
  for (const TrialRecord& r : g.records) {
    PlannerInfo& p = g.planners[planner_index.at(r.planner)];
    if (r.w1) p.w1 = r.w1;
    if (r.w2) p.w2 = r.w2;
    if (!r.settings_json.empty()) last_of.emplace(r.planner, &r);
  }
  for (const auto& [label, r] : last_of)
    take_weights(g.planners[planner_index.at(label)], YAML::Load(r->settings_json));
  read_manifest(g, path);
  if (auto file = experiment_file(path)) read_experiment(g, *file);
  // The experiment's order, whatever order the trials ended in; planners it does not name
  // (records merged from elsewhere) follow in order of first appearance.
  if (!g.planner_order.empty()) {
    auto rank = [&](const PlannerInfo& p) {
      return size_t(std::find(g.planner_order.begin(), g.planner_order.end(), p.label) -
                    g.planner_order.begin());
    };
    std::stable_sort(g.planners.begin(), g.planners.end(),
                     [&](const PlannerInfo& a, const PlannerInfo& b) { return rank(a) < rank(b); });
  }
  for (PlannerInfo& p : g.planners) {
    if (!p.w1) p.w1 = number_in(p.label, "w1");
    if (!p.w2) p.w2 = number_in(p.label, "w2");
  }
  if (!g.size)
    if (auto side = side_in(g.name)) g.size = *side;
  if (!g.reference.empty()) {
    bool present = false;
    for (const PlannerInfo& p : g.planners) present |= p.label == g.reference;
    if (!present) g.reference.clear();
  }
  if (g.reference.empty())
    for (const PlannerInfo& p : g.planners)
      if (p.algorithm == "mra") {
        g.reference = p.label;
        break;
      }
  if (g.reference.empty()) g.reference = g.planners.front().label;
  return g;
}

using ByProblem = std::map<uint32_t, const TrialRecord*>;

std::map<std::string, ByProblem> index(const Group& g) {
  std::map<std::string, ByProblem> by;
  for (const TrialRecord& r : g.records) by[r.planner][r.problem] = &r;
  return by;
}

std::vector<PlannerRow> table(const Group& g) {
  std::vector<std::string> order;
  for (const PlannerInfo& p : g.planners) order.push_back(p.label);
  return planner_rows(g.records, order, g.reference);
}

// The paper's Fig. 5: each baseline's mean over the reference's, on the problems every planner
// of the experiment solved.
std::vector<Improvement> improvements(const Group& g) {
  auto by = index(g);
  std::set<uint32_t> all;
  for (const auto& [problem, r] : by[g.reference]) all.insert(problem);
  for (const PlannerInfo& p : g.planners)
    for (auto it = all.begin(); it != all.end();) {
      auto f = by[p.label].find(*it);
      it = f == by[p.label].end() || f->second->status != TrialStatus::kSolved ? all.erase(it)
                                                                               : std::next(it);
    }
  std::vector<Improvement> out;
  for (const PlannerInfo& p : g.planners) {
    if (p.label == g.reference) continue;
    std::vector<double> bt, be, bc, rt, re, rc;
    for (uint32_t problem : all) {
      const TrialRecord* b = by[p.label][problem];
      const TrialRecord* r = by[g.reference][problem];
      bt.push_back(b->seconds);
      be.push_back(double(b->total_expansions));
      bc.push_back(b->cost);
      rt.push_back(r->seconds);
      re.push_back(double(r->total_expansions));
      rc.push_back(r->cost);
    }
    auto over = [](const std::vector<double>& a, const std::vector<double>& b) {
      const double mb = mean(b);
      return mb > 0 ? mean(a) / mb : std::numeric_limits<double>::quiet_NaN();
    };
    out.push_back({p.label, all.size(), over(bt, rt), over(be, re), over(bc, rc)});
  }
  return out;
}

std::ofstream open_out(const fs::path& p) {
  std::ofstream out(p, std::ios::trunc);
  if (!out) throw InputError(p.string() + ": cannot write: " + std::strerror(errno));
  return out;
}

// Every write is checked: a full disk (or /dev/full) is an error naming the file, not exit 0.
void close_out(std::ofstream& out, const fs::path& p) {
  out.flush();
  const bool written = static_cast<bool>(out);
  const int err = errno;
  out.close();
  if (!written || !out)
    throw InputError(p.string() + ": cannot write: " + std::strerror(written ? errno : err));
}

std::string experiment_id(const Group& g) {
  std::string id;
  for (char c : g.name) id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return id.empty() ? "experiment" : id;
}

// The statuses the OMPL log's `status` enum lists, its values their positions. kStopped is
// never recorded.
constexpr TrialStatus kLogStatuses[] = {TrialStatus::kSolved,     TrialStatus::kTimeout,
                                        TrialStatus::kNoPath,     TrialStatus::kExpansionLimit,
                                        TrialStatus::kCrashed,    TrialStatus::kError,
                                        TrialStatus::kOutOfMemory};

// `text` with newlines as spaces: one line of the log.
std::string one_line(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\n' || c == '\r' ? ' ' : c;
  return out;
}

// A planner's settings as "key = value" lines: the records' settings (every setting, defaults
// included), else the weights the report found.
std::vector<std::string> planner_properties(const PlannerInfo& p, const ByProblem& runs) {
  std::vector<std::string> lines = {"algorithm = " +
                                    (p.algorithm.empty() ? std::string("unknown") : p.algorithm)};
  const TrialRecord* with_settings = nullptr;
  for (const auto& [problem, r] : runs)
    if (!r->settings_json.empty()) {
      with_settings = r;
      break;
    }
  if (with_settings && !with_settings->planner_plugin.empty())
    lines.push_back("plugin = " + one_line(with_settings->planner_plugin) + " " +
                    one_line(with_settings->planner_version));
  if (with_settings) {
    const YAML::Node settings = YAML::Load(with_settings->settings_json);
    if (settings.IsMap())
      for (const auto& item : settings) {
        std::string value;
        if (item.second.IsScalar()) {
          value = item.second.Scalar();
        } else {
          YAML::Emitter flow;
          flow << YAML::Flow << item.second;
          value = flow.c_str();
        }
        lines.push_back(one_line(item.first.as<std::string>()) + " = " + one_line(value));
      }
    return lines;
  }
  if (p.w1) lines.push_back("w1 = " + full(*p.w1));
  if (p.w2) lines.push_back("w2 = " + full(*p.w2));
  if (p.weight) lines.push_back("weight = " + full(*p.weight));
  return lines;
}

// A multi-line block of the log: no line of `text` may close it early.
std::string log_block(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    out += (line.rfind("|>>>", 0) == 0 ? " " : "") + line + "\n";
  return out;
}

// OMPL's benchmark log (doc/markdown/benchmark.md, "The benchmark logfile format"), as
// ompl_benchmark_statistics.py reads it into the database Planner Arena opens: one experiment,
// each planner's runs one per problem. It names no path of this machine: the setup block is
// the experiment file's text.
void write_ompl_log(const Group& g, const fs::path& file) {
  std::ofstream out = open_out(file);
  double total = 0, longest = 0;
  for (const TrialRecord& r : g.records) {
    total += r.seconds;
    longest = std::max(longest, r.seconds);
  }
  // The campaign's start (its manifest), else the records' last write.
  std::time_t when = std::time(nullptr);
  struct stat st {};
  if (g.started)
    when = *g.started;
  else if (::stat((fs::path(g.dir) / "trials.jsonl").c_str(), &st) == 0)
    when = st.st_mtime;
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&when));
  auto by = index(g);
  size_t runs = 0;
  for (const auto& [label, problems] : by) runs = std::max(runs, problems.size());
  auto word = [](const std::string& text) {
    std::string w;
    for (char c : text) w += std::isspace(static_cast<unsigned char>(c)) ? '_' : c;
    return w.empty() ? std::string("unknown") : w;
  };
  out << std::setprecision(10);
  out << "mra version " << MRA_REPORT_VERSION << "\n";
  out << "Experiment " << word(g.name) << "\n";
  out << "Running on " << word(g.hostname) << "\n";
  out << "Starting at " << date << "\n";
  out << "<<<|\n";
  if (!g.experiment_text.empty())
    out << log_block(g.experiment_text);
  else
    out << "domain: " << printable(g.domain.empty() ? "unknown" : g.domain) << "\n"
        << "map: " << printable(g.map.empty() ? "unknown" : g.map) << "\n";
  out << "|>>>\n";
  if (!g.machine.empty()) out << "<<<|\n" << log_block(g.machine) << "|>>>\n";
  out << g.seed.value_or(0) << " is the random seed\n";
  out << g.time_limit.value_or(std::ceil(longest)) << " seconds per run\n";
  out << double(g.memory_limit.value_or(0)) / (1024.0 * 1024.0) << " MB per run\n";
  out << runs << " runs per planner\n";
  out << total << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (TrialStatus status : kLogStatuses) out << "|" << to_string(status);
  out << "\n";
  out << g.planners.size() << " planners\n";
  for (const PlannerInfo& p : g.planners) {
    out << one_line(p.label) << "\n";
    const std::vector<std::string> properties = planner_properties(p, by[p.label]);
    out << properties.size() << " common properties\n";
    for (const std::string& line : properties) out << line << "\n";
    out << "11 properties for each run\n"
        << "problem INTEGER\n"
        << "time REAL\n"
        << "solved BOOLEAN\n"
        << "status ENUM\n"
        << "seed INTEGER\n"
        << "solution length REAL\n"
        << "simplified solution length REAL\n"
        << "simplification time REAL\n"
        << "expansions INTEGER\n"
        << "generated INTEGER\n"
        << "memory REAL\n";
    out << by[p.label].size() << " runs\n";
    for (const auto& [problem, r] : by[p.label]) {
      const bool solved = r->status == TrialStatus::kSolved;
      const size_t status =
          size_t(std::find(std::begin(kLogStatuses), std::end(kLogStatuses), r->status) -
                 std::begin(kLogStatuses));
      // The seed as SQLite's INTEGER holds it: signed 64 bits (two's complement), exactly.
      out << problem << "; " << r->seconds << "; " << (solved ? 1 : 0) << "; " << status << "; "
          << int64_t(r->seed) << "; ";
      if (solved) out << r->cost;
      out << "; ";
      if (solved && r->processed_cost >= 0) out << r->processed_cost;
      out << "; ";
      if (solved && r->processed_cost >= 0) out << r->processed_seconds;
      out << "; " << r->total_expansions << "; " << r->generated << "; "
          << double(r->memory_bytes) / (1024.0 * 1024.0) << "; \n";
    }
    out << ".\n";
  }
  close_out(out, file);
}

std::string script_path() {
  if (const char* env = std::getenv("MRA_REPORT_PLOTS"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path().parent_path() / "share/mra/scripts/report_plots.py";
    if (fs::is_regular_file(beside)) return beside.string();
  }
  return MRA_REPORT_SOURCE_SCRIPT;
}

// Runs `python SCRIPT --quiet-missing ARGS... DIR`; the exit status, 127 when `python` cannot be
// started.
constexpr int kTimedOut = -1;

// $MRA_REPORT_PLOT_SECONDS, else 300: the plotting step's limit.
double plot_seconds() {
  if (const char* env = std::getenv("MRA_REPORT_PLOT_SECONDS"); env && *env) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && *end == '\0' && v > 0 && std::isfinite(v)) return v;
    throw InputError("MRA_REPORT_PLOT_SECONDS: expected a positive number of seconds, got '" +
                     printable(env) + "'");
  }
  return 300.0;
}

int run_python(const std::string& python, const std::string& script,
               const std::vector<std::string>& args, const fs::path& dir, double seconds) {
  std::vector<std::string> argv_s = {python, script, "--quiet-missing"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  argv_s.push_back(dir.string());
  std::vector<char*> argv;
  for (std::string& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return 127;
  // A plotting step that never ends (a hung font cache, a huge campaign) must not hold the
  // report: killed after its limit.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) return 127;
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return kTimedOut;
    }
    ::usleep(20000);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Runs the plotting script; returns "" or the one line saying why there are no plots. The
// python3 first on PATH may be a private one (pyenv) without Debian's matplotlib, so the
// system's is tried after it; $MRA_PYTHON overrides both.
std::string make_plots(const fs::path& output, const std::vector<std::string>& args) {
  const std::string script = script_path();
  if (!fs::is_regular_file(script))
    return "plots skipped: the plotting script is missing: " + script;
  std::vector<std::string> pythons = {"python3", "/usr/bin/python3"};
  if (const char* env = std::getenv("MRA_PYTHON"); env && *env) pythons = {env};
  bool found = false;
  const double seconds = plot_seconds();
  for (const std::string& python : pythons) {
    const int status = run_python(python, script, args, output, seconds);
    if (status == 0) return "";
    if (status == kTimedOut) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g", seconds);
      return "plots failed: " + script + " did not finish within " + limit +
             " s and was stopped (MRA_REPORT_PLOT_SECONDS sets the limit)";
    }
    if (status == 127) continue;
    found = true;
    if (status == 3) continue;  // this python has no matplotlib
    return "plots failed: " + script + " exited with status " + std::to_string(status);
  }
  if (!found)
    return "plots skipped: python3 is not installed (Debian: apt-get install python3-matplotlib)";
  return "plots skipped: matplotlib is not installed (Debian: apt-get install python3-matplotlib)";
}

// The figures scripts/report_plots.py draws, by file stem, and what each shows.
struct Figure {
  const char* stem;
  const char* caption;
};
constexpr Figure kFigures[] = {
    {"improvement",
     "each baseline's mean over the reference's on the problems every planner solved; bars start "
     "at 1 on a log axis, above 1 where the reference is better (Fig. 5)"},
    {"times",
     "solved trials' times per planner: the box spans the interquartile range, the line is the "
     "median, the triangle the mean"},
    {"success",
     "fraction of the problems solved within each time, timeouts included (never solved)"},
    {"sweep_w1", "MRA* mean time against w1 at one w2 (Fig. 8, left)"},
    {"sweep_w2", "MRA* mean time against w2 at one w1 (Fig. 8, right)"},
    {"sweep_grid", "MRA* mean time over the w1 × w2 grid"},
    {"scaling", "mean time and peak engine memory against the map's side"},
};
constexpr const char* kFormats[] = {"png", "svg", "pdf"};

// The value of a --slice KEY=VALUE, checked against the weights the planners have.
std::pair<std::string, double> parse_slice(const std::string& slice,
                                           const std::vector<Group>& groups) {
  const size_t eq = slice.find('=');
  const std::string key = slice.substr(0, eq);
  if (eq == std::string::npos || (key != "w1" && key != "w2"))
    throw InputError("report: --slice: expected w1=VALUE or w2=VALUE, got '" + printable(slice) +
                     "'");
  const std::string text = slice.substr(eq + 1);
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value))
    throw InputError("report: --slice " + key + ": expected a number, got '" + printable(text) +
                     "'");
  std::set<double> known;
  for (const Group& g : groups)
    for (const PlannerInfo& p : g.planners)
      if (p.w1 && p.w2) known.insert(key == "w1" ? *p.w1 : *p.w2);
  if (!known.count(value)) {
    std::string list;
    for (double v : known) list += (list.empty() ? "" : ", ") + full(v);
    throw InputError(
        "report: --slice " + key + "=" + printable(text) + ": no planner has " + key + " = " +
        printable(text) +
        (list.empty() ? " (no planner has both w1 and w2)" : " (recorded: " + list + ")"));
  }
  return {key, value};
}

std::vector<std::string> parse_formats(const std::string& list) {
  std::vector<std::string> formats;
  std::istringstream in(list);
  for (std::string f; std::getline(in, f, ',');) {
    if (std::find(std::begin(kFormats), std::end(kFormats), f) == std::end(kFormats))
      throw InputError("report: --formats: unknown format '" + printable(f) +
                       "' (expected png, svg or pdf, separated by commas)");
    if (std::find(formats.begin(), formats.end(), f) == formats.end()) formats.push_back(f);
  }
  if (formats.empty()) throw InputError("report: --formats: expected png, svg or pdf");
  return formats;
}

// `path` as the report folder's reader reaches it: relative, so report.md names no path of
// this machine.
std::string relative_to(const fs::path& path, const fs::path& folder) {
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(path), fs::absolute(folder), ec);
  return ec || rel.empty() ? path.filename().string() : rel.generic_string();
}

}  // namespace

int report_command(const std::vector<std::string>& args, std::ostream& out) {
  std::vector<std::string> dirs, slices;
  std::string output, ompl_log, reference, formats_list = "png,svg,pdf";
  bool plots = true;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw InputError("report: " + a + " needs a value");
      return args[++i];
    };
    if (a == "--output" || a == "-o")
      output = value();
    else if (a == "--ompl-log")
      ompl_log = value();
    else if (a == "--reference")
      reference = value();
    else if (a == "--slice")
      slices.push_back(value());
    else if (a == "--formats")
      formats_list = value();
    else if (a == "--no-plots")
      plots = false;
    else if (a.rfind("--", 0) == 0)
      throw InputError("report: unknown option '" + printable(a) + "'");
    else
      dirs.push_back(a);
  }
  if (dirs.empty())
    throw InputError(
        "report: usage: mra report DIR... [--output R] [--ompl-log FILE] [--reference LABEL] "
        "[--slice w1=V|w2=V] [--formats png,svg,pdf] [--no-plots]");
  const std::vector<std::string> formats = parse_formats(formats_list);

  std::vector<Group> groups;
  for (const std::string& d : dirs) {
    groups.push_back(load_group(d));
    if (!reference.empty()) {
      bool present = false;
      for (const PlannerInfo& p : groups.back().planners) present |= p.label == reference;
      if (!present)
        throw InputError(d + ": --reference: no planner '" + printable(reference) + "' recorded");
      groups.back().reference = reference;
    }
  }
  std::vector<std::string> plot_args = {"--formats", formats_list};
  {
    std::set<std::string> keys;
    for (const std::string& slice : slices) {
      const auto [key, value] = parse_slice(slice, groups);
      if (!keys.insert(key).second)
        throw InputError("report: --slice " + key + ": given twice (one slice per weight)");
      plot_args.insert(plot_args.end(), {"--slice", key + "=" + full(value)});
    }
  }
  {
    std::set<std::string> names;
    for (Group& g : groups) {
      std::string base = g.name;
      for (int k = 2; !names.insert(g.name).second; ++k) g.name = base + "-" + std::to_string(k);
    }
  }
  if (!ompl_log.empty() && groups.size() != 1)
    throw InputError(
        "report: --ompl-log takes one DIR (an OMPL log holds one experiment); the "
        "report folder has one log per DIR under ompl/");

  const fs::path r = output.empty() ? fs::path(dirs.front()) / "report" : fs::path(output);
  std::error_code ec;
  fs::create_directories(r / "ompl", ec);
  if (ec) throw InputError(r.string() + ": cannot create the report folder: " + ec.message());
  // Figures of an earlier report in this folder would be linked as if they were this one's.
  for (const Figure& f : kFigures)
    for (const char* format : kFormats) fs::remove(r / (std::string(f.stem) + "." + format), ec);

  std::ofstream tables = open_out(r / "tables.csv");
  tables << "experiment,domain,map,planner,reference,trials,solved,success_rate,mean_time_s,"
            "mean_time_ci95_halfwidth,median_time_s,median_time_ci95_low,median_time_ci95_high,"
            "mean_cost,mean_expansions,median_expansions,peak_memory_bytes,common_solved,"
            "time_ratio,expansions_ratio,cost_ratio,time_q1_s,time_q3_s,time_limit_s,par10_s\n";
  std::ofstream improvement = open_out(r / "improvement.csv");
  improvement << "experiment,planner,reference,common_solved,time_improvement,"
                 "expansions_improvement,cost_improvement\n";
  std::ofstream sweep = open_out(r / "sweep.csv");
  sweep << "experiment,planner,w1,w2,trials,solved,mean_time_s,mean_time_ci95_halfwidth,"
           "median_time_s,mean_expansions,mean_cost,success_rate,time_q1_s,time_q3_s,par10_s\n";
  std::ofstream scaling = open_out(r / "scaling.csv");
  scaling << "experiment,size,planner,trials,solved,mean_time_s,mean_time_ci95_halfwidth,"
             "median_time_s,peak_memory_bytes\n";
  std::ofstream runs = open_out(r / "runs.csv");
  runs << "experiment,planner,problem,status,time_s,time_limit_s,cost,processed_cost,"
          "total_expansions,memory_bytes,seed\n";

  std::ostringstream report;
  report << "# Report\n\n"
         << "From " << groups.size() << " output folder(s). Times in seconds over the solved "
         << "trials. Intervals are 95%: mean ± t(0.975, n−1)·s/√n (Student t), and for the "
         << "median the order statistics [x₍ₗ₎, x₍ₙ₊₁₋ₗ₎] with l the largest index such that "
         << "P(Binomial(n, ½) < l) ≤ 0.025 (distribution-free; none below n = 6). IQR is the "
         << "solved times' first to third quartile (linear interpolation). PAR10 is the mean "
         << "over every trial, an unsolved one (timeout, no path, failure) counting as ten times "
         << "the time limit. Ratios are the planner's mean over the reference's on the problems "
         << "both solved.\n\n";

  AnytimeReport anytime(r);
  for (const Group& g : groups) {
    const std::vector<PlannerRow> rows = table(g);
    const double limit = g.time_limit.value_or(std::numeric_limits<double>::quiet_NaN());
    report << "## " << md(g.name) << "\n\n";
    report << "Records: `" << relative_to(fs::path(g.dir) / "trials.jsonl", r) << "`";
    if (!g.domain.empty()) report << "; domain " << md(g.domain);
    if (!g.map.empty()) report << ", map " << md(g.map);
    if (g.size) report << ", " << *g.size << " a side";
    if (g.time_limit) report << "; time limit " << *g.time_limit << " s";
    report << "; reference **" << md(g.reference) << "**.\n\n";
    report << "| planner | success | mean t [s] (95% CI) | median t [s] (95% CI) | IQR t [s] | "
              "PAR10 [s] | mean cost | mean exp | median exp | common | t ratio | exp ratio | "
              "cost ratio |\n"
           << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::vector<double> par10(rows.size());
    for (size_t k = 0; k < rows.size(); ++k) {
      const PlannerRow& row = rows[k];
      par10[k] = penalised_mean(row.solved_t, row.trials - row.solved, limit, 10);
      const double rate = row.success_rate();
      report << "| " << md(row.planner) << " | " << fmt(100 * rate, 0) << "% (" << row.solved << "/"
             << row.trials << ") | " << secs(row.mean_t);
      if (std::isfinite(row.mean_t_hw)) report << " ± " << secs(row.mean_t_hw);
      report << " | " << secs(row.median_t);
      if (std::isfinite(row.median_lo))
        report << " [" << secs(row.median_lo) << ", " << secs(row.median_hi) << "]";
      report << " | ";
      if (std::isfinite(row.q1_t)) report << secs(row.q1_t) << "–" << secs(row.q3_t);
      report << " | " << secs(par10[k]) << " | " << fmt(row.mean_cost, 1) << " | "
             << fmt(row.mean_exp, 0) << " | " << fmt(row.median_exp, 0) << " | " << row.common
             << " | " << fmt(row.t_ratio, 2) << " | " << fmt(row.exp_ratio, 2) << " | "
             << fmt(row.cost_ratio, 3) << " |\n";
      tables << csv(g.name) << "," << csv(g.domain) << "," << csv(g.map) << "," << csv(row.planner)
             << "," << csv(g.reference) << "," << row.trials << "," << row.solved << ","
             << full(rate) << "," << full(row.mean_t) << "," << full(row.mean_t_hw) << ","
             << full(row.median_t) << "," << full(row.median_lo) << "," << full(row.median_hi)
             << "," << full(row.mean_cost) << "," << full(row.mean_exp) << ","
             << full(row.median_exp) << "," << row.peak_memory << "," << row.common << ","
             << full(row.t_ratio) << "," << full(row.exp_ratio) << "," << full(row.cost_ratio)
             << "," << full(row.q1_t) << "," << full(row.q3_t) << "," << full(limit) << ","
             << full(par10[k]) << "\n";
      if (g.size)
        scaling << csv(g.name) << "," << *g.size << "," << csv(row.planner) << "," << row.trials
                << "," << row.solved << "," << full(row.mean_t) << "," << full(row.mean_t_hw) << ","
                << full(row.median_t) << "," << row.peak_memory << "\n";
    }
    report << "\n";

    const std::vector<Improvement> imp = improvements(g);
    if (!imp.empty()) {
      report << "Improvement of **" << md(g.reference) << "** (baseline mean / reference mean "
             << "on the " << imp.front().common << " problems every planner solved):\n\n"
             << "| baseline | time | expansions | cost |\n|---|---|---|---|\n";
      for (const Improvement& i : imp) {
        report << "| " << md(i.planner) << " | " << fmt(i.time, 2) << " | " << fmt(i.expansions, 2)
               << " | " << fmt(i.cost, 3) << " |\n";
        improvement << csv(g.name) << "," << csv(i.planner) << "," << csv(g.reference) << ","
                    << i.common << "," << full(i.time) << "," << full(i.expansions) << ","
                    << full(i.cost) << "\n";
      }
      report << "\n";
    }

    for (size_t k = 0; k < rows.size(); ++k) {
      const PlannerInfo& p = g.planners[k];
      if (!p.w1 || !p.w2) continue;
      sweep << csv(g.name) << "," << csv(p.label) << "," << full(*p.w1) << "," << full(*p.w2) << ","
            << rows[k].trials << "," << rows[k].solved << "," << full(rows[k].mean_t) << ","
            << full(rows[k].mean_t_hw) << "," << full(rows[k].median_t) << ","
            << full(rows[k].mean_exp) << "," << full(rows[k].mean_cost) << ","
            << full(rows[k].success_rate()) << "," << full(rows[k].q1_t) << ","
            << full(rows[k].q3_t) << "," << full(par10[k]) << "\n";
    }

    const auto by = index(g);
    for (const PlannerInfo& p : g.planners)
      for (const auto& [problem, rec] : by.at(p.label))
        runs << csv(g.name) << "," << csv(p.label) << "," << problem << ","
             << to_string(rec->status) << "," << full(rec->seconds) << "," << full(limit) << ","
             << (rec->status == TrialStatus::kSolved ? full(rec->cost) : "") << ","
             << (rec->processed_cost >= 0 ? full(rec->processed_cost) : "") << ","
             << rec->total_expansions << "," << rec->memory_bytes << "," << rec->seed << "\n";

    report << anytime.add(g.name, g.records);
    write_ompl_log(g, r / "ompl" / (experiment_id(g) + ".log"));

    // Pictures the run rendered (the experiment's `pictures:` key), copied so the report stands
    // alone.
    const fs::path pictures = fs::path(g.dir) / "pictures";
    std::vector<fs::path> pngs;
    if (fs::is_directory(pictures))
      for (const auto& entry : fs::directory_iterator(pictures))
        if (entry.is_regular_file() && entry.path().extension() == ".png")
          pngs.push_back(entry.path());
    std::sort(pngs.begin(), pngs.end());
    if (pngs.size() > kPicturesPerGroup) pngs.resize(kPicturesPerGroup);
    if (!pngs.empty()) {
      const fs::path dest = r / "pictures" / experiment_id(g);
      fs::create_directories(dest, ec);
      report << "Pictures:\n\n";
      for (const fs::path& png : pngs) {
        fs::copy_file(png, dest / png.filename(), fs::copy_options::overwrite_existing, ec);
        if (ec)
          throw InputError((dest / png.filename()).string() + ": cannot copy: " + ec.message());
        const std::string rel = "pictures/" + experiment_id(g) + "/" + png.filename().string();
        report << "![" << md(png.stem().string()) << "](" << rel << ")\n";
      }
      report << "\n";
    }
  }
  report << "Numbers unrounded: `tables.csv`, `improvement.csv`, `sweep.csv` (planners with "
            "known w1 and w2), `scaling.csv`, one line per trial in `runs.csv`. OMPL benchmark "
            "logs (open with `ompl_benchmark_statistics.py`, then Planner Arena): `ompl/*.log`.\n";
  close_out(tables, r / "tables.csv");
  close_out(improvement, r / "improvement.csv");
  close_out(sweep, r / "sweep.csv");
  close_out(scaling, r / "scaling.csv");
  close_out(runs, r / "runs.csv");

  if (!ompl_log.empty()) write_ompl_log(groups.front(), ompl_log);

  const std::string plot_problem = plots ? make_plots(r, plot_args) : "plots skipped (--no-plots)";
  if (!plot_problem.empty()) report << "\n" << plot_problem << "\n";
  // Only the figures the script drew: it draws one where the data has what it shows.
  std::ostringstream figures;
  for (const Figure& f : kFigures) {
    std::vector<std::string> present;
    for (const std::string& format : formats)
      if (fs::is_regular_file(r / (std::string(f.stem) + "." + format)))
        present.push_back(std::string(f.stem) + "." + format);
    if (present.empty()) continue;
    const auto image = std::find_if(present.begin(), present.end(), [](const std::string& name) {
      return name.size() > 4 && name.compare(name.size() - 4, 4, ".pdf") != 0;
    });
    if (image != present.end()) figures << "![" << f.stem << "](" << *image << ")\n\n";
    figures << "`" << f.stem << "`: " << f.caption << ".";
    for (const std::string& name : present) figures << " [" << name << "](" << name << ")";
    figures << "\n\n";
  }
  if (!figures.str().empty()) report << "\n## Figures\n\n" << figures.str();
  std::ofstream md_out = open_out(r / "report.md");
  md_out << report.str();
  close_out(md_out, r / "report.md");
  if (!plot_problem.empty() && plots) std::cerr << "mra: report: " << plot_problem << "\n";
  out << "wrote " << (r / "report.md").string() << " (" << groups.size() << " experiment(s))\n";
  return 0;
}

}  // namespace mra::host::report
