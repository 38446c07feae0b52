// End-to-end tests of the `mra` host binary. Every case builds its own small world (a 64x64
// map, a scenario file when needed, an experiment YAML) in a fresh temporary directory, runs the
// real executable through /bin/sh with stdout and stderr redirected to files, and checks the exit
// code, both streams and the files written. Cases share nothing, so ctest may run them in
// parallel.
//
// The contract checked for bad input: exactly one line on stderr, starting with "mra: ", naming
// the file (as "FILE:LINE:" where the input has lines) and the offending key, problem or path; a
// non-zero exit; no crash; and no trial recorded.
#include <yaml-cpp/yaml.h>
#include <catch2/catch.hpp>
#include <support/png_text.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

// ---- Small utilities ---------------------------------------------------------------------------

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// The lines of `text`; a final newline does not start an extra, empty line.
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// 1-based number of the first line of `text` that contains `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const std::vector<std::string> lines = split_lines(text);
  for (size_t i = 0; i < lines.size(); ++i)
    if (contains(lines[i], needle)) return static_cast<int>(i) + 1;
  throw std::logic_error("test bug: '" + needle + "' is not in the text");
}

std::string at_line(const fs::path& file, int line) {
  return file.string() + ":" + std::to_string(line) + ":";
}

// Whether `message` contains "FILE:<digits>:".
bool names_file_and_line(const std::string& message, const std::string& file) {
  for (size_t pos = message.find(file + ":"); pos != std::string::npos;
       pos = message.find(file + ":", pos + 1)) {
    size_t i = pos + file.size() + 1, digits = 0;
    while (i < message.size() && std::isdigit(static_cast<unsigned char>(message[i])))
      ++i, ++digits;
    if (digits > 0 && i < message.size() && message[i] == ':') return true;
  }
  return false;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// ---- Running the binary ------------------------------------------------------------------------

struct RunResult {
  std::string command;
  int code = -1;         // exit status, when the process exited
  bool crashed = false;  // killed by a signal
  int signal = 0;
  std::string out, err;

  std::string describe() const {
    std::ostringstream s;
    s << "command: " << command << "\nexit: " << code << (crashed ? " (killed by signal " : "")
      << (crashed ? std::to_string(signal) + ")" : "") << "\n--- stdout ---\n"
      << out << "--- stderr ---\n"
      << err << "--------------";
    return s.str();
  }
};

struct RunEnv {
  std::optional<fs::path> cwd;                            // default: the sandbox root
  std::optional<std::string> plugin_path;                 // MRA_PLUGIN_PATH; unset when absent
  std::vector<std::pair<std::string, std::string>> vars;  // more environment variables
  std::optional<double> kill_after;  // SIGKILL the run after this many seconds (timeout(1))
};

// A fresh temporary directory per test case, removed afterwards (kept when MRA_TEST_KEEP is set,
// for debugging).
class Sandbox {
 public:
  Sandbox() {
    static std::atomic<unsigned> counter{0};
    for (unsigned attempt = 0;; ++attempt) {
      fs::path candidate =
          fs::temp_directory_path() / ("mra_host_cli_" + std::to_string(::getpid()) + "_" +
                                       std::to_string(counter++) + "_" + std::to_string(attempt));
      std::error_code ec;
      if (fs::create_directory(candidate, ec)) {
        root_ = fs::canonical(candidate);
        break;
      }
      if (attempt > 100) throw std::runtime_error("cannot create a temporary directory");
    }
    fs::create_directories(root_ / ".captures");
  }
  ~Sandbox() {
    if (std::getenv("MRA_TEST_KEEP")) return;
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  const fs::path& root() const { return root_; }
  fs::path path(const std::string& relative) const { return root_ / relative; }
  fs::path write(const std::string& relative, const std::string& text) const {
    write_text(path(relative), text);
    return path(relative);
  }

  // Runs `mra ARGS...` in the sandbox (or env.cwd) with MRA_PLUGIN_PATH unset unless given.
  RunResult mra(const std::vector<std::string>& args, const RunEnv& env = {}) {
    std::string command = "exec env -u MRA_PLUGIN_PATH";
    if (env.plugin_path) command += " MRA_PLUGIN_PATH=" + shell_quote(*env.plugin_path);
    for (const auto& [name, value] : env.vars) command += " " + name + "=" + shell_quote(value);
    if (env.kill_after) command += " timeout -s KILL " + std::to_string(*env.kill_after);
    command += " " + shell_quote(MRA_BIN);
    for (const std::string& a : args) command += " " + shell_quote(a);
    return shell(command, env.cwd);
  }

  // Runs a shell command line (that may start mra several times, as GNU parallel does) in the
  // sandbox or `cwd`, capturing its output.
  RunResult shell(const std::string& command_line, const std::optional<fs::path>& cwd = {}) {
    const unsigned n = runs_++;
    const fs::path out = root_ / ".captures" / ("run" + std::to_string(n) + ".out");
    const fs::path err = root_ / ".captures" / ("run" + std::to_string(n) + ".err");
    const std::string command = "cd " + shell_quote((cwd ? *cwd : root_).string()) + " && " +
                                command_line + " </dev/null >" + shell_quote(out.string()) + " 2>" +
                                shell_quote(err.string());
    RunResult r;
    r.command = command;
    const int status = std::system(command.c_str());
    if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
    if (status != -1 && WIFSIGNALED(status)) {
      r.crashed = true;
      r.signal = WTERMSIG(status);
    }
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
  }

 private:
  fs::path root_;
  unsigned runs_ = 0;
};

// ---- The world: a map, scenarios, experiments
// ----------------------------------------------------

constexpr int kSide = 64;

// A 64x64 map with a wall (x = 32, y < 48) that forces detours, a short horizontal wall and a
// block. Everything free is 8-connected without corner cutting.
bool blocked_cell(int x, int y) {
  return (x == 32 && y < 48) || (y == 16 && x >= 40 && x < 60) ||
         (x >= 8 && x < 16 && y >= 40 && y < 44);
}

std::vector<std::string> map_rows() {
  std::vector<std::string> rows;
  for (int y = 0; y < kSide; ++y) {
    std::string row;
    for (int x = 0; x < kSide; ++x) row += blocked_cell(x, y) ? '@' : '.';
    rows.push_back(row);
  }
  return rows;
}

std::string map_text(const std::vector<std::string>& rows, const std::string& type = "type octile",
                     int height = -1, int width = -1) {
  std::string text =
      type + "\nheight " + std::to_string(height >= 0 ? height : static_cast<int>(rows.size())) +
      "\nwidth " + std::to_string(width >= 0 ? width : static_cast<int>(rows[0].size())) +
      "\nmap\n";
  for (const std::string& row : rows) text += row + "\n";
  return text;
}

// Optimal 8-connected cost (1 straight, sqrt 2 diagonal, no corner cutting) on the map above.
double optimal_cost(int sx, int sy, int gx, int gy) {
  const double kSqrt2 = std::sqrt(2.0);
  auto free_at = [](int x, int y) {
    return x >= 0 && y >= 0 && x < kSide && y < kSide && !blocked_cell(x, y);
  };
  std::vector<double> dist(kSide * kSide, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[sy * kSide + sx] = 0;
  open.push({0.0, sy * kSide + sx});
  while (!open.empty()) {
    auto [d, cell] = open.top();
    open.pop();
    if (d > dist[cell]) continue;
    const int x = cell % kSide, y = cell / kSide;
    if (x == gx && y == gy) return d;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !free_at(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && !(free_at(x + dx, y) && free_at(x, y + dy))) continue;
        const double nd = d + (dx != 0 && dy != 0 ? kSqrt2 : 1.0);
        const int next = (y + dy) * kSide + x + dx;
        if (nd < dist[next]) {
          dist[next] = nd;
          open.push({nd, next});
        }
      }
  }
  return -1;
}

struct ScenRow {
  int sx, sy, gx, gy;
  double optimal;  // < 0: compute it
};

std::string scen_text(const std::vector<ScenRow>& rows, const std::string& map_name = "grid.map") {
  std::ostringstream s;
  s << "version 1\n";
  s.precision(17);
  for (const ScenRow& r : rows) {
    double opt = r.optimal >= 0 ? r.optimal : optimal_cost(r.sx, r.sy, r.gx, r.gy);
    s << 0 << '\t' << map_name << '\t' << kSide << '\t' << kSide << '\t' << r.sx << '\t' << r.sy
      << '\t' << r.gx << '\t' << r.gy << '\t' << opt << "\n";
  }
  return s.str();
}

// An experiment file as sections that cases replace or edit.
struct ExperimentYaml {
  std::string head = "name: host_test\nseed: 1\ntime_limit: 5\n";
  std::string domain =
      "domain:\n"
      "  plugin: grid2d\n"
      "  config:\n"
      "    map: grid.map\n"
      "    resolutions: [1, 3, 9]\n";
  std::string problems =
      "problems:\n"
      "  kind: random\n"
      "  count: 3\n"
      "  seed: 7\n";
  std::string planners =
      "planners:\n"
      "  - {label: MRA, algorithm: mra, w1: 2, w2: 2, resolutions: [1, 3, 9]}\n"
      "  - {label: WA, algorithm: wa, weight: 2}\n"
      "  - {label: AStar, algorithm: astar}\n";
  std::string tail;

  std::string text() const { return head + domain + problems + planners + tail; }
};

const std::vector<std::string> kPlanners = {"MRA", "WA", "AStar"};
constexpr size_t kProblems = 3;

// A sandbox with grid.map and exp.yaml written, ready to run.
struct World {
  Sandbox sb;
  ExperimentYaml yaml;
  fs::path exp;  // the experiment file (absolute)
  std::string text;

  World() { sb.write("grid.map", map_text(map_rows())); }

  // Writes the experiment (as `name`, default exp.yaml) and returns its path.
  fs::path write(const std::string& name = "exp.yaml") {
    text = yaml.text();
    exp = sb.write(name, text);
    return exp;
  }
  fs::path write_text(const std::string& yaml_text, const std::string& name = "exp.yaml") {
    text = yaml_text;
    exp = sb.write(name, text);
    return exp;
  }
  RunResult run(std::vector<std::string> extra = {}, const RunEnv& env = {}) {
    std::vector<std::string> args = {"run", exp.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return sb.mra(args, env);
  }
  int line(const std::string& needle) const { return line_of(text, needle); }
  fs::path default_output() const { return sb.path("results/host_test"); }
};

// The bad-input contract. `needles` must all appear in the one error line.
void require_input_error(const RunResult& r, const std::vector<std::string>& needles) {
  INFO(r.describe());
  CHECK_FALSE(r.crashed);
  CHECK(r.code != 0);
  CHECK(r.code != -1);
  const std::vector<std::string> lines = split_lines(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(r.err.back() == '\n');
  const std::string& message = lines[0];
  CHECK(starts_with(message, "mra: "));
  for (const std::string& needle : needles) {
    INFO("expected in the message: " << needle);
    CHECK(contains(message, needle));
  }
  // Nothing ran: no per-trial progress lines and no summary on stdout.
  CHECK_FALSE(contains(r.out, "problem "));
  CHECK_FALSE(contains(r.out, "success"));
}

// require_input_error, and that the message points into `file` at some line, and that no trial
// was recorded in the experiment's default output directory.
void require_experiment_error(const World& w, const RunResult& r,
                              const std::vector<std::string>& needles) {
  require_input_error(r, needles);
  INFO(r.describe());
  CHECK(names_file_and_line(r.err, w.exp.string()));
  CHECK_FALSE(fs::exists(w.default_output() / "trials.jsonl"));
}

// ---- Reading results
// -----------------------------------------------------------------------------

struct Trial {
  std::string raw;
  YAML::Node node;
  std::string key() const {
    return node["planner"].as<std::string>() + "#" + node["problem"].as<std::string>();
  }
};

// Every line of trials.jsonl must be one JSON object with the trial fields.
std::vector<Trial> read_trials(const fs::path& file) {
  REQUIRE(fs::exists(file));
  const std::string text = read_text(file);
  REQUIRE_FALSE(text.empty());
  CHECK(text.back() == '\n');
  std::vector<Trial> trials;
  const std::vector<std::string> lines = split_lines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    INFO(file.string() << " line " << i + 1 << ": " << line);
    REQUIRE_FALSE(line.empty());
    REQUIRE(line.front() == '{');
    REQUIRE(line.back() == '}');
    YAML::Node node;
    REQUIRE_NOTHROW(node = YAML::Load(line));
    REQUIRE(node.IsMap());
    for (const char* field : {"planner", "problem", "status", "time_s", "cost", "expansions",
                              "generated", "path_states"}) {
      INFO("field " << field);
      REQUIRE(node[field]);
    }
    REQUIRE(node["expansions"].IsSequence());
    trials.push_back({line, node});
  }
  return trials;
}

std::map<std::string, Trial> by_key(const std::vector<Trial>& trials) {
  std::map<std::string, Trial> out;
  for (const Trial& t : trials) {
    INFO("duplicate trial " << t.key());
    CHECK(out.emplace(t.key(), t).second);
  }
  return out;
}

void require_good_run(const RunResult& r) {
  INFO(r.describe());
  REQUIRE_FALSE(r.crashed);
  REQUIRE(r.code == 0);
}

// Every (planner, problem) of the default experiment is recorded once and solved.
void require_complete_trials(const fs::path& file) {
  const std::vector<Trial> trials = read_trials(file);
  REQUIRE(trials.size() == kPlanners.size() * kProblems);
  const auto keyed = by_key(trials);
  for (const std::string& planner : kPlanners)
    for (size_t p = 0; p < kProblems; ++p) {
      INFO(planner << " problem " << p);
      CHECK(keyed.count(planner + "#" + std::to_string(p)) == 1);
    }
}

}  // namespace

// =================================================================================================
// Experiment files
// =================================================================================================

TEST_CASE("experiment: invalid YAML syntax", "[host][experiment]") {
  World w;
  const std::string text =
      "name: host_test\n"
      "seed: 1\n"
      "time_limit: 5\n"
      "domain:\n"
      "  plugin: grid2d\n"
      "  config: {map: grid.map, resolutions: [1, 3]\n"
      "problems: {kind: random, count: 3}\n"
      "planners:\n"
      "  - {label: AStar, algorithm: astar}\n";
  w.write_text(text);
  RunResult r = w.run();
  require_experiment_error(w, r, {"invalid YAML"});
  // The unclosed flow mapping opens on line 6; the parser notices at the latest on line 7.
  INFO(r.describe());
  CHECK((contains(r.err, at_line(w.exp, 6)) || contains(r.err, at_line(w.exp, 7))));
}

TEST_CASE("experiment: missing experiment file", "[host][experiment]") {
  Sandbox sb;
  const fs::path missing = sb.path("nope.yaml");
  RunResult r = sb.mra({"run", missing.string()});
  require_input_error(r, {missing.string()});
}

// =================================================================================================
// Domain configuration and maps
// =================================================================================================

// =================================================================================================
// Problems
// =================================================================================================

namespace {
void use_scenario(World& w, const std::string& scen_name = "grid.map.scen") {
  w.yaml.problems =
      "problems:\n"
      "  kind: scenario\n"
      "  file: " +
      scen_name + "\n";
}
}  // namespace

// =================================================================================================
// Plugins
// =================================================================================================

namespace {
void use_domain_plugin(World& w, const std::string& plugin) {
  w.yaml.domain =
      "domain:\n"
      "  plugin: " +
      plugin +
      "\n"
      "  config:\n"
      "    map: grid.map\n";
}
}  // namespace

TEST_CASE("plugins: mra plugins lists the bundled plugins", "[host][plugins]") {
  Sandbox sb;
  RunResult r = sb.mra({"plugins"});
  INFO(r.describe());
  REQUIRE_FALSE(r.crashed);
  REQUIRE(r.code == 0);
  std::map<std::string, std::vector<std::string>> rows;
  for (const std::string& line : split_lines(r.out)) {
    std::istringstream in(line);
    std::vector<std::string> fields{std::istream_iterator<std::string>(in),
                                    std::istream_iterator<std::string>()};
    if (!fields.empty()) rows[fields[0]] = fields;
  }
  REQUIRE(rows.count("grid2d"));
  REQUIRE(rows.count("round_robin"));
  const std::vector<std::string>& grid = rows["grid2d"];
  const std::vector<std::string>& rr = rows["round_robin"];
  REQUIRE(grid.size() == 5);
  REQUIRE(rr.size() == 5);
  CHECK(grid[1] == "domain");
  CHECK(rr[1] == "scheduler");
  CHECK(grid[2] == "0.1.0");
  CHECK(rr[2] == "0.1.0");
  CHECK(grid[3] == "3.2");
  CHECK(rr[3] == "3.2");
  CHECK(fs::equivalent(grid[4], MRA_GRID2D_PLUGIN));
  CHECK(fs::equivalent(rr[4], MRA_ROUND_ROBIN_PLUGIN));
}

TEST_CASE("plugins: columns hold a long reverse-DNS id", "[host][plugins]") {
  World w;
  const fs::path dir = w.sb.path("third party");
  fs::create_directories(dir);
  fs::copy_file(MRA_FIXTURE_LONG_ID, dir / "car_lattice.so");
  RunEnv env;
  env.plugin_path = dir.string();
  RunResult r = w.sb.mra({"plugins"}, env);
  INFO(r.describe());
  REQUIRE(r.code == 0);
  // Every row's kind starts in the header's kind column.
  const std::vector<std::string> lines = split_lines(r.out);
  REQUIRE_FALSE(lines.empty());
  const size_t kind_column = lines[0].find("kind");
  bool listed = false;
  for (const std::string& line : lines) {
    if (line.empty() || line[0] == ' ' || starts_with(line, "(broken)")) continue;
    INFO(line);
    listed |= starts_with(line, "org.thirdparty.car_lattice_with_trailer ");
    if (line != lines[0])
      CHECK((line.compare(kind_column, 6, "domain") == 0 ||
             line.compare(kind_column, 9, "scheduler") == 0 ||
             line.compare(kind_column, 7, "planner") == 0));
  }
  CHECK(listed);
}

TEST_CASE("plugins: one library of a domain and a scheduler serves one experiment",
          "[host][plugins][library]") {
  World w;
  const fs::path dir = w.sb.path("pair");
  fs::create_directories(dir);
  const fs::path file = dir / "pair.so";
  fs::copy_file(MRA_FIXTURE_DOMAIN_AND_SCHEDULER, file);
  RunEnv env;
  env.plugin_path = dir.string();
  // mra plugins: one line per plugin of the file, each with its kind; --verbose adds the keys.
  RunResult listed = w.sb.mra({"plugins", "--verbose"}, env);
  INFO(listed.describe());
  REQUIRE(listed.code == 0);
  std::map<std::string, std::string> rows;
  for (const std::string& line : split_lines(listed.out))
    if (contains(line, file.string())) rows[line.substr(0, line.find(' '))] = line;
  REQUIRE(rows.size() == 2);
  CHECK(contains(rows["mra.test.pair_domain"], " domain "));
  CHECK(contains(rows["mra.test.pair_scheduler"], " scheduler "));
  CHECK(contains(listed.out, "    length (integer, sweeps, default 64): cells in the line\n"));
  CHECK(contains(listed.out, "    log_reset (boolean, default false): log what reset is told\n"));
  // One experiment: the domain by its id, the scheduler of the same file by FILE#ID.
  w.yaml.domain = "domain:\n  plugin: mra.test.pair_domain\n  config:\n    length: 64\n";
  w.yaml.problems = "problems: {start: [0, 30], goal: [40, 50]}\n";
  w.yaml.planners = "planners:\n  - {label: MRA, algorithm: mra, w1: 2, w2: 2, scheduler: '" +
                    file.string() +
                    "#mra.test.pair_scheduler', scheduler_config: {log_reset: true}}\n";
  w.write();
  RunResult r = w.run({"--jobs", "1"}, env);
  require_good_run(r);
  INFO(r.describe());
  // The scheduler's lines name it and its planner; its reset saw the domain's names.
  CHECK(contains(r.out + r.err,
                 "plugin scheduler 'mra.test.pair_scheduler' of planner 'MRA' "
                 "(MRA problem 0): warning: reset: 2 queues, w2 2, variant alg1: "
                 "q0 resolution '1' (0) heuristic 'distance' (0) weight 2; "
                 "q1 resolution '2' (1) heuristic 'distance' (0) weight 2"));
  const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
  REQUIRE(trials.size() == 2);
  for (const auto& [key, trial] : trials) CHECK(trial.node["status"].as<std::string>() == "solved");
  YAML::Node plugins = YAML::LoadFile((w.default_output() / "plugins.json").string());
  REQUIRE(plugins.size() == 3);  // the domain, the planner, the scheduler
  CHECK(plugins[0]["id"].as<std::string>() == "mra.test.pair_domain");
  CHECK(plugins[2]["id"].as<std::string>() == "mra.test.pair_scheduler");
  CHECK(fs::equivalent(plugins[0]["path"].as<std::string>(), plugins[2]["path"].as<std::string>()));
}

TEST_CASE("plugins: a file with bad descriptors is listed as broken, in one line",
          "[host][plugins][descriptors]") {
  World w;
  const fs::path dir = w.sb.path("bad");
  fs::create_directories(dir);
  fs::copy_file(MRA_FIXTURE_DUPLICATE_ID, dir / "dup.so");
  RunEnv env;
  env.plugin_path = dir.string();
  RunResult listed = w.sb.mra({"plugins"}, env);
  INFO(listed.describe());
  REQUIRE(listed.code == 0);
  CHECK(contains(listed.out, "(broken)"));
  CHECK(contains(listed.out,
                 "    malformed descriptors: plugin id "
                 "'mra.test.descriptors_duplicate_id' is listed twice"));
  w.yaml.domain = "domain:\n  plugin: " + (dir / "dup.so").string() + "\n";
  w.write();
  require_input_error(w.run({}, env), {(dir / "dup.so").string(), "listed twice"});
}

TEST_CASE("plugins: libraries that are no plugin on the path are known without loading them",
          "[host][plugins]") {
  World w;
  const fs::path dir = w.sb.path("libs");
  fs::create_directories(dir);
  // Each constructor takes 3 s: probing the ten in children would take 30 s a run.
  for (int i = 0; i < 10; ++i)
    fs::copy_file(MRA_FIXTURE_NO_ENTRY_SLOW, dir / ("libother" + std::to_string(i) + ".so"));
  RunEnv env;
  env.plugin_path = dir.string();
  env.kill_after = 60;
  w.write();
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r = w.run({"--quiet"}, env);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  require_good_run(r);
  CHECK(seconds < 10);
  RunResult listed = w.sb.mra({"plugins"}, env);
  INFO(listed.describe());
  CHECK(contains(listed.out, "libother0.so"));
  CHECK(contains(listed.out, "does not export the entry symbol"));
}

TEST_CASE("plugins: MRA_PLUGIN_PATH adds a directory", "[host][plugins]") {
  World w;
  const fs::path dir = w.sb.path("extra plugins");  // a space, to check quoting nowhere breaks
  fs::create_directories(dir);
  fs::copy_file(MRA_FIXTURE_FAIL_CREATE, dir / "fail_create.so");
  fs::copy_file(MRA_FIXTURE_NO_ENTRY, dir / "no_entry.so");
  fs::copy_file(MRA_FIXTURE_ABI_MAJOR, dir / "abi_major.so");
  RunEnv env;
  env.plugin_path = dir.string();

  SECTION("mra plugins lists the good plugin and reports the bad ones") {
    RunResult r = w.sb.mra({"plugins", "--verbose"}, env);
    INFO(r.describe());
    REQUIRE_FALSE(r.crashed);
    REQUIRE(r.code == 0);
    bool listed = false;
    for (const std::string& line : split_lines(r.out))
      if (starts_with(line, "test.fail_create ")) {
        listed = true;
        CHECK(contains(line, "domain"));
        CHECK(contains(line, "9.8.7"));
        CHECK(contains(line, " 3.2 "));
        CHECK(contains(line, (dir / "fail_create.so").string()));
      }
    CHECK(listed);
    CHECK(contains(r.out, "grid2d"));  // the bundled directory is still searched
    CHECK(contains(r.out, "searched: " + dir.string()));
    // Each broken file is listed as broken, with its reason on the next line; stderr says how
    // many there were.
    const std::vector<std::string> out = split_lines(r.out);
    std::map<std::string, std::string> broken;  // path -> reason
    for (size_t i = 0; i + 1 < out.size(); ++i)
      // Columns: id 22, kind 11, version 10, abi 6, then the path (which may hold spaces).
      if (starts_with(out[i], "(broken)")) broken[out[i].substr(49)] = out[i + 1];
    REQUIRE(broken.size() == 2);
    CHECK(contains(broken[(dir / "no_entry.so").string()], "mra_entry"));
    CHECK(contains(broken[(dir / "no_entry.so").string()], "MRA_PLUGIN_EXPORT"));
    CHECK(contains(broken[(dir / "abi_major.so").string()], "plugin ABI 1.0, host ABI 3.2"));
    CHECK(split_lines(r.err) ==
          std::vector<std::string>{"mra: 2 plugin file(s) are broken (listed above)"});
  }

  SECTION("an experiment finds a plugin there by id") {
    use_domain_plugin(w, "test.fail_create");
    w.write();
    RunResult r = w.run({}, env);
    require_experiment_error(w, r, {"fail_create fixture refuses config key 'map'"});
    // Without the variable, the id is unknown.
    RunResult without = w.run();
    require_experiment_error(w, without, {"'test.fail_create'"});
  }
}

// =================================================================================================
// Command line
// =================================================================================================

TEST_CASE("cli: --version", "[host][cli]") {
  Sandbox sb;
  RunResult r = sb.mra({"--version"});
  INFO(r.describe());
  REQUIRE_FALSE(r.crashed);
  CHECK(r.code == 0);
  CHECK(r.out == std::string("mra ") + MRA_EXPECTED_VERSION + " (commit " + MRA_EXPECTED_COMMIT +
                     ", plugin ABI 3.2)\n");
  CHECK_FALSE(std::string(MRA_EXPECTED_COMMIT).empty());
  CHECK(r.err.empty());
}

TEST_CASE("cli: unknown command gives usage", "[host][cli]") {
  Sandbox sb;
  RunResult r = sb.mra({"bogus"});
  INFO(r.describe());
  REQUIRE_FALSE(r.crashed);
  CHECK(r.code != 0);
  CHECK(starts_with(r.err, "mra: "));
  CHECK(contains(r.err, "'bogus'"));
  CHECK(contains(r.err + r.out, "usage: mra"));
}

TEST_CASE("cli: no arguments gives usage and fails", "[host][cli]") {
  Sandbox sb;
  RunResult r = sb.mra({});
  INFO(r.describe());
  REQUIRE_FALSE(r.crashed);
  CHECK(r.code != 0);
  CHECK(contains(r.err + r.out, "usage: mra"));
}

TEST_CASE("cli: --help succeeds", "[host][cli]") {
  Sandbox sb;
  RunResult r = sb.mra({"--help"});
  INFO(r.describe());
  REQUIRE_FALSE(r.crashed);
  CHECK(r.code == 0);
  CHECK(contains(r.out, "usage: mra"));
}

TEST_CASE("cli: run without an experiment", "[host][cli]") {
  Sandbox sb;
  RunResult r = sb.mra({"run"});
  require_input_error(r, {"EXPERIMENT.yaml"});
}

TEST_CASE("cli: run with an unknown option", "[host][cli]") {
  World w;
  w.write();
  RunResult r = w.run({"--frobnicate"});
  require_input_error(r, {"--frobnicate"});
  CHECK_FALSE(fs::exists(w.default_output()));
}

// Every command's options, as its --help lists them (the same table the parser reads).
const std::vector<std::pair<std::string, std::vector<std::string>>> kCommandOptions = {
    {"run",
     {"--output", "--resume", "--retry-failed", "--jobs", "--shard", "--quiet", "--log-level",
      "--report", "--help"}},
    {"merge", {"--output", "--help"}},
    {"report",
     {"--output", "--ompl-log", "--reference", "--slice", "--formats", "--no-plots", "--help"}},
    {"plugins", {"--verbose", "--help"}},
    {"validate", {"--experiment", "--samples", "--timeout", "--help"}}};

TEST_CASE("cli: every command answers --help and -h with all its options", "[host][cli]") {
  Sandbox sb;
  for (const auto& [command, options] : kCommandOptions)
    for (const std::string flag : {"--help", "-h"}) {
      INFO(command << " " << flag);
      RunResult r = sb.mra({command, flag});
      INFO(r.describe());
      REQUIRE_FALSE(r.crashed);
      CHECK(r.code == 0);
      CHECK(r.err.empty());
      CHECK(starts_with(r.out, "usage: mra " + command + " "));
      for (const std::string& option : options) {
        INFO("expected in the help: " << option);
        CHECK(contains(r.out, option));
      }
    }
}

TEST_CASE("cli: the top-level usage lists every command", "[host][cli]") {
  Sandbox sb;
  RunResult r = sb.mra({"--help"});
  INFO(r.describe());
  REQUIRE(r.code == 0);
  for (const auto& [command, options] : kCommandOptions) {
    INFO(command);
    CHECK(contains(r.out, "\n  " + command + " "));
  }
  // Each command's summary, `help`'s too, starts in one column.
  std::istringstream lines(r.out);
  std::set<size_t> columns;
  size_t rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  ", 0) != 0 || line.rfind("  --", 0) == 0) continue;
    const size_t gap = line.find("  ", 2);
    REQUIRE(gap != std::string::npos);
    columns.insert(line.find_first_not_of(' ', gap));
    ++rows;
  }
  CHECK(rows == kCommandOptions.size() + 1);
  CHECK(columns.size() == 1);
}

TEST_CASE("cli: an unknown option names the command and suggests the nearest", "[host][cli]") {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"run", "x.yaml", "--job", "2"}, "mra: run: unknown option '--job'; did you mean '--jobs'?"},
      {{"run", "x.yaml", "--outptu", "o"},
       "mra: run: unknown option '--outptu'; did you mean '--output'?"},
      {{"report", "d", "--refrence", "A"},
       "mra: report: unknown option '--refrence'; did you mean '--reference'?"},
      {{"report", "d", "--no-plot"},
       "mra: report: unknown option '--no-plot'; did you mean '--no-plots'?"},
      {{"merge", "a", "--ouput", "o"},
       "mra: merge: unknown option '--ouput'; did you mean '--output'?"},
      {{"plugins", "--verbos"},
       "mra: plugins: unknown option '--verbos'; did you mean '--verbose'?"},
      {{"validate", "p.so", "--sample", "3"},
       "mra: validate: unknown option '--sample'; did you mean '--samples'?"},
      // Nothing near: no suggestion.
      {{"run", "x.yaml", "--frobnicate"}, "mra: run: unknown option '--frobnicate'"},
      // Abbreviations are refused, as the help spells every option in full.
      {{"run", "x.yaml", "--out", "o"},
       "mra: run: unknown option '--out'; did you mean '--output'?"},
  };
  Sandbox sb;
  for (const Case& c : cases) {
    RunResult r = sb.mra(c.args);
    INFO(r.describe());
    CHECK(r.code == 2);
    CHECK(r.err == c.message + "\n");
    CHECK(r.out.empty());
  }
}

TEST_CASE("cli: report and validate read the options the help lists", "[host][cli]") {
  Sandbox sb;
  // report: the forms the table accepts reach the report (here: a folder that is not an output).
  RunResult r = sb.mra({"report", "missing_dir", "--reference=A", "--no-plots", "-o", "r"});
  INFO(r.describe());
  CHECK(r.code == 2);
  CHECK(contains(r.err, "missing_dir"));
  CHECK_FALSE(contains(r.err, "unknown option"));
  // validate: --samples=N is forwarded and checked by validate itself.
  RunResult v = sb.mra({"validate", "p.so", "--samples=zero"});
  INFO(v.describe());
  CHECK(v.code == 2);
  CHECK(contains(v.err, "--samples"));
  CHECK(contains(v.err, "zero"));
}

TEST_CASE("cli: a bad shard from Slurm names the Slurm variables", "[host][cli]") {
  World w;
  w.write();
  struct Case {
    std::vector<std::pair<std::string, std::string>> vars;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {{{"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_COUNT", "4"}},
       {"SLURM_ARRAY_TASK_ID=7", "SLURM_ARRAY_TASK_COUNT=4", "shard 7/4"}},
      {{{"SLURM_ARRAY_TASK_ID", "3"},
        {"SLURM_ARRAY_TASK_COUNT", "4"},
        {"SLURM_ARRAY_TASK_MIN", "5"}},
       {"SLURM_ARRAY_TASK_ID=3", "SLURM_ARRAY_TASK_MIN=5"}},
      {{{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}},
       {"SLURM_ARRAY_TASK_ID=x", "whole numbers"}},
      {{{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "4z"}},
       {"SLURM_ARRAY_TASK_COUNT=4z", "whole numbers"}},
  };
  for (const Case& c : cases) {
    RunEnv env;
    env.vars = c.vars;
    RunResult r = w.run({}, env);
    require_input_error(r, c.needles);
    CHECK_FALSE(contains(r.err, "--shard"));
  }
  // --shard given: the option is named.
  RunResult r = w.run({"--shard", "4/4"});
  require_input_error(r, {"--shard", "'4/4'"});
}

// =================================================================================================
// Good runs
// =================================================================================================

TEST_CASE("console: times with three significant digits and a summary that holds long labels",
          "[host][run]") {
  World w;
  const std::string label = "MRA-w1_2-w2_2-with-a-long-label";
  w.yaml.planners = "planners:\n  - {label: " + label +
                    ", algorithm: mra, w1: 2, w2: 2, resolutions: [1, 3, 9]}\n"
                    "  - {label: AStar, algorithm: astar}\n";
  w.write();
  RunResult r = w.run();
  INFO(r.describe());
  REQUIRE(r.code == 0);
  // A time: three significant digits and a unit, e.g. "21.4 µs", "2.10 ms", "1.25 s".
  const std::regex time(R"((^| )([0-9]\.[0-9]{2}|[0-9]{2}\.[0-9]|[0-9]{3}) (µs|ms|s)( |$))");
  size_t trial_lines = 0;
  std::set<size_t> status_columns;  // where " solved " stands on each trial line
  std::vector<std::string> summary;
  bool in_summary = false;
  for (const std::string& line : split_lines(r.out)) {
    CHECK_FALSE(contains(line, "0.0000"));
    if (starts_with(line, "  problem ")) {
      ++trial_lines;
      INFO(line);
      CHECK(std::regex_search(line, time));
      status_columns.insert(line.find(" solved "));
    }
    if (starts_with(line, "planner ")) in_summary = true;
    if (in_summary) summary.push_back(line);
  }
  CHECK(trial_lines == 2 * kProblems);
  // The trial lines' planner column holds the long label too: their statuses line up.
  CHECK(status_columns.size() == 1);
  REQUIRE(summary.size() >= 5);
  // The planner column holds the long label: every row's success column ends where the header's
  // does, and the label is whole.
  const size_t success_end = summary[0].find("success") + std::string("success").size();
  for (size_t k = 1; k <= 2; ++k) {
    INFO(summary[k]);
    CHECK(summary[k].find('%') + 1 == success_end);
    CHECK(std::regex_search(summary[k], time));
  }
  CHECK(starts_with(summary[1], label + " "));
  CHECK(contains(r.out, "means and medians: over each planner's solved trials"));
}

TEST_CASE("run: trials, summary.csv and the summary table", "[host][run]") {
  World w;
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  INFO(r.describe());
  for (const std::string& line : split_lines(r.err)) CHECK(starts_with(line, "progress: "));

  const fs::path out = w.default_output();
  const std::vector<Trial> trials = read_trials(out / "trials.jsonl");
  REQUIRE(trials.size() == kPlanners.size() * kProblems);
  const auto keyed = by_key(trials);
  for (size_t p = 0; p < kProblems; ++p) {
    std::map<std::string, YAML::Node> row;
    for (const std::string& planner : kPlanners) {
      const std::string key = planner + "#" + std::to_string(p);
      INFO(key);
      REQUIRE(keyed.count(key));
      const YAML::Node& n = keyed.at(key).node;
      CHECK(n["status"].as<std::string>() == "solved");
      CHECK(n["time_s"].as<double>() >= 0);
      CHECK(n["cost"].as<double>() > 0);
      CHECK(n["expansions"].size() >= 1);
      CHECK(n["generated"].as<uint64_t>() > 0);
      CHECK(n["path_states"].as<uint64_t>() >= 2);
      row[planner] = n;
    }
    // Same problem for every planner, and the costs respect the suboptimality bounds.
    const double astar = row["AStar"]["cost"].as<double>();
    CHECK(row["MRA"]["start"].as<std::string>() == row["AStar"]["start"].as<std::string>());
    CHECK(row["WA"]["goal"].as<std::string>() == row["AStar"]["goal"].as<std::string>());
    CHECK(row["WA"]["cost"].as<double>() >= astar - 1e-9);
    CHECK(row["WA"]["cost"].as<double>() <= 2 * astar + 1e-9);
    CHECK(row["MRA"]["cost"].as<double>() >= astar - 1e-9);
    CHECK(row["MRA"]["cost"].as<double>() <= 4 * astar + 1e-9);
  }

  const std::vector<std::string> csv = split_lines(read_text(out / "summary.csv"));
  REQUIRE(csv.size() == 1 + kPlanners.size());
  CHECK(starts_with(csv[0], "planner,"));
  for (size_t i = 0; i < kPlanners.size(); ++i) {
    INFO(csv[i + 1]);
    CHECK(starts_with(csv[i + 1], kPlanners[i] + ",3,3,"));
  }

  // The table: a header and one row per planner, each with a 100% success rate.
  const std::vector<std::string> lines = split_lines(r.out);
  auto header = std::find_if(lines.begin(), lines.end(), [](const std::string& l) {
    return starts_with(l, "planner") && contains(l, "success");
  });
  REQUIRE(header != lines.end());
  for (size_t i = 0; i < kPlanners.size(); ++i) {
    REQUIRE(header + 1 + i < lines.end());
    const std::string& line = *(header + 1 + i);
    INFO(line);
    CHECK(starts_with(line, kPlanners[i] + " "));
    CHECK(contains(line, "100.0%"));
  }
}

TEST_CASE("run: summary.csv quotes labels with commas and quotes", "[host][run]") {
  World w;
  w.yaml.planners =
      "planners:\n"
      "  - {label: 'MRA, fast', algorithm: mra, w1: 2, w2: 2}\n"
      "  - {label: 'A* \"opt\"', algorithm: astar}\n";
  w.write();
  RunResult r = w.run({"--quiet"});
  require_good_run(r);
  const std::vector<std::string> csv = split_lines(read_text(w.default_output() / "summary.csv"));
  REQUIRE(csv.size() == 3);
  INFO(csv[1] << "\n" << csv[2]);
  CHECK(starts_with(csv[1], "\"MRA, fast\",3,3,"));
  CHECK(starts_with(csv[2], "\"A* \"\"opt\"\"\",3,3,"));
  // The reference column names the first mra planner, quoted the same way.
  CHECK(contains(csv[2], ",\"MRA, fast\","));
}

TEST_CASE("run: --quiet prints only the summary", "[host][run]") {
  World w;
  w.write();
  RunResult r = w.run({"--quiet"});
  require_good_run(r);
  INFO(r.describe());
  CHECK_FALSE(contains(r.out, "problem   0"));
  CHECK(contains(r.out, "success"));
  require_complete_trials(w.default_output() / "trials.jsonl");
}

TEST_CASE("run: --report writes the campaign's report when it ends", "[host][run]") {
  World w;
  w.write();
  RunResult r = w.run({"--quiet", "--report"});
  require_good_run(r);
  require_complete_trials(w.default_output() / "trials.jsonl");
  const fs::path report = w.default_output() / "report";
  const std::string md = read_text(report / "report.md");
  INFO(r.describe() << "\n" << md);
  // One table row per planner, from this run's records.
  for (const std::string& planner : kPlanners) CHECK(contains(md, "| " + planner + " |"));
  const std::vector<std::string> csv = split_lines(read_text(report / "tables.csv"));
  CHECK(csv.size() == 1 + kPlanners.size());
  // The OMPL log carries what the campaign's manifest recorded: the workers' memory limit and
  // the experiment's seed, not zeros.
  const YAML::Node manifest = YAML::LoadFile((w.default_output() / "manifest.json").string());
  const uint64_t limit = manifest["memory_limit_bytes"].as<uint64_t>();
#ifndef MRA_TEST_SANITIZED
  CHECK(limit >= (1ull << 30));  // the default: 3/4 of the memory for one worker, at least 1 GiB
#endif
  std::string log;
  for (const auto& entry : fs::directory_iterator(report / "ompl")) log = read_text(entry.path());
  INFO(log);
  std::ostringstream megabytes;
  megabytes << std::setprecision(10) << double(limit) / (1024.0 * 1024.0) << " MB per run\n";
  CHECK(contains(log, "\n" + megabytes.str()));
  CHECK(contains(log, "\n1 is the random seed\n"));
}

TEST_CASE("run: the same seed gives the same trials and another seed other problems",
          "[host][run]") {
  World w;
  w.write();
  RunResult a = w.run({"--output", w.sb.path("a").string()});
  RunResult b = w.run({"--output", w.sb.path("b").string()});
  require_good_run(a);
  require_good_run(b);
  const auto ta = by_key(read_trials(w.sb.path("a/trials.jsonl")));
  const auto tb = by_key(read_trials(w.sb.path("b/trials.jsonl")));
  REQUIRE(ta.size() == kPlanners.size() * kProblems);
  REQUIRE(tb.size() == ta.size());
  for (const auto& [key, trial] : ta) {
    INFO(key);
    REQUIRE(tb.count(key));
    const YAML::Node& x = trial.node;
    const YAML::Node& y = tb.at(key).node;
    CHECK(x["start"].as<std::string>() == y["start"].as<std::string>());
    CHECK(x["goal"].as<std::string>() == y["goal"].as<std::string>());
    CHECK(x["status"].as<std::string>() == y["status"].as<std::string>());
    CHECK(x["cost"].as<std::string>() == y["cost"].as<std::string>());
    CHECK(x["total_expansions"].as<std::string>() == y["total_expansions"].as<std::string>());
    CHECK(x["generated"].as<std::string>() == y["generated"].as<std::string>());
    CHECK(x["path_states"].as<std::string>() == y["path_states"].as<std::string>());
    std::vector<uint64_t> ex, ey;
    for (const auto& e : x["expansions"]) ex.push_back(e.as<uint64_t>());
    for (const auto& e : y["expansions"]) ey.push_back(e.as<uint64_t>());
    CHECK(ex == ey);
  }

  // Another problems seed draws other problems.
  w.yaml.problems =
      "problems:\n"
      "  kind: random\n"
      "  count: 3\n"
      "  seed: 8\n";
  w.write();
  RunResult c = w.run({"--output", w.sb.path("c").string()});
  require_good_run(c);
  const auto tc = by_key(read_trials(w.sb.path("c/trials.jsonl")));
  std::set<std::string> problems_a, problems_c;
  for (const auto& [key, trial] : ta)
    problems_a.insert(trial.node["start"].as<std::string>() + trial.node["goal"].as<std::string>());
  for (const auto& [key, trial] : tc)
    problems_c.insert(trial.node["start"].as<std::string>() + trial.node["goal"].as<std::string>());
  CHECK(problems_a.size() == kProblems);
  CHECK(problems_c.size() == kProblems);
  CHECK(problems_a != problems_c);
}

TEST_CASE("run: seed_label gives a planner another's trial seeds, and a DTS search its choices",
          "[host][run]") {
  // DTS draws its choices from the trial seed, which derives from the label: A and B (the same
  // planner) search differently; C (seed_label: A) as A does, and so does AMRA* flat's first
  // iteration (its first weights are A's), whose search is MRA*'s.
  World w;
  w.yaml.planners =
      "planners:\n"
      "  - {label: A, algorithm: mra, w1: 4, w2: 4, resolutions: [1, 3, 9], scheduler: dts}\n"
      "  - {label: B, algorithm: mra, w1: 4, w2: 4, resolutions: [1, 3, 9], scheduler: dts}\n"
      "  - {label: C, algorithm: mra, w1: 4, w2: 4, resolutions: [1, 3, 9], scheduler: dts,\n"
      "     seed_label: A}\n"
      "  - {label: F, algorithm: amra, inflate_anchor: false, w1: [4, 1], w2: [4, 1],\n"
      "     resolutions: [1, 3, 9], scheduler: dts, seed_label: A}\n";
  w.yaml.problems =
      "problems:\n"
      "  kind: random\n"
      "  count: 6\n"
      "  seed: 7\n";
  w.write();
  RunResult r = w.run({"--quiet"});
  require_good_run(r);
  const auto t = by_key(read_trials(w.default_output() / "trials.jsonl"));
  REQUIRE(t.size() == 24);
  auto expansions = [](const YAML::Node& n) {
    std::vector<uint64_t> v;
    for (const auto& e : n["expansions"]) v.push_back(e.as<uint64_t>());
    return v;
  };
  int differs = 0;
  for (int p = 0; p < 6; ++p) {
    const std::string k = "#" + std::to_string(p);
    INFO("problem " << p);
    const YAML::Node &a = t.at("A" + k).node, &b = t.at("B" + k).node, &c = t.at("C" + k).node,
                     &f = t.at("F" + k).node;
    REQUIRE(a["status"].as<std::string>() == "solved");
    CHECK(c["seed"].as<uint64_t>() == a["seed"].as<uint64_t>());
    CHECK(f["seed"].as<uint64_t>() == a["seed"].as<uint64_t>());
    CHECK(b["seed"].as<uint64_t>() != a["seed"].as<uint64_t>());
    CHECK(expansions(c) == expansions(a));
    CHECK(c["cost"].as<std::string>() == a["cost"].as<std::string>());
    REQUIRE(f["solutions"].size() >= 1);
    CHECK(f["solutions"][0]["expansions"].as<uint64_t>() == a["total_expansions"].as<uint64_t>());
    CHECK(f["solutions"][0]["cost"].as<double>() == a["cost"].as<double>());
    differs += expansions(b) != expansions(a);
  }
  // The seed matters on these problems: without seed_label the same planner searches otherwise.
  CHECK(differs > 0);
}

TEST_CASE("run: --output overrides the experiment's output", "[host][run]") {
  World w;
  w.yaml.head = "name: host_test\nseed: 1\ntime_limit: 5\noutput: from_yaml\n";
  w.write();

  SECTION("the experiment's output is relative to its file") {
    RunResult r = w.run();
    require_good_run(r);
    require_complete_trials(w.sb.path("from_yaml/trials.jsonl"));
  }
  SECTION("an absolute --output") {
    RunResult r = w.run({"--output", w.sb.path("override").string()});
    require_good_run(r);
    require_complete_trials(w.sb.path("override/trials.jsonl"));
    CHECK(fs::exists(w.sb.path("override/summary.csv")));
    CHECK_FALSE(fs::exists(w.sb.path("from_yaml")));
  }
  SECTION("a relative --output is relative to the working directory") {
    fs::create_directories(w.sb.path("cwd"));
    RunEnv env;
    env.cwd = w.sb.path("cwd");
    RunResult r = w.run({"--output", "rel_out"}, env);
    require_good_run(r);
    require_complete_trials(w.sb.path("cwd/rel_out/trials.jsonl"));
    CHECK_FALSE(fs::exists(w.sb.path("from_yaml")));
  }
  SECTION("an empty --output is refused, not taken for the experiment's") {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"run", w.exp.string(), "--output", ""},
          std::vector<std::string>{"merge", "from_yaml", "--output", ""}}) {
      INFO(args[0]);
      require_input_error(w.sb.mra(args), {args[0] + ": --output: empty"});
      CHECK_FALSE(fs::exists(w.sb.path("from_yaml")));
    }
  }
}

TEST_CASE("run: relative paths in the experiment resolve against its directory", "[host][run]") {
  Sandbox sb;
  sb.write("project/maps/grid.map", map_text(map_rows()));
  sb.write("project/scens/grid.map.scen",
           scen_text({{1, 1, 60, 60, -1}, {5, 60, 60, 5, -1}, {40, 10, 20, 10, -1}}));
  ExperimentYaml y;
  y.head = "name: host_test\nseed: 1\ntime_limit: 5\noutput: results/rel\n";
  y.domain =
      "domain:\n"
      "  plugin: grid2d\n"
      "  config:\n"
      "    map: maps/grid.map\n"
      "    resolutions: [1, 3, 9]\n";
  y.problems =
      "problems:\n"
      "  kind: scenario\n"
      "  file: scens/grid.map.scen\n";
  sb.write("project/exp.yaml", y.text());
  fs::create_directories(sb.path("elsewhere"));
  RunEnv env;
  env.cwd = sb.path("elsewhere");
  RunResult r = sb.mra({"run", "../project/exp.yaml"}, env);
  require_good_run(r);
  require_complete_trials(sb.path("project/results/rel/trials.jsonl"));
  CHECK(fs::exists(sb.path("project/results/rel/summary.csv")));
  CHECK_FALSE(fs::exists(sb.path("elsewhere/results")));
}

TEST_CASE("run: scenario problems carry their optimum and astar reaches it", "[host][run]") {
  World w;
  const std::vector<ScenRow> rows = {{1, 1, 60, 60, -1}, {5, 60, 60, 5, -1}, {40, 10, 20, 10, -1}};
  w.sb.write("grid.map.scen", scen_text(rows));
  use_scenario(w);
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
  REQUIRE(trials.size() == kPlanners.size() * rows.size());
  for (size_t p = 0; p < rows.size(); ++p) {
    const double optimum = optimal_cost(rows[p].sx, rows[p].sy, rows[p].gx, rows[p].gy);
    INFO("problem " << p << " optimum " << optimum);
    REQUIRE(optimum > 0);
    const YAML::Node& astar = trials.at("AStar#" + std::to_string(p)).node;
    CHECK(astar["start"].as<std::string>() ==
          "(" + std::to_string(rows[p].sx) + ", " + std::to_string(rows[p].sy) + ")");
    CHECK(astar["reference_cost"].as<double>() == Approx(optimum).epsilon(1e-12));
    CHECK(astar["cost"].as<double>() == Approx(optimum).epsilon(1e-9));
    for (const std::string planner : {"MRA", "WA"}) {
      const double cost = trials.at(planner + "#" + std::to_string(p)).node["cost"].as<double>();
      CHECK(cost >= optimum - 1e-9);
      CHECK(cost <= 4 * optimum + 1e-9);
    }
  }
}

TEST_CASE("run: pictures are PNG files", "[host][run]") {
  World w;
  w.yaml.tail = "pictures:\n  planners: [MRA, WA]\n  problems: [0, 2]\n";
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  INFO(r.describe());
  CHECK_FALSE(contains(r.out, "warning"));
  const fs::path dir = w.default_output() / "pictures";
  const std::string signature = "\x89PNG\r\n\x1a\n";
  std::set<std::string> names;
  for (const auto& item : fs::directory_iterator(dir)) names.insert(item.path().filename());
  CHECK(names == std::set<std::string>{"MRA-problem0.png", "MRA-problem2.png", "WA-problem0.png",
                                       "WA-problem2.png"});
  for (const std::string& name : names) {
    INFO(name);
    const std::string bytes = read_text(dir / name);
    CHECK(bytes.size() > 64);
    CHECK(bytes.compare(0, signature.size(), signature) == 0);
  }
}

// The file takes a file-safe form of the label; the picture's title (the PNG's Title text) the
// label as written, which the host hands the domain in the render request (ABI 3.2).
TEST_CASE("run: a picture's title names the planner by its label as written", "[host][run]") {
  World w;
  w.yaml.planners =
      "planners:\n"
      "  - {label: \"WA* (w=2)\", algorithm: wa, weight: 2}\n";
  w.yaml.tail = "pictures:\n  planners: [\"WA* (w=2)\"]\n  problems: [1]\n";
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  INFO(r.describe());
  const fs::path png = w.default_output() / "pictures" / "WA___w_2_-problem1.png";
  REQUIRE(fs::exists(png));
  const std::optional<std::string> title = mra::test::png_text(png.string(), "Title");
  REQUIRE(title);
  CHECK(title->rfind("WA* (w=2), problem 1: ", 0) == 0);
}

TEST_CASE("run: astar matches the published optimum on a shared Moving AI scenario",
          "[host][run][shared]") {
  const fs::path map = fs::path(MRA_SHARED_DATA_DIR) / "movingai/sc1/Aftershock.map";
  const fs::path scen = fs::path(MRA_SHARED_DATA_DIR) / "movingai/sc1/Aftershock.map.scen";
  if (!fs::exists(map) || !fs::exists(scen)) {
    WARN("skipped: " << map << " is absent");
    return;
  }
  World w;
  w.yaml.domain = "domain:\n  plugin: grid2d\n  config:\n    map: " + map.string() +
                  "\n    resolutions: [1, 3, 9]\n";
  w.yaml.problems =
      "problems:\n  kind: scenario\n  file: " + scen.string() + "\n  first: 40\n  count: 3\n";
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  const auto trials = read_trials(w.default_output() / "trials.jsonl");
  REQUIRE(trials.size() == kPlanners.size() * 3);
  for (const Trial& t : trials) {
    INFO(t.raw);
    CHECK(t.node["status"].as<std::string>() == "solved");
    const double reference = t.node["reference_cost"].as<double>();
    const double cost = t.node["cost"].as<double>();
    if (t.node["planner"].as<std::string>() == "AStar")
      CHECK(std::abs(cost - reference) <= 1e-5 * reference);
    else
      CHECK(cost >= reference * (1 - 1e-5));
  }
}

// =================================================================================================
// Results are never lost
// =================================================================================================

TEST_CASE("results: an existing campaign is never overwritten or corrupted", "[host][results]") {
  World w;
  w.write();
  const fs::path out = w.sb.path("campaign");
  const fs::path trials = out / "trials.jsonl";
  RunResult first = w.run({"--output", out.string()});
  require_good_run(first);
  require_complete_trials(trials);
  const std::string original = read_text(trials);
  const std::string original_summary = read_text(out / "summary.csv");

  SECTION("a rerun without --resume is refused") {
    RunResult r = w.run({"--output", out.string()});
    require_input_error(r, {trials.string(), "--resume"});
    CHECK(read_text(trials) == original);
    CHECK(read_text(out / "summary.csv") == original_summary);
  }

  SECTION("a bad experiment with the same output leaves it alone") {
    World bad;
    bad.yaml.head = "name: host_test\nseed: 1\ntime_limit: abc\n";
    bad.write();
    RunResult r = bad.run({"--output", out.string()});
    require_input_error(r, {"time_limit"});
    CHECK(read_text(trials) == original);
    RunResult resumed = bad.run({"--output", out.string(), "--resume"});
    require_input_error(resumed, {"time_limit"});
    CHECK(read_text(trials) == original);
  }

  SECTION("a resumed experiment that fails in its domain leaves it alone") {
    World bad;
    bad.yaml.domain = "domain:\n  plugin: grid2d\n  config:\n    map: absent.map\n";
    bad.write();
    RunResult r = bad.run({"--output", out.string(), "--resume"});
    require_input_error(r, {"absent.map"});
    CHECK(read_text(trials) == original);
    CHECK(read_text(out / "summary.csv") == original_summary);
  }

  SECTION("--resume skips every recorded trial") {
    RunResult r = w.run({"--output", out.string(), "--resume"});
    require_good_run(r);
    INFO(r.describe());
    CHECK(contains(r.out, "skipped " + std::to_string(kPlanners.size() * kProblems)));
    CHECK_FALSE(contains(r.out, "warning"));
    CHECK(read_text(trials) == original);
    // The summary still covers all trials.
    const std::vector<std::string> csv = split_lines(read_text(out / "summary.csv"));
    REQUIRE(csv.size() == 1 + kPlanners.size());
    for (size_t i = 0; i < kPlanners.size(); ++i)
      CHECK(starts_with(csv[i + 1], kPlanners[i] + ",3,3,"));
  }

  SECTION("a torn last record is re-run on --resume and nothing else changes") {
    std::vector<std::string> lines = split_lines(original);
    const std::string last = lines.back();
    const YAML::Node last_node = YAML::Load(last);
    const std::string torn_key =
        last_node["planner"].as<std::string>() + "#" + last_node["problem"].as<std::string>();
    lines.pop_back();
    std::string torn;
    for (const std::string& line : lines) torn += line + "\n";
    torn += last.substr(0, last.size() / 2);  // a crash mid-write: no closing brace, no newline
    write_text(trials, torn);

    RunResult r = w.run({"--output", out.string(), "--resume"});
    require_good_run(r);
    {
      INFO(r.describe());
      CHECK(contains(r.out, "warning"));
      CHECK(contains(r.out, trials.string()));
      CHECK(contains(r.out, "skipped " + std::to_string(kPlanners.size() * kProblems - 1)));
    }

    // The records before the torn one are untouched, byte for byte.
    const std::vector<std::string> after_lines = split_lines(read_text(trials));
    REQUIRE(after_lines.size() >= lines.size());
    for (size_t i = 0; i < lines.size(); ++i) {
      INFO("line " << i + 1);
      CHECK(after_lines[i] == lines[i]);
    }
    // Every line is a whole record (the torn fragment is gone) and the torn trial is recorded
    // exactly once, re-run.
    size_t records = 0, torn_records = 0;
    for (size_t i = 0; i < after_lines.size(); ++i) {
      const std::string& line = after_lines[i];
      INFO(trials.string() << " line " << i + 1 << ": " << line);
      YAML::Node node;
      bool parsed = !line.empty() && line.front() == '{' && line.back() == '}';
      if (parsed) {
        try {
          node = YAML::Load(line);
          parsed = node.IsMap() && node["planner"] && node["problem"] && node["status"];
        } catch (const YAML::Exception&) {
          parsed = false;
        }
      }
      CHECK(parsed);
      if (!parsed) continue;
      ++records;
      if (node["planner"].as<std::string>() + "#" + node["problem"].as<std::string>() == torn_key)
        ++torn_records;
    }
    CHECK(after_lines.size() == kPlanners.size() * kProblems);
    CHECK(records == kPlanners.size() * kProblems);
    CHECK(torn_records == 1);

    // And the campaign can be resumed again.
    RunResult again = w.run({"--output", out.string(), "--resume"});
    INFO(again.describe());
    CHECK_FALSE(again.crashed);
    CHECK(again.code == 0);
    CHECK(again.err.empty());
    CHECK(contains(again.out, "skipped " + std::to_string(kPlanners.size() * kProblems)));
  }

  SECTION("a corrupt record in the middle is refused, not dropped") {
    std::vector<std::string> lines = split_lines(original);
    lines[1] = "this is not a trial";
    std::string corrupt;
    for (const std::string& line : lines) corrupt += line + "\n";
    write_text(trials, corrupt);
    RunResult r = w.run({"--output", out.string(), "--resume"});
    require_input_error(r, {trials.string() + ":2:"});
    CHECK(read_text(trials) == corrupt);
  }
}

// ---- Untrusted input: files that never end, YAML that explodes, bytes that are not text -------

TEST_CASE("untrusted: 8 nested aliases under domain.config are refused quickly",
          "[host][untrusted]") {
  World w;
  std::string bomb = "  config:\n    map: grid.map\n    a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 8; ++i) {
    bomb += "    a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    bomb += "]\n";
  }
  w.yaml.domain = "domain:\n  plugin: grid2d\n" + bomb;
  w.write();
  RunResult r = w.run();
  require_experiment_error(w, r, {"more than 1000000 nodes", "aliases"});
}

TEST_CASE("untrusted: YAML nested 100000 deep is one clear error", "[host][untrusted]") {
  World w;
  w.write_text(w.yaml.text() + "extra: " + std::string(100000, '[') + std::string(100000, ']') +
               "\n");
  RunResult r = w.run();
  require_experiment_error(w, r, {"nests too deeply"});
}

TEST_CASE("untrusted: an experiment that is not a regular file", "[host][untrusted]") {
  Sandbox sb;
  for (const std::string& target : {std::string("/dev/zero"), sb.root().string()}) {
    RunResult r = sb.mra({"run", target});
    require_input_error(r, {target, "not a regular file"});
  }
  const fs::path fifo = sb.path("pipe.yaml");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  RunResult r = sb.mra({"run", fifo.string()});
  require_input_error(r, {fifo.string(), "not a regular file"});
}

TEST_CASE("untrusted: a trials file that is a directory", "[host][untrusted]") {
  World w;
  w.write();
  fs::create_directories(w.default_output() / "trials.jsonl");
  RunResult r = w.run({"--resume"});
  require_input_error(r, {(w.default_output() / "trials.jsonl").string(), "not a regular file"});
}

TEST_CASE("untrusted: terminal escapes from the input are not echoed raw", "[host][untrusted]") {
  World w;
  w.yaml.domain =
      "domain:\n"
      "  plugin: grid2d\n"
      "  config:\n"
      "    map: grid.map\n"
      "    \"evil\\e[31m\": 1\n";
  w.write();
  RunResult r = w.run();
  require_experiment_error(w, r, {"evil\\x1b[31m"});
  CHECK_FALSE(contains(r.err, "\x1b"));
}

TEST_CASE("untrusted: a bad memory_budget value", "[host][untrusted]") {
  World w;
  w.yaml.head += "memory_budget: lots\n";
  w.write();
  RunResult r = w.run();
  require_experiment_error(w, r, {at_line(w.exp, w.line("memory_budget")), "memory_budget"});
}

// ---- ABI 3.0 through the host: heuristics, queues, limits, records ----------------------------

TEST_CASE("run: a heuristic the domain does not offer is named with the known ones",
          "[host][heuristics]") {
  World w;
  w.yaml.planners = "planners:\n  - {label: WA, algorithm: wa, heuristic: informed}\n";
  w.write();
  RunResult r = w.run();
  require_experiment_error(w, r, {"heuristic 'informed'", "not one of the domain's heuristics"});
}

TEST_CASE("run: explicit MRA* queues by resolution and heuristic", "[host][heuristics]") {
  World w;
  w.yaml.planners =
      "planners:\n"
      "  - label: MRA\n"
      "    algorithm: mra\n"
      "    queues: [{resolution: 1}, {resolution: 9}]\n"
      "  - {label: AStar, algorithm: astar}\n";
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
  for (size_t p = 0; p < kProblems; ++p) {
    const YAML::Node& mra = trials.at("MRA#" + std::to_string(p)).node;
    CHECK(mra["status"].as<std::string>() == "solved");
    CHECK(mra["expansions"].size() == 3);  // the anchor and the two listed queues
    CHECK(mra["cost"].as<double>() <=
          3 * trials.at("AStar#" + std::to_string(p)).node["cost"].as<double>() + 1e-9);
  }
  // A queue that names an unknown resolution points at its own line.
  World bad;
  bad.yaml.planners =
      "planners:\n"
      "  - label: MRA\n"
      "    algorithm: mra\n"
      "    queues:\n"
      "      - {resolution: 1}\n"
      "      - {resolution: 5}\n";
  bad.write();
  r = bad.run();
  require_experiment_error(bad, r, {at_line(bad.exp, bad.line("resolution: 5")), "resolution '5'"});
}

TEST_CASE("run: MRA* variants from YAML keep the w2 bound and change the search", "[host][run]") {
  World w;
  w.yaml.planners =
      "planners:\n"
      "  - {label: Alg1, algorithm: mra, w1: 3, w2: 2}\n"
      "  - {label: Shared, algorithm: mra, w1: 3, w2: 2, variant: shared_actions}\n"
      "  - {label: Optimistic, algorithm: mra, w1: 3, w2: 2, variant: optimistic}\n"
      "  - {label: AStar, algorithm: astar}\n";
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
  int differing = 0;
  for (size_t p = 0; p < kProblems; ++p) {
    const std::string n = "#" + std::to_string(p);
    const double optimum = trials.at("AStar" + n).node["cost"].as<double>();
    const YAML::Node& alg1 = trials.at("Alg1" + n).node;
    for (const char* label : {"Alg1", "Shared", "Optimistic"}) {
      const YAML::Node& t = trials.at(label + n).node;
      INFO(label << n);
      CHECK(t["status"].as<std::string>() == "solved");
      CHECK(t["cost"].as<double>() <= 2 * optimum + 1e-9);
    }
    differing += trials.at("Optimistic" + n).node["expansions"].as<std::vector<uint64_t>>() !=
                 alg1["expansions"].as<std::vector<uint64_t>>();
  }
  CHECK(differing > 0);
}

TEST_CASE("run: max_expansions ends a trial as expansion_limit", "[host][run]") {
  World w;
  w.yaml.planners = "planners:\n  - {label: AStar, algorithm: astar, max_expansions: 3}\n";
  w.yaml.problems = "problems: {kind: list, problems: [{start: [1, 1], goal: [60, 60]}]}\n";
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  const auto trials = read_trials(w.default_output() / "trials.jsonl");
  REQUIRE(trials.size() == 1);
  CHECK(trials[0].node["status"].as<std::string>() == "expansion_limit");
  CHECK(trials[0].node["total_expansions"].as<uint64_t>() == 3);
}

TEST_CASE("run: a plugin's error inside a list of mappings is at the item's line",
          "[host][config]") {
  World w;
  w.yaml.problems =
      "problems:\n"
      "  kind: list\n"
      "  problems:\n"
      "    - {start: [1, 1], goal: [60, 60]}\n"
      "    - {start: [2, 2], goal: [61, banana]}\n";
  w.write();
  RunResult r = w.run();
  require_experiment_error(w, r, {at_line(w.exp, w.line("banana")), "banana"});
}

TEST_CASE("run: plugins.json records each plugin's path, version, ABI and hash", "[host][run]") {
  World w;
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  YAML::Node plugins = YAML::LoadFile((w.default_output() / "plugins.json").string());
  REQUIRE(plugins.IsSequence());
  // The domain, each planner's plugin, then the scheduler the MRA planner runs.
  REQUIRE(plugins.size() == 5);  // three planners
  CHECK(plugins[0]["role"].as<std::string>() == "domain");
  CHECK(plugins[0]["id"].as<std::string>() == "grid2d");
  CHECK(plugins[0]["abi"].as<std::string>() == "3.2");
  CHECK(fs::equivalent(plugins[0]["path"].as<std::string>(), MRA_GRID2D_PLUGIN));
  CHECK(plugins[0]["fnv1a64"].as<std::string>().size() == 16);
  CHECK(plugins[1]["role"].as<std::string>() == "planner 'MRA'");
  CHECK(plugins[1]["id"].as<std::string>() == "mra");
  const YAML::Node last = plugins[plugins.size() - 1];
  CHECK(last["role"].as<std::string>() == "scheduler of planner 'MRA'");
  CHECK(last["id"].as<std::string>() == "round_robin");
}

// ---- A plugin is a stranger's code: what it returns is checked, what it does is survived ------

namespace {
// An experiment on the loader's plain-C line fixture (a line of 64 cells; see
// tests/loader/fixtures/line_domain.c) whose expand returns `corrupt` at cell 10, with more
// domain config lines `extra`.
void use_line_fixture(World& w, const std::string& corrupt, const std::string& extra = "") {
  w.yaml.domain = "domain:\n  plugin: " + std::string(MRA_FIXTURE_C_DOMAIN) +
                  "\n  config:\n    length: 64\n" +
                  (corrupt.empty() ? "" : "    corrupt: {kind: " + corrupt + ", at: 10}\n") + extra;
  w.yaml.problems = "problems: {start: [0, 30], goal: [40, 50]}\n";
  w.yaml.planners =
      "planners:\n"
      "  - {label: AStar, algorithm: astar}\n"
      "  - {label: MRA, algorithm: mra, w1: 2, w2: 2}\n";
}
}  // namespace

TEST_CASE("untrusted plugin: a bad value from expand ends only the trials it reaches",
          "[host][untrusted]") {
  // Problem 0 (0 -> 40) passes cell 10; problem 1 (30 -> 50) never comes near it.
  for (const char* kind : {"nan_cost", "negative_cost", "zero_cost", "inf_h", "negative_h",
                           "high_mask", "past_capacity"}) {
    World w;
    use_line_fixture(w, kind);
    w.write();
    RunResult r = w.run();
    INFO(kind << "\n" << r.describe());
    REQUIRE_FALSE(r.crashed);
    CHECK(r.code == 1);  // the campaign ran; some trials are errors
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    for (const std::string planner : {"AStar", "MRA"}) {
      const YAML::Node& bad = trials.at(planner + "#0").node;
      CHECK(bad["status"].as<std::string>() == "error");
      const std::string error = bad["error"].as<std::string>();
      CHECK(contains(error, "expand("));
      CHECK(contains(error, "x=10"));  // the state, in the domain's own text form
      CHECK(contains(error, "'mra.test.c_domain' (" + std::string(MRA_FIXTURE_C_DOMAIN) + ")"));
      CHECK(trials.at(planner + "#1").node["status"].as<std::string>() == "solved");
    }
  }
}

TEST_CASE("untrusted plugin: a bad processed path or bad counters cost only themselves",
          "[host][untrusted][post_process]") {
  {  // the good case, for contrast: processed cost, counters and trajectory files
    World w;
    use_line_fixture(w, "", "    post_process: ok\n    trial_stats: ok\n");
    w.write();
    RunResult r = w.run();
    INFO(r.describe());
    REQUIRE(r.code == 0);
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    const YAML::Node& astar = trials.at("AStar#0").node;
    CHECK(astar["status"].as<std::string>() == "solved");
    CHECK(astar["cost"].as<double>() == 40.0);
    CHECK(astar["processed_cost"].as<double>() == 40.0);
    CHECK(astar["domain_stats"]["problem"].as<double>() == 0.0);
    CHECK(trials.at("MRA#1").node["domain_stats"]["problem"].as<double>() == 1.0);
    CHECK(astar["domain_stats"]["expansions"].as<double>() >= 40.0);
    const std::string trajectory =
        read_text(w.default_output() / "trajectories/AStar-problem0.txt");
    CHECK(contains(trajectory, "processed cost 40 (21 states)"));
    CHECK(contains(trajectory, "\nx=0\nx=2\nx=4\n"));
    CHECK(contains(trajectory, "\nx=38\nx=40\n"));
  }
  {  // a processed path with a step no move of the domain makes: refused, the raw path kept
    World w;
    use_line_fixture(w, "", "    post_process: shortcut\n");
    w.write();
    RunResult r = w.run();
    INFO(r.describe());
    REQUIRE(r.code == 0);
    CHECK(contains(r.err,
                   "warning: mra.test.c_domain: AStar problem 0: the processed path is "
                   "refused, the raw one kept: the processed path: "));
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    for (const auto& [key, trial] : trials) {
      INFO(key);
      CHECK(trial.node["status"].as<std::string>() == "solved");
      CHECK_FALSE(trial.node["processed_cost"]);
      CHECK(contains(trial.node["error"].as<std::string>(), "post-processing failed: "));
    }
    const std::string trajectory =
        read_text(w.default_output() / "trajectories/AStar-problem0.txt");
    CHECK(contains(trajectory, "raw cost 40 (41 states)\n"));
    CHECK(contains(trajectory, "\nx=0\nx=1\nx=2\n"));
  }
  {  // a processed path that ends off the goal, and duplicate counter names
    World w;
    use_line_fixture(w, "", "    post_process: not_goal\n    trial_stats: duplicate_name\n");
    w.write();
    RunResult r = w.run();
    INFO(r.describe());
    REQUIRE_FALSE(r.crashed);
    CHECK(r.code == 0);  // every search solved; the defects are recorded, not fatal
    CHECK(contains(r.err, "trial_stats: 'expansions' is named twice"));
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    for (const auto& [key, trial] : trials) {
      INFO(key);
      CHECK(trial.node["status"].as<std::string>() == "solved");
      CHECK(trial.node["cost"].as<double>() > 0);
      CHECK_FALSE(trial.node["processed_cost"]);
      CHECK_FALSE(trial.node["domain_stats"]);
      const std::string error = trial.node["error"].as<std::string>();
      CHECK(contains(error, "post-processing failed: "));
      CHECK(contains(error, "the processed path does not end at a goal"));
    }
    // The raw path still goes to its trajectory file.
    CHECK(contains(read_text(w.default_output() / "trajectories/MRA-problem1.txt"), "x=50\n"));
  }
  {  // a trajectory that cannot be written fails its trial, naming the file
    World w;
    use_line_fixture(w, "", "    post_process: ok\n");
    w.write();
    fs::create_directories(w.default_output());
    w.sb.write("results/host_test/trajectories", "a file where the folder should be\n");
    RunResult r = w.run({"--resume"});
    INFO(r.describe());
    REQUIRE_FALSE(r.crashed);
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    CHECK(r.code == 1);
    const YAML::Node& astar = trials.at("AStar#0").node;
    CHECK(astar["status"].as<std::string>() == "error");
    CHECK(astar["processed_cost"].as<double>() == 40.0);
    const std::string error = astar["error"].as<std::string>();
    CHECK(contains(error, "cannot write the trajectory file "));
    CHECK(contains(error, "AStar-problem0.txt"));
  }
}

TEST_CASE("untrusted plugin: a domain trajectory file that cannot be written costs one line only",
          "[host][untrusted][trajectory_file]") {
  {  // the good case: the domain gets the stem, the raw and the processed states
    World w;
    use_line_fixture(w, "", "    post_process: ok\n    trajectory_file: ok\n");
    w.write();
    RunResult r = w.run();
    INFO(r.describe());
    REQUIRE(r.code == 0);
    const std::string file = read_text(w.default_output() / "trajectories/AStar-problem0.line");
    CHECK(contains(file, "raw 0\nraw 1\nraw 2\n"));
    CHECK(contains(file, "raw 40\nprocessed 0\nprocessed 2\n"));
    CHECK_FALSE(contains(r.err, "trajectory files"));
  }
  {  // the domain's write fails: one line naming the plugin and the file; records and text stay
    World w;
    use_line_fixture(w, "", "    post_process: ok\n    trajectory_file: fail\n");
    w.write();
    RunResult r = w.run();
    INFO(r.describe());
    REQUIRE_FALSE(r.crashed);
    CHECK(r.code == 0);
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    const YAML::Node& astar = trials.at("AStar#0").node;
    CHECK(astar["status"].as<std::string>() == "solved");
    CHECK(astar["processed_cost"].as<double>() == 40.0);
    CHECK(contains(read_text(w.default_output() / "trajectories/AStar-problem0.txt"),
                   "processed cost 40"));
    const std::string stem = (w.default_output() / "trajectories/AStar-problem0").string();
    int lines = 0;
    std::istringstream err(r.err);
    for (std::string line; std::getline(err, line);)
      if (contains(line, stem + ".line")) {
        ++lines;
        CHECK(contains(line, "mra.test.c_domain"));
        CHECK(contains(line, "cannot write on purpose"));
      }
    CHECK(lines == 1);
  }
}

TEST_CASE("records: each trial's seed is set before set_problem and recorded with the settings",
          "[host][records]") {
  std::map<std::string, double> seen_by_jobs[2];
  for (const char* jobs : {"1", "2"}) {
    World w;
    use_line_fixture(w, "", "    trial_stats: seed\n");
    w.write();
    RunResult r = w.run({"--jobs", jobs});
    INFO(r.describe());
    REQUIRE(r.code == 0);
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    std::set<uint64_t> seeds;
    for (const auto& [key, trial] : trials) {
      INFO(key << ": " << trial.raw);
      const YAML::Node& n = trial.node;
      CHECK(n["schema"].as<int>() == 2);
      const uint64_t seed = n["seed"].as<uint64_t>();
      seeds.insert(seed);
      // What set_problem saw is this trial's seed, whatever ran before it in the worker.
      CHECK(n["domain_stats"]["set_problem_seed"].as<double>() == double(seed & 0xffffffffu));
      seen_by_jobs[std::string(jobs) == "2"][key] = double(seed);
      CHECK(n["problem_s"].as<double>() >= 0);
    }
    CHECK(seeds.size() == 4);
    const YAML::Node& mra = trials.at("MRA#0").node["settings"];
    CHECK(mra["w1"].as<double>() == 2.0);
    CHECK(mra["w2"].as<double>() == 2.0);
    CHECK(mra["variant"].as<std::string>() == "alg1");
    CHECK(mra["scheduler"].IsDefined());
    CHECK(trials.at("AStar#0").node["settings"].IsMap());
  }
  CHECK(seen_by_jobs[0] == seen_by_jobs[1]);
}

// A worker runs its first task once, untimed and unrecorded, before the trial (warm_up): the
// trial's clock does not see the page faults of what a search touches.
TEST_CASE("records: a worker warms up once on its first task before any trial's clock",
          "[host][records]") {
  for (const char* jobs : {"1", "2"}) {
    World w;
    use_line_fixture(w, "", "    trial_stats: calls\n    log_info: preparing the line\n");
    w.write();
    RunResult r = w.run({"--jobs", jobs, "--log-level", "info"});
    INFO(jobs << "\n" << r.describe());
    REQUIRE(r.code == 0);
    std::vector<int> calls;
    for (const Trial& t : read_trials(w.default_output() / "trials.jsonl"))
      calls.push_back(t.node["domain_stats"]["set_problem_calls"].as<int>());
    std::sort(calls.begin(), calls.end());
    INFO("set_problem calls per trial, in its worker");
    REQUIRE(calls.size() == 4);
    if (std::string(jobs) == "1") {
      CHECK(calls == std::vector<int>{2, 3, 4, 5});
    } else {
      // Each worker that ran a trial warmed up once, before its first.
      CHECK(calls.front() == 2);
      const auto firsts = std::count(calls.begin(), calls.end(), 2);
      CHECK((firsts == 1 || firsts == 2));
    }
    // The warm-up's plugin lines are muted: one line per trial, and one per problem from the
    // campaign's checks of the domain before any trial.
    const std::string text = r.out + r.err;
    size_t lines = 0;
    for (size_t at = 0; (at = text.find("info: preparing the line", at)) != std::string::npos; ++at)
      ++lines;
    CHECK(lines == 4 + 2);
  }
}

TEST_CASE("records: set_problem's time is the problem_s phase, counted for lattice planners",
          "[host][records]") {
  {
    World w;
    use_line_fixture(w, "", "    slow_set_problem: 120\n");
    w.write();
    RunResult r = w.run();
    INFO(r.describe());
    REQUIRE(r.code == 0);
    for (const Trial& t : read_trials(w.default_output() / "trials.jsonl")) {
      INFO(t.raw);
      const double problem_s = t.node["problem_s"].as<double>();
      CHECK(problem_s >= 0.11);
      CHECK(t.node["time_s"].as<double>() >= problem_s + t.node["search_s"].as<double>());
    }
  }
  {  // the time limit covers it: a precomputation longer than the limit is a timeout
    World w;
    use_line_fixture(w, "", "    slow_set_problem: 400\n");
    w.yaml.head = "name: host_test\nseed: 1\ntime_limit: 0.2\n";
    w.write();
    RunResult r = w.run();
    INFO(r.describe());
    REQUIRE(r.code == 0);
    for (const Trial& t : read_trials(w.default_output() / "trials.jsonl"))
      CHECK(t.node["status"].as<std::string>() == "timeout");
  }
}

TEST_CASE("resume: a long value that changed is shown where it differs", "[host][resume]") {
  World w;
  const std::string padding(300, 'a');
  use_line_fixture(w, "", "    log: " + padding + "1\n");
  w.write();
  require_good_run(w.run({"--quiet"}));
  use_line_fixture(w, "", "    log: " + padding + "2\n");
  w.write();
  require_input_error(w.run({"--resume"}),
                      {"cannot resume", "domain was ...", "aaaa1", ", now ...", "aaaa2"});
}

TEST_CASE("logging: plugin lines name the plugin and the trial, and --log-level shows more",
          "[host][log]") {
  World w;
  use_line_fixture(w, "", "    log_info: preparing the line\n");
  w.write();
  RunResult quiet = w.run({"--output", "a"});
  INFO(quiet.describe());
  REQUIRE(quiet.code == 0);
  CHECK_FALSE(contains(quiet.out + quiet.err, "preparing the line"));
  RunResult shown = w.run({"--output", "b", "--log-level", "info"});
  INFO(shown.describe());
  REQUIRE(shown.code == 0);
  CHECK(contains(shown.out + shown.err,
                 "plugin mra.test.c_domain (AStar problem 0): info: preparing the line"));
  CHECK(contains(shown.out + shown.err,
                 "plugin mra.test.c_domain (MRA problem 1): info: preparing the line"));
  RunResult bad = w.run({"--output", "c", "--log-level", "loud"});
  CHECK(bad.code == 2);
  CHECK(contains(bad.err, "--log-level: expected error, warning, info or debug, got 'loud'"));
}

TEST_CASE("untrusted plugin: a NULL function in the vtable is refused before any trial",
          "[host][untrusted]") {
  World w;
  use_line_fixture(w, "");
  w.yaml.domain += "    vtable: evaluate\n";
  w.write();
  RunResult r = w.run();
  require_experiment_error(w, r, {"evaluate"});
}

TEST_CASE("untrusted plugin: an aborting plugin beside the one named costs nothing",
          "[host][untrusted]") {
  World w;
  w.write();
  RunEnv env;
  env.plugin_path = fs::path(MRA_FIXTURE_ABORTING).parent_path().string();
  env.vars.push_back({"MRA_PROBE_CACHE_DIR", w.sb.path("probe-cache").string()});
  RunResult r = w.run({}, env);
  require_good_run(r);
  require_complete_trials(w.default_output() / "trials.jsonl");
  RunResult list = w.sb.mra({"plugins"}, env);
  INFO(list.describe());
  CHECK_FALSE(list.crashed);
  CHECK(list.code == 0);
  CHECK(contains(list.out, "(broken)"));
  CHECK(contains(list.out, "grid2d"));
}

// Every discovery probes every file on the path: a constructor that never returns would cost its
// whole timeout in each (the resolution's child, the campaign process, every later command).
TEST_CASE("plugins: a file whose probe hung is not probed again for its whole timeout",
          "[host][plugins][probe]") {
  Sandbox sb;
  const fs::path dir = sb.path("plugins");
  fs::create_directories(dir);
  fs::copy_file(MRA_FIXTURE_HANGING, dir / "fixture_hanging.so");
  RunEnv env;
  env.plugin_path = dir.string();
  env.vars.push_back({"MRA_PROBE_CACHE_DIR", sb.path("probe-cache").string()});
  env.kill_after = 60;
  auto timed = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = sb.mra({"plugins", "--verbose"}, env);
    return std::make_pair(
        r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  const auto [first, first_s] = timed();
  INFO(first.describe());
  CHECK(first.code == 0);
  CHECK(contains(first.out, "timed out"));
  CHECK(first_s >= 9);  // probed: the whole 10 s timeout
  const auto [again, again_s] = timed();
  INFO(again.describe());
  CHECK(again.code == 0);
  CHECK(contains(again.out, "timed out"));
  CHECK(contains(again.out, "remembered"));
  CHECK(again_s < 5);
  // Another environment (a plugin may behave by its variables) is probed afresh.
  env.vars.push_back({"MRA_TEST_OTHER_ENVIRONMENT", "1"});
  const auto [other, other_s] = timed();
  CHECK_FALSE(contains(other.out, "remembered"));
  CHECK(other_s >= 9);
}

// ---- Bad input, table-driven --------------------------------------------------------------------

namespace {
// One bad experiment: the sections it replaces in the default experiment (kKeep: kept), the
// text whose line the error must name (kAnyLine: any line of the file), what else the error
// line must say ("@/" stands for the sandbox's folder), and files to write beside it.
struct BadInput {
  std::string what;
  std::optional<std::string> head, domain, problems, planners, tail;
  std::optional<std::string> at;
  std::vector<std::string> needles;
  std::vector<std::pair<std::string, std::string>> files = {};
};
const std::optional<std::string> kKeep, kAnyLine;

const std::vector<BadInput>& bad_inputs() {
  static const std::vector<BadInput> cases = {
      {"unknown top-level key is named with its line",
       kKeep,
       kKeep,
       kKeep,
       "planers:\n  - {label: AStar, algorithm: astar}\n",
       kKeep,
       "planers:",
       {"'planers'"}},
      {"missing planners", kKeep, kKeep, kKeep, "", kKeep, kAnyLine, {"missing", "'planners'"}},
      // yaml-cpp keeps one of two equal keys silently; `seed: 1` and `seed: 2` is ambiguous.
      {"a key given twice",
       "name: host_test\nseed: 1\ntime_limit: 5\nseed: 2\n",
       kKeep,
       kKeep,
       kKeep,
       kKeep,
       "seed: 2",
       {"seed"}},
      {"missing map file names the path",
       kKeep,
       "domain:\n  plugin: grid2d\n  config:\n    map: maps/absent.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"@/maps/absent.map"}},
      {"map with a bad header",
       kKeep,
       "domain:\n  plugin: grid2d\n  config:\n    map: bad.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/bad.map'", "line 1:", "type octile"},
       {{"bad.map", map_text(map_rows(), "type octal")}}},
      {"map with a bad width line",
       kKeep,
       "domain:\n  plugin: grid2d\n  config:\n    map: bad.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/bad.map'", "line 3:", "width"},
       {{"bad.map",
         [] {
           std::string text = map_text(map_rows());
           return text.replace(text.find("width 64"), 8, "width sixty");
         }()}}},
      {"map with a short row",
       kKeep,
       "domain:\n  plugin: grid2d\n  config:\n    map: bad.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/bad.map'", "line 9:", "row 5", "63"},
       {{"bad.map",
         [] {
           std::vector<std::string> rows = map_rows();
           rows[4].pop_back();  // row 5, file line 9
           return map_text(rows);
         }()}}},
      {"map with too few rows",
       kKeep,
       "domain:\n  plugin: grid2d\n  config:\n    map: bad.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/bad.map'", "line ", "64 rows", "63"},
       {{"bad.map",
         [] {
           std::vector<std::string> rows = map_rows();
           rows.pop_back();
           return map_text(rows, "type octile", 64, 64);
         }()}}},
      {"map with too many rows",
       kKeep,
       "domain:\n  plugin: grid2d\n  config:\n    map: bad.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/bad.map'", "line 69:", "64 rows", "65"},
       {{"bad.map",
         [] {
           std::vector<std::string> rows = map_rows();
           rows.push_back(rows.back());  // a 65th row on file line 69
           return map_text(rows, "type octile", 64, 64);
         }()}}},
      {"map with an unknown character",
       kKeep,
       "domain:\n  plugin: grid2d\n  config:\n    map: bad.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/bad.map'", "line 7", "column 7", "'x'"},
       {{"bad.map",
         [] {
           std::vector<std::string> rows = map_rows();
           rows[2][6] = 'x';  // row 3 is file line 7; column 7
           return map_text(rows);
         }()}}},
      {"scenario start on a blocked cell",
       kKeep,
       kKeep,
       "problems:\n  kind: scenario\n  file: grid.map.scen\n",
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/grid.map.scen'", "line 3", "start", "(32, 5)", "blocked"},
       {{"grid.map.scen", scen_text({{1, 1, 60, 60, -1}, {32, 5, 60, 60, 10.0}})}}},
      {"scenario goal out of bounds",
       kKeep,
       kKeep,
       "problems:\n  kind: scenario\n  file: grid.map.scen\n",
       kKeep,
       kKeep,
       kAnyLine,
       {"'@/grid.map.scen'", "line 2", "goal", "(70, 3)"},
       {{"grid.map.scen", scen_text({{1, 1, 70, 3, 10.0}})}}},
      {"missing scenario file names the path",
       kKeep,
       kKeep,
       "problems:\n  kind: scenario\n  file: grid.map.scen\n",
       kKeep,
       kKeep,
       kAnyLine,
       {"@/grid.map.scen"}},
      {"unknown domain plugin id",
       kKeep,
       "domain:\n  plugin: no_such_plugin\n  config:\n    map: grid.map\n",
       kKeep,
       kKeep,
       kKeep,
       "no_such_plugin",
       {"'no_such_plugin'"}},
      // Relative plugin paths resolve against the experiment's directory.
      {"domain plugin path that does not exist",
       kKeep,
       "domain:\n  plugin: ./missing.so\n  config:\n    map: grid.map\n",
       kKeep,
       kKeep,
       kKeep,
       "missing.so",
       {"@/missing.so"}},
      {"shared object without the entry symbol",
       kKeep,
       "domain:\n  plugin: " + std::string(MRA_FIXTURE_NO_ENTRY) +
           "\n  config:\n    map: grid.map\n",
       kKeep,
       kKeep,
       kKeep,
       "fixture_no_entry",
       {fs::path(MRA_FIXTURE_NO_ENTRY).filename().string(), "mra_entry"}},
      {"ABI major version mismatch",
       kKeep,
       "domain:\n  plugin: " + std::string(MRA_FIXTURE_ABI_MAJOR) +
           "\n  config:\n    map: grid.map\n",
       kKeep,
       kKeep,
       kKeep,
       "fixture_abi_major",
       {fs::path(MRA_FIXTURE_ABI_MAJOR).filename().string(), "ABI", "3.2", "1.0"}},
      {"domain create failure shows the plugin's message",
       kKeep,
       "domain:\n  plugin: " + std::string(MRA_FIXTURE_FAIL_CREATE) +
           "\n  config:\n    map: grid.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"fail_create fixture refuses config key 'map'"}},
      {"scheduler id that is a domain plugin",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, scheduler: grid2d}\n",
       kKeep,
       "scheduler: grid2d",
       {"MRA", "grid2d", "domain", "scheduler"}},
      {"unknown scheduler id",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, scheduler: no_such_scheduler}\n",
       kKeep,
       "no_such_scheduler",
       {"'no_such_scheduler'", "scheduler"}},
      {"unknown MRA* variant",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, variant: smha}\n",
       kKeep,
       "variant: smha",
       {"variant", "'smha'", "alg1", "shared_actions"}},
      {"unknown planner key is named with its line",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - label: WA\n"
       "    algorithm: wa\n"
       "    wieght: 2\n",
       kKeep,
       "wieght",
       {"wieght"}},
      {"missing domain.plugin",
       kKeep,
       "domain:\n"
       "  config:\n"
       "    map: grid.map\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"missing", "domain.plugin"}},
      {"time_limit that is not a number",
       "name: host_test\nseed: 1\ntime_limit: abc\n",
       kKeep,
       kKeep,
       kKeep,
       kKeep,
       "time_limit",
       {"time_limit", "abc"}},
      {"non-positive time_limit",
       "name: host_test\nseed: 1\ntime_limit: 0\n",
       kKeep,
       kKeep,
       kKeep,
       kKeep,
       "time_limit",
       {"time_limit"}},
      {"negative seed",
       "name: host_test\nseed: -1\ntime_limit: 5\n",
       kKeep,
       kKeep,
       kKeep,
       kKeep,
       "seed: -1",
       {"seed", "-1"}},
      {"planners that is not a list",
       kKeep,
       kKeep,
       kKeep,
       "planners: 5\n",
       kKeep,
       "planners: 5",
       {"planners"}},
      {"w1 below 1",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - label: MRA\n"
       "    algorithm: mra\n"
       "    w1: 0.5\n",
       kKeep,
       "w1: 0.5",
       {"w1", "0.5"}},
      {"weight 0",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - label: WA\n"
       "    algorithm: wa\n"
       "    weight: 0\n",
       kKeep,
       "weight: 0",
       {"weight"}},
      {"duplicate planner labels",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - {label: Same, algorithm: wa, weight: 2}\n"
       "  - {label: Same, algorithm: astar}\n",
       kKeep,
       "algorithm: astar",
       {"duplicate", "'Same'"}},
      {"unknown algorithm",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - {label: X, algorithm: dijkstra}\n",
       kKeep,
       "dijkstra",
       {"'dijkstra'", "algorithm"}},
      {"planner resolution the domain does not have",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - {label: AStar, algorithm: astar}\n"
       "  - {label: Coarse, algorithm: wa_mr, weight: 2, resolutions: [1, 5]}\n",
       kKeep,
       "Coarse",
       {"'5'", "Coarse"}},
      {"reference that names no planner",
       kKeep,
       kKeep,
       kKeep,
       kKeep,
       "reference: Nobody\n",
       "Nobody",
       {"'Nobody'"}},
      {"pictures of a problem that does not exist",
       kKeep,
       kKeep,
       kKeep,
       kKeep,
       "pictures:\n  planners: [MRA]\n  problems: [7]\n",
       "problems: [7]",
       {"pictures", "7"}},
      {"unknown key in domain.config is named",
       kKeep,
       "domain:\n"
       "  plugin: grid2d\n"
       "  config:\n"
       "    map: grid.map\n"
       "    resolution: [1, 3]\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"'resolution'", "grid2d"}},
      {"bad resolutions value",
       kKeep,
       "domain:\n"
       "  plugin: grid2d\n"
       "  config:\n"
       "    map: grid.map\n"
       "    resolutions: [1, 4]\n",
       kKeep,
       kKeep,
       kKeep,
       kAnyLine,
       {"resolutions", "4"}},
      {"unknown problems key",
       kKeep,
       kKeep,
       "problems:\n"
       "  kind: random\n"
       "  count: 3\n"
       "  sead: 7\n",
       kKeep,
       kKeep,
       kAnyLine,
       {"'sead'", "problems"}},
      {"count 0",
       kKeep,
       kKeep,
       "problems:\n"
       "  kind: random\n"
       "  count: 0\n",
       kKeep,
       kKeep,
       kAnyLine,
       {"count", "0"}},
      {"unknown kind",
       kKeep,
       kKeep,
       "problems:\n"
       "  kind: randum\n"
       "  count: 3\n",
       kKeep,
       kKeep,
       kAnyLine,
       {"kind", "'randum'"}},
      {"bad scheduler_config key for round_robin",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - label: MRA\n"
       "    algorithm: mra\n"
       "    scheduler: round_robin\n"
       "    scheduler_config: {bogus_key: 1}\n",
       kKeep,
       kAnyLine,
       {"'bogus_key'", "MRA"}},
      {"scheduler keys on a planner that is not mra",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - {label: WA, algorithm: wa, scheduler: round_robin}\n",
       kKeep,
       "scheduler: round_robin",
       {"scheduler"}},
      {"a plugin section nested past 64 levels is refused",
       kKeep,
       kKeep,
       "problems:\n  kind: random\n  count: 3\n  deep: " + std::string(70, '[') +
           std::string(70, ']') + "\n",
       kKeep,
       kKeep,
       kAnyLine,
       {"nests deeper than 64"}},
      {"an experiment that is not UTF-8 names the line",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - {label: \"MRA\xff\xfe\", algorithm: mra}\n",
       kKeep,
       "algorithm: mra",
       {"not valid UTF-8"}},
      {"huge weights are refused, not run into infinite keys",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, w1: 1e308, w2: 2}\n",
       kKeep,
       kAnyLine,
       {"w1 must be in [1, 1e6]"}},
      {"an empty list of heuristics is refused, not the default",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, heuristics: []}\n",
       kKeep,
       "heuristics: []",
       {"'heuristics'", "empty"}},
      {"seed_label naming no planner",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n"
       "  - {label: MRA, algorithm: mra}\n"
       "  - {label: MRA2, algorithm: mra,\n"
       "     seed_label: MRB}\n",
       kKeep,
       "seed_label: MRB",
       {"seed_label", "no planner is labelled 'MRB'"}},
      {"an empty seed_label",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, seed_label: \"\"}\n",
       kKeep,
       "seed_label",
       {"seed_label", "must not be empty"}},
      {"a seed_label that is not a string",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, seed_label: [MRA]}\n",
       kKeep,
       "seed_label",
       {"seed_label", "expected a string"}},
      {"an empty list of resolutions is refused, not every resolution",
       kKeep,
       kKeep,
       kKeep,
       "planners:\n  - {label: MRA, algorithm: mra, resolutions: []}\n",
       kKeep,
       "resolutions: []",
       {"'resolutions'", "empty"}},
  };
  return cases;
}
}  // namespace

TEST_CASE("experiment: bad input is one error line naming file, line and key",
          "[host][experiment]") {
  for (const BadInput& c : bad_inputs()) {
    INFO(c.what);
    World w;
    if (c.head) w.yaml.head = *c.head;
    if (c.domain) w.yaml.domain = *c.domain;
    if (c.problems) w.yaml.problems = *c.problems;
    if (c.planners) w.yaml.planners = *c.planners;
    if (c.tail) w.yaml.tail = *c.tail;
    for (const auto& [name, content] : c.files) w.sb.write(name, content);
    w.write();
    std::vector<std::string> needles;
    for (std::string needle : c.needles) {
      if (starts_with(needle, "@/")) needle = w.sb.path(needle.substr(2)).string();
      if (starts_with(needle, "'@/")) needle = "'" + w.sb.path(needle.substr(3)).string();
      needles.push_back(needle);
    }
    if (c.at) needles.push_back(at_line(w.exp, w.line(*c.at)));
    require_experiment_error(w, w.run(), needles);
  }
}

TEST_CASE("experiment: an error in flow-style YAML names the line and the column",
          "[host][experiment]") {
  // Many nodes share a line in flow style; FILE:LINE:COL says which one is wrong. Each case names
  // the line and the text the column must point at (its first match from the line's needle on).
  struct Case {
    const char* what;
    std::string domain, planners;
    std::string line_needle, column_needle;
    std::string message;
  };
  const ExperimentYaml defaults;
  const std::vector<Case> cases = {
      {"a planner key's bad value (the experiment's reader)", defaults.domain,
       "planners:\n  - {label: MRA, algorithm: mra, w1: 0.5, w2: 2}\n", "w1: 0.5", "0.5", "w1"},
      {"an unknown planner key", defaults.domain,
       "planners:\n  - {label: MRA, algorithm: mra, banana: 1}\n", "banana", "banana", "banana"},
      {"a key given twice in a plugin's config (the config tree)",
       "domain:\n  plugin: grid2d\n  config: {map: grid.map, resolutions: [1, 3], map: x.map}\n",
       defaults.planners, "config: {", "map: x.map", "given twice"},
      {"invalid YAML (the parser's own position)", defaults.domain,
       "planners:\n  - {label: MRA, algorithm: mra]\n", "algorithm: mra]", "]", "invalid YAML"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    World w;
    w.yaml.domain = c.domain;
    w.yaml.planners = c.planners;
    w.write();
    const int line = w.line(c.line_needle);
    const std::string text_line = split_lines(w.text)[size_t(line) - 1];
    const size_t column = text_line.find(c.column_needle, text_line.find(c.line_needle));
    REQUIRE(column != std::string::npos);
    const std::string at =
        w.exp.string() + ":" + std::to_string(line) + ":" + std::to_string(column + 1) + ": ";
    require_experiment_error(w, w.run(), {at, c.message});
  }
}

// ---- Isolation: a plugin's crash, hang, exit or hunger costs only its trial -------------------

namespace {
// The line fixture whose expand misbehaves ($MRA_TEST_MISBEHAVE, see fixtures/misbehaving.c) at
// cell 10: problem 0 (0 -> 40) reaches it, problem 1 (30 -> 50) does not.
#ifdef MRA_TEST_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

void use_misbehaving_fixture(World& w, const std::string& time_limit = "0.5") {
  w.yaml.head = "name: host_test\nseed: 1\ntime_limit: " + time_limit + "\nmemory_limit: 256MiB\n";
  w.yaml.domain = "domain:\n  plugin: " + std::string(MRA_FIXTURE_MISBEHAVING) +
                  "\n  config:\n    length: 64\n";
  w.yaml.problems = "problems: {start: [0, 30], goal: [40, 50]}\n";
  w.yaml.planners =
      "planners:\n"
      "  - {label: AStar, algorithm: astar}\n"
      "  - {label: MRA, algorithm: mra, w1: 2, w2: 2}\n";
}

RunEnv misbehaving(const std::string& how) {
  RunEnv env;
  env.vars.push_back({"MRA_TEST_MISBEHAVE", how + ":10"});
  return env;
}
}  // namespace

TEST_CASE("isolation: a plugin that crashes, aborts, exits, hangs or hogs memory costs its trial",
          "[host][isolation]") {
  struct Case {
    const char* how;
    const char* status;
    const char* signal;  // "" when none is recorded
    const char* error;
    int code;
  };
  for (const Case& c : {Case{"segv", "crashed", "SIGSEGV", "SIGSEGV", 1},
                        Case{"abort", "crashed", "SIGABRT", "SIGABRT", 1},
                        Case{"exit0", "crashed", "", "exit status 0", 1},
                        Case{"exit3", "crashed", "", "exit status 3", 1},
                        Case{"hang", "timeout", "", "did not return", 0},
                        Case{"hog", "out_of_memory", "", "memory", 1},
                        Case{"oom", "out_of_memory", "", "fixture: no memory left", 1},
                        Case{"scribble", "crashed", "", "is not a trial record", 1},
                        Case{"forksegv", "crashed", "SIGSEGV", "SIGSEGV", 1}}) {
    World w;
    // Touching a few hundred MiB page by page takes a while on a loaded machine, and so does a
    // sanitizer's report of a crash (it symbolizes the stack before the worker dies): with the
    // short limit such a worker is killed as a hang first.
    const bool hog = std::string(c.how) == "hog";
    const bool sanitizer_report = kSanitized && std::string(c.status) == "crashed";
    use_misbehaving_fixture(w, hog ? "30" : sanitizer_report ? "20" : "0.5");
    w.write();
    RunEnv env = misbehaving(c.how);
    const fs::path helper_pid = w.sb.path("helper.pid");
    env.vars.push_back({"MRA_TEST_HELPER_PID_FILE", helper_pid.string()});
    RunResult r = w.run({"--jobs", "2"}, env);
    INFO(c.how << "\n" << r.describe());
    REQUIRE_FALSE(r.crashed);
    CHECK(r.code == c.code);
    CHECK(contains(r.out, "success"));       // the campaign reached its summary
    if (std::string(c.how) == "forksegv") {  // the helper died with its worker's process group
      // (A killed process whose new parent has not reaped it yet is a zombie: dead too.)
      const fs::path stat = "/proc/" + std::to_string(std::stol(read_text(helper_pid))) + "/stat";
      const std::string state = fs::exists(stat) ? read_text(stat) : "";
      const size_t paren = state.rfind(')');
      CHECK(
          (state.empty() || (paren != std::string::npos && state.compare(paren + 2, 1, "Z") == 0)));
    }
    const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
    REQUIRE(trials.size() == 4);
    for (const std::string planner : {"AStar", "MRA"}) {
      const YAML::Node& bad = trials.at(planner + "#0").node;
      const std::string status = bad["status"].as<std::string>();
      CHECK(status == c.status);
      // Under ASan the sanitizer's own handlers take a SIGSEGV, a SIGABRT or an exit (its leak
      // check at exit needs memory past the worker's limit) and end the worker their own way:
      // the trial is still `crashed`, with the sanitizer's reason instead of the plugin's.
      if (!(kSanitized && std::string(c.status) == "crashed")) {
        CHECK(contains(bad["error"].as<std::string>(), c.error));
        if (*c.signal) CHECK(bad["signal"].as<std::string>() == c.signal);
      }
      CHECK(bad["jobs"].as<int>() == 2);
      const YAML::Node& good = trials.at(planner + "#1").node;
      CHECK(good["status"].as<std::string>() == "solved");
      CHECK(good["peak_rss_bytes"].as<uint64_t>() > 0);
    }
  }
}

TEST_CASE("isolation: a plugin that fails before the first trial costs one line naming the step",
          "[host][isolation][resolve]") {
  struct Case {
    const char* in;                    // $MRA_TEST_MISBEHAVE_IN
    std::vector<std::string> needles;  // the plugin and the step
    std::vector<std::string> how;      // how it failed (a sanitizer reports crashes its own way)
  };
  const std::string fixture = MRA_FIXTURE_MISBEHAVING;
  const std::string id = "mra.test.misbehaving";
  const std::vector<Case> cases = {
      // A constructor runs in the probe before the file is loaded, named by path or by id.
      {"constructor:segv", {fixture, "probe"}, {"signal 11"}},
      {"constructor:exit3", {fixture, "probe"}, {"status 3"}},
      {"create:segv", {id, fixture, "create: "}, {"crashed with SIGSEGV"}},
      {"create:exit3", {id, "create: "}, {"ended the process (exit status 3)"}},
      {"load_problems:segv", {id, "load_problems: "}, {"crashed with SIGSEGV"}},
      {"set_problem:hang", {id, "set_problem(0): "}, {"did not return within 1.55 s"}},
      {"set_problem:segv", {id, "set_problem(0): "}, {"crashed with SIGSEGV"}},
      {"set_problem:hog", {id, "set_problem(0): "}, {"out of memory", "memory_limit"}},
      {"state_to_text:segv", {id, "state_to_text(0): "}, {"crashed with SIGSEGV"}},
  };
  for (const Case& c : cases) {
    INFO(c.in);
    World w;
    use_misbehaving_fixture(w);
    w.write();
    RunEnv env;
    env.vars.push_back({"MRA_TEST_MISBEHAVE_IN", c.in});
    env.kill_after = 60;
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = w.run({}, env);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<std::string> needles = c.needles;
    if (!kSanitized) needles.insert(needles.end(), c.how.begin(), c.how.end());
    // Under a sanitizer the child's own report of the crash is forwarded before the host's line,
    // as a plugin's log lines are: the host's line is the last.
    if (kSanitized) {
      const std::vector<std::string> lines = split_lines(r.err);
      if (!lines.empty()) r.err = lines.back() + "\n";
    }
    require_input_error(r, needles);
    CHECK(r.code == 2);
    CHECK(seconds < 20);
    CHECK_FALSE(fs::exists(w.default_output() / "trials.jsonl"));
  }
}

// The campaign process resolves the experiment again after its child did: a plugin that passes
// once and fails when run again must cost one line there too, not the campaign process.
TEST_CASE("isolation: a plugin that fails only when resolved again costs one line naming the step",
          "[host][isolation][resolve]") {
  struct Case {
    const char* in;                    // $MRA_TEST_MISBEHAVE_IN, from its second call on
    std::vector<std::string> needles;  // the plugin, the step and how it failed
  };
  const std::string id = "mra.test.misbehaving";
  const std::vector<Case> cases = {
      {"create:segv", {id, "create: ", "crashed with SIGSEGV"}},
      {"create:exit3", {id, "create: ", "exit status 3"}},
      {"load_problems:segv", {id, "load_problems: ", "crashed with SIGSEGV"}},
      {"set_problem:hang", {id, "set_problem(0): ", "did not return within 1.55 s"}},
      {"set_problem:segv", {id, "set_problem(0): ", "crashed with SIGSEGV"}},
      {"set_problem:hog", {id, "set_problem(0): ", "memory_limit"}},
  };
  for (const Case& c : cases) {
    INFO(c.in);
    // Under ASan the campaign process's second resolution cannot keep to the fixture's 256 MiB
    // (the sanitizer's own reservations exceed it: every case reports running out of memory),
    // and a crash is reported by the sanitizer first.
    if (kSanitized) continue;
    World w;
    use_misbehaving_fixture(w);
    w.write();
    // An earlier run's records: kept whatever the resumed run's second resolution does.
    RunResult first = w.run();
    require_good_run(first);
    const fs::path trials = w.default_output() / "trials.jsonl";
    const std::string recorded = read_text(trials);
    RunEnv env;
    env.vars.push_back({"MRA_TEST_MISBEHAVE_IN", c.in});
    env.vars.push_back({"MRA_TEST_MISBEHAVE_COUNT_FILE", w.sb.path("calls").string()});
    env.kill_after = 60;
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = w.run({"--resume"}, env);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    require_input_error(r, c.needles);
    CHECK(r.code == 2);
    CHECK(seconds < 20);
    CHECK(read_text(trials) == recorded);
  }
}

TEST_CASE("isolation: what a plugin logged before it failed in resolution is shown once",
          "[host][isolation][resolve]") {
  World w;
  use_misbehaving_fixture(w);
  // The line domain logs `log_info` in set_problem, before state_to_text crashes.
  w.yaml.domain += "    log_info: said-before-the-crash\n";
  w.write();
  RunEnv env;
  env.vars.push_back({"MRA_TEST_MISBEHAVE_IN", "state_to_text:segv"});
  RunResult r = w.run({"--log-level", "info"}, env);
  INFO(r.describe());
  CHECK(r.code == 2);
  CHECK(contains(r.err, "state_to_text(0): "));
  const std::vector<std::string> lines = split_lines(r.out);
  CHECK(std::count_if(lines.begin(), lines.end(), [](const std::string& line) {
          return contains(line, "said-before-the-crash");
        }) == 1);
}

TEST_CASE("isolation: --resume skips crashed trials and --retry-failed runs them again",
          "[host][isolation][resume]") {
  World w;
  use_misbehaving_fixture(w);
  w.write();
  RunResult first = w.run({}, misbehaving("segv"));
  INFO(first.describe());
  REQUIRE(first.code == 1);
  RunResult again = w.run({"--resume"});
  INFO(again.describe());
  CHECK(again.code == 0);
  CHECK(read_trials(w.default_output() / "trials.jsonl").size() == 4);
  CHECK(contains(again.out, "skipped 4"));
  RunResult retry = w.run({"--resume", "--retry-failed"});
  INFO(retry.describe());
  CHECK(retry.code == 0);
  const std::vector<Trial> trials = read_trials(w.default_output() / "trials.jsonl");
  REQUIRE(trials.size() == 6);  // the two crashed trials again, after their old records
  for (size_t i = 4; i < 6; ++i) {
    CHECK(trials[i].node["problem"].as<int>() == 0);
    CHECK(trials[i].node["status"].as<std::string>() == "solved");
  }
  CHECK(contains(retry.out, "100.0%"));  // the summary counts each trial's last record
  // The report agrees: each trial's last record, not "recorded twice".
  RunResult report =
      w.sb.mra({"report", w.default_output().string(), "--output", "report", "--no-plots"});
  INFO(report.describe());
  CHECK(report.code == 0);
  const std::string md = read_text(w.sb.path("report") / "report.md");
  CHECK(contains(md, "| AStar |"));
}

// `mra report` reads what a campaign wrote and the experiment file its manifest names: each bad
// one is one line naming the file (and the key), non-zero exit.
TEST_CASE("report: bad campaign folders and outputs are one line naming the file",
          "[host][report][untrusted]") {
  struct Case {
    std::string what;
    std::function<void(World&)> spoil;  // after a good run
    std::vector<std::string> extra;     // more arguments of `mra report`
    std::vector<std::string> needles;   // "@/" is the sandbox
  };
  const std::vector<Case> cases = {
      {"trials.jsonl is a symlink loop",
       [](World& w) {
         const fs::path trials = w.default_output() / "trials.jsonl";
         fs::remove(trials);
         fs::create_symlink("trials.jsonl", trials);
       },
       {},
       {"trials.jsonl", "cannot read the trial records", "symbolic link"}},
      {"--ompl-log on a full disk",
       [](World&) {},
       {"--ompl-log", "/dev/full"},
       {"/dev/full", "cannot write"}},
      {"the experiment file was edited since: a value of the wrong type",
       [](World& w) {
         std::string text = read_text(w.exp);
         text.replace(text.find("time_limit: 5"), 13, "time_limit: abc");
         w.sb.write(w.exp.filename().string(), text);
       },
       {},
       {"@/exp.yaml", "time_limit", "expected a number"}},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    World w;
    w.write();
    require_good_run(w.run());
    c.spoil(w);
    std::vector<std::string> args = {"report", w.default_output().string(), "--output", "report",
                                     "--no-plots"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    RunResult r = w.sb.mra(args);
    INFO(r.describe());
    CHECK(r.code == 2);
    const std::vector<std::string> lines = split_lines(r.err);
    REQUIRE(lines.size() == 1);
    for (std::string needle : c.needles) {
      if (starts_with(needle, "@/")) needle = w.sb.path(needle.substr(2)).string();
      INFO("expected: " << needle);
      CHECK(contains(lines[0], needle));
    }
  }
}

TEST_CASE("report: a label with a newline, an ESC or HTML is escaped in report.md",
          "[host][report][untrusted]") {
  World w;
  w.write();
  require_good_run(w.run());
  // The label as the records hold it (JSON escapes), as any program may have written them.
  const fs::path trials = w.default_output() / "trials.jsonl";
  std::string text = read_text(trials);
  const std::string plain = "\"planner\":\"AStar\"";
  const std::string hostile = "\"planner\":\"A*\\nStar <script>alert(1)</script> \\u001b[31m|x\"";
  REQUIRE(contains(text, plain));
  for (size_t at; (at = text.find(plain)) != std::string::npos;)
    text.replace(at, plain.size(), hostile);
  w.sb.write("records.jsonl", text);
  fs::copy_file(w.sb.path("records.jsonl"), trials, fs::copy_options::overwrite_existing);
  RunResult r = w.sb.mra({"report", w.default_output().string(), "--output", "report", "--no-plots",
                          "--reference", "MRA"});
  INFO(r.describe());
  REQUIRE(r.code == 0);
  const std::string md = read_text(w.sb.path("report") / "report.md");
  CHECK_FALSE(contains(md, "<script>"));
  CHECK_FALSE(contains(md, "\x1b"));
  CHECK(contains(md, "&lt;script&gt;"));
  // The row stays one line of the table.
  bool row = false;
  for (const std::string& line : split_lines(md))
    row |= starts_with(line, "| A\\*") && contains(line, "Star &lt;script&gt;") &&
           contains(line, "\\|x |");
  CHECK(row);
}

TEST_CASE("report: a plotting step that never ends is stopped at its limit with one line",
          "[host][report]") {
  World w;
  w.write();
  require_good_run(w.run());
  w.sb.write("slow_python", "#!/bin/sh\nexec sleep 60\n");
  fs::permissions(w.sb.path("slow_python"), fs::perms::owner_all);
  RunEnv env;
  env.vars.push_back({"MRA_PYTHON", w.sb.path("slow_python").string()});
  env.vars.push_back({"MRA_REPORT_PLOT_SECONDS", "1"});
  env.kill_after = 50;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r = w.sb.mra({"report", w.default_output().string(), "--output", "report"}, env);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(r.describe());
  CHECK_FALSE(r.crashed);
  CHECK(seconds < 30);
  CHECK(contains(r.err, "did not finish within 1 s"));
  CHECK(fs::exists(w.sb.path("report") / "report.md"));
}

TEST_CASE("run: --jobs runs trials in parallel workers and records how many", "[host][run]") {
  World w;
  w.write();
  RunResult r = w.run({"--jobs", "3"});
  require_good_run(r);
  require_complete_trials(w.default_output() / "trials.jsonl");
  for (const Trial& t : read_trials(w.default_output() / "trials.jsonl"))
    CHECK(t.node["jobs"].as<int>() == 3);
  RunResult bad = w.sb.mra({"run", w.exp.string(), "--jobs", "0", "--output", "elsewhere"});
  require_input_error(bad, {"--jobs", "'0'"});
}

TEST_CASE("run: solved trials' paths are written to paths.jsonl", "[host][run]") {
  World w;
  w.write();
  require_good_run(w.run());
  const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
  const std::vector<std::string> lines = split_lines(read_text(w.default_output() / "paths.jsonl"));
  REQUIRE(lines.size() == trials.size());
  for (const std::string& line : lines) {
    YAML::Node n = YAML::Load(line);
    const Trial& t =
        trials.at(n["planner"].as<std::string>() + "#" + n["problem"].as<std::string>());
    REQUIRE(n["states"].IsSequence());
    CHECK(n["states"].size() == t.node["path_states"].as<size_t>());
    CHECK(n["states"][0].as<std::string>() == t.node["start"].as<std::string>());
  }
}

TEST_CASE("experiment: a list on a numeric planner key makes one planner per value",
          "[host][experiment]") {
  World w;
  w.yaml.planners =
      "planners:\n"
      "  - {label: MRA*, algorithm: mra, w1: [1.5, 2, 3], w2: [2, 4]}\n"
      "  - {label: WA, algorithm: wa, weight: [2, 5]}\n";
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  std::set<std::string> labels;
  for (const Trial& t : read_trials(w.default_output() / "trials.jsonl"))
    labels.insert(t.node["planner"].as<std::string>());
  CHECK(labels == std::set<std::string>{"MRA* w1=1.5 w2=2", "MRA* w1=1.5 w2=4", "MRA* w1=2 w2=2",
                                        "MRA* w1=2 w2=4", "MRA* w1=3 w2=2", "MRA* w1=3 w2=4",
                                        "WA weight=2", "WA weight=5"});
  World bad;
  bad.yaml.planners = "planners:\n  - {label: M, algorithm: mra, w1: [2, 0.5]}\n";
  bad.write();
  require_experiment_error(bad, bad.run(), {at_line(bad.exp, bad.line("0.5")), "w1", "0.5"});
}

TEST_CASE("run: a second run on one output directory is refused, naming the holder",
          "[host][run]") {
  World w;
  w.write();
  fs::create_directories(w.default_output());
  const std::string lock = (w.default_output() / ".lock").string();
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  const std::string pid = "4242\n";
  REQUIRE(::write(fd, pid.data(), pid.size()) == ssize_t(pid.size()));
  RunResult r = w.run();
  ::close(fd);
  require_input_error(r, {"pid 4242", w.default_output().string()});
  CHECK_FALSE(fs::exists(w.default_output() / "trials.jsonl"));
  require_good_run(w.run());  // the lock released, the same command runs
}

TEST_CASE("run: deleting OUTPUT/.lock under a running campaign lets no second run in",
          "[host][run]") {
  World w;
  use_misbehaving_fixture(w, "3");
  w.write();
  const fs::path out = w.default_output();
  // The first run hangs in problem 0's trials; once it writes its manifest it holds the lock.
  const std::string started = "for i in $(seq 600); do [ -s " +
                              shell_quote((out / "manifest.json").string()) +
                              " ] && break; sleep 0.05; done; ";
  const RunResult r = w.sb.shell(
      "{ MRA_TEST_MISBEHAVE=hang:10 " + shell_quote(MRA_BIN) + " run " +
      shell_quote(w.exp.string()) + " --quiet >first.out 2>&1 & pid=$!; " + started + "rm -f " +
      shell_quote((out / ".lock").string()) + "; " + shell_quote(MRA_BIN) + " run " +
      shell_quote(w.exp.string()) + " --resume --quiet; echo second=$?; kill -KILL $pid; }");
  INFO(r.describe());
  CHECK(contains(r.out, "second=2"));
  CHECK(contains(r.err, "another mra run"));
}

TEST_CASE("resume: a path line whose record was never written is not written twice",
          "[host][resume]") {
  World w;
  w.write();
  require_good_run(w.run({"--quiet"}));
  const fs::path trials = w.default_output() / "trials.jsonl";
  const fs::path paths = w.default_output() / "paths.jsonl";
  // As a kill between the last trial's path line and its record leaves the folder.
  std::vector<std::string> records = split_lines(read_text(trials));
  REQUIRE(records.size() == kPlanners.size() * kProblems);
  records.pop_back();
  std::string text;
  for (const std::string& line : records) text += line + "\n";
  write_text(trials, text);
  require_good_run(w.run({"--resume", "--quiet"}));
  std::map<std::string, int> lines_per_trial;
  for (const std::string& line : split_lines(read_text(paths))) {
    const YAML::Node n = YAML::Load(line);
    ++lines_per_trial[n["planner"].as<std::string>() + "#" + n["problem"].as<std::string>()];
  }
  CHECK(lines_per_trial.size() == kPlanners.size() * kProblems);
  for (const auto& [trial, count] : lines_per_trial) {
    INFO(trial);
    CHECK(count == 1);
  }
}

TEST_CASE("resume: a changed experiment is refused, saying what changed", "[host][resume]") {
  World w;
  w.write();
  require_good_run(w.run());
  const std::string before = read_text(w.default_output() / "trials.jsonl");
  w.yaml.problems = "problems:\n  kind: random\n  count: 3\n  seed: 8\n";
  w.write();
  RunResult r = w.run({"--resume"});
  require_input_error(r, {"manifest.json", "cannot resume", "problems was", "seed: 7", "seed: 8"});
  CHECK(read_text(w.default_output() / "trials.jsonl") == before);
  w.yaml = ExperimentYaml();
  w.yaml.planners = "planners:\n  - {label: Other, algorithm: astar}\n";
  w.write();
  require_input_error(w.run({"--resume"}), {"cannot resume", "planner MRA was"});
  w.yaml = ExperimentYaml();
  w.yaml.head = "name: host_test\nseed: 1\ntime_limit: 6\n";
  w.write();
  require_input_error(w.run({"--resume"}), {"cannot resume", "time_limit was 5, now 6"});
  // Without the manifest (a campaign of an older host) the records themselves are compared.
  fs::remove(w.default_output() / "manifest.json");
  w.yaml = ExperimentYaml();
  w.yaml.problems = "problems:\n  kind: random\n  count: 3\n  seed: 8\n";
  w.write();
  require_input_error(w.run({"--resume"}), {"cannot resume", "problem 0 was start"});
  // Keys in another order, block style instead of flow: the same experiment.
  w.yaml = ExperimentYaml();
  w.yaml.problems = "problems:\n  seed: 7\n  count: 3\n  kind: random\n";
  w.yaml.planners =
      "planners:\n"
      "  - {w2: 2, algorithm: mra, label: MRA, resolutions: [1, 3, 9], w1: 2}\n"
      "  - weight: 2\n    label: WA\n    algorithm: wa\n"
      "  - {algorithm: astar, label: AStar}\n";
  w.write();
  RunResult same = w.run({"--resume"});
  require_good_run(same);
  CHECK(contains(same.out, "skipped 9"));
  const YAML::Node manifest = YAML::LoadFile((w.default_output() / "manifest.json").string());
  CHECK(manifest["host"]["version"].as<std::string>() == MRA_EXPECTED_VERSION);
  CHECK(manifest["plugins"][0]["id"].as<std::string>() == "grid2d");
  CHECK(manifest["machine"]["cores"].as<int>() > 0);
  CHECK(manifest["campaign"]["planner WA"].as<std::string>() ==
        "{algorithm: wa, label: WA, weight: 2}");
}

TEST_CASE("resume: a planner label of 1100 characters resumes (the manifest is read as JSON)",
          "[host][resume]") {
  World w;
  const std::string label(1100, 'L');
  w.yaml.planners = "planners:\n  - {label: " + label + ", algorithm: astar}\n";
  w.write();
  RunResult first = w.run();
  INFO(first.describe());
  REQUIRE(first.code == 0);
  RunResult again = w.run({"--resume"});
  INFO(again.describe());
  CHECK(again.code == 0);
  CHECK(contains(again.out, "skipped 3"));
  RunResult report =
      w.sb.mra({"report", w.default_output().string(), "--output", "report", "--no-plots"});
  INFO(report.describe());
  CHECK(report.code == 0);
}

TEST_CASE("resume: a data file that changed is refused, naming the file", "[host][resume]") {
  struct Case {
    const char* what;
    std::function<void(World&)> setup;   // before the first run
    std::function<void(World&)> change;  // between the runs
    std::vector<std::string> needles;
  };
  auto with_folder = [](World& w) {
    use_misbehaving_fixture(w, "5");
    // The line domain logs `log_info`: a config value that names a folder of data.
    w.yaml.domain = "domain:\n  plugin: " + std::string(MRA_FIXTURE_MISBEHAVING) +
                    "\n  config:\n    length: 64\n    log_info: scenes\n";
    w.sb.write("scenes/a.txt", "one\n");
    w.sb.write("scenes/deep/b.txt", "two\n");
  };
  const std::vector<Case> cases = {
      {"the map",
       [](World&) {},
       [](World& w) {
         std::vector<std::string> rows = map_rows();
         rows[63][63] = '@';
         w.sb.write("grid.map", map_text(rows));
       },
       {"data grid.map was sha256 "}},
      {"the scenario",
       [](World& w) {
         w.sb.write("grid.map.scen", scen_text({{1, 1, 60, 60, -1}, {5, 60, 60, 5, -1}}));
         use_scenario(w);
       },
       [](World& w) {
         w.sb.write("grid.map.scen", scen_text({{1, 1, 60, 60, -1}, {5, 60, 60, 5, 1000}}));
       },
       {"data grid.map.scen was sha256 "}},
      {"a file of a folder the config names",
       with_folder,
       [](World& w) { w.sb.write("scenes/deep/b.txt", "three\n"); },
       {"data scenes/deep/b.txt was sha256 "}},
      {"a file added to that folder",
       with_folder,
       [](World& w) { w.sb.write("scenes/c.txt", "new\n"); },
       {"data scenes/c.txt is new"}},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    World w;
    c.setup(w);
    w.write();
    RunResult first = w.run();
    INFO(first.describe());
    REQUIRE(first.code == 0);
    const std::string before = read_text(w.default_output() / "trials.jsonl");
    RunResult same = w.run({"--resume"});
    INFO(same.describe());
    CHECK(same.code == 0);  // unchanged data resumes
    c.change(w);
    std::vector<std::string> needles = {"manifest.json", "cannot resume"};
    needles.insert(needles.end(), c.needles.begin(), c.needles.end());
    require_input_error(w.run({"--resume"}), needles);
    CHECK(read_text(w.default_output() / "trials.jsonl") == before);
  }
}

TEST_CASE("durable: SIGKILL at 10 random moments, then --resume: every trial exactly once",
          "[host][resume][durable]") {
  World w;
  w.yaml.domain += "    scale: 8\n";  // 512 x 512: trials long enough to be killed amid
  w.yaml.problems = "problems:\n  kind: random\n  count: 20\n  seed: 7\n";
  w.write();
  const size_t total = 20 * kPlanners.size();
  uint64_t x = 0x2545f4914f6cdd1dull;  // deterministic "random" moments
  size_t interrupted = 0;
  for (int kill = 0; kill < 10; ++kill) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    const double seconds = 0.05 + double(x % 300) / 1000.0;
    RunEnv env;
    env.kill_after = seconds;
    const RunResult r = w.run({"--resume", "--jobs", "2", "--quiet"}, env);
    // timeout(1) kills its whole process group, itself included, when it is exec'ed.
    if (r.code == 128 + SIGKILL || (r.crashed && r.signal == SIGKILL)) ++interrupted;
    if (!fs::exists(w.default_output() / "trials.jsonl")) continue;
    // Every complete line parses and no trial is there twice; a torn last line is cut next run.
    const std::string text = read_text(w.default_output() / "trials.jsonl");
    std::vector<std::string> lines = split_lines(text);
    if (!text.empty() && text.back() != '\n') lines.pop_back();
    std::set<std::string> keys;
    for (const std::string& line : lines) {
      YAML::Node n;
      REQUIRE_NOTHROW(n = YAML::Load(line));
      CHECK(keys.insert(n["planner"].as<std::string>() + "#" + n["problem"].as<std::string>())
                .second);
    }
  }
  CHECK(interrupted >= 5);
  RunResult last = w.run({"--resume"});
  require_good_run(last);
  const std::vector<Trial> trials = read_trials(w.default_output() / "trials.jsonl");
  CHECK(trials.size() == total);
  CHECK(by_key(trials).size() == total);
}

TEST_CASE("interrupt: SIGTERM stops a campaign cleanly and --resume finishes it",
          "[host][resume][interrupt]") {
  World w;
  w.yaml.domain += "    scale: 16\n";  // 1024 x 1024: the campaign outlasts the signal
  w.yaml.problems = "problems:\n  kind: random\n  count: 30\n  seed: 7\n";
  w.write();
  const size_t total = 30 * kPlanners.size();
  // The signal goes once the campaign has recorded a trial (at most 60 s of polling): the run is
  // then under way, past resolution, whatever the machine's load.
  const std::string campaign_started = "for i in $(seq 1200); do [ -s " +
                                       shell_quote((w.default_output() / "trials.jsonl").string()) +
                                       " ] && break; sleep 0.05; done; ";
  // As a batch system does: SIGTERM to the campaign's process, which passes it to its workers.
  const RunResult stopped =
      w.sb.shell("{ " + shell_quote(MRA_BIN) + " run " + shell_quote(w.exp.string()) +
                 " --jobs 2 --quiet & pid=$!; " + campaign_started +
                 "kill -TERM $pid; "
                 "wait $pid; }");
  INFO(stopped.describe());
  REQUIRE(stopped.code == 128 + SIGTERM);
  CHECK(contains(stopped.err, "interrupted by SIGTERM"));
  CHECK(contains(stopped.err, "--resume"));
  // Only complete trials were recorded: none of the interrupted ones as crashed or stopped.
  // (On a very busy machine no trial may have ended yet: the file is then empty.)
  auto recorded = [&] {
    const fs::path file = w.default_output() / "trials.jsonl";
    return read_text(file).empty() ? std::vector<Trial>() : read_trials(file);
  };
  const std::vector<Trial> partial = recorded();
  CHECK(partial.size() < total);
  for (const Trial& t : partial) {
    INFO(t.raw);
    const std::string status = t.node["status"].as<std::string>();
    CHECK((status == "solved" || status == "no_path"));
  }
  CHECK(fs::exists(w.default_output() / "summary.csv"));

  // As Ctrl-C does: the signal to the workers too, at the same moment. A worker must stop its
  // trial, not die (which would be recorded as a crash).
  // Ready when a worker exists (resumed trials are already recorded, so the file says nothing).
  const RunResult grouped =
      w.sb.shell("{ " + shell_quote(MRA_BIN) + " run " + shell_quote(w.exp.string()) +
                 " --resume --jobs 2 --quiet & pid=$!; "
                 "for i in $(seq 1200); do pgrep -P $pid >/dev/null && break; sleep 0.05; done; "
                 "pkill -TERM -P $pid; kill -TERM $pid; wait $pid; }");
  INFO(grouped.describe());
  REQUIRE(grouped.code == 128 + SIGTERM);
  CHECK(contains(grouped.err, "interrupted by SIGTERM"));
  const std::vector<Trial> more = recorded();
  CHECK(more.size() >= partial.size());
  for (const Trial& t : more) {
    INFO(t.raw);
    const std::string status = t.node["status"].as<std::string>();
    CHECK((status == "solved" || status == "no_path"));
  }

  RunResult rest = w.run({"--resume", "--quiet"});
  require_good_run(rest);
  const std::vector<Trial> all = read_trials(w.default_output() / "trials.jsonl");
  CHECK(all.size() == total);
  CHECK(by_key(all).size() == total);
}

TEST_CASE("interrupt: SIGTERM during resolution stops the plugin call and the run cleanly",
          "[host][interrupt]") {
  World w;
  use_line_fixture(w, "");
  const fs::path ready = w.sb.path("ready");
  w.yaml.problems =
      "problems: {start: [0], goal: [40], wait_for_stop: true, ready_file: " + ready.string() +
      "}\n";
  w.write();
  // load_problems polls should_stop (up to 20 s) once it has made the ready file.
  const RunResult r =
      w.sb.shell("{ " + shell_quote(MRA_BIN) + " run " + shell_quote(w.exp.string()) +
                 " --quiet & pid=$!; for i in $(seq 1200); do [ -e " + shell_quote(ready.string()) +
                 " ] && break; sleep 0.05; done; kill -TERM $pid; wait $pid; }");
  INFO(r.describe());
  REQUIRE(fs::exists(ready));
  CHECK(r.code == 128 + SIGTERM);
  CHECK(
      contains(r.err, "mra: interrupted by SIGTERM while resolving the experiment: no trial ran"));
  CHECK_FALSE(contains(r.err, "never asked to stop"));
  CHECK_FALSE(fs::exists(w.default_output() / "trials.jsonl"));
}

namespace {
// `mra ARGS` started in `cwd` as a terminal starts it: SIGINT at its default (a shell's `&` would
// ignore it), in a process group of its own, stderr to `err`; its pid.
pid_t start_mra(const std::vector<std::string>& args,
                const std::vector<std::pair<std::string, std::string>>& vars, const fs::path& cwd,
                const fs::path& err) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("MRA_PLUGIN_PATH=", 0) != 0) env.push_back(*e);
  for (const auto& [name, value] : vars) env.push_back(name + "=" + value);
  std::vector<std::string> argv = {MRA_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> argv_p, env_p;
  for (std::string& a : argv) argv_p.push_back(a.data());
  for (std::string& e : env) env_p.push_back(e.data());
  argv_p.push_back(nullptr);
  env_p.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addchdir_np(&files, cwd.c_str());
  posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int failed = posix_spawn(&pid, argv_p[0], &files, &attr, argv_p.data(), env_p.data());
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  return failed ? -1 : pid;
}

// Whether process `pid` is gone (or a zombie nobody has reaped yet) within `seconds`.
bool gone_within(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
    const size_t paren = stat.rfind(')');
    if (paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z')
      return true;
    if (std::chrono::steady_clock::now() > end) return false;
    ::usleep(20000);
  }
}
}  // namespace

TEST_CASE(
    "interrupt: SIGINT while a plugin loads ends the run at once, leaves no child, keeps records",
    "[host][interrupt][resolve]") {
  // A plugin that hangs (sleeping, never asking should_stop) in its constructor (the probe), in
  // create or in load_problems; Ctrl-C sends SIGINT to the whole group, `kill -INT` to mra alone.
  // `discovered`: a copy of it is on the search path too, so the campaign process's own discovery
  // of the planner plugins probes it (in the experiment's reading) and hangs there first.
  struct Case {
    const char* in;
    bool discovered;
  };
  for (const Case c : {Case{"constructor:hang", true}, Case{"constructor:hang", false},
                       Case{"create:hang", false}, Case{"load_problems:hang", false}})
    for (const bool group : {false, true}) {
      const char* in = c.in;
      INFO(in << (c.discovered ? " (on the search path)" : "")
              << (group ? ", SIGINT to the process group" : ", SIGINT to mra"));
      World w;
      use_misbehaving_fixture(w, "30");  // the step limits (tens of seconds) are not what ends it
      w.write();
      RunResult first = w.run();
      require_good_run(first);
      const fs::path trials = w.default_output() / "trials.jsonl";
      const std::string recorded = read_text(trials);
      const fs::path ready = w.sb.path("hanging.pid"), err = w.sb.path("interrupted.err");
      std::vector<std::pair<std::string, std::string>> vars = {
          {"MRA_TEST_MISBEHAVE_IN", in},
          {"MRA_TEST_MISBEHAVE_READY_FILE", ready.string()},
          {"MRA_PROBE_CACHE_DIR", "off"}};
      if (c.discovered) {
        const fs::path dir = w.sb.path("search");
        fs::create_directories(dir);
        fs::copy_file(MRA_FIXTURE_MISBEHAVING, dir / "libmisbehaving_copy.so");
        vars.push_back({"MRA_PLUGIN_PATH", dir.string()});
      }
      const pid_t pid =
          start_mra({"run", w.exp.string(), "--resume", "--quiet"}, vars, w.sb.path(""), err);
      REQUIRE(pid > 0);
      for (int i = 0; i < 1200 && !fs::exists(ready); ++i) ::usleep(50000);
      const bool started = fs::exists(ready);
      const pid_t hanging = pid_t(std::atol(read_text(ready).c_str()));
      ::usleep(100000);  // inside the hang, not before it
      const auto t0 = std::chrono::steady_clock::now();
      ::kill(group ? -pid : pid, SIGINT);
      int status = 0;
      pid_t waited = 0;
      while ((waited = ::waitpid(pid, &status, WNOHANG)) == 0 &&
             std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
        ::usleep(20000);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (waited == 0) {
        ::kill(-pid, SIGKILL);
        ::waitpid(pid, &status, 0);
      }
      const std::string text = read_text(err);
      INFO("stderr: " << text);
      REQUIRE(started);
      CHECK(waited == pid);
      CHECK(seconds < 5);
      CHECK(WIFEXITED(status));
      CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGINT));
      CHECK(split_lines(text).size() == 1);
      CHECK(contains(text, "mra: interrupted by SIGINT while re"));
      CHECK(contains(text, "no trial ran"));
      // No process of the run is left: neither the one that hung nor any other of its group.
      CHECK(hanging > 0);
      CHECK(gone_within(hanging, 3));
      CHECK(gone_within(-pid, 3));
      CHECK(read_text(trials) == recorded);
    }
}

TEST_CASE("run: progress on stderr off a terminal and --quiet silences it", "[host][run]") {
  World w;
  w.write();
  RunResult r = w.run();
  require_good_run(r);
  CHECK(contains(r.err, "progress: 9/9 trials, 0 failed, "));
  CHECK(r.err.find('\r') == std::string::npos);  // plain lines, no terminal control
  RunResult quiet = w.sb.mra({"run", w.exp.string(), "--quiet", "--output", "q"});
  require_good_run(quiet);
  CHECK(quiet.err.empty());
}

// ---- Scale out: shards and merge ------------------------------------------------------------

namespace {
// A record without what depends on the machine, the moment or the order trials ran in.
std::string timeless(const YAML::Node& record) {
  std::map<std::string, std::string> fields;
  for (const auto& item : record) {
    const std::string key = item.first.as<std::string>();
    if (key == "time_s" || key == "problem_s" || key == "setup_s" || key == "search_s" ||
        key == "post_s" || key == "peak_rss_bytes" || key == "memory_bytes")
      continue;
    YAML::Emitter e;
    e << YAML::Flow << item.second;
    fields[key] = e.c_str();
  }
  std::string out;
  for (const auto& [k, v] : fields) out += k + "=" + v + ";";
  return out;
}
}  // namespace

TEST_CASE("shards: 4 shards through GNU parallel, merged, equal the unsharded run",
          "[host][shard]") {
  if (std::system("command -v parallel >/dev/null 2>&1") != 0) {
    WARN("GNU parallel is not installed (scripts/install_deps.sh installs it); skipped");
    return;
  }
  World w;
  w.yaml.problems = "problems:\n  kind: random\n  count: 6\n  seed: 7\n";
  w.write();
  require_good_run(w.run({"--output", "whole", "--quiet"}));
  const RunResult sharded_run = w.sb.shell("parallel --halt now,fail=1 " + shell_quote(MRA_BIN) +
                                           " run " + shell_quote(w.exp.string()) +
                                           " --shard {}/4 --output shard{} --quiet ::: 0 1 2 3");
  INFO(sharded_run.describe());
  REQUIRE(sharded_run.code == 0);
  size_t sharded = 0;
  for (int k = 0; k < 4; ++k)
    sharded += read_trials(w.sb.path("shard" + std::to_string(k)) / "trials.jsonl").size();
  CHECK(sharded == 6 * kPlanners.size());
  RunResult merged =
      w.sb.mra({"merge", "shard0", "shard1", "shard2", "shard3", "--output", "merged"});
  INFO(merged.describe());
  REQUIRE(merged.code == 0);
  CHECK(contains(merged.out, "0 missing, 0 duplicate"));
  std::vector<std::string> whole, combined;
  for (const Trial& t : read_trials(w.sb.path("whole") / "trials.jsonl"))
    whole.push_back(timeless(t.node));
  for (const Trial& t : read_trials(w.sb.path("merged") / "trials.jsonl"))
    combined.push_back(timeless(t.node));
  CHECK(combined == whole);  // the same records, in the same order
  CHECK(split_lines(read_text(w.sb.path("merged") / "paths.jsonl")).size() == whole.size());
  // The merged summary is the unsharded one, times aside (columns 5 and 6, and the time ratio).
  auto timeless_summary = [&](const char* dir) {
    std::vector<std::string> rows;
    for (const std::string& line : split_lines(read_text(w.sb.path(dir) / "summary.csv"))) {
      std::vector<std::string> cells;
      std::stringstream in(line);
      for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
      REQUIRE(cells.size() == 13);
      cells[4] = cells[5] = cells[10] = "";
      std::string row;
      for (const std::string& c : cells) row += c + ",";
      rows.push_back(row);
    }
    return rows;
  };
  const std::vector<std::string> whole_summary = timeless_summary("whole");
  CHECK(whole_summary.size() == 1 + kPlanners.size());
  CHECK(timeless_summary("merged") == whole_summary);

  RunResult partial = w.sb.mra({"merge", "shard0", "shard1", "shard1", "--output", "partial"});
  INFO(partial.describe());
  CHECK(partial.code == 1);
  CHECK(contains(partial.out, "missing: planner"));
  CHECK(contains(partial.out, "duplicate: planner"));

  w.yaml.head = "name: host_test\nseed: 2\ntime_limit: 5\n";
  w.write("other.yaml");
  require_good_run(w.sb.mra({"run", w.exp.string(), "--output", "other", "--quiet"}));
  require_input_error(w.sb.mra({"merge", "shard0", "other", "--output", "mixed"}),
                      {"not the campaign of", "seed was 1, now 2"});
  require_input_error(w.sb.mra({"run", w.exp.string(), "--shard", "4/4", "--output", "x"}),
                      {"--shard", "4/4"});
  w.yaml.head = ExperimentYaml().head;
  w.write();
  require_input_error(
      w.sb.mra({"run", w.exp.string(), "--shard", "1/4", "--output", "shard0", "--resume"}),
      {"cannot resume", "shard 0/4, not 1/4"});
}

namespace {
// `text` with every `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}
}  // namespace

TEST_CASE("merge: keeps every shard's trajectories", "[host][shard][merge]") {
  World w;
  use_line_fixture(w, "", "    post_process: ok\n");
  w.write();
  auto trajectories = [&w](const std::string& dir) {
    size_t n = 0;
    if (fs::is_directory(w.sb.path(dir) / "trajectories"))
      for (const auto& item : fs::directory_iterator(w.sb.path(dir) / "trajectories"))
        n += item.path().extension() == ".txt";
    return n;
  };
  for (const char* shard : {"0/2", "1/2"})
    require_good_run(w.run({"--shard", shard, "--output", std::string("s") + shard[0], "--quiet"}));
  const size_t shards = trajectories("s0") + trajectories("s1");
  CHECK(trajectories("s0") > 0);
  CHECK(trajectories("s1") > 0);
  RunResult merged = w.sb.mra({"merge", "s0", "s1", "--output", "merged"});
  INFO(merged.describe());
  REQUIRE(merged.code == 0);
  CHECK(trajectories("merged") == shards);
}

TEST_CASE("merge: bad shards are refused in one line naming the shard", "[host][shard][merge]") {
  World w;
  w.yaml.problems = "problems:\n  kind: random\n  count: 6\n  seed: 7\n";
  w.yaml.tail = "pictures:\n  planners: [MRA, WA, AStar]\n  problems: [0, 1, 2, 3, 4, 5]\n";
  w.write();
  for (const char* shard : {"0/2", "1/2", "0/3"})
    require_good_run(w.run(
        {"--shard", shard, "--output", std::string("s") + shard[0] + "of" + shard[2], "--quiet"}));
  // The good merge keeps every shard's pictures.
  RunResult good = w.sb.mra({"merge", "s0of2", "s1of2", "--output", "merged"});
  INFO(good.describe());
  REQUIRE(good.code == 0);
  size_t pictures = 0;
  CHECK(fs::is_directory(w.sb.path("merged") / "pictures"));
  if (fs::is_directory(w.sb.path("merged") / "pictures"))
    for (const auto& item : fs::directory_iterator(w.sb.path("merged") / "pictures"))
      pictures += item.path().extension() == ".png";
  CHECK(pictures == 18);
  // ... and merges again, alone or with nothing more.
  RunResult again = w.sb.mra({"merge", "merged", "--output", "merged_again"});
  INFO(again.describe());
  CHECK(again.code == 0);

  struct Case {
    const char* what;
    std::vector<std::string> folders;  // merged; "c0", "c1" are edited copies of s0of2, s1of2
    std::function<void(World&)> edit;
    std::vector<std::string> needles;
  };
  auto edit_file = [](World& w, const std::string& file, const std::string& from,
                      const std::string& to) {
    const std::string before = read_text(w.sb.path(file));
    REQUIRE(contains(before, from));
    w.sb.write(file, replaced(before, from, to));
  };
  const std::vector<Case> cases = {
      {"a problem count of -1",
       {"c0", "c1"},
       [&](World& w) {
         edit_file(w, "c0/manifest.json", "\"problem count\": \"6\"", "\"problem count\": \"-1\"");
       },
       {"c0/manifest.json", "problem count", "'-1'"}},
      {"a problem count of abc",
       {"c0", "c1"},
       [&](World& w) {
         edit_file(w, "c0/manifest.json", "\"problem count\": \"6\"", "\"problem count\": \"abc\"");
       },
       {"c0/manifest.json", "problem count", "'abc'"}},
      {"a record of a planner the manifest does not name",
       {"c0", "c1"},
       [&](World& w) {
         edit_file(w, "c1/trials.jsonl", "\"planner\":\"WA\"", "\"planner\":\"Ghost\"");
       },
       {"c1/trials.jsonl", "record", "'Ghost'", "not in the campaign"}},
      {"a record of a problem past the count",
       {"c0", "c1"},
       [&](World& w) { edit_file(w, "c1/trials.jsonl", "\"problem\":0,", "\"problem\":99,"); },
       {"c1/trials.jsonl", "problem 99", "past the manifest's problem count (6)"}},
      {"records of another experiment (other starts)",
       {"c0", "c1"},
       [&](World& w) { edit_file(w, "c1/trials.jsonl", "\"start\":\"", "\"start\":\"9"); },
       {"c1/trials.jsonl", "records of another experiment"}},
      {"a shard still being written",
       {"c0", "c1"},
       [](World&) {},  // (the lock is taken below)
       {"c1", "still being written", "pid 4242"}},
      {"a shard of another split",
       {"c0", "s0of3"},
       [](World&) {},
       {"s0of3/manifest.json", "another split", "0/3", "0/2"}},
      {"records of another shard under this shard's manifest",
       {"c0", "c1"},
       [](World& w) {
         fs::copy_file(w.sb.path("s0of2/trials.jsonl"), w.sb.path("c1/trials.jsonl"),
                       fs::copy_options::overwrite_existing);
       },
       {"c1/trials.jsonl", "belongs to shard 0/2", "shard 1/2"}},
      {"a manifest that is not JSON",
       {"c0", "c1"},
       [](World& w) { w.sb.write("c1/manifest.json", "{\"campaign\": {"); },
       {"c1/manifest.json", "cannot read the manifest: not JSON"}},
      {"a shard whose data file differs",
       {"c0", "c1"},
       [&](World& w) { edit_file(w, "c1/manifest.json", "\"sha256 ", "\"sha256 0"); },
       {"c1/manifest.json", "data grid.map was sha256"}},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    for (const char* d : {"c0", "c1", "out"}) fs::remove_all(w.sb.path(d));
    fs::copy(w.sb.path("s0of2"), w.sb.path("c0"), fs::copy_options::recursive);
    fs::copy(w.sb.path("s1of2"), w.sb.path("c1"), fs::copy_options::recursive);
    c.edit(w);
    int lock = -1;
    if (std::string(c.what) == "a shard still being written") {
      lock = ::open(w.sb.path("c1/.lock").c_str(), O_RDWR | O_CREAT, 0644);
      REQUIRE(lock >= 0);
      REQUIRE(::flock(lock, LOCK_EX | LOCK_NB) == 0);
      REQUIRE(::ftruncate(lock, 0) == 0);
      REQUIRE(::write(lock, "4242\n", 5) == 5);
    }
    std::vector<std::string> args = {"merge"};
    args.insert(args.end(), c.folders.begin(), c.folders.end());
    args.insert(args.end(), {"--output", "out"});
    RunEnv env;
    env.kill_after = 10;
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = w.sb.mra(args, env);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (lock >= 0) ::close(lock);
    require_input_error(r, c.needles);
    CHECK(r.code == 2);
    CHECK(seconds < 5);
    CHECK_FALSE(fs::exists(w.sb.path("out/trials.jsonl")));
  }
}

// ---- Anytime planners' records ---------------------------------------------------------------

TEST_CASE("records: ara and amra hold their solutions as time_s, cost, bound, expansions",
          "[host][anytime]") {
  World w;
  w.yaml.problems = "problems:\n  kind: random\n  count: 4\n  seed: 11\n";
  w.yaml.planners =
      "planners:\n"
      "  - {label: ARA, algorithm: ara, epsilon: [5, 3, 2, 1.5, 1]}\n"
      "  - {label: AMRA, algorithm: amra, w1: 4, w2: 3, w1_decrement: 1, w2_decrement: 1,\n"
      "     resolutions: [1, 3, 9]}\n"
      "  - {label: AStar, algorithm: astar}\n";
  w.write();
  const RunResult r = w.run();
  INFO(r.describe());
  REQUIRE(r.code == 0);
  const auto trials = by_key(read_trials(w.default_output() / "trials.jsonl"));
  int checked = 0;
  for (uint32_t p = 0; p < 4; ++p) {
    const YAML::Node astar = trials.at("AStar#" + std::to_string(p)).node;
    if (astar["status"].as<std::string>() != "solved") continue;
    const double optimum = astar["cost"].as<double>();
    CHECK_FALSE(astar["solutions"]);  // not an anytime planner
    for (const std::string planner : {"ARA", "AMRA"}) {
      const Trial& t = trials.at(planner + "#" + std::to_string(p));
      INFO(t.raw);
      REQUIRE(t.node["status"].as<std::string>() == "solved");
      const YAML::Node s = t.node["solutions"];
      REQUIRE(s.IsSequence());
      REQUIRE(s.size() == (planner == "ARA" ? 5u : 4u));
      for (size_t i = 0; i < s.size(); ++i) {
        REQUIRE(s[i].IsMap());
        REQUIRE(s[i].size() == 4);
        const double time = s[i]["time_s"].as<double>(), cost = s[i]["cost"].as<double>();
        const double bound = s[i]["bound"].as<double>();
        CHECK(cost <= bound * optimum * (1 + 1e-9));
        CHECK(s[i]["expansions"].as<uint64_t>() <= t.node["total_expansions"].as<uint64_t>());
        if (i > 0) {
          CHECK(time >= s[i - 1]["time_s"].as<double>());
          CHECK(cost <= s[i - 1]["cost"].as<double>());
        }
      }
      // ARA*'s bound is its tighter epsilon' = min(epsilon, cost / lowest g + h of OPEN and
      // INCONS).
      if (planner == "ARA") {
        CHECK(s[0]["bound"].as<double>() >= 1.0);
        CHECK(s[0]["bound"].as<double>() <= 5.0);
      } else {
        CHECK(s[0]["bound"].as<double>() == 12.0);
      }
      CHECK(s[s.size() - 1]["bound"].as<double>() == 1.0);
      CHECK(s[s.size() - 1]["cost"].as<double>() == Approx(optimum).epsilon(1e-9));
      CHECK(t.node["cost"].as<double>() == s[s.size() - 1]["cost"].as<double>());
      CHECK(t.node["optimal"].as<bool>());
      CHECK(t.node["planner_stats"]["proven_optimal"].as<double>() == 1.0);
      ++checked;
    }
  }
  CHECK(checked >= 4);
}

TEST_CASE("records: an anytime planner's errors name the key", "[host][anytime]") {
  struct Case {
    std::string planner, needle;
  };
  for (const Case& c : std::vector<Case>{
           {"{label: A, algorithm: ara, epsilon: [3, 4]}", "must not rise"},
           {"{label: A, algorithm: ara, epsilon: 0.5}", "must be in [1, 1e6]"},
           {"{label: A, algorithm: ara, epsilon: [3, 1], epsilon_decrement: 1}",
            "'epsilon_decrement' only with a number"},
           {"{label: A, algorithm: ara, epsilon: 3, epsilon_decrement: 0}", "must be > 0"},
           {"{label: A, algorithm: ara, epsilon: 1e5, epsilon_decrement: 1}",
            "more than 10000 iterations"},
           {"{label: A, algorithm: amra, w1: [2, 1], w2: [1, 0.5]}", "must be in [1, 1e6]"},
           {"{label: A, algorithm: amra, w1: 3, variant: optimistic}", "variant"},
           {"{label: A, algorithm: ara, resolutions: [1, 3]}", "takes one resolution"}}) {
    World w;
    w.yaml.planners = "planners:\n  - " + c.planner + "\n";
    w.write();
    const RunResult r = w.run();
    INFO(c.planner << "\n" << r.describe());
    CHECK(r.code != 0);
    CHECK(contains(r.err, c.needle));
    CHECK(contains(r.err, "exp.yaml"));
  }
}
