#include "experiment.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <set>

namespace fs = std::filesystem;

namespace mra::host {
namespace {

// Reads one YAML mapping with a known set of keys, reporting errors at the offending line.
class Reader {
 public:
  Reader(const std::string& file, const YAML::Node& node, std::string path)
      : file_(file), node_(node), path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    throw InputError(file_ + ":" + std::to_string(at.Mark().line + 1) + ": " + message);
  }
  [[noreturn]] void fail(const std::string& message) const { fail(node_, message); }

  std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  SourceLocation location(const YAML::Node& at) const { return {file_, at.Mark().line + 1}; }
  SourceLocation location() const { return location(node_); }

  void require_map() const {
    if (!node_.IsMap()) fail((path_.empty() ? "the experiment" : path_) + ": expected a mapping");
  }
  void allow_keys(std::initializer_list<const char*> keys) const {
    require_map();
    std::set<std::string> seen;
    for (const auto& item : node_) {
      std::string key = item.first.as<std::string>();
      // yaml-cpp keeps one of two equal keys silently; an ambiguous experiment must not run.
      if (!seen.insert(key).second) fail(item.first, "key '" + key_path(key) + "' is given twice");
      if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) ==
          keys.end()) {
        std::string known;
        for (const char* k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
        fail(item.first, "unknown key '" + key_path(key) + "' (expected one of: " + known + ")");
      }
    }
  }
  bool has(const char* key) const { return bool(node_[key]); }
  YAML::Node get(const char* key) const { return node_[key]; }
  YAML::Node require(const char* key) const {
    YAML::Node n = node_[key];
    if (!n) fail("missing required key '" + key_path(key) + "'");
    return n;
  }

  std::string string(const char* key, const std::string& fallback, bool required = false) const {
    YAML::Node n = required ? require(key) : node_[key];
    if (!n) return fallback;
    if (!n.IsScalar()) fail(n, key_path(key) + ": expected a string");
    return n.as<std::string>();
  }
  double number(const char* key, double fallback, bool required = false) const {
    YAML::Node n = required ? require(key) : node_[key];
    if (!n) return fallback;
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      fail(n, key_path(key) + ": expected a number, got '" + scalar_text(n) + "'");
    return v;
  }
  uint64_t count(const char* key, uint64_t fallback) const {
    YAML::Node n = node_[key];
    if (!n) return fallback;
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v) || v < 0)
      fail(n, key_path(key) + ": expected a non-negative integer, got '" + scalar_text(n) + "'");
    return uint64_t(v);
  }
  std::vector<std::string> string_list(const char* key) const {
    std::vector<std::string> out;
    YAML::Node n = node_[key];
    if (!n) return out;
    if (!n.IsSequence()) fail(n, key_path(key) + ": expected a list");
    for (const auto& item : n) {
      if (!item.IsScalar()) fail(item, key_path(key) + ": expected a list of scalars");
      out.push_back(item.as<std::string>());
    }
    return out;
  }

  static std::string scalar_text(const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  }

 private:
  std::string file_;
  YAML::Node node_;
  std::string path_;
};

// Flattens a plugin's config mapping into key/value strings (see mra_config in the ABI).
void flatten(const Reader& r, const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out,
             std::map<std::string, int>& lines) {
  if (!prefix.empty() && !lines.count(prefix)) lines[prefix] = node.Mark().line + 1;
  if (node.IsScalar()) {
    out.emplace_back(prefix, node.Scalar());
  } else if (node.IsSequence()) {
    std::string joined;
    for (const auto& item : node) {
      if (!item.IsScalar()) r.fail(item, prefix + ": lists may only hold scalars");
      joined += (joined.empty() ? "" : ",") + item.Scalar();
    }
    out.emplace_back(prefix, joined);
  } else if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& item : node) {
      std::string key = prefix.empty() ? item.first.as<std::string>()
                                       : prefix + "." + item.first.as<std::string>();
      if (!seen.insert(key).second) r.fail(item.first, "key '" + key + "' is given twice");
      lines[key] = item.first.Mark().line + 1;
      flatten(r, item.second, key, out, lines);
    }
  } else if (node.IsNull()) {
    out.emplace_back(prefix, "");
  }
}

ConfigSource config_of(const Reader& r, const YAML::Node& node, const std::string& key,
                       const std::string& base_dir, const SourceLocation& fallback) {
  ConfigSource source;
  source.location = node ? r.location(node) : fallback;
  std::vector<std::pair<std::string, std::string>> entries;
  if (node && !node.IsNull()) {
    if (!node.IsMap()) r.fail(node, key + ": expected a mapping");
    flatten(r, node, "", entries, source.key_lines);
  }
  source.entries = loader::ConfigEntries(std::move(entries), base_dir);
  return source;
}

PlannerConfig read_planner(const std::string& file, const YAML::Node& node, size_t index,
                           const std::string& base_dir) {
  Reader r(file, node, "planners[" + std::to_string(index) + "]");
  r.allow_keys({"label", "algorithm", "w1", "w2", "weight", "resolutions", "scheduler",
                "scheduler_config", "max_expansions"});
  PlannerConfig p;
  p.location = r.location();
  p.label = r.string("label", "", true);
  if (p.label.empty()) r.fail(r.key_path("label") + ": must not be empty");
  p.algorithm = r.string("algorithm", "", true);
  const std::set<std::string> algorithms = {"mra", "wa", "wa_mr", "astar"};
  if (!algorithms.count(p.algorithm))
    r.fail(r.get("algorithm"), r.key_path("algorithm") + ": unknown algorithm '" + p.algorithm +
                                   "' (expected mra, wa, wa_mr or astar)");
  auto weight = [&](const char* key, double fallback) {
    double w = r.number(key, fallback);
    if (w < 1.0) r.fail(r.get(key), r.key_path(key) + ": must be >= 1, got " + r.get(key).Scalar());
    return w;
  };
  bool is_mra = p.algorithm == "mra";
  for (const char* key : {"w1", "w2", "scheduler", "scheduler_config"})
    if (!is_mra && r.has(key))
      r.fail(r.get(key), r.key_path(key) + ": only planners with algorithm 'mra' take this key");
  if ((is_mra || p.algorithm == "astar") && r.has("weight"))
    r.fail(r.get("weight"), r.key_path("weight") + ": algorithm '" + p.algorithm +
                                " does not take 'weight'" + (is_mra ? " (use w1 and w2)" : ""));
  p.w1 = weight("w1", 3.0);
  p.w2 = weight("w2", 3.0);
  p.weight = p.algorithm == "astar" ? 1.0 : weight("weight", 3.0);
  p.resolutions = r.string_list("resolutions");
  if ((p.algorithm == "wa" || p.algorithm == "astar") && p.resolutions.size() > 1)
    r.fail(r.get("resolutions"),
           r.key_path("resolutions") + ": algorithm '" + p.algorithm + "' takes one resolution");
  p.max_expansions = r.count("max_expansions", 0);
  p.scheduler.plugin = r.string("scheduler", "round_robin");
  p.scheduler.location = r.has("scheduler") ? r.location(r.get("scheduler")) : r.location();
  p.scheduler.config = config_of(r, r.get("scheduler_config"), r.key_path("scheduler_config"),
                                 base_dir, p.scheduler.location);
  return p;
}

}  // namespace

SourceLocation ConfigSource::locate(const std::string& message) const {
  const std::string marker = "key '";
  size_t begin = message.find(marker);
  if (begin != std::string::npos) {
    begin += marker.size();
    size_t end = message.find('\'', begin);
    auto it = key_lines.find(message.substr(begin, end - begin));
    if (end != std::string::npos && it != key_lines.end())
      return SourceLocation{location.file, it->second};
  }
  return location;
}

Experiment load_experiment(const std::string& path) {
  Experiment e;
  std::error_code ec;
  fs::path file = fs::absolute(path, ec).lexically_normal();
  e.file = path;
  e.base_dir = file.parent_path().string();
  if (!fs::is_regular_file(file, ec)) throw InputError(path + ": cannot open experiment file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& ex) {
    throw InputError(path + ":" + std::to_string(ex.mark.line + 1) + ": invalid YAML: " + ex.msg);
  }
  Reader r(path, root, "");
  if (!root.IsMap()) throw InputError(path + ":1: expected a mapping at the top level");
  r.allow_keys({"name", "seed", "time_limit", "output", "domain", "problems", "planners",
                "reference", "pictures"});
  e.name = r.string("name", file.stem().string());
  e.seed = r.count("seed", 1);
  e.time_limit = r.number("time_limit", 120.0);
  if (!(e.time_limit > 0)) r.fail(r.get("time_limit"), "time_limit: must be > 0 seconds");
  std::string output = r.string("output", "results/" + e.name);
  e.output_dir = (fs::path(output).is_absolute() ? fs::path(output) : file.parent_path() / output)
                     .lexically_normal()
                     .string();

  Reader domain(path, r.require("domain"), "domain");
  domain.allow_keys({"plugin", "config"});
  e.domain.plugin = domain.string("plugin", "", true);
  e.domain.location = domain.location(domain.get("plugin"));
  e.domain.config =
      config_of(domain, domain.get("config"), "domain.config", e.base_dir, domain.location());

  YAML::Node problems = r.require("problems");
  if (!problems.IsMap()) r.fail(problems, "problems: expected a mapping");
  e.problems = config_of(r, problems, "problems", e.base_dir, r.location(problems));

  YAML::Node planners = r.require("planners");
  if (!planners.IsSequence() || planners.size() == 0)
    r.fail(planners, "planners: expected a non-empty list");
  std::set<std::string> labels;
  for (size_t i = 0; i < planners.size(); ++i) {
    e.planners.push_back(read_planner(path, planners[i], i, e.base_dir));
    if (!labels.insert(e.planners.back().label).second)
      r.fail(planners[i], "planners[" + std::to_string(i) + "].label: duplicate label '" +
                              e.planners.back().label + "'");
  }

  e.reference = r.string("reference", "");
  if (e.reference.empty()) {
    for (const PlannerConfig& p : e.planners)
      if (p.algorithm == "mra") {
        e.reference = p.label;
        break;
      }
    if (e.reference.empty()) e.reference = e.planners.front().label;
  } else if (!labels.count(e.reference)) {
    r.fail(r.get("reference"), "reference: no planner is labelled '" + e.reference + "'");
  }

  if (r.has("pictures")) {
    Reader pictures(path, r.get("pictures"), "pictures");
    pictures.allow_keys({"planners", "problems"});
    e.pictures.location =
        pictures.location(pictures.has("problems") ? pictures.get("problems") : r.get("pictures"));
    e.pictures.planners = pictures.string_list("planners");
    for (const std::string& label : e.pictures.planners)
      if (!labels.count(label))
        pictures.fail(pictures.get("planners"),
                      "pictures.planners: no planner is labelled '" + label + "'");
    for (const std::string& index : pictures.string_list("problems")) {
      try {
        size_t used = 0;
        long long v = std::stoll(index, &used);
        if (used != index.size() || v < 0) throw std::invalid_argument(index);
        e.pictures.problems.push_back(uint32_t(v));
      } catch (const std::exception&) {
        pictures.fail(pictures.get("problems"),
                      "pictures.problems: expected problem indices, got '" + index + "'");
      }
    }
  }
  return e;
}

}  // namespace mra::host
