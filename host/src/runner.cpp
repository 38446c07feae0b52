#include "runner.hpp"

#include "fingerprint.hpp"
#include "process/child.hpp"
#include "report/planner_table.hpp"

#include "text.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <thread>

#include <mra/abi/plugin.h>
#include <sys/utsname.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace mra::host {
namespace {

// Which plugin files this campaign ran, so a result can be traced to the exact build.
void write_plugin_records(const std::string& path,
                          const std::vector<std::pair<std::string, const loader::Plugin*>>& used) {
  std::ofstream out(path, std::ios::trunc);
  out << "[\n";
  for (size_t i = 0; i < used.size(); ++i) {
    const loader::Plugin& p = *used[i].second;
    out << "  {\"role\": " << json_string(used[i].first) << ", \"id\": " << json_string(p.id())
        << ", \"version\": " << json_string(p.version()) << ", \"abi\": \"" << p.entry().abi_major
        << "." << p.entry().abi_minor << "\", \"path\": " << json_string(p.path())
        << ", \"fnv1a64\": \"" << p.file_hash() << "\"}" << (i + 1 < used.size() ? "," : "")
        << "\n";
  }
  out << "]\n";
  if (!out.flush())
    throw InputError(path + ": cannot write the plugin records: " + std::strerror(errno));
}

// Resuming must continue the same campaign: a recorded trial whose planner is gone, or whose
// problem now has another start or goal, would be summarised beside trials it does not match.
void check_resumable(const ResolvedExperiment& r, const std::vector<TrialRecord>& previous,
                     const std::string& trials_path) {
  std::map<std::string, size_t> planners;
  for (size_t k = 0; k < r.experiment->planners.size(); ++k)
    planners[r.experiment->planners[k].label] = k;
  for (const TrialRecord& rec : previous) {
    const std::string what = trials_path + ": cannot resume: the experiment changed: ";
    if (!planners.count(rec.planner))
      throw InputError(what + "planner '" + printable(rec.planner) +
                       "' is recorded but no longer in the experiment");
    if (rec.problem >= r.problems.size())
      throw InputError(what + "problem " + std::to_string(rec.problem) +
                       " is recorded but the experiment now has " +
                       std::to_string(r.problems.size()) + " problems");
    if (rec.start != r.start_texts[rec.problem] || rec.goal != r.problems[rec.problem].goal_text)
      throw InputError(what + "problem " + std::to_string(rec.problem) + " was start " +
                       printable(rec.start) + ", goal " + printable(rec.goal) + "; now start " +
                       printable(r.start_texts[rec.problem]) + ", goal " +
                       printable(r.problems[rec.problem].goal_text));
  }
}

// A kill between a solved trial's path line and its record leaves a path line of a trial that
// runs again: before resuming, paths.jsonl keeps one line per recorded solved trial, no other.
void prune_path_lines(const std::string& path, const std::vector<TrialRecord>& previous) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return;
  std::map<std::pair<std::string, uint32_t>, bool> solved;  // the last record of each trial
  for (const TrialRecord& rec : previous)
    solved[{rec.planner, rec.problem}] = rec.status == TrialStatus::kSolved;
  std::ifstream in(path, std::ios::binary);
  std::string kept;
  size_t dropped = 0;
  std::set<std::pair<std::string, uint32_t>> seen;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json n = nlohmann::json::parse(line, nullptr, false);
    bool keep = false;
    if (n.is_object() && n.contains("planner") && n["planner"].is_string() &&
        n.contains("problem") && n["problem"].is_number_unsigned()) {
      const std::pair<std::string, uint32_t> key{n["planner"].get<std::string>(),
                                                 n["problem"].get<uint32_t>()};
      const auto it = solved.find(key);
      keep = it != solved.end() && it->second && seen.insert(key).second;
    }
    if (keep)
      kept += line + "\n";
    else
      ++dropped;
  }
  if (in.bad()) throw InputError(path + ": cannot read the paths file: " + std::strerror(errno));
  if (dropped == 0) return;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << kept;
    if (!out.flush())
      throw InputError(tmp + ": cannot write the paths file: " + std::strerror(errno));
  }
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path + ": cannot replace the paths file: " + ec.message());
}

// What must not change between the runs of one campaign: the experiment's canonical form, per
// role each plugin's id, version, ABI and file hash, and the SHA-256 of each data file the
// configurations name.
Fields campaign_fields(const ResolvedExperiment& r, const std::string& output) {
  Fields fields = r.experiment->canonical;
  fields.push_back({"problem count", std::to_string(r.problems.size())});
  fields.push_back({"reference", r.experiment->reference});
  for (const auto& [role, p] : r.plugins())
    fields.push_back({"plugin " + role, p->id() + " " + p->version() + " abi " +
                                            std::to_string(p->entry().abi_major) + "." +
                                            std::to_string(p->entry().abi_minor) + " fnv1a64 " +
                                            p->file_hash()});
  for (const auto& [file, hash] : data_fingerprints(*r.experiment, output))
    fields.push_back({"data " + file, hash});
  return fields;
}

// The processor's model, as /proc/cpuinfo names it; "" where it does not.
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      const size_t value = line.find_first_not_of(" \t", line.find(':') + 1);
      return value == std::string::npos ? "" : line.substr(value);
    }
  return "";
}

std::string machine_json() {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  utsname u{};
  ::uname(&u);
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return "{\"hostname\": " + json_string(host) + ", \"cpu\": " + json_string(cpu_model()) +
         ", \"os\": " + json_string(std::string(u.sysname) + " " + u.release + " " + u.machine) +
         ", \"cores\": " + std::to_string(std::thread::hardware_concurrency()) +
         ", \"memory_bytes\": " +
         std::to_string(pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : 0) + "}";
}

// OUTPUT/manifest.json: the campaign's fingerprint. Written whole to a temporary file and renamed,
// so a kill never leaves half a manifest.
void write_manifest(const std::string& path, const ResolvedExperiment& r, const Fields& fields,
                    const RunOptions& options) {
  std::string text = "{\n  \"format\": 1,\n  \"experiment_file\": " +
                     json_string(fs::absolute(r.experiment->file).string()) + ",\n  \"shard\": \"" +
                     std::to_string(options.shard) + "/" + std::to_string(options.shards) + "\"" +
                     ",\n  \"campaign\": {";
  for (size_t i = 0; i < fields.size(); ++i)
    text += std::string(i ? "," : "") + "\n    " + json_string(fields[i].first) + ": " +
            json_string(fields[i].second);
  text += "\n  },\n  \"plugins\": [";
  const auto used = r.plugins();
  for (size_t i = 0; i < used.size(); ++i) {
    const loader::Plugin& p = *used[i].second;
    text += std::string(i ? "," : "") + "\n    {\"role\": " + json_string(used[i].first) +
            ", \"id\": " + json_string(p.id()) + ", \"version\": " + json_string(p.version()) +
            ", \"abi\": \"" + std::to_string(p.entry().abi_major) + "." +
            std::to_string(p.entry().abi_minor) + "\", \"path\": " + json_string(p.path()) +
            ", \"fnv1a64\": \"" + p.file_hash() + "\"}";
  }
  text += "\n  ],\n  \"host\": {\"version\": \"" MRA_VERSION "\", \"abi\": \"" +
          std::to_string(MRA_ABI_VERSION_MAJOR) + "." + std::to_string(MRA_ABI_VERSION_MINOR) +
          "\"},\n  \"memory_limit_bytes\": " + std::to_string(options.memory_limit) +
          ",\n  \"machine\": " + machine_json() + "\n}\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out.flush())
      throw InputError(tmp + ": cannot write the manifest: " + std::strerror(errno));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path + ": cannot write the manifest: " + ec.message());
}

}  // namespace

// The manifest's campaign fields and shard, read as the JSON it is (a YAML reader refuses keys
// of 1,024 characters and more, as a long planner label makes). Absent: empty.
ManifestInfo read_manifest(const std::string& path) {
  ManifestInfo info;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return info;
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof())
    throw InputError(path + ": cannot read the manifest: " + std::strerror(errno));
  nlohmann::ordered_json root;
  try {
    root = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& ex) {
    throw InputError(path + ": cannot read the manifest: not JSON (at byte " +
                     std::to_string(ex.byte) + ")");
  }
  if (!root.is_object()) throw InputError(path + ": cannot read the manifest: not a JSON object");
  const auto campaign = root.find("campaign");
  if (campaign == root.end() || !campaign->is_object())
    throw InputError(path + ": cannot read the manifest: no \"campaign\" object");
  for (const auto& [key, value] : campaign->items()) {
    if (!value.is_string())
      throw InputError(path + ": cannot read the manifest: campaign key " + json_string(key) +
                       ": not a string");
    info.fields.push_back({key, value.get<std::string>()});
  }
  const auto shard = root.find("shard");
  if (shard != root.end()) {
    if (!shard->is_string())
      throw InputError(path + ": cannot read the manifest: key \"shard\": not a string");
    info.shard = shard->get<std::string>();
  }
  return info;
}

Fields read_manifest_fields(const std::string& path) { return read_manifest(path).fields; }

// The first difference between two campaigns, "" when none.
std::string manifest_difference(const Fields& before, const Fields& now) {
  std::map<std::string, std::string> a(before.begin(), before.end()), b(now.begin(), now.end());
  for (const auto& [key, value] : before) {
    auto it = b.find(key);
    if (it == b.end()) return key + " was " + printable(value, 200) + ", now it is gone";
    if (it->second != value) {
      // Long values (a domain's whole config) are shown from a little before the first
      // character that differs, so the difference itself is never cut off.
      size_t same = 0;
      while (same < value.size() && same < it->second.size() && value[same] == it->second[same])
        ++same;
      const size_t from = same > 40 ? same - 40 : 0;
      auto excerpt = [&](const std::string& text) {
        return (from ? "..." : "") + printable(text.substr(from), 200);
      };
      return key + " was " + excerpt(value) + ", now " + excerpt(it->second);
    }
  }
  for (const auto& [key, value] : now)
    if (!a.count(key)) return key + " is new (" + printable(value, 200) + ")";
  return "";
}

int run_experiment(const Experiment& e, const RunOptions& given, std::ostream& log) {
  RunOptions options = given;
  const std::string output = options.output_dir.empty()
                                 ? e.output_dir
                                 : fs::absolute(options.output_dir).lexically_normal().string();
  const std::string trials_path = (fs::path(output) / "trials.jsonl").string();
  if (!options.memory_limit)
    options.memory_limit = e.memory_limit ? e.memory_limit : default_memory_limit(options.jobs);

  // From here on a signal ends the run cleanly, during resolution too.
  InterruptGuard interrupts;
  auto interrupted = [&](const std::string& what) {
    const int signal = InterruptGuard::signal();
    std::cerr << "mra: interrupted by " << process::signal_name(signal) << what << "\n";
    return 128 + signal;
  };
  ResolvedExperiment resolved;
  try {
    // First in a child under a trial's limits: a plugin that crashes, hangs or hogs memory while
    // loading or checking its problems costs one line, not the campaign process.
    if (!rehearse_resolution(e, log, options.log_level, options.memory_limit))
      return interrupted(" while resolving the experiment: no trial ran");
    resolved = resolve_guarded(e, log, options.log_level, options.memory_limit);
  } catch (const std::exception&) {
    InterruptGuard::watch(nullptr);
    if (InterruptGuard::signal())
      return interrupted(" while resolving the experiment: no trial ran");
    throw;
  }
  struct Unwatch {
    ~Unwatch() { InterruptGuard::watch(nullptr); }
  } unwatch;  // before `resolved` goes: its host must not be asked to stop once freed
  if (InterruptGuard::signal()) return interrupted(" while resolving the experiment: no trial ran");

  std::error_code ec;
  fs::create_directories(output, ec);
  if (ec) throw InputError(output + ": cannot create output directory: " + ec.message());
  OutputLock lock(output);

  // An existing campaign is never appended to by accident, nor continued once it changed.
  std::vector<std::string> warnings;
  std::vector<TrialRecord> previous = TrialLog::read(trials_path, &warnings);
  if (!options.resume && fs::exists(trials_path, ec) && fs::file_size(trials_path, ec) > 0)
    throw InputError(trials_path + ": results already exist (" + std::to_string(previous.size()) +
                     " trials); pass --resume to continue them or --output to write elsewhere");
  for (const std::string& w : warnings) log << "warning: " << w << "\n";
  const std::string manifest = (fs::path(output) / "manifest.json").string();
  const Fields fields = campaign_fields(resolved, output);
  if (!previous.empty()) {
    const Fields before = read_manifest_fields(manifest);
    const std::string changed = before.empty() ? "" : manifest_difference(before, fields);
    if (!changed.empty())
      throw InputError(manifest + ": cannot resume: the experiment changed: " + changed +
                       " (run it into a new --output)");
    const std::string shard = std::to_string(options.shard) + "/" + std::to_string(options.shards);
    const std::string old_shard = read_manifest(manifest).shard;
    if (!old_shard.empty() && old_shard != shard)
      throw InputError(manifest + ": cannot resume: this folder holds shard " + old_shard +
                       ", not " + shard);
  }
  check_resumable(resolved, previous, trials_path);
  prune_path_lines((fs::path(output) / "paths.jsonl").string(), previous);
  write_manifest(manifest, resolved, fields, options);

  if (resolved.wants_pictures) fs::create_directories(fs::path(output) / "pictures", ec);
  write_plugin_records((fs::path(output) / "plugins.json").string(), resolved.plugins());

  if (!options.quiet)
    log << "experiment '" << e.name << "': " << resolved.problems.size() << " problems x "
        << resolved.planners.size() << " planners, " << options.jobs << " job"
        << (options.jobs == 1 ? "" : "s") << ", domain " << resolved.domain_plugin.id() << " "
        << resolved.domain_plugin.version() << " (" << resolved.domain_plugin.path() << ", fnv1a64 "
        << resolved.domain_plugin.file_hash() << "), output " << output << "\n";

  bool any_error = false;
  int interrupted_by = 0;
  std::vector<TrialRecord> records = run_campaign(resolved, options, output, std::move(previous),
                                                  log, &any_error, &interrupted_by);

  std::vector<std::string> order;
  for (const PlannerConfig& p : e.planners) order.push_back(p.label);
  const std::vector<report::PlannerRow> rows = report::planner_rows(records, order, e.reference);
  log << "\n" << report::format_summary(rows, e.reference);
  report::write_summary_csv((fs::path(output) / "summary.csv").string(), rows, e.reference);
  log << "wrote " << trials_path << " and " << (fs::path(output) / "summary.csv").string() << "\n";
  if (interrupted_by)
    return interrupted(": " + std::to_string(records.size()) + " trials recorded in " +
                       trials_path + "; run the same command with --resume to finish the campaign");
  return any_error ? 1 : 0;
}

}  // namespace mra::host
