#include "experiment.hpp"

#include "planners/planner.hpp"
#include "text.hpp"
#include "yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace mra::host {
namespace {

// The experiment file's text, refusing what is not a small regular UTF-8 file: a FIFO would
// block, /dev/zero never ends, and JSON records must stay valid UTF-8.
std::string read_experiment_text(const std::string& shown, const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError(shown + ": cannot open experiment file: no such file");
  if (!fs::is_regular_file(file, ec))
    throw InputError(shown + ": cannot open experiment file: not a regular file");
  const uintmax_t size = fs::file_size(file, ec);
  if (ec || size > kMaxExperimentBytes)
    throw InputError(shown + ": experiment file is larger than " +
                     std::to_string(kMaxExperimentBytes >> 20) + " MiB");
  std::ifstream in(file, std::ios::binary);
  std::string text(size_t(size), '\0');
  if (!in.read(text.data(), std::streamsize(size)))
    throw InputError(shown + ": cannot read experiment file");
  const size_t bad = first_invalid_utf8(text);
  if (bad != std::string::npos)
    throw InputError(shown + ":" +
                     std::to_string(1 + std::count(text.begin(), text.begin() + long(bad), '\n')) +
                     ": the file is not valid UTF-8 (byte " + std::to_string(bad) + ")");
  return text;
}

// "1073741824", "512MiB", "4 GiB", "2G": a byte count.
uint64_t parse_bytes(const Reader& r, const YAML::Node& node, const char* key) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = text.substr(used);
  unit.erase(0, unit.find_first_not_of(' '));
  const std::map<std::string, double> units = {
      {"", 1},          {"B", 1},           {"K", 1024.0},       {"KiB", 1024.0},
      {"M", 1048576.0}, {"MiB", 1048576.0}, {"G", 1073741824.0}, {"GiB", 1073741824.0}};
  auto it = units.find(unit);
  if (used == 0 || it == units.end() || !(value > 0) || value * it->second > 1.8e19)
    r.fail(node, std::string(key) + ": expected a positive size such as 4GiB or 512MiB, got '" +
                     printable(text) + "'");
  return uint64_t(value * it->second);
}

// Thrown by emit_sorted when a document expands (through aliases) past its node budget.
struct TooLarge {};

// `node` into `out` with every mapping's keys sorted, visiting at most `budget` nodes: aliases
// expand here, and 8 nested aliases of 10 items are 10^8 nodes.
void emit_sorted(YAML::Emitter& out, const YAML::Node& node, size_t& budget) {
  if (budget == 0) throw TooLarge{};
  --budget;
  if (node.IsMap()) {
    // Keys are sorted through a map of indices: assigning a YAML::Node (as std::sort would)
    // rewrites the document it refers to. A key that is not a scalar sorts by its flow form; a
    // repeated key (refused elsewhere) is kept, not dropped.
    std::vector<std::pair<YAML::Node, YAML::Node>> items;
    std::multimap<std::string, size_t> order;
    for (const auto& item : node) {
      YAML::Emitter key;
      key << YAML::Flow;
      emit_sorted(key, item.first, budget);
      order.emplace(key.c_str(), items.size());
      items.emplace_back(item.first, item.second);
    }
    out << YAML::BeginMap;
    for (const auto& entry : order) {
      out << YAML::Key;
      emit_sorted(out, items[entry.second].first, budget);
      out << YAML::Value;
      emit_sorted(out, items[entry.second].second, budget);
    }
    out << YAML::EndMap;
  } else if (node.IsSequence()) {
    out << YAML::BeginSeq;
    for (const auto& item : node) emit_sorted(out, item, budget);
    out << YAML::EndSeq;
  } else {
    out << node;
  }
}

// The meaning of a YAML value as one flow-style line, mapping keys sorted: --resume compares
// these, and reordering keys (or switching block and flow style) changes no experiment. A value
// too large to expand keeps its written order and aliases; the configuration tree refuses it
// later with its file and line.
std::string flow(const YAML::Node& node) {
  size_t budget = loader::ConfigLimits().max_nodes;
  try {
    YAML::Emitter out;
    out << YAML::Flow;
    emit_sorted(out, node, budget);
    return out.c_str();
  } catch (const TooLarge&) {
    YAML::Emitter out;
    out << YAML::Flow << node;
    return out.c_str();
  }
}

// Planner `index` of the experiment; a list on one of its kind's grid keys (`w1: [2, 3]`)
// makes one planner per value (per combination, for several keys), labelled
// "LABEL key=value ...", in the order the values are written.
std::vector<PlannerConfig> read_planners(const std::string& file, const YAML::Node& node,
                                         size_t index, const std::string& base_dir) {
  Reader r(file, node, "planners[" + std::to_string(index) + "]");
  r.require_map();
  const std::string algorithm = r.string("algorithm", "", true);
  const PlannerKind* kind = plugin_planner_kind(r, r.get("algorithm"), algorithm, base_dir);
  if (!kind->takes_any_key) {
    std::vector<std::string> all_keys = {"label", "algorithm", "max_expansions", "seed_label"};
    all_keys.insert(all_keys.end(), kind->keys.begin(), kind->keys.end());
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      if (std::count(all_keys.begin(), all_keys.end(), key)) continue;
      std::string takes;
      for (const std::string& k : all_keys) takes += (takes.empty() ? "" : ", ") + k;
      r.fail(item.first, r.key_path(key) + ": algorithm '" + algorithm +
                             "' does not take this key (it takes: " + takes + ")");
    }
  }
  std::vector<std::string> written;  // allow_keys then refuses only a key given twice
  for (const auto& item : node) written.push_back(item.first.as<std::string>());
  r.allow_keys(written);
  const std::string label = r.string("label", "", true);
  if (label.empty()) r.fail(r.key_path("label") + ": must not be empty");

  // The grid: every combination of the listed values, the first key varying slowest.
  std::vector<std::pair<std::string, std::vector<YAML::Node>>> sweeps;
  for (const std::string& key : kind->grid_keys) {
    YAML::Node values = node[key];
    if (!values || !values.IsSequence()) continue;
    if (values.size() == 0) r.fail(values, r.key_path(key) + ": an empty list sweeps nothing");
    std::vector<YAML::Node> items;
    for (const auto& v : values) {
      if (!v.IsScalar()) r.fail(v, r.key_path(key) + ": expected a list of numbers");
      items.push_back(v);
    }
    sweeps.push_back({key, items});
  }
  std::vector<PlannerConfig> out;
  std::vector<size_t> at(sweeps.size(), 0);
  for (;;) {
    // The combination is set in place: YAML::Clone would lose the line marks errors need. The
    // planner mapping is not read again afterwards.
    YAML::Node one = node;
    PlannerConfig p;
    p.label = label;
    for (size_t i = 0; i < sweeps.size(); ++i) {
      YAML::Node value = sweeps[i].second[at[i]];
      one[sweeps[i].first] = value;
      p.label += " " + sweeps[i].first + "=" + value.Scalar();
    }
    Reader pr(file, one, "planners[" + std::to_string(index) + "]");
    p.location = r.location();
    p.algorithm = algorithm;
    p.kind = kind;
    p.max_expansions = pr.count("max_expansions", 0);
    p.seed_label = pr.string("seed_label", "");
    if (pr.has("seed_label")) {
      p.seed_label_location = pr.location(pr.get("seed_label"));
      if (p.seed_label.empty())
        pr.fail(pr.get("seed_label"), pr.key_path("seed_label") + ": must not be empty");
    }
    p.plugin = kind->plugin;
    kind->parse(pr, p, base_dir, one);
    p.canonical = flow(one);
    out.push_back(std::move(p));
    size_t i = sweeps.size();
    while (i > 0 && ++at[i - 1] == sweeps[i - 1].second.size()) at[--i] = 0;
    if (i == 0) break;
  }
  return out;
}

}  // namespace

PlannerConfig plugin_planner_config(const std::string& plugin, const std::string& label,
                                    const std::string& base_dir) {
  YAML::Node node;
  node["label"] = label;
  node["algorithm"] = plugin;
  std::vector<PlannerConfig> planners = read_planners("(validate)", node, 0, base_dir);
  return planners.front();
}

std::string ConfigSource::where(const mra_config_node* node) const {
  // Only a node of this section's tree is trusted to be readable: a plugin may hand back any
  // pointer, and an unknown one is reported at the section instead of being dereferenced.
  if (node && tree && tree->owns(node)) return loader::ConfigTree::where(node);
  return location.where();
}

uint64_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  uint64_t half = pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) / 2 : (8ull << 30);
  return std::min<uint64_t>(half, 16ull << 30);
}

uint64_t default_memory_limit(unsigned jobs) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  (void)jobs;
  return 0;
#else
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  const uint64_t ram = pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : (8ull << 30);
  return std::max<uint64_t>(ram / 4 * 3 / std::max(1u, jobs), 1ull << 30);
#endif
}

Experiment load_experiment(const std::string& path) {
  Experiment e;
  std::error_code ec;
  fs::path file = fs::absolute(path, ec).lexically_normal();
  e.file = path;
  e.base_dir = file.parent_path().string();
  const std::string text = read_experiment_text(path, file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& ex) {
    throw InputError(SourceLocation{path, ex.mark.line + 1, ex.mark.column + 1}.where() +
                     ": the YAML nests too deeply (more than " + std::to_string(ex.depth()) +
                     " levels)");
  } catch (const YAML::Exception& ex) {
    throw InputError(SourceLocation{path, ex.mark.line + 1, ex.mark.column + 1}.where() +
                     ": invalid YAML: " + ex.msg);
  }
  Reader r(path, root, "");
  if (!root.IsMap()) throw InputError(path + ":1: expected a mapping at the top level");
  r.allow_keys({"name", "seed", "time_limit", "memory_budget", "memory_limit", "output", "domain",
                "problems", "planners", "reference", "pictures"});
  e.name = r.string("name", file.stem().string());
  e.seed = r.count("seed", 1);
  e.time_limit = r.number("time_limit", 120.0);
  if (!(e.time_limit > 0)) r.fail(r.get("time_limit"), "time_limit: must be > 0 seconds");
  e.memory_budget = r.has("memory_budget") ? parse_bytes(r, r.get("memory_budget"), "memory_budget")
                                           : default_memory_budget();
  e.memory_budget_location =
      r.has("memory_budget") ? r.location(r.get("memory_budget")) : r.location();
  if (r.has("memory_limit")) e.memory_limit = parse_bytes(r, r.get("memory_limit"), "memory_limit");
  std::string output = r.string("output", "results/" + e.name);
  e.output_dir = (fs::path(output).is_absolute() ? fs::path(output) : file.parent_path() / output)
                     .lexically_normal()
                     .string();

  auto canonical = [&](const char* key) {
    e.canonical.push_back({key, r.has(key) ? flow(r.get(key)) : std::string("~")});
  };
  for (const char* key :
       {"seed", "time_limit", "memory_budget", "memory_limit", "domain", "problems"})
    canonical(key);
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
  for (size_t i = 0; i < planners.size(); ++i)
    for (PlannerConfig& p : read_planners(path, planners[i], i, e.base_dir)) {
      if (!labels.insert(p.label).second)
        r.fail(planners[i],
               "planners[" + std::to_string(i) + "].label: duplicate label '" + p.label + "'");
      e.canonical.push_back({"planner " + p.label, p.canonical});
      e.planners.push_back(std::move(p));
    }

  for (const PlannerConfig& p : e.planners)
    if (!p.seed_label.empty() && !labels.count(p.seed_label))
      throw InputError(p.seed_label_location.where() + ": seed_label: no planner is labelled '" +
                       p.seed_label + "'");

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
