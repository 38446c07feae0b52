// `mra merge`: the output folders of one campaign's shards made into one, as if it had run
// unsharded. Manifests must agree; missing and duplicate trials are reported.
#include "campaign.hpp"
#include "report/planner_table.hpp"
#include "runner.hpp"
#include "text.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace mra::host {

int merge_outputs(const std::vector<std::string>& inputs, const std::string& output,
                  std::ostream& log) {
  if (inputs.empty()) throw InputError("merge: no output folders given");
  const std::string first_manifest = (fs::path(inputs[0]) / "manifest.json").string();
  const Fields fields = read_manifest_fields(first_manifest);
  if (fields.empty()) throw InputError(first_manifest + ": no manifest (not an mra output folder)");
  for (size_t i = 1; i < inputs.size(); ++i) {
    const std::string manifest = (fs::path(inputs[i]) / "manifest.json").string();
    const Fields other = read_manifest_fields(manifest);
    if (other.empty()) throw InputError(manifest + ": no manifest (not an mra output folder)");
    const std::string changed = manifest_difference(fields, other);
    if (!changed.empty())
      throw InputError(manifest + ": not the campaign of " + first_manifest + ": " + changed);
  }
  std::vector<std::string> labels;
  std::string reference;
  uint32_t problems = 0;
  for (const auto& [key, value] : fields) {
    if (key.rfind("planner ", 0) == 0) labels.push_back(key.substr(8));
    if (key == "problem count") problems = uint32_t(std::stoul(value));
    if (key == "reference") reference = value;
  }

  std::error_code ec;
  const std::string trials_path = (fs::path(output) / "trials.jsonl").string();
  if (fs::exists(trials_path, ec))
    throw InputError(trials_path + ": results already exist; merge into a new folder");
  fs::create_directories(output, ec);
  if (ec) throw InputError(output + ": cannot create output directory: " + ec.message());
  OutputLock lock(output);

  // Each trial from the shard that holds it; inside one folder the last record wins (a retried
  // trial), across folders a second one is a duplicate.
  using Key = std::pair<std::string, uint32_t>;
  std::map<Key, std::pair<TrialRecord, size_t>> kept;
  std::vector<std::string> duplicates;
  for (size_t i = 0; i < inputs.size(); ++i) {
    std::vector<std::string> warnings;
    std::map<Key, TrialRecord> mine;
    for (TrialRecord& r :
         TrialLog::read((fs::path(inputs[i]) / "trials.jsonl").string(), &warnings))
      mine[{r.planner, r.problem}] = std::move(r);
    for (const std::string& w : warnings) log << "warning: " << w << "\n";
    for (auto& [key, r] : mine) {
      auto it = kept.find(key);
      if (it != kept.end()) {
        duplicates.push_back("planner '" + printable(key.first) + "' problem " +
                             std::to_string(key.second) + " in " + inputs[it->second.second] +
                             " and " + inputs[i]);
        continue;
      }
      kept.emplace(key, std::make_pair(std::move(r), i));
    }
  }

  TrialLog trials(trials_path);
  std::vector<std::string> missing;
  std::vector<TrialRecord> merged;
  for (uint32_t p = 0; p < problems; ++p)
    for (const std::string& label : labels) {
      auto it = kept.find({label, p});
      if (it == kept.end()) {
        missing.push_back("planner '" + printable(label) + "' problem " + std::to_string(p));
        continue;
      }
      trials.append(it->second.first);
      merged.push_back(it->second.first);
    }
  TrialLog paths((fs::path(output) / "paths.jsonl").string());
  for (size_t i = 0; i < inputs.size(); ++i) {
    std::ifstream in(fs::path(inputs[i]) / "paths.jsonl");
    for (std::string line; std::getline(in, line);) {
      try {
        YAML::Node n = YAML::Load(line);
        auto it = kept.find({n["planner"].as<std::string>(), n["problem"].as<uint32_t>()});
        if (it != kept.end() && it->second.second == i) paths.append_line(line);
      } catch (const YAML::Exception&) {
        // A torn last line of a killed shard: its trial was not recorded either.
      }
    }
  }
  fs::copy_file(first_manifest, fs::path(output) / "manifest.json",
                fs::copy_options::overwrite_existing, ec);
  fs::copy_file(fs::path(inputs[0]) / "plugins.json", fs::path(output) / "plugins.json",
                fs::copy_options::overwrite_existing, ec);

  // The summary of the whole campaign, as `mra run` would have written it unsharded.
  const std::vector<report::PlannerRow> rows = report::planner_rows(merged, labels, reference);
  report::write_summary_csv((fs::path(output) / "summary.csv").string(), rows, reference);
  log << report::format_summary(rows, reference);

  log << "merged " << (kept.size()) << " trials from " << inputs.size() << " folders into "
      << output << ": " << missing.size() << " missing, " << duplicates.size() << " duplicate\n";
  const size_t kShow = 20;
  for (size_t i = 0; i < missing.size() && i < kShow; ++i)
    log << "  missing: " << missing[i] << "\n";
  if (missing.size() > kShow) log << "  ... and " << missing.size() - kShow << " more missing\n";
  for (size_t i = 0; i < duplicates.size() && i < kShow; ++i)
    log << "  duplicate: " << duplicates[i] << "\n";
  if (duplicates.size() > kShow)
    log << "  ... and " << duplicates.size() - kShow << " more duplicates\n";
  return missing.empty() && duplicates.empty() ? 0 : 1;
}

}  // namespace mra::host
