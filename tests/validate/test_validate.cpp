// `mra validate` end to end: the real binary on deliberately broken fixture plugins (each must
// fail exactly the check its bug breaks and pass the others) and on the bundled plugins (which
// must pass everything). Output is read through popen; stderr goes to a file per run.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kFixtures = MRA_VALIDATE_FIXTURE_DIR;
const std::string kData = MRA_VALIDATE_DATA_DIR;
const std::string kLineYaml = kData + "/line.yaml";

std::string fixture(const std::string& name) { return kFixtures + "/" + name + ".so"; }

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct Line {
  std::string status, detail;
};

struct Result {
  std::string command;
  int code = -1;
  std::vector<std::string> lines;  // stdout
  std::string err;
  std::vector<std::string> order;  // check names, in output order
  std::map<std::string, Line> checks;
  std::string summary;  // the last line when it is the summary

  std::string describe() const {
    std::string out = "command: " + command + "\nexit: " + std::to_string(code) + "\n--- stdout\n";
    for (const std::string& l : lines) out += l + "\n";
    return out + "--- stderr\n" + err;
  }
  const Line& at(const std::string& name) const {
    auto it = checks.find(name);
    if (it != checks.end()) return it->second;
    FAIL("no line for check '" << name << "'\n" << describe());
    static const Line kNone;
    return kNone;
  }
};

Result validate(const std::vector<std::string>& args) {
  static std::atomic<unsigned> counter{0};
  const fs::path err = fs::temp_directory_path() / ("mra_validate_" + std::to_string(::getpid()) +
                                                    "_" + std::to_string(counter++) + ".err");
  Result r;
  r.command = shell_quote(MRA_BIN) + " validate";
  for (const std::string& a : args) r.command += " " + shell_quote(a);
  FILE* pipe = ::popen((r.command + " </dev/null 2>" + shell_quote(err.string())).c_str(), "r");
  REQUIRE(pipe);
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.err = read_text(err);
  std::error_code ignored;
  fs::remove(err, ignored);
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    r.lines.push_back(line);
    // "PASS  name: detail"
    const std::string tag = line.substr(0, 4);
    const size_t colon = line.find(": ", 6);
    if ((tag == "PASS" || tag == "WARN" || tag == "FAIL") && line.compare(4, 2, "  ") == 0 &&
        colon != std::string::npos && colon > 6) {
      const std::string name = line.substr(6, colon - 6);
      r.order.push_back(name);
      // The check's time, " (0.0123 s)", is not part of its detail.
      std::string detail = line.substr(colon + 2);
      const size_t timed = detail.rfind(" (");
      if (timed != std::string::npos && detail.size() > 3 &&
          detail.compare(detail.size() - 3, 3, " s)") == 0)
        detail.erase(timed);
      r.checks[name] = Line{tag, detail};
    }
  }
  int passed = 0, warned = 0, failed = 0;
  if (!r.lines.empty() && std::sscanf(r.lines.back().c_str(), "%d passed, %d warned, %d failed",
                                      &passed, &warned, &failed) == 3)
    r.summary = r.lines.back();
  return r;
}

const std::vector<std::string> kDomainChecks = {
    "entry",          "exports",     "unknown-ids",    "create",           "problems",
    "buffer-bounds",  "determinism", "positive-costs", "heuristic-values", "space-mask",
    "goal-heuristic", "consistency", "extensions"};
const std::vector<std::string> kSchedulerChecks = {
    "entry",   "exports", "unknown-ids", "create", "scheduler-choice", "scheduler-determinism",
    "feedback"};

std::string summary_of(int passed, int warned, int failed) {
  return std::to_string(passed) + " passed, " + std::to_string(warned) + " warned, " +
         std::to_string(failed) + " failed";
}

// Every line is a check line but the summary, which counts them; nothing else on stdout.
void require_well_formed(const Result& r, const std::vector<std::string>& names) {
  INFO(r.describe());
  REQUIRE(r.order == names);
  REQUIRE(r.lines.size() == names.size() + 1);
  int counts[3] = {0, 0, 0};
  for (const auto& [name, line] : r.checks)
    ++counts[line.status == "PASS" ? 0 : line.status == "WARN" ? 1 : 2];
  REQUIRE(r.summary == summary_of(counts[0], counts[1], counts[2]));
  REQUIRE(r.code == (counts[2] > 0 ? 1 : 0));
}

void require_all_pass(const Result& r, const std::vector<std::string>& names) {
  require_well_formed(r, names);
  INFO(r.describe());
  for (const std::string& name : names) CHECK(r.at(name).status == "PASS");
  // Each check says how long it took: "(0.0123 s)".
  for (size_t i = 0; i + 1 < r.lines.size(); ++i) {
    const std::string& line = r.lines[i];
    const size_t open = line.rfind(" (");
    CHECK((open != std::string::npos && line.size() > open + 4 &&
           line.compare(line.size() - 3, 3, " s)") == 0 &&
           std::isdigit(static_cast<unsigned char>(line[open + 2]))));
  }
  CHECK(r.code == 0);
}

// `broken` fails `check` (with `detail` in its text) and passes every other check.
void require_only_failure(const std::string& broken, const std::string& check,
                          const std::string& detail, std::vector<std::string> extra_args = {}) {
  std::vector<std::string> args = {fixture(broken), "--experiment", kLineYaml};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  Result r = validate(args);
  require_well_formed(r, kDomainChecks);
  INFO(r.describe());
  for (const std::string& name : kDomainChecks) {
    if (name == check) {
      CHECK(r.at(name).status == "FAIL");
      CHECK_THAT(r.at(name).detail, Catch::Contains(detail));
    } else {
      CHECK(r.at(name).status == "PASS");
    }
  }
  CHECK(r.code == 1);
  CHECK(r.summary == summary_of(static_cast<int>(kDomainChecks.size()) - 1, 0, 1));
}

}  // namespace

// ---- The bundled plugins pass everything -------------------------------------------------------

TEST_CASE("validate: grid2d with the quickstart experiment passes every check") {
  Result r =
      validate({MRA_GRID2D_PLUGIN, "--experiment", MRA_SOURCE_DIR "/configs/quickstart.yaml"});
  require_all_pass(r, kDomainChecks);
  CHECK_THAT(r.at("entry").detail, Catch::Contains("id 'grid2d', domain plugin"));
  CHECK_THAT(r.at("problems").detail, Catch::Contains("30 problem(s) loaded"));
  CHECK_THAT(r.at("create").detail, Catch::Contains("3 resolution(s) (1, 7, 21)"));
  // The walks reach every resolution, not only the finest.
  const std::string detail = r.at("space-mask").detail;
  const size_t at = detail.find("(per resolution: ");
  REQUIRE(at != std::string::npos);
  int fine = 0, mid = 0, coarse = 0;
  REQUIRE(std::sscanf(detail.c_str() + at, "(per resolution: 1: %d, 7: %d, 21: %d)", &fine, &mid,
                      &coarse) == 3);
  CHECK(fine > 0);
  CHECK(mid > 0);
  CHECK(coarse > 0);
  CHECK(fine + mid + coarse == 200);
}

TEST_CASE("validate: round_robin passes every scheduler check") {
  Result r = validate({MRA_ROUND_ROBIN_PLUGIN});
  require_all_pass(r, kSchedulerChecks);
  CHECK_THAT(r.at("feedback").detail, Catch::Contains("not offered"));
}

TEST_CASE("validate: a file of a domain and a scheduler is validated one plugin at a time") {
  // Without an id the file is ambiguous: entry fails, naming the ids and FILE#ID.
  Result both = validate({MRA_LOADER_PAIR_PLUGIN});
  INFO(both.describe());
  CHECK(both.at("entry").status == "FAIL");
  CHECK_THAT(both.at("entry").detail,
             Catch::Contains("holds 2 plugins ('mra.test.pair_domain', 'mra.test.pair_scheduler'): "
                             "name one as FILE#ID"));
  // FILE#ID chooses one; the scheduler passes every scheduler check.
  Result scheduler = validate({std::string(MRA_LOADER_PAIR_PLUGIN) + "#mra.test.pair_scheduler"});
  require_all_pass(scheduler, kSchedulerChecks);
  CHECK_THAT(scheduler.at("entry").detail,
             Catch::Contains("id 'mra.test.pair_scheduler', scheduler plugin") &&
                 Catch::Contains("4 params (one of 2 in the file)"));
}

#ifdef MRA_DTS_PLUGIN
TEST_CASE("validate: dts passes every scheduler check") {
  require_all_pass(validate({MRA_DTS_PLUGIN}), kSchedulerChecks);
}
#endif

#ifdef MRA_PR2ARM_PLUGIN
TEST_CASE("validate: pr2arm with its quickstart experiment passes every check") {
  // The experiment reads the PR2 model from ../shared/data beside the checkout.
  if (!fs::exists(MRA_SOURCE_DIR "/../shared/data/pr2")) return;
  Result r = validate(
      {MRA_PR2ARM_PLUGIN, "--experiment", MRA_SOURCE_DIR "/configs/pr2arm/quickstart.yaml"});
  require_all_pass(r, kDomainChecks);
  CHECK_THAT(r.at("create").detail, Catch::Contains("3 resolution(s) (3, 9, 27)"));
  CHECK_THAT(r.at("space-mask").detail, Catch::Contains("27: "));
}
#endif

TEST_CASE("validate: the plain-C template domain passes every check") {
  Result r = validate({fixture("template_room"), "--experiment", kData + "/room.yaml"});
  require_all_pass(r, kDomainChecks);
  CHECK_THAT(r.at("entry").detail, Catch::Contains("template.room"));
}

TEST_CASE("validate: the correct line fixture passes every check") {
  Result r = validate({fixture("good_line"), "--experiment", kLineYaml, "--samples", "37"});
  require_all_pass(r, kDomainChecks);
  CHECK_THAT(r.at("buffer-bounds").detail, Catch::Contains("37 sampled expansions"));
  CHECK_THAT(r.at("problems").detail,
             Catch::Contains("4 problem(s) loaded") &&
                 Catch::Contains("refuses index 4 with \"no such problem\""));
  CHECK_THAT(r.at("entry").detail, Catch::Contains("ABI 3.2"));
  // Heuristic 1 is twice the distance, inadmissible: only heuristic 0 is held to the rules.
  CHECK_THAT(r.at("consistency").detail, Catch::Contains("heuristic 0"));
  CHECK_THAT(r.at("goal-heuristic").detail, Catch::Contains("each of 4 problem(s)"));
}

TEST_CASE("validate: the correct scheduler fixture passes every check") {
  Result r = validate({fixture("good_scheduler")});
  require_all_pass(r, kSchedulerChecks);
  CHECK_THAT(r.at("feedback").detail, Catch::Contains("returned ok"));
}

// ---- Each broken domain fails exactly its check ------------------------------------------------

TEST_CASE("validate: a plugin built for another ABI major fails entry and the rest is skipped") {
  Result r = validate({fixture("wrong_version"), "--experiment", kLineYaml});
  require_well_formed(r, {"entry", "exports", "remaining checks"});
  INFO(r.describe());
  CHECK(r.at("entry").status == "FAIL");
  CHECK_THAT(r.at("entry").detail,
             Catch::Contains("another ABI major version (plugin ABI 4.2, host ABI 3.2)"));
  CHECK(r.at("exports").status == "PASS");
  CHECK(r.at("remaining checks").status == "WARN");
  CHECK_THAT(r.at("remaining checks").detail, Catch::Contains("skipped"));
  CHECK(r.summary == "1 passed, 1 warned, 1 failed");
}

TEST_CASE("validate: a NaN second heuristic fails heuristic-values") {
  require_only_failure("nan_h1", "heuristic-values",
                       "has heuristic 1 (\"double\") = nan (heuristics must be finite and >= 0)");
}

TEST_CASE("validate: a successor in no space that is not a goal fails space-mask") {
  require_only_failure("mask0_nongoal", "space-mask",
                       "with space mask 0 and no GOAL flag: it lies in no resolution's space");
}

TEST_CASE("validate: successors that claim a coarse space evaluate says they are not in fail") {
  require_only_failure("claimed_coarse", "space-mask",
                       "space mask 3, but evaluate of the same state gives 1");
}

TEST_CASE("validate: a start that lies in no space fails problems") {
  Result r = validate({fixture("start_nowhere"), "--experiment", kLineYaml});
  INFO(r.describe());
  CHECK(r.at("problems").status == "FAIL");
  CHECK_THAT(r.at("problems").detail,
             Catch::Contains("problem 0's start") && Catch::Contains("lies in no space"));
}

TEST_CASE("validate: an entry that is not exported fails entry and exports, with the hint") {
  Result r = validate({fixture("hidden_entry"), "--experiment", kLineYaml});
  require_well_formed(r, {"entry", "exports", "remaining checks"});
  INFO(r.describe());
  const std::string hint = "declare it with MRA_PLUGIN_EXPORT from <mra/abi/plugin.h>";
  CHECK(r.at("entry").status == "FAIL");
  CHECK_THAT(r.at("entry").detail, Catch::Contains("'mra_entry'") && Catch::Contains(hint));
  CHECK(r.at("exports").status == "FAIL");
  CHECK_THAT(r.at("exports").detail,
             Catch::Contains("mra_entry is not exported; nothing is: " + hint));
}

TEST_CASE("validate: a NULL last_error fails create and skips the rest") {
  Result r = validate({fixture("null_last_error"), "--experiment", kLineYaml});
  require_well_formed(r, kDomainChecks);
  INFO(r.describe());
  CHECK(r.at("create").status == "FAIL");
  CHECK_THAT(r.at("create").detail,
             Catch::Contains("the domain vtable has NULL entries: last_error"));
  CHECK(r.at("consistency").detail == "skipped (no domain instance)");
  CHECK(r.code == 1);
}

TEST_CASE("validate: a last_error that says nothing is a warning") {
  Result r = validate({fixture("silent_errors"), "--experiment", kLineYaml});
  require_well_formed(r, kDomainChecks);
  INFO(r.describe());
  CHECK(r.at("problems").status == "WARN");
  CHECK_THAT(r.at("problems").detail,
             Catch::Contains("last_error gave no message after that refusal"));
  CHECK(r.at("consistency").status == "PASS");  // the sampling checks still run
  CHECK(r.code == 0);
}

TEST_CASE("validate: a region goal reached by a snap successor of space mask 0 passes") {
  Result r = validate(
      {MRA_LOADER_LINE_PLUGIN, "--experiment", kData + "/region_snap.yaml", "--samples", "120"});
  require_all_pass(r, kDomainChecks);
  CHECK_THAT(r.at("create").detail, Catch::Contains("2 heuristic(s) (distance, double)"));
  CHECK_THAT(r.at("goal-heuristic").detail, Catch::Contains("reached from each of 3 problem(s)") &&
                                                Catch::Contains("(3 with space mask 0)"));
  CHECK_THAT(r.at("space-mask").detail,
             Catch::Contains("goal successor(s) with space mask 0 (reached, never expanded)"));
}

// ---- The optional extensions -------------------------------------------------------------------

TEST_CASE("validate: the bundled grid2d's extensions hold on every sampled state and edge") {
  Result r =
      validate({MRA_GRID2D_PLUGIN, "--experiment", MRA_SOURCE_DIR "/configs/quickstart.yaml"});
  INFO(r.describe());
  const std::string detail = r.at("extensions").detail;
  CHECK_THAT(detail, Catch::Contains("mra.dense_index/1") &&
                         Catch::Contains("mra.continuous_space/1 (2-D)") &&
                         Catch::Contains("inside the dense box") &&
                         Catch::Contains("lattice edges valid motions"));
}

// The loader's line fixture with one extension configured per case: a good or a broken one.
Result validate_line_extensions(const std::string& domain_config) {
  static int counter = 0;
  const fs::path dir =
      fs::temp_directory_path() /
      ("mra_validate_ext_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::create_directories(dir);
  const fs::path yaml = dir / "experiment.yaml";
  std::ofstream(yaml) << "domain:\n  plugin: mra.test.c_domain\n  config: " << domain_config
                      << "\nproblems: {start: [2, 15], goal: [30, 35]}\n"
                         "planners:\n  - {label: MRA*, algorithm: mra, resolutions: [\"1\", "
                         "\"2\"]}\n";
  Result r = validate({MRA_LOADER_LINE_PLUGIN, "--experiment", yaml.string(), "--samples", "60"});
  fs::remove_all(dir);
  require_well_formed(r, kDomainChecks);
  return r;
}

TEST_CASE("validate: extensions: good ones pass, naming what they offer") {
  {
    Result r = validate_line_extensions("{length: 40}");
    INFO(r.describe());
    CHECK(r.at("extensions").status == "PASS");
    CHECK(r.at("extensions").detail == "no optional extension offered");
  }
  {
    Result r =
        validate_line_extensions("{length: 40, dense_box: 40, post_process: ok, trial_stats: ok}");
    INFO(r.describe());
    CHECK(r.at("extensions").status == "PASS");
    CHECK_THAT(r.at("extensions").detail,
               Catch::Contains("mra.dense_index/1, mra.post_process/1 (lattice and continuous "
                               "paths), mra.trial_stats/1") &&
                   Catch::Contains("inside the dense box") &&
                   Catch::Contains("2 counters read by name") &&
                   Catch::Contains("post-processed 2 lattice and 0 continuous greedy path(s)"));
    CHECK(r.code == 0);
  }
  {
    Result r = validate_line_extensions("{length: 40, trajectory_file: ok}");
    INFO(r.describe());
    CHECK(r.at("extensions").status == "PASS");
    CHECK_THAT(r.at("extensions").detail, Catch::Contains("mra.trajectory_file/1-draft"));
  }
  {
    Result r = validate_line_extensions("{length: 40, post_process: lattice_only}");
    INFO(r.describe());
    CHECK(r.at("extensions").status == "PASS");
    CHECK_THAT(r.at("extensions").detail, Catch::Contains("mra.post_process/1 (lattice paths)"));
  }
}

TEST_CASE("validate: extensions: each broken one fails extensions only, naming what is wrong") {
  const std::pair<const char*, const char*> cases[] = {
      // The box [0, 10) of a line of 40 cells: states leave it.
      {"{length: 40, dense_box: 10}",
       "mra.dense_index/1: state x=15 has word 0 = 15, outside the "
       "box [0, 10) (problem 1)"},
      {"{length: 40, post_process: short_struct}",
       "mra.post_process/1: 'process' lies past struct_size 8 (the host cannot read it)"},
      {"{length: 40, post_process: not_goal}", "problem 0: domain 'mra.test.c_domain' ("},
      {"{length: 40, post_process: not_goal}",
       "post_process: the processed path does not end at a goal"},
      {"{length: 40, post_process: count_past}",
       "post_process: returned 16 states for a path of 15"},
      {"{length: 40, post_process: fail}", "post_process: fixture: post_process fails on purpose"},
      {"{length: 40, trial_stats: bad_name}",
       "trial_stats: stat 1 has no valid name (lowercase letters, digits, '_')"},
      {"{length: 40, trial_stats: nan_value}", "trial_stats: 'problem' is not finite"},
      {"{length: 40, trial_stats: count_65}", "mra.trial_stats/1 is malformed"},
      {"{length: 40, trajectory_file: short_struct}",
       "mra.trajectory_file/1-draft: 'write' lies past struct_size 8 (the host cannot read it)"},
      {"{length: 40, trajectory_file: null_write}", "mra.trajectory_file/1-draft: 'write' is NULL"},
  };
  for (const auto& [config, message] : cases) {
    Result r = validate_line_extensions(config);
    INFO(r.describe());
    for (const std::string& name : kDomainChecks)
      CHECK(r.at(name).status == (name == "extensions" ? "FAIL" : "PASS"));
    CHECK_THAT(r.at("extensions").detail, Catch::Contains(message));
    CHECK(r.code == 1);
  }
}

TEST_CASE("validate: a second exported symbol fails exports") {
  require_only_failure("extra_export", "exports",
                       "exports 2 symbol(s) besides mra_entry: line_debug_calls, line_debug_reset");
}

TEST_CASE("validate: an expand that ignores capacity fails buffer-bounds") {
  require_only_failure("overrun", "buffer-bounds", "with capacity 1 wrote past capacity (count 2");
}

TEST_CASE("validate: successors reordered between calls fail determinism") {
  require_only_failure("nondeterministic", "determinism",
                       "gave different batches on two calls: successor 0: state x=");
}

TEST_CASE("validate: a zero edge cost fails positive-costs") {
  require_only_failure("zero_cost", "positive-costs", "costs 0 (costs must be finite and > 0)");
}

TEST_CASE("validate: a successor outside its resolution's space fails space-mask") {
  require_only_failure("bad_mask", "space-mask", "at resolution 1 (\"2\") produced x=");
}

TEST_CASE("validate: h0(goal) = 1 fails goal-heuristic") {
  require_only_failure("nonzero_goal_h", "goal-heuristic",
                       "has h0 = 1 in the successor batch, expected 0");
}

TEST_CASE("validate: an inflated heuristic fails consistency and names the edge") {
  require_only_failure("inconsistent_h", "consistency", "> c + h0(x=");
  // "h0(x=5) = 3000 > c + h0(x=4) = 1 + 31 = 32 on an edge at resolution 0 ("1")": the numbers
  // are those of a real violating edge out of an inflated cell (every 5th).
  Result r = validate({fixture("inconsistent_h"), "--experiment", kLineYaml});
  int from = -1, to = -1;
  double hs = 0, c = 0, ht = 0, sum = 0;
  REQUIRE(std::sscanf(r.at("consistency").detail.c_str(),
                      "h0(x=%d) = %lf > c + h0(x=%d) = %lf + %lf = %lf", &from, &hs, &to, &c, &ht,
                      &sum) == 6);
  CHECK(from % 5 == 0);
  CHECK(c == std::abs(from - to));
  CHECK(sum == c + ht);
  CHECK(hs > sum);
}

TEST_CASE("validate: a crashing expand fails the checks that expand, and the validator goes on") {
  Result r = validate({fixture("crash_expand"), "--experiment", kLineYaml});
  require_well_formed(r, kDomainChecks);
  INFO(r.describe());
  const std::set<std::string> expanding = {"buffer-bounds",    "determinism", "positive-costs",
                                           "heuristic-values", "space-mask",  "goal-heuristic",
                                           "consistency"};
  for (const std::string& name : kDomainChecks) {
    if (expanding.count(name)) {
      CHECK(r.at(name).status == "FAIL");
      // "crashed with SIGSEGV in expand of state {4} at resolution 1 ("2") with capacity 2"; a
      // sanitizer build reports the fault itself and exits non-zero instead of dying.
      CHECK_THAT(r.at(name).detail, Catch::StartsWith("crashed "));
      CHECK_THAT(r.at(name).detail, Catch::Contains("in expand of state {") &&
                                        Catch::Contains("at resolution 1 (\"2\")"));
    } else {
      CHECK(r.at(name).status == "PASS");
    }
  }
  CHECK(r.code == 1);
  CHECK(r.summary == "6 passed, 0 warned, 7 failed");
}

TEST_CASE("validate: an expand that hangs times out, killed after --timeout") {
  require_only_failure("hang_small_buffer", "buffer-bounds",
                       "timed out after 1 s in expand of state {", {"--timeout", "1"});
}

TEST_CASE(
    "validate: a slow plugin's searches stop at half of --timeout and pass what they covered") {
  // Every expand takes 1 ms and each problem's greedy walk to its goal needs about 900 of them,
  // so the searching checks (goal-heuristic, and post-processing in extensions) cannot try every
  // problem within half of a 4 s timeout. They stop starting work there and pass with what they
  // checked, rather than being killed at the timeout as a hang.
  const fs::path dir =
      fs::temp_directory_path() / ("mra_validate_slow_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path yaml = dir / "slow.yaml";
  std::ofstream(yaml) << "domain:\n  plugin: mra.test.validate.line\n  config: {length: 600}\n"
                         "problems: {kind: fixed, start: [0, 1, 2, 3, 4, 5], goal: [599, 598, "
                         "597, 596, 595, 594]}\n"
                         "planners:\n  - {label: MRA*, algorithm: mra, resolutions: [\"1\", "
                         "\"2\"]}\n";
  Result r = validate(
      {fixture("slow_expand"), "--experiment", yaml.string(), "--timeout", "4", "--samples", "60"});
  fs::remove_all(dir);
  require_all_pass(r, kDomainChecks);
  // Some goal was checked, and the problems left are named.
  CHECK_THAT(r.at("goal-heuristic").detail,
             Catch::StartsWith("h0 = 0 at the goal state reached from each of") &&
                 Catch::Contains("to 5 not checked: half of --timeout (2 s) was spent"));
}

TEST_CASE("validate: a domain's problems are loaded once for all the checks that use them") {
  // An author's large map made every check load all problems again; one child now runs the
  // problem checks one after another on one instance. A crash costs a fresh child (and a load).
  const fs::path log =
      fs::temp_directory_path() / ("mra_validate_loads_" + std::to_string(::getpid()));
  fs::remove(log);
  ::setenv("MRA_TEST_LOAD_LOG", log.string().c_str(), 1);
  Result r = validate({fixture("count_loads"), "--experiment", kLineYaml});
  ::unsetenv("MRA_TEST_LOAD_LOG");
  const std::string loads = read_text(log);
  fs::remove(log);
  require_all_pass(r, kDomainChecks);
  CHECK(loads == "x");
}

// ---- Each broken scheduler fails exactly its check ---------------------------------------------

TEST_CASE("validate: broken schedulers fail exactly their check") {
  struct Case {
    const char* fixture;
    const char* check;
    const char* detail;
  };
  const Case cases[] = {
      {"first_queue", "scheduler-choice", "with only queue 1 non-empty, choose returned 0"},
      {"global_rng", "scheduler-determinism", "two instances seeded 1 chose differently at step"},
      {"feedback_status", "feedback",
       "returned \"internal error\" (feedback fails on purpose), expected ok"},
  };
  for (const Case& c : cases) {
    Result r = validate({fixture(c.fixture)});
    require_well_formed(r, kSchedulerChecks);
    INFO(r.describe());
    for (const std::string& name : kSchedulerChecks) {
      if (name == c.check) {
        CHECK(r.at(name).status == "FAIL");
        CHECK_THAT(r.at(name).detail, Catch::Contains(c.detail));
      } else {
        CHECK(r.at(name).status == "PASS");
      }
    }
  }
}

// ---- Configs and problems ----------------------------------------------------------------------

TEST_CASE("validate: without --experiment the sampling checks are skipped with a warning") {
  SECTION("a domain that takes an empty config") {
    Result r = validate({fixture("good_line")});
    require_well_formed(r, kDomainChecks);
    INFO(r.describe());
    CHECK(r.at("create").status == "PASS");
    CHECK_THAT(r.at("create").detail, Catch::Contains("created with an empty config"));
    CHECK(r.at("problems").status == "WARN");
    CHECK(r.at("consistency").status == "WARN");
    CHECK(r.at("consistency").detail == "skipped (no problems)");
    CHECK(r.code == 0);
  }
  SECTION("a domain that needs a config") {
    Result r = validate({MRA_GRID2D_PLUGIN});
    require_well_formed(r, kDomainChecks);
    INFO(r.describe());
    CHECK(r.at("unknown-ids").status == "PASS");
    CHECK(r.at("create").status == "WARN");
    CHECK_THAT(r.at("create").detail, Catch::StartsWith("create with an empty config failed: ") &&
                                          Catch::EndsWith("; pass --experiment"));
    for (const char* name : {"problems", "buffer-bounds", "consistency"})
      CHECK(r.at(name).detail == "skipped (no domain instance)");
    CHECK(r.at("extensions").detail == "skipped (no domain instance)");
    CHECK(r.summary == "3 passed, 10 warned, 0 failed");
    CHECK(r.code == 0);
  }
}

TEST_CASE("validate: the scheduler config comes from the experiment's mra planner") {
  const fs::path dir =
      fs::temp_directory_path() / ("mra_validate_sched_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path yaml = dir / "experiment.yaml";
  std::ofstream(yaml) << "domain: {plugin: grid2d}\n"
                         "problems: {kind: random}\n"
                         "planners:\n"
                         "  - {label: WA, algorithm: wa}\n"
                         "  - {label: MRA*, algorithm: mra, scheduler: round_robin,\n"
                         "     scheduler_config: {bogus_key: 1}}\n";
  Result r = validate({MRA_ROUND_ROBIN_PLUGIN, "--experiment", yaml.string()});
  fs::remove_all(dir);
  require_well_formed(r, kSchedulerChecks);
  INFO(r.describe());
  CHECK(r.at("create").status == "FAIL");
  CHECK_THAT(r.at("create").detail,
             Catch::Contains("scheduler_config of planner 'MRA*'") && Catch::Contains("bogus_key"));
  CHECK(r.at("feedback").detail == "skipped (no scheduler instance)");
  CHECK(r.code == 1);
}

const std::vector<std::string> kPlannerChecks = {
    "entry", "exports", "unknown-ids", "create", "solve", "expansion-budget", "determinism"};

TEST_CASE("validate: a planner plugin is created against the experiment and solves as trials do") {
  const fs::path dir =
      fs::temp_directory_path() / ("mra_validate_planner_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path yaml = dir / "experiment.yaml";
  {
    std::ofstream map(dir / "open.map");
    map << "type octile\nheight 16\nwidth 16\nmap\n";
    for (int row = 0; row < 16; ++row) map << "................\n";
  }
  std::ofstream(yaml) << "domain: {plugin: grid2d, config: {map: open.map}}\n"
                         "problems: {kind: random, count: 4}\n"
                         "planners:\n"
                         "  - {label: WA, algorithm: wa, weight: 2}\n";
  const std::string engine = std::string(MRA_ENGINE_PLUGIN);
  SECTION("the experiment's planner of the plugin") {
    Result r = validate({engine + "#wa", "--experiment", yaml.string()});
    require_all_pass(r, kPlannerChecks);
    CHECK_THAT(r.at("create").detail, Catch::Contains("planner 'WA' created"));
    CHECK_THAT(r.at("solve").detail, Catch::Contains("3 of 3 problem(s) solved"));
    CHECK_THAT(r.at("expansion-budget").detail, Catch::Contains("after 1 expansion(s)"));
  }
  SECTION("a plugin the experiment does not name runs with an empty configuration") {
    Result r = validate({engine + "#astar", "--experiment", yaml.string()});
    require_all_pass(r, kPlannerChecks);
    CHECK_THAT(r.at("create").detail, Catch::Contains("planner 'astar' created"));
  }
  SECTION("a configuration the planner refuses fails create, naming the key") {
    std::ofstream(yaml) << "domain: {plugin: grid2d, config: {map: open.map}}\n"
                           "problems: {kind: random, count: 4}\n"
                           "planners:\n"
                           "  - {label: A, algorithm: astar, heuristic: nope}\n";
    Result r = validate({engine + "#astar", "--experiment", yaml.string()});
    require_well_formed(r, kPlannerChecks);
    INFO(r.describe());
    CHECK(r.at("create").status == "FAIL");
    CHECK_THAT(r.at("create").detail, Catch::Contains("heuristic 'nope'"));
    CHECK(r.at("solve").detail == "skipped (no planner instance)");
    CHECK(r.code == 1);
  }
  SECTION("without an experiment the planner checks are skipped") {
    Result r = validate({engine + "#astar"});
    require_well_formed(r, {"entry", "exports", "unknown-ids", "create"});
    CHECK(r.at("create").status == "WARN");
  }
  fs::remove_all(dir);
}

TEST_CASE("validate: a file that is not a plugin fails entry and exports") {
  Result r = validate({kLineYaml});
  require_well_formed(r, {"entry", "exports", "remaining checks"});
  INFO(r.describe());
  CHECK(r.at("entry").status == "FAIL");
  CHECK_THAT(r.at("entry").detail, Catch::Contains("cannot load shared object"));
  CHECK(r.at("exports").detail == "not an ELF file");
}

// ---- Bad usage ---------------------------------------------------------------------------------

TEST_CASE("validate: bad usage is one line on stderr and exit code 2") {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const fs::path dir =
      fs::temp_directory_path() / ("mra_validate_usage_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path loop = dir / "loop.so";
  std::error_code ignored;
  fs::remove(loop, ignored);
  fs::create_symlink(loop, loop);
  const Case cases[] = {
      {{"/no/such/plugin.so"}, "mra: /no/such/plugin.so: no such plugin file"},
      {{loop.string()}, "mra: " + loop.string() + ": cannot open plugin file: Too many levels"},
      {{dir.string()}, "mra: " + dir.string() + ": not a regular file"},
      {{}, "mra: validate: missing PLUGIN.so ("},
      {{fixture("good_line"), "--samples", "0"}, "mra: validate: --samples: expected an integer"},
      {{fixture("good_line"), "--timeout", "soon"}, "mra: validate: --timeout: expected a number"},
      {{fixture("good_line"), "--experiment"}, "mra: validate: --experiment: missing value"},
      {{fixture("good_line"), "--bogus"}, "mra: validate: unknown option '--bogus'"},
      {{fixture("good_line"), "--experiment", "/no/such.yaml"},
       "mra: /no/such.yaml: cannot open experiment file"},
  };
  for (const Case& c : cases) {
    Result r = validate(c.args);
    INFO(r.describe());
    CHECK(r.code == 2);
    CHECK(r.lines.empty());
    CHECK_THAT(r.err, Catch::StartsWith(c.message));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  fs::remove_all(dir, ignored);
}
