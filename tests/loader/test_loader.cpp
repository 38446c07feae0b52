// The host-side plugin loader (core/src/loader/plugin_loader.cpp) against real shared objects:
// the plain-C fixtures of tests/loader/fixtures (a line domain built in many variants, a
// scheduler, a plugin of ABI 1.0) and the bundled round_robin scheduler plugin.
#include <mra/loader/config_tree.hpp>
#include <mra/loader/plugin_loader.hpp>
#include <mra/search/path_check.hpp>
#include <mra/search/search.hpp>
#include <support/search_info.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using Catch::Contains;
using Catch::EndsWith;
using mra::loader::AbiDomain;
using mra::loader::AbiScheduler;
using mra::loader::ConfigTree;
using mra::loader::HostServices;
using mra::loader::Plugin;
using mra::loader::PluginError;
using mra::loader::PluginInfo;
using mra::loader::PluginKind;
using mra::search::MultiResolutionSearch;
using mra::search::PlannerSpec;
using mra::search::SearchResult;
using mra::search::SearchStatus;
using mra::test::SearchInfoFor;

static_assert(mra::search::is_domain<AbiDomain>::value, "AbiDomain models the domain concept");

namespace {

const std::string kFixtureDir = MRA_TEST_FIXTURE_DIR;
const std::string kBundledDir = MRA_TEST_BUNDLED_DIR;

// What the loader reports as a file's path: absolute and lexically normal.
std::string reported(const std::string& path) {
  return fs::absolute(fs::path(path)).lexically_normal().string();
}

// A configuration tree parsed from YAML; "" gives the NULL root of an absent section.
std::unique_ptr<ConfigTree> yaml(const std::string& text = "") {
  auto tree = std::make_unique<ConfigTree>("test.yaml", "/base");
  if (!text.empty()) ConfigTree::parse_into(*tree, text);
  return tree;
}

// One host for the whole test program, logging into a string stream the tests can read.
std::ostringstream& host_log() {
  static std::ostringstream log;
  return log;
}
HostServices& host() {
  static HostServices services(&host_log(), MRA_LOG_INFO, 1u << 30);
  return services;
}

std::string abi(unsigned major, unsigned minor) {
  return std::to_string(major) + "." + std::to_string(minor);
}
const std::string kHostAbi = abi(MRA_ABI_VERSION_MAJOR, MRA_ABI_VERSION_MINOR);

// "domain 'mra.test.c_domain' (/abs/fixture_c_domain.so)": how messages name the fixture.
std::string named(const char* path, const std::string& id = "mra.test.c_domain") {
  return "domain '" + id + "' (" + reported(path) + ")";
}

// Sets or unsets an environment variable for one scope and restores what was there before.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = std::string(old);
    if (value)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_.c_str(), old_->c_str(), 1);
    else
      ::unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

// A fresh, empty directory, removed at the end of the scope.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("mra_test_loader_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// FNV-1a 64, written here independently of the loader's, as 16 hex digits.
std::string fnv1a(const std::string& bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// A host-owned successor batch of the capacity a domain asks for (or another one).
struct Batch {
  Batch(uint32_t capacity, uint32_t heuristics)
      : states(capacity),
        costs(capacity),
        h(size_t(capacity) * heuristics),
        masks(capacity),
        flags(capacity) {
    batch = mra_successor_batch{sizeof(mra_successor_batch),
                                capacity,
                                0,
                                heuristics,
                                states.data(),
                                costs.data(),
                                h.data(),
                                masks.data(),
                                flags.data()};
  }
  explicit Batch(const AbiDomain& d) : Batch(d.max_successors(), d.heuristic_count()) {}
  mra_successor_batch& fresh() {
    batch.count = 0;
    return batch;
  }
  std::vector<int32_t> states;
  std::vector<double> costs, h;
  std::vector<uint32_t> masks, flags;
  mra_successor_batch batch{};
};

// The fixture's test-only counters (see FIXTURE_COUNTERS_ID in line_domain.c).
struct FixtureCounters {
  uint32_t struct_size;
  int32_t live;
  uint32_t created;
  uint32_t out_of_space_expansions;
  uint32_t init_calls, deinit_calls;
  char init_path[4096];
};
const FixtureCounters& counters(const Plugin& plugin) {
  auto* c = static_cast<const FixtureCounters*>(
      plugin.entry().get_factory("mra.test.fixture_counters/2"));
  REQUIRE(c != nullptr);
  REQUIRE(c->struct_size == sizeof(FixtureCounters));
  return *c;
}
int32_t live_instances(const Plugin& plugin) {
  return __atomic_load_n(&counters(plugin).live, __ATOMIC_SEQ_CST);
}
uint32_t created_instances(const Plugin& plugin) {
  return __atomic_load_n(&counters(plugin).created, __ATOMIC_SEQ_CST);
}
uint32_t out_of_space_expansions(const Plugin& plugin) {
  return __atomic_load_n(&counters(plugin).out_of_space_expansions, __ATOMIC_SEQ_CST);
}

// A domain of the C fixture over `config`, with problems `problems` loaded and problem 0 set.
std::unique_ptr<AbiDomain> line(const std::string& config, const std::string& problems = "") {
  static const Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  auto tree = yaml(config);
  auto d = std::make_unique<AbiDomain>(plugin, *tree, host());
  if (!problems.empty()) {
    auto p = yaml(problems);
    REQUIRE(d->load_problems(*p) >= 1);
    d->set_problem(0);
  }
  return d;
}

// Checks that a found path is made of real edges of the domain and costs what the search said.
void check_path(const AbiDomain& domain, const PlannerSpec& spec, const SearchResult& result,
                int32_t start) {
  REQUIRE(result.status == SearchStatus::kSolved);
  REQUIRE(result.path_length >= 1);
  CHECK(result.path.front() == start);
  mra::search::PathCheck check = mra::search::check_path(
      domain, result.path, result.path_length, &start, result.cost, spec.action_resolutions());
  INFO(check.reason);
  CHECK(check.ok);
}

}  // namespace

// ---- Loading a plugin ------------------------------------------------------------------------

TEST_CASE("the plain-C domain plugin loads and reports its entry", "[loader]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  CHECK(plugin.id() == "mra.test.c_domain");
  CHECK(plugin.version() == "0.3.1");
  CHECK(plugin.kind_name() == "domain");
  CHECK(plugin.kind() == PluginKind::kDomain);
  CHECK(plugin.descriptor().name == "C line");
  CHECK(plugin.descriptor().description.find("plain C") != std::string::npos);
  REQUIRE(plugin.plugins().size() == 1);
  // Its configuration keys, as the descriptor lists them.
  const std::vector<mra::loader::ParamInfo>& params = plugin.descriptor().params;
  REQUIRE(params.size() == 11);
  CHECK(params[0].key == "length");
  CHECK(params[0].kind == MRA_PARAM_INTEGER);
  CHECK(params[0].default_value == "64");
  CHECK(params[0].sweep());
  CHECK(params[5].key == "corrupt");
  CHECK(params[5].kind == MRA_PARAM_TREE);
  CHECK_FALSE(params[5].sweep());
  CHECK(plugin.entry().abi_major == MRA_ABI_VERSION_MAJOR);
  CHECK(plugin.entry().abi_minor == MRA_ABI_VERSION_MINOR);
  CHECK(plugin.entry().min_host_minor == 0u);
  CHECK(plugin.entry().struct_size == sizeof(mra_plugin_entry));
  CHECK(plugin.path() == reported(MRA_TEST_C_DOMAIN));
  CHECK(plugin.domain_factory().struct_size == sizeof(mra_domain_factory));
  CHECK(plugin.domain_factory().count(&plugin.domain_factory()) == 1u);
  CHECK(plugin.entry().get_factory("mra.no_such_factory/1") == nullptr);
  CHECK_THROWS_WITH(plugin.scheduler_factory(),
                    Contains(plugin.path()) && Contains("'mra.test.c_domain'") &&
                        Contains("is a domain plugin, not a scheduler plugin"));
}

TEST_CASE("file_hash is FNV-1a 64 of the file's bytes", "[loader]") {
  // The test's own FNV-1a against the published test vectors, then against the loader's.
  REQUIRE(fnv1a("") == "cbf29ce484222325");
  REQUIRE(fnv1a("a") == "af63dc4c8601ec8c");
  REQUIRE(fnv1a("foobar") == "85944171f73967e8");
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  CHECK(plugin.file_hash() == fnv1a(read_file(MRA_TEST_C_DOMAIN)));
  // Another build (here: the same bytes and one more) has another hash.
  TempDir dir;
  fs::copy_file(MRA_TEST_C_DOMAIN, dir.path() / "other.so");
  std::ofstream(dir.path() / "other.so", std::ios::app | std::ios::binary) << 'x';
  Plugin other = Plugin::load(dir.file("other.so"));
  CHECK(other.file_hash().size() == 16);
  CHECK(other.file_hash() != plugin.file_hash());
  CHECK(other.file_hash() == fnv1a(read_file(dir.file("other.so"))));
}

TEST_CASE("a relative plugin path is made absolute", "[loader]") {
  fs::path relative = fs::relative(fs::path(MRA_TEST_C_DOMAIN), fs::current_path());
  REQUIRE(relative.is_relative());
  Plugin plugin = Plugin::load(relative.string());
  CHECK(fs::path(plugin.path()).is_absolute());
  CHECK(plugin.path() == reported(MRA_TEST_C_DOMAIN));
}

TEST_CASE("copies of a plugin share one library, initialised once, outliving them", "[loader]") {
  TempDir dir;
  const std::string path = dir.file("line.so");
  fs::copy_file(MRA_TEST_C_DOMAIN, path);
  const std::string deinit_file = dir.file("deinit.txt");
  ScopedEnv env("MRA_TEST_DEINIT_FILE", deinit_file.c_str());

  std::optional<AbiDomain> domain;
  {
    Plugin a = Plugin::load(path);
    Plugin b = Plugin::load(path);
    Plugin c = a;
    CHECK(&a.entry() == &b.entry());  // one image
    CHECK(&a.entry() == &c.entry());
    CHECK(counters(a).init_calls == 1u);
    CHECK(std::string(counters(a).init_path) == reported(path));
    CHECK(counters(a).deinit_calls == 0u);
    auto config = yaml("length: 8");
    domain.emplace(a, *config, host());
  }
  // Every Plugin object is gone; the domain keeps the library loaded and initialised.
  CHECK(read_file(deinit_file).empty());
  int32_t x = 5;
  CHECK(domain->state_to_text(&x) == "x=5");
  CHECK(domain->plugin().id() == "mra.test.c_domain");
  domain.reset();
  // The last owner called deinit, once, before unloading.
  CHECK(read_file(deinit_file) == "deinit\n");
  // Loading it again initialises it again.
  Plugin again = Plugin::load(path);
  CHECK(counters(again).init_calls == 1u);
}

TEST_CASE("a file replaced under a loaded name is not initialised twice", "[loader]") {
  TempDir dir;
  const std::string path = dir.file("line.so");
  fs::copy_file(MRA_TEST_C_DOMAIN, path);
  Plugin first = Plugin::load(path);
  REQUIRE(counters(first).init_calls == 1u);
  // A rebuild: a new file (a new inode) under the same name, while the old image is loaded.
  fs::copy_file(MRA_TEST_C_DOMAIN, dir.file("new.so"));
  fs::rename(dir.file("new.so"), path);
  Plugin second = Plugin::load(path);
  CHECK(&second.entry() == &first.entry());  // dlopen gave the loaded image back
  CHECK(counters(second).init_calls == 1u);
}

TEST_CASE("a failing init refuses the plugin with its message, and deinit is not called",
          "[loader][refuse]") {
  TempDir dir;
  const std::string deinit_file = dir.file("deinit.txt");
  ScopedEnv env("MRA_TEST_DEINIT_FILE", deinit_file.c_str());
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_FAILING_INIT),
                    Contains(reported(MRA_TEST_FAILING_INIT)) && Contains("init failed") &&
                        Contains("fixture: init refused on purpose"));
  CHECK(read_file(deinit_file).empty());
  // The probe calls init too (before it reads any descriptor), and says the same.
  const PluginInfo info = mra::loader::probe_plugin(MRA_TEST_FAILING_INIT);
  // The plugin's message says what went wrong; its status is not repeated after it.
  CHECK(info.problem == "init failed: fixture: init refused on purpose");
  CHECK(info.plugins.empty());
  CHECK(read_file(deinit_file).empty());
  // Resolving an id skips it, naming it among the files that could not be read.
  CHECK_THROWS_WITH(
      mra::loader::find_plugin("mra.test.failing_init", "", {kFixtureDir}, PluginKind::kDomain),
      Contains("no domain plugin with id 'mra.test.failing_init'") &&
          Contains("could not be read"));
}

// ---- Versions -----------------------------------------------------------------------------------

TEST_CASE("a plugin of ABI 1.0 is refused, naming both versions", "[loader][refuse][version]") {
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_ABI1),
                    Contains(reported(MRA_TEST_ABI1)) && Contains("another ABI major version") &&
                        Contains("plugin ABI 1.0") && Contains("host ABI " + kHostAbi));
  // The probe says the same, and still tells which plugin it is.
  PluginInfo info = mra::loader::probe_plugin(MRA_TEST_ABI1);
  CHECK_FALSE(info.ok());
  CHECK(info.refused_id == "mra.test.abi1");
  CHECK(info.plugins.empty());
  CHECK(info.abi_major == 1u);
  CHECK_THAT(info.problem, Contains("plugin ABI 1.0") && Contains("host ABI " + kHostAbi));
}

TEST_CASE("a plugin of a later ABI major is refused, naming both versions",
          "[loader][refuse][version]") {
  const std::string theirs = "plugin ABI " + abi(MRA_ABI_VERSION_MAJOR + 1, MRA_ABI_VERSION_MINOR);
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_WRONG_MAJOR), Contains(reported(MRA_TEST_WRONG_MAJOR)) &&
                                                            Contains(theirs) &&
                                                            Contains("host ABI " + kHostAbi));
  CHECK_THAT(mra::loader::probe_plugin(MRA_TEST_WRONG_MAJOR).problem, Contains(theirs));
}

TEST_CASE("a newer minor loads when this host can serve it, and is refused when not",
          "[loader][version]") {
  SECTION("built against 3.(k+1), needing only 3.k: loads and runs") {
    Plugin plugin = Plugin::load(MRA_TEST_NEWER_MINOR_SERVABLE);
    CHECK(plugin.entry().abi_minor == MRA_ABI_VERSION_MINOR + 1);
    CHECK(plugin.entry().min_host_minor == 0u);
    // Its entry, descriptors and params are longer than this host's (fields of the newer minor):
    // only the prefix is read.
    CHECK(plugin.entry().struct_size > sizeof(mra_plugin_entry));
    const mra_domain_factory& factory = plugin.domain_factory();
    CHECK(factory.get_descriptor(&factory, 0)->struct_size > sizeof(mra_plugin_descriptor));
    CHECK(factory.get_descriptor(&factory, 0)->params[0]->struct_size > sizeof(mra_param_info));
    CHECK(plugin.descriptor().params.size() == 11);
    auto config = yaml("length: 30");
    AbiDomain domain(plugin, *config, host());
    auto problems = yaml("{start: [2], goal: [25]}");
    REQUIRE(domain.load_problems(*problems) == 1);
    domain.set_problem(0);
    MultiResolutionSearch<AbiDomain> search(domain);
    const int32_t start = 2;
    SearchResult r = search.solve(PlannerSpec::weighted_a(0, 1.0), &start, nullptr);
    REQUIRE(r.status == SearchStatus::kSolved);
    CHECK(r.cost == 23.0);
    CHECK(mra::loader::probe_plugin(MRA_TEST_NEWER_MINOR_SERVABLE).ok());
  }
  SECTION("built against 3.(k+1) and needing it: refused, naming the versions") {
    const std::string needs = "ABI 3." + std::to_string(MRA_ABI_VERSION_MINOR + 1) + " or later";
    const std::string versions = "plugin ABI " +
                                 abi(MRA_ABI_VERSION_MAJOR, MRA_ABI_VERSION_MINOR + 1) +
                                 ", host ABI " + kHostAbi;
    CHECK_THROWS_WITH(Plugin::load(MRA_TEST_NEWER_MINOR),
                      Contains(reported(MRA_TEST_NEWER_MINOR)) && Contains("needs a newer host") &&
                          Contains(needs) && Contains(versions));
    // Refused before init: nothing of the library ran, so it is not known by its ids.
    PluginInfo info = mra::loader::probe_plugin(MRA_TEST_NEWER_MINOR);
    CHECK(info.plugins.empty());
    CHECK_THAT(info.problem, Contains(needs) && Contains(versions));
  }
  SECTION("min_host_minor past its own abi_minor: a malformed entry") {
    CHECK_THROWS_WITH(Plugin::load(MRA_TEST_CONTRADICTORY_MINOR),
                      Contains("malformed entry") &&
                          Contains("min_host_minor " + std::to_string(MRA_ABI_VERSION_MINOR + 1)) &&
                          Contains("abi_minor " + std::to_string(MRA_ABI_VERSION_MINOR)));
  }
}

// ---- Other refusals at load -------------------------------------------------------------------

TEST_CASE("a shared object without the entry symbol is refused, with the export hint",
          "[loader][refuse]") {
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_NO_ENTRY),
                    Contains(reported(MRA_TEST_NO_ENTRY)) && Contains("not an mra plugin") &&
                        Contains("'" MRA_PLUGIN_ENTRY_SYMBOL "'") &&
                        Contains("declare it with MRA_PLUGIN_EXPORT from <mra/abi/plugin.h>") &&
                        Contains("mra_add_plugin"));
  CHECK_THAT(mra::loader::probe_plugin(MRA_TEST_NO_ENTRY).problem, Contains("MRA_PLUGIN_EXPORT"));
}

TEST_CASE("malformed entries and factories are refused, naming the file", "[loader][refuse]") {
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_TRUNCATED_ENTRY),
                    Contains(reported(MRA_TEST_TRUNCATED_ENTRY)) && Contains("malformed entry") &&
                        Contains("struct_size"));
  // The entry is fine, the factory is not: refused at load, not at the first create.
  CHECK_THROWS_WITH(Plugin::load(MRA_TEST_SMALL_FACTORY),
                    Contains(reported(MRA_TEST_SMALL_FACTORY)) &&
                        Contains("malformed domain factory: struct_size") &&
                        Contains("does not cover create"));
}

TEST_CASE("bad descriptors are refused in one line naming the file, at load and in the probe",
          "[loader][refuse][descriptors]") {
  const struct {
    const char* path;
    std::string problem;
  } cases[] = {
      {MRA_TEST_DESCRIPTORS_DUPLICATE_ID,
       "malformed descriptors: plugin id 'mra.test.descriptors_duplicate_id' is listed twice "
       "(domain and domain); ids are unique in a library"},
      {MRA_TEST_DESCRIPTORS_NULL_ID, "malformed descriptor: domain 0: id is NULL"},
      {MRA_TEST_DESCRIPTORS_BAD_PARAM_KIND,
       "malformed descriptor: domain 'mra.test.descriptors_bad_param_kind': key 'log_info' has "
       "unknown kind 9 (MRA_PARAM_*: 1..6)"},
      {MRA_TEST_DESCRIPTORS_NULL_PARAM_KEY,
       "malformed descriptor: domain 'mra.test.descriptors_null_param_key': param 9: key is "
       "NULL or empty"},
      {MRA_TEST_DESCRIPTORS_SWEEP_TREE,
       "malformed descriptor: domain 'mra.test.descriptors_sweep_tree': key 'corrupt' is a tree "
       "key with the sweep flag"},
      {MRA_TEST_DESCRIPTORS_NULL_DESCRIPTOR, "malformed descriptor: domain 0 is NULL"},
      {MRA_TEST_DESCRIPTORS_NULL_COUNT, "malformed domain factory: count is NULL"},
  };
  for (const auto& c : cases) {
    INFO(c.path);
    std::string message;
    try {
      Plugin::load(c.path);
    } catch (const PluginError& e) {
      message = e.what();
    }
    // One line: the file, then the problem.
    CHECK(message.rfind(reported(c.path) + ": " + c.problem, 0) == 0);
    CHECK(message.find('\n') == std::string::npos);
    const PluginInfo info = mra::loader::probe_plugin(c.path);
    CHECK_THAT(info.problem, Contains(c.problem));
    CHECK(info.plugins.empty());
  }
}

TEST_CASE("one library holds a domain and a scheduler, each found by id and kind",
          "[loader][library]") {
  const PluginInfo info = mra::loader::probe_plugin(MRA_TEST_DOMAIN_AND_SCHEDULER);
  INFO(info.problem);
  REQUIRE(info.ok());
  REQUIRE(info.plugins.size() == 2);
  CHECK(info.plugins[0].id == "mra.test.pair_domain");
  CHECK(info.plugins[0].kind == PluginKind::kDomain);
  CHECK(info.plugins[1].id == "mra.test.pair_scheduler");
  CHECK(info.plugins[1].kind == PluginKind::kScheduler);
  CHECK(info.plugins[1].params.size() == 4);
  CHECK(info.find(PluginKind::kScheduler, "mra.test.pair_scheduler") == &info.plugins[1]);
  CHECK(info.find(PluginKind::kDomain, "mra.test.pair_scheduler") == nullptr);

  const std::vector<std::string> dirs = {kFixtureDir};
  Plugin d = mra::loader::find_plugin("mra.test.pair_domain", "", dirs, PluginKind::kDomain);
  Plugin s = mra::loader::find_plugin("mra.test.pair_scheduler", "", dirs, PluginKind::kScheduler);
  CHECK(d.path() == reported(MRA_TEST_DOMAIN_AND_SCHEDULER));
  CHECK(s.path() == d.path());
  CHECK(s.id() == "mra.test.pair_scheduler");
  CHECK(&d.entry() == &s.entry());  // one library, loaded and initialised once
  CHECK(counters(d).init_calls == 1u);
  // Both usable from one search: the domain searched with MRA* scheduled by its twin.
  auto config = yaml("length: 40");
  AbiDomain domain(d, *config, host());
  auto problems = yaml("{start: [3], goal: [31]}");
  REQUIRE(domain.load_problems(*problems) == 1);
  domain.set_problem(0);
  auto scheduler_config = yaml();
  AbiScheduler scheduler(s, *scheduler_config, host(), 1);
  MultiResolutionSearch<AbiDomain> search(domain);
  const int32_t start = 3;
  const PlannerSpec spec = PlannerSpec::mra({0, 1}, 2.0, 2.0);
  SearchResult r = search.solve(spec, &start, &scheduler);
  check_path(domain, spec, r, start);
  // Each factory refuses the other's id, and an id it does not hold.
  const mra_domain_factory& df = d.domain_factory();
  mra_domain* out = nullptr;
  char text[128] = "";
  mra_error error{sizeof(mra_error), mra_message_buffer{text, sizeof text}, nullptr};
  const mra_config view = config->view();
  CHECK(df.create(&df, host().raw(), "mra.test.pair_scheduler", &view, &out, &error) ==
        MRA_ERROR_NOT_FOUND);
  CHECK(out == nullptr);
}

TEST_CASE("a planner factory is read, checked and chosen like the others", "[loader][library]") {
  const PluginInfo info = mra::loader::probe_plugin(MRA_TEST_DOMAIN_AND_PLANNER);
  INFO(info.problem);
  REQUIRE(info.ok());
  REQUIRE(info.plugins.size() == 2);
  CHECK(info.plugins[1].kind == PluginKind::kPlanner);
  CHECK(info.plugins[1].kind_name() == "planner");
  CHECK(info.plugins[1].id == "mra.test.with_planner_planner");
  REQUIRE(info.plugins[1].params.size() == 1);
  CHECK(info.plugins[1].params[0].key == "greed");
  Plugin planner = mra::loader::find_plugin("mra.test.with_planner_planner", "", {kFixtureDir},
                                            PluginKind::kPlanner);
  CHECK(planner.kind_name() == "planner");
  const mra_planner_factory& f = planner.planner_factory();
  CHECK(f.count(&f) == 1u);
  mra_planner* out = nullptr;
  char text[128] = "";
  mra_error error{sizeof(mra_error), mra_message_buffer{text, sizeof text}, nullptr};
  auto config = yaml();
  const mra_config view = config->view();
  CHECK(f.create(&f, host().raw(), planner.id().c_str(), &view, nullptr, &out, &error) ==
        MRA_ERROR_UNSUPPORTED);
  CHECK(std::string(text) == "fixture: this planner creates nothing");
  CHECK_THROWS_WITH(planner.domain_factory(), Contains("is a planner plugin, not a domain plugin"));
  // The domain of the same file is its only domain: a path alone chooses it.
  Plugin domain =
      mra::loader::find_plugin(MRA_TEST_DOMAIN_AND_PLANNER, "", {}, PluginKind::kDomain);
  CHECK(domain.id() == "mra.test.with_planner");
  CHECK_THROWS_WITH(domain.planner_factory(), Contains("is a domain plugin, not a planner plugin"));
}

TEST_CASE("a file of two plugins of one kind needs FILE#ID", "[loader][library]") {
  const std::string file = reported(MRA_TEST_TWO_DOMAINS);
  CHECK_THROWS_WITH(mra::loader::find_plugin(MRA_TEST_TWO_DOMAINS, "", {}, PluginKind::kDomain),
                    Contains(file + ": holds 2 domain plugins ('mra.test.two_domains', "
                                    "'mra.test.two_domains_twin'): name one as FILE#ID"));
  Plugin twin =
      mra::loader::find_plugin(std::string(MRA_TEST_TWO_DOMAINS) + "#mra.test.two_domains_twin", "",
                               {}, PluginKind::kDomain);
  CHECK(twin.id() == "mra.test.two_domains_twin");
  CHECK(twin.descriptor().name == "C line (twin)");
  auto config = yaml("length: 5");
  AbiDomain domain(twin, *config, host());
  CHECK(domain.name() == "domain 'mra.test.two_domains_twin' (" + file + ")");
  // Relative to the experiment directory, as any path.
  Plugin first = mra::loader::find_plugin("fixture_two_domains.so#mra.test.two_domains",
                                          kFixtureDir, {}, PluginKind::kDomain);
  CHECK(first.id() == "mra.test.two_domains");
  CHECK_THROWS_WITH(mra::loader::find_plugin(std::string(MRA_TEST_TWO_DOMAINS) + "#mra.test.nope",
                                             "", {}, PluginKind::kDomain),
                    Contains(file + ": holds no domain plugin 'mra.test.nope' (it holds domain "
                                    "'mra.test.two_domains', domain 'mra.test.two_domains_twin')"));
  CHECK_THROWS_WITH(
      mra::loader::find_plugin(std::string(MRA_TEST_TWO_DOMAINS) + "#mra.test.two_domains", "", {},
                               PluginKind::kScheduler),
      Contains("holds no scheduler plugin 'mra.test.two_domains'"));
  CHECK(mra::loader::split_plugin_reference("a/b.so#x.y") ==
        std::make_pair(std::string("a/b.so"), std::string("x.y")));
  CHECK(mra::loader::split_plugin_reference("round_robin") ==
        std::make_pair(std::string("round_robin"), std::string()));
}

TEST_CASE("a plugin built against the frozen ABI 3.0 headers loads and runs on this host",
          "[loader][version][frozen]") {
  // fixture_frozen_3_0 is line_domain.c compiled against tests/abi/frozen_3_0, never edited:
  // whatever 3.x minor this host is, it must serve it.
  Plugin plugin = Plugin::load(MRA_TEST_FROZEN_3_0);
  CHECK(plugin.entry().abi_major == 3u);
  CHECK(plugin.entry().abi_minor == 0u);
  CHECK(plugin.entry().min_host_minor == 0u);
  CHECK(plugin.descriptor().params.size() == 11);
  auto config = yaml("{length: 30, dense_box: 30, heuristics: 2}");
  AbiDomain domain(plugin, *config, host());
  auto problems = yaml("{start: [2], goal: [25]}");
  REQUIRE(domain.load_problems(*problems) == 1);
  domain.set_problem(0);
  MultiResolutionSearch<AbiDomain> search(domain);
  const int32_t start = 2;
  SearchResult r = search.solve(PlannerSpec::weighted_a(0, 1.0), &start, nullptr);
  REQUIRE(r.status == SearchStatus::kSolved);
  CHECK(r.cost == 23.0);
  CHECK(mra::loader::probe_plugin(MRA_TEST_FROZEN_3_0).ok());
}

// ABI 3.2 appended the planner's label to mra.render_png/1's request: a plugin of 3.2 reads it, a
// 3.0 plugin (the frozen headers) ignores it, and a 3.2 plugin given a 3.1 host's shorter request
// does without it.
TEST_CASE("the render request's label reaches a new plugin and an old one ignores it",
          "[loader][version][frozen][render]") {
  TempDir dir;
  const std::string out = dir.file("A__w_2_-problem0.png");
  mra_render_request request{};
  request.struct_size = sizeof request;
  request.path = out.c_str();
  request.label = "A* (w=2)";
  auto config = yaml("{length: 8, pictures: true}");

  Plugin current = Plugin::load(MRA_TEST_C_DOMAIN);
  AbiDomain domain(current, *config, host());
  REQUIRE(domain.render_extension() != nullptr);
  domain.render_png(request);
  CHECK(read_file(out) == "struct_size 80\nlabel A* (w=2)\n");
  // What a 3.1 host sends: the request ends before the label, and the plugin must not read it.
  request.struct_size = offsetof(mra_render_request, label);
  domain.render_png(request);
  CHECK(read_file(out) == "struct_size 72\nno label\n");

  Plugin frozen = Plugin::load(MRA_TEST_FROZEN_3_0);
  AbiDomain old(frozen, *config, host());
  request.struct_size = sizeof request;
  old.render_png(request);
  CHECK(read_file(out) == "struct_size 80\nno label\n");
}

TEST_CASE("an id with control characters is refused and never echoed raw", "[loader][refuse]") {
  std::string message;
  try {
    Plugin::load(MRA_TEST_ODD_ID);
  } catch (const PluginError& e) {
    message = e.what();
  }
  CHECK_THAT(message, Contains("malformed descriptor: domain 0: id 'mra.test.\\x1b[31mred\\x0a'"));
  CHECK(message.find('\x1b') == std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
  PluginInfo info = mra::loader::probe_plugin(MRA_TEST_ODD_ID);
  CHECK(info.plugins.empty());
  CHECK_THAT(info.problem, Contains("\\x1b"));
}

TEST_CASE("a missing file, a non-ELF file and a symlink loop are refused with their path",
          "[loader][refuse]") {
  CHECK_THROWS_WITH(Plugin::load("/nonexistent/mra/nothing.so"),
                    Contains("/nonexistent/mra/nothing.so") && Contains("cannot open"));
  // A relative path is reported as the absolute path that was tried.
  CHECK_THROWS_WITH(Plugin::load("no_such_dir/nothing.so"),
                    Contains((fs::current_path() / "no_such_dir" / "nothing.so").string()));
  TempDir dir;
  std::ofstream(dir.path() / "fake.so") << "not an ELF file\n";
  CHECK_THROWS_WITH(Plugin::load(dir.file("fake.so")),
                    Contains(dir.file("fake.so")) && Contains("cannot load shared object"));
  fs::create_symlink(dir.path() / "loop.so", dir.path() / "loop.so");
  CHECK_THROWS_WITH(Plugin::load(dir.file("loop.so")),
                    Contains(dir.file("loop.so")) && Contains("symbolic links"));
  fs::create_directory(dir.path() / "dir.so");
  CHECK_THROWS_WITH(Plugin::load(dir.file("dir.so")),
                    Contains(dir.file("dir.so")) && Contains("not a regular file"));
}

// ---- AbiDomain: the instance
// ----------------------------------------------------------------------

TEST_CASE("AbiDomain destroys the instance it created", "[loader][domain]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  const int32_t live = live_instances(plugin);
  const uint32_t created = created_instances(plugin);
  {
    auto a_config = yaml(), b_config = yaml("length: 3");
    AbiDomain a(plugin, *a_config, host());
    AbiDomain b(plugin, *b_config, host());
    CHECK(live_instances(plugin) == live + 2);
    CHECK(created_instances(plugin) == created + 2);
  }
  CHECK(live_instances(plugin) == live);
  // A refused configuration creates nothing; one refused after create is destroyed.
  auto bad = yaml("colour: red");
  CHECK_THROWS_AS(AbiDomain(plugin, *bad, host()), PluginError);
  CHECK(created_instances(plugin) == created + 2);
  auto bad_info = yaml("info: zero_words");
  CHECK_THROWS_AS(AbiDomain(plugin, *bad_info, host()), PluginError);
  auto bad_vtable = yaml("vtable: evaluate");
  CHECK_THROWS_AS(AbiDomain(plugin, *bad_vtable, host()), PluginError);
  CHECK(created_instances(plugin) == created + 4);
  CHECK(live_instances(plugin) == live);
}

TEST_CASE("AbiDomain: info, problems, goal texts and heuristics of the C domain",
          "[loader][domain]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  auto config = yaml("{length: 20, heuristics: 2}");
  AbiDomain domain(plugin, *config, host());
  CHECK(domain.state_words() == 1);
  CHECK(domain.max_successors() == 3);
  CHECK(domain.resolution_count() == 2);
  CHECK(domain.heuristic_count() == 2);
  CHECK(domain.resolution_names() == (std::vector<std::string>{"1", "2"}));
  CHECK(domain.heuristic_names() == (std::vector<std::string>{"distance", "double"}));
  CHECK(domain.raw()->struct_size == sizeof(mra_domain));
  CHECK(domain.name() == named(MRA_TEST_C_DOMAIN));
  CHECK(domain.render_extension() == nullptr);
  CHECK_THROWS_WITH(domain.render_png(mra_render_request{}),
                    Contains("'mra.test.c_domain'") && Contains("cannot render"));

  auto problems = yaml("{start: [3, 0, 19], goal: [17, 19, 2]}");
  REQUIRE(domain.load_problems(*problems) == 3);
  AbiDomain::Problem p0 = domain.problem(0);
  CHECK(p0.start == std::vector<int32_t>{3});
  CHECK(p0.goal_text == "x=17");
  CHECK(p0.reference_cost == 14.0);
  AbiDomain::Problem p2 = domain.problem(2);
  CHECK(p2.start == std::vector<int32_t>{19});
  CHECK(p2.goal_text == "x=2");
  // Past the count: refused by the host, without calling the plugin.
  CHECK_THROWS_WITH(domain.problem(3), Contains("problem_get(3)") && Contains("only 3 problems"));
  CHECK_THROWS_WITH(domain.set_problem(3), Contains("set_problem(3)") && Contains("only 3"));

  // A new load replaces the list; a region goal has a text of its own.
  auto region = yaml("{start: [1], region: [[10, 12]], snap: true}");
  REQUIRE(domain.load_problems(*region) == 1);
  CHECK(domain.problem(0).goal_text == "x in [10, 12], snapped");
  CHECK(domain.problem(0).reference_cost == 9.5);
  CHECK_THROWS_AS(domain.problem(1), PluginError);
  domain.set_problem(0);
  int32_t x = 5;
  CHECK(domain.state_to_text(&x) == "x=5");
  x = -12;
  CHECK(domain.state_to_text(&x) == "snap(x=11)");
}

TEST_CASE("ConfigTree: positions are FILE:LINE:COL, so flow-style nodes on one line differ",
          "[loader][config]") {
  auto tree = yaml("a: {b: 1, c: [2, 3]}\nd:\n");
  const mra_config_node* a = tree->root()->children[0];
  CHECK(ConfigTree::where(a) == "test.yaml:1:4");
  CHECK(ConfigTree::where(a->children[0]) == "test.yaml:1:8");
  CHECK(ConfigTree::where(a->children[1]->children[1]) == "test.yaml:1:18");
  // A null value has no mark of its own: it is placed at its key.
  CHECK(ConfigTree::where(tree->root()->children[1]) == "test.yaml:2:1");
  CHECK(ConfigTree::position("f.yaml", 3, 0) == "f.yaml:3");  // column unknown
  struct Case {
    const char* text;
    const char* message;
  };
  for (const Case& c : {Case{"a: 1\nb: {x: 1, x: 2}\n", "test.yaml:2:11: key 'x' is given twice"},
                        Case{"a: [1, 2\nb: 3\n", "test.yaml:2:2: invalid YAML"}}) {
    INFO(c.text);
    ConfigTree bad("test.yaml", "/base");
    CHECK_THROWS_WITH(ConfigTree::parse_into(bad, c.text), Catch::Matchers::StartsWith(c.message));
  }
}

TEST_CASE("AbiDomain: the plugin's messages and nodes come through", "[loader][domain]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  auto catch_error = [](auto&& body) -> std::pair<std::string, const mra_config_node*> {
    try {
      body();
    } catch (const PluginError& e) {
      return {e.what(), e.node()};
    }
    FAIL("no PluginError");
    return {"", nullptr};
  };

  SECTION("an unknown config key, at its line and column") {
    auto config = yaml("length: 9\nwidth: 3\n");
    auto [what, node] = catch_error([&] { AbiDomain(plugin, *config, host()); });
    CHECK_THAT(what, Contains(named(MRA_TEST_C_DOMAIN)) && Contains("create: unknown key 'width'"));
    REQUIRE(node != nullptr);
    CHECK(ConfigTree::where(node) == "test.yaml:2:8");  // the value 3 of `width: 3`
  }
  SECTION("a bad config value") {
    auto config = yaml("length: zero");
    CHECK_THROWS_WITH(AbiDomain(plugin, *config, host()),
                      Contains("key 'length'") && Contains("'zero'"));
  }
  SECTION("bad problems, at the line of the item at fault") {
    auto config = yaml("length: 10");
    AbiDomain domain(plugin, *config, host());
    auto seed = yaml("{start: [1], goal: [2], seed: 1}");
    CHECK_THROWS_WITH(domain.load_problems(*seed),
                      EndsWith("load_problems: problems: unknown key 'seed'"));
    auto outside = yaml("start: [1, 2]\ngoal:\n  - 3\n  - 10\n");
    auto [what, node] = catch_error([&] { domain.load_problems(*outside); });
    CHECK_THAT(what, Contains("item 1 is not a cell of the line"));
    REQUIRE(node != nullptr);
    CHECK(ConfigTree::where(node) == "test.yaml:4:5");
    auto neither = yaml("{start: [1]}");
    CHECK_THROWS_WITH(domain.load_problems(*neither),
                      EndsWith("exactly one of 'goal' and 'region'"));
  }
  SECTION("a node that is not in the tree of the failing call is dropped") {
    // Here the plugin names the root of create's config, long gone: the host must not print it.
    auto config = yaml("{length: 10, corrupt: {kind: stale_node, at: 4}}");
    AbiDomain domain(plugin, *config, host());
    auto problems = yaml("{start: [1], goal: [2]}");
    auto [what, node] = catch_error([&] { domain.load_problems(*problems); });
    CHECK_THAT(what, Contains("fixture: names a node of an old tree"));
    CHECK(node == nullptr);
    const int32_t four = 4;
    Batch batch(domain);
    auto [expand_what, expand_node] = catch_error([&] { domain.expand(&four, 0, batch.fresh()); });
    CHECK_THAT(expand_what, Contains("expand(x=4, resolution 0): fixture: names a node"));
    CHECK(expand_node == nullptr);
  }
}

TEST_CASE("AbiDomain: expand and evaluate through the domain concept", "[loader][domain]") {
  auto domain = line("{length: 10, heuristics: 2}", "{start: [4], goal: [7]}");
  Batch batch(*domain);
  const int32_t start = 4;
  SECTION("resolution 0 moves by 1") {
    mra_successor_batch& out = batch.fresh();
    domain->expand(&start, 0, out);
    REQUIRE(out.count == 2);
    CHECK(batch.states[0] == 3);
    CHECK(batch.states[1] == 5);
    CHECK(batch.costs[0] == 1.0);
    CHECK(batch.h[0] == 4.0);  // successor 0, heuristic 0
    CHECK(batch.h[1] == 8.0);  // successor 0, heuristic 1: twice
    CHECK(batch.h[2] == 2.0);
    CHECK(batch.masks[0] == 1u);  // odd: resolution 0 only
    CHECK(batch.flags[0] == 0u);
  }
  SECTION("resolution 1 moves by 2 and stays in its space") {
    mra_successor_batch& out = batch.fresh();
    domain->expand(&start, 1, out);
    REQUIRE(out.count == 2);
    CHECK(batch.states[0] == 2);
    CHECK(batch.states[1] == 6);
    CHECK(batch.costs[0] == 2.0);
    CHECK(batch.masks[1] == 3u);
  }
  SECTION("evaluate") {
    double h[2];
    uint32_t space, flags;
    domain->evaluate(&start, h, &space, &flags);
    CHECK(h[0] == 3.0);
    CHECK(h[1] == 6.0);
    CHECK(space == 3u);
    CHECK(flags == 0u);
    const int32_t goal = 7;
    domain->evaluate(&goal, h, &space, &flags);
    CHECK(h[0] == 0.0);
    CHECK(flags == MRA_STATE_FLAG_GOAL);
  }
  SECTION("failed statuses become errors with the plugin's message") {
    CHECK_THROWS_WITH(domain->expand(&start, 2, batch.fresh()),
                      Contains(named(MRA_TEST_C_DOMAIN)) && Contains("expand(x=4, resolution 2)") &&
                          EndsWith("expand: bad argument (resolution 2)"));
    Batch small(1, 2);
    CHECK_THROWS_WITH(domain->expand(&start, 0, small.fresh()), EndsWith("the batch is full"));
    CHECK(small.batch.count <= small.batch.capacity);
  }
  SECTION("a batch that holds another number of heuristics is the host's error") {
    Batch wrong(3, 1);
    CHECK_THROWS_WITH(
        domain->expand(&start, 0, wrong.fresh()),
        Contains("host error") && Contains("holds 1 heuristics") && Contains("offers 2"));
  }
}

TEST_CASE("a region goal reached by a snap successor of space mask 0", "[loader][domain]") {
  auto domain = line("length: 30", "{start: [2], region: [[20, 24]], snap: true}");
  Batch batch(*domain);
  const int32_t in_region = 21;
  domain->expand(&in_region, 0, batch.fresh());
  REQUIRE(batch.batch.count == 3);
  CHECK(batch.states[2] == -22);
  CHECK(batch.masks[2] == 0u);
  CHECK(batch.flags[2] == MRA_STATE_FLAG_GOAL);
  CHECK(batch.costs[2] == 0.5);
  CHECK(batch.flags[0] == 0u);  // the cells themselves are not goals
  MultiResolutionSearch<AbiDomain> search(*domain);
  const int32_t start = 2;
  for (const PlannerSpec& spec :
       {PlannerSpec::weighted_a(0, 1.0), PlannerSpec::mra({0, 1}, 2, 2)}) {
    AbiScheduler scheduler(Plugin::load(MRA_TEST_C_SCHEDULER), *yaml(), host(), 1);
    SearchResult r = search.solve(spec, &start, &scheduler);
    INFO(r.error);
    REQUIRE(r.status == SearchStatus::kSolved);
    // The path ends at a snap state, taken from a cell of the region.
    CHECK(r.path.back() < 0);
    CHECK(-1 - r.path.back() >= 20);
    CHECK(-1 - r.path.back() <= 24);
    CHECK(r.cost >= 18.5 - 1e-9);
    CHECK(r.cost <= 4 * 18.5 + 1e-9);
    if (spec.algorithm == mra::search::Algorithm::kWeightedA) CHECK(r.cost == 18.5);
    check_path(*domain, spec, r, start);
  }
}

// ---- AbiDomain: refusals at creation ------------------------------------------------------------

TEST_CASE("a vtable with a NULL required function is refused at creation", "[loader][refuse]") {
  const char* slots[] = {"get_info", "load_problems", "problem_get", "set_problem", "expand",
                         "evaluate", "state_to_text", "last_error",  "destroy"};
  for (const char* slot : slots) {
    INFO(slot);
    auto config = yaml(std::string("vtable: ") + slot);
    CHECK_THROWS_WITH(AbiDomain(Plugin::load(MRA_TEST_C_DOMAIN), *config, host()),
                      Contains(named(MRA_TEST_C_DOMAIN)) &&
                          Contains(std::string("vtable has no ") + slot + " (NULL)"));
  }
  // get_extension is the one that may be NULL.
  auto config = yaml("vtable: get_extension");
  AbiDomain domain(Plugin::load(MRA_TEST_C_DOMAIN), *config, host());
  CHECK(domain.render_extension() == nullptr);
}

TEST_CASE("a vtable whose struct_size is 8 is refused at creation", "[loader][refuse]") {
  auto config = yaml("vtable: size_8");
  CHECK_THROWS_WITH(AbiDomain(Plugin::load(MRA_TEST_C_DOMAIN), *config, host()),
                    Contains(named(MRA_TEST_C_DOMAIN)) &&
                        Contains("vtable struct_size 8 is smaller than the ABI 3.0 vtable (" +
                                 std::to_string(sizeof(mra_domain)) + " bytes)"));
}

TEST_CASE("get_info that fails or describes an impossible domain is refused", "[loader][refuse]") {
  const std::pair<const char*, const char*> cases[] = {
      {"fail", "get_info: fixture: get_info fails on purpose"},
      {"zero_words", "state_words 0 is not in 1..4096"},
      {"resolutions_33", "resolution_count 33 is not in 1..32"},
      {"heuristics_0", "heuristic_count 0 is not in 1..16"},
      {"heuristics_17", "heuristic_count 17 is not in 1..16"},
      {"null_resolution_names", "resolution_names is NULL"},
      {"null_heuristic_name", "heuristic_names[1] is NULL or empty"},
      {"duplicate_names", "resolution_names has '1' twice"},
      {"zero_successors", "max_successors 0 is not in 1.."},
      {"huge_successors", "max_successors 2147483647 is not in 1.."},
  };
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  const int32_t live = live_instances(plugin);
  for (const auto& [defect, message] : cases) {
    INFO(defect);
    auto config = yaml(std::string("info: ") + defect);
    CHECK_THROWS_WITH(AbiDomain(plugin, *config, host()),
                      Contains(named(MRA_TEST_C_DOMAIN)) && Contains(message));
  }
  CHECK(live_instances(plugin) == live);  // each destroyed after its refusal
}

TEST_CASE("a failing create becomes a PluginError carrying the plugin's message",
          "[loader][refuse]") {
  Plugin plugin = Plugin::load(MRA_TEST_FAILING_CREATE);  // loading itself is fine
  auto config = yaml("length: 4");
  try {
    AbiDomain domain(plugin, *config, host());
    FAIL("create succeeded");
  } catch (const PluginError& e) {
    CHECK_THAT(e.what(), Contains(named(MRA_TEST_FAILING_CREATE, "mra.test.failing_create")) &&
                             Contains("create: fixture: create refused on purpose"));
    CHECK(e.node() == config->root());
  }
}

// ---- AbiDomain: refusals at run time ------------------------------------------------------------

TEST_CASE("bad values from expand end the call with a message naming plugin, call and state",
          "[loader][refuse][runtime]") {
  const std::pair<const char*, const char*> cases[] = {
      {"nan_cost", "successor 0 has cost nan (costs must be finite and > 0)"},
      {"inf_cost", "successor 0 has cost inf"},
      {"zero_cost", "successor 0 has cost 0 "},
      {"negative_cost", "successor 0 has cost -1 "},
      {"nan_h", "successor 0 has heuristic 0 = nan (heuristics must be finite and >= 0)"},
      {"inf_h", "successor 0 has heuristic 0 = inf"},
      {"negative_h", "successor 0 has heuristic 0 = -2"},
      {"high_mask", "successor 0 has space mask 5 with bits past resolution_count 2"},
      {"past_capacity", "count 8 is past the batch capacity 3"},
      {"batch_capacity", "the domain changed the batch's capacity or arrays"},
  };
  for (const auto& [kind, message] : cases) {
    INFO(kind);
    auto domain = line(std::string("{length: 30, corrupt: {kind: ") + kind + ", at: 12}}",
                       "{start: [3], goal: [20]}");
    Batch batch(*domain);
    const int32_t fine = 11, bad = 12;
    domain->expand(&fine, 0, batch.fresh());  // other states are unaffected
    CHECK(batch.batch.count == 2);
    CHECK_THROWS_WITH(
        domain->expand(&bad, 0, batch.fresh()),
        Contains(named(MRA_TEST_C_DOMAIN) + ": expand(x=12, resolution 0): ") && Contains(message));
    CHECK(batch.batch.count <= batch.batch.capacity);
    CHECK(batch.batch.capacity == 3u);
  }
}

TEST_CASE("bad values of any heuristic are refused, not only of heuristic 0",
          "[loader][refuse][runtime]") {
  auto domain =
      line("{length: 30, heuristics: 2, corrupt: {kind: negative_h, at: 12, heuristic: 1}}",
           "{start: [3], goal: [20]}");
  Batch batch(*domain);
  const int32_t bad = 12;
  CHECK_THROWS_WITH(domain->expand(&bad, 1, batch.fresh()),
                    Contains("expand(x=12, resolution 1): successor 0 has heuristic 1 = -2"));
  double h[2];
  uint32_t space, flags;
  CHECK_THROWS_WITH(domain->evaluate(&bad, h, &space, &flags),
                    Contains(named(MRA_TEST_C_DOMAIN) + ": evaluate(x=12): heuristic 1 = -2"));
}

TEST_CASE("bad values from evaluate and failed calls end the call with the plugin's message",
          "[loader][refuse][runtime]") {
  double h;
  uint32_t space, flags;
  const int32_t bad = 12;
  {
    auto domain = line("{length: 30, corrupt: {kind: nan_h, at: 12}}", "{start: [3], goal: [20]}");
    CHECK_THROWS_WITH(domain->evaluate(&bad, &h, &space, &flags),
                      Contains("evaluate(x=12): heuristic 0 = nan"));
  }
  {
    auto domain =
        line("{length: 30, corrupt: {kind: high_mask, at: 12}}", "{start: [3], goal: [20]}");
    CHECK_THROWS_WITH(domain->evaluate(&bad, &h, &space, &flags),
                      Contains("evaluate(x=12): space mask 7 has bits past resolution_count 2"));
  }
  {
    auto domain = line("{length: 30, corrupt: {kind: fail, at: 12, message: 'no luck at 12'}}",
                       "{start: [3], goal: [20]}");
    CHECK_THROWS_WITH(domain->evaluate(&bad, &h, &space, &flags),
                      EndsWith("evaluate(x=12): no luck at 12"));
    Batch batch(*domain);
    CHECK_THROWS_WITH(domain->expand(&bad, 0, batch.fresh()),
                      EndsWith("expand(x=12, resolution 0): no luck at 12"));
  }
  {
    // A plugin that says nothing: its status is what the message says.
    auto domain = line("{length: 30, corrupt: {kind: fail, at: 12, message: ''}}",
                       "{start: [3], goal: [20]}");
    CHECK_THROWS_WITH(domain->evaluate(&bad, &h, &space, &flags),
                      EndsWith("evaluate(x=12): internal error (6)"));
  }
}

TEST_CASE("post_process: a good processed path is kept, every bad one refused by name",
          "[loader][refuse][runtime][post_process]") {
  const std::vector<int32_t> path = {3, 4, 5, 6, 7, 8};
  {
    auto plain = line("{length: 30}", "{start: [3], goal: [8]}");
    CHECK_FALSE(plain->can_post_process());
    CHECK_THROWS_WITH(plain->post_process(path, 6, 1), Contains("cannot post-process paths"));
  }
  {
    auto domain = line("{length: 30, post_process: ok}", "{start: [3], goal: [8]}");
    domain->set_problem(0);
    REQUIRE(domain->can_post_process());
    const AbiDomain::Processed processed = domain->post_process(path, 6, 1);
    CHECK(processed.count == 4u);
    CHECK(processed.states == std::vector<int32_t>{3, 5, 7, 8});
    CHECK(processed.cost == 5.0);
    CHECK_THROWS_WITH(domain->post_process(path, 5, 1),
                      Contains("post_process: the path has 6 words, not 5 states"));
  }
  const std::pair<const char*, const char*> cases[] = {
      {"wrong_start", "post_process: the processed path does not begin at the start"},
      {"not_goal", "post_process: the processed path does not end at a goal"},
      {"count_zero", "post_process: returned 0 states for a path of 6"},
      {"count_past", "post_process: returned 7 states for a path of 6"},
      {"nan_cost", "post_process: returned a cost that is not finite and >= 0"},
      {"negative_cost", "post_process: returned a cost that is not finite and >= 0"},
      {"fail", "post_process: fixture: post_process fails on purpose"},
  };
  for (const auto& [kind, message] : cases) {
    INFO(kind);
    auto domain =
        line(std::string("{length: 30, post_process: ") + kind + "}", "{start: [3], goal: [8]}");
    domain->set_problem(0);
    CHECK_THROWS_WITH(domain->post_process(path, 6, 1),
                      Contains(named(MRA_TEST_C_DOMAIN)) && Contains(message));
  }
}

TEST_CASE(
    "process_points: a continuous path's count and cost are checked by name, an older "
    "struct is not read past its size",
    "[loader][refuse][runtime][post_process]") {
  const std::vector<double> points = {3.0, 4.5, 6.0, 8.0};  // four 1D points
  {
    auto plain = line("{length: 30}", "{start: [3], goal: [8]}");
    CHECK_FALSE(plain->can_process_points());
    CHECK_THROWS_WITH(plain->process_points(points, 1, 1),
                      Contains("cannot post-process continuous paths"));
  }
  {
    // process_points lies past this struct's size: the loader neither offers nor calls it.
    auto older = line("{length: 30, post_process: lattice_only}", "{start: [3], goal: [8]}");
    older->set_problem(0);
    CHECK(older->can_post_process());
    CHECK_FALSE(older->can_process_points());
    CHECK_THROWS_WITH(older->process_points(points, 1, 1),
                      Contains("no process_points in mra.post_process/1"));
  }
  {
    // A struct too short for `process` is not read at all: the host offers no post-processing.
    auto broken = line("{length: 30, post_process: short_struct}", "{start: [3], goal: [8]}");
    CHECK_FALSE(broken->can_post_process());
    CHECK_FALSE(broken->can_process_points());
  }
  {
    auto domain = line("{length: 30, post_process: ok}", "{start: [3], goal: [8]}");
    domain->set_problem(0);
    REQUIRE(domain->can_process_points());
    const AbiDomain::ProcessedPoints processed = domain->process_points(points, 1, 1);
    CHECK(processed.count == 2u);
    CHECK(processed.points == std::vector<double>{3.0, 8.0});
    CHECK(processed.cost == 5.0);
    CHECK_THROWS_WITH(domain->process_points(points, 3, 1),
                      Contains("process_points: the path has 4 values, not a whole number of "
                               "3-dimensional points"));
    CHECK_THROWS_WITH(domain->process_points({}, 1, 1), Contains("process_points: the path has 0"));
  }
  const std::pair<const char*, const char*> cases[] = {
      {"count_zero", "process_points: returned 0 states for a path of 4"},
      {"count_past", "process_points: returned 5 states for a path of 4"},
      {"nan_cost", "process_points: returned a cost that is not finite and >= 0"},
      {"negative_cost", "process_points: returned a cost that is not finite and >= 0"},
      {"fail", "process_points: fixture: process_points fails on purpose"},
  };
  for (const auto& [kind, message] : cases) {
    INFO(kind);
    auto domain =
        line(std::string("{length: 30, post_process: ") + kind + "}", "{start: [3], goal: [8]}");
    domain->set_problem(0);
    CHECK_THROWS_WITH(domain->process_points(points, 1, 1),
                      Contains(named(MRA_TEST_C_DOMAIN)) && Contains(message));
  }
  {
    // The path itself is the caller's to check against the continuous space (the host's
    // continuous path check): a wrong first point passes here.
    auto domain = line("{length: 30, post_process: wrong_start}", "{start: [3], goal: [8]}");
    domain->set_problem(0);
    CHECK(domain->process_points(points, 1, 1).points.front() == 4.0);
  }
}

TEST_CASE("trial_stats: counters come by name, malformed ones are refused by name",
          "[loader][refuse][runtime][trial_stats]") {
  {
    auto domain = line("{length: 30, trial_stats: ok}", "{start: [3, 4], goal: [8, 9]}");
    domain->set_problem(1);
    Batch batch(*domain);
    const int32_t x = 5;
    domain->expand(&x, 0, batch.fresh());
    domain->expand(&x, 1, batch.fresh());
    const auto stats = domain->trial_stats();
    REQUIRE(stats.size() == 2u);
    CHECK(stats[0] == std::pair<std::string, double>("expansions", 2.0));
    CHECK(stats[1] == std::pair<std::string, double>("problem", 1.0));
    domain->set_problem(0);
    CHECK(domain->trial_stats()[0].second == 0.0);
    CHECK(line("{length: 30}", "{start: [3], goal: [8]}")->trial_stats().empty());
  }
  const std::pair<const char*, const char*> cases[] = {
      {"duplicate_name", "trial_stats: 'expansions' is named twice"},
      {"bad_name", "trial_stats: stat 1 has no valid name (lowercase letters, digits, '_')"},
      {"null_name", "trial_stats: stat 1 has no valid name"},
      {"nan_value", "trial_stats: 'problem' is not finite"},
      {"count_zero", "mra.trial_stats/1 is malformed"},
      {"count_65", "mra.trial_stats/1 is malformed"},
      {"null_read", "mra.trial_stats/1 is malformed"},
      {"fail", "trial_stats: fixture: trial_stats fails on purpose"},
  };
  for (const auto& [kind, message] : cases) {
    INFO(kind);
    auto domain =
        line(std::string("{length: 30, trial_stats: ") + kind + "}", "{start: [3], goal: [8]}");
    domain->set_problem(0);
    CHECK_THROWS_WITH(domain->trial_stats(),
                      Contains(named(MRA_TEST_C_DOMAIN)) && Contains(message));
  }
}

TEST_CASE("a bad value ends the search as an error instead of a wrong answer or a hang",
          "[loader][refuse][runtime]") {
  // Before the checks: a NaN cost gave no_path, a negative one looped the back-pointers.
  for (const char* kind : {"nan_cost", "negative_cost", "zero_cost", "nan_h", "past_capacity"}) {
    INFO(kind);
    auto domain = line(std::string("{length: 40, corrupt: {kind: ") + kind + ", at: 9}}",
                       "{start: [3], goal: [30]}");
    MultiResolutionSearch<AbiDomain> search(*domain);
    const int32_t start = 3;
    const auto t0 = std::chrono::steady_clock::now();
    SearchResult r = search.solve(PlannerSpec::weighted_a(0, 1.0), &start, nullptr);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
    CHECK(r.status == SearchStatus::kError);
    CHECK_THAT(r.error,
               Contains(named(MRA_TEST_C_DOMAIN)) && Contains("expand(x=9, resolution 0)"));
  }
}

TEST_CASE("plugin messages are escaped and capped", "[loader][runtime]") {
  const std::string long_text(5000, 'y');
  auto domain = line("{length: 30, corrupt: {kind: fail, at: 12, message: \"bell\\a esc\\e[2J " +
                         long_text + "\"}}",
                     "{start: [3], goal: [20]}");
  Batch batch(*domain);
  const int32_t bad = 12;
  std::string message;
  try {
    domain->expand(&bad, 0, batch.fresh());
  } catch (const PluginError& e) {
    message = e.what();
  }
  CHECK_THAT(message, Contains("bell\\x07 esc\\x1b[2J yyy"));
  CHECK(message.find('\x1b') == std::string::npos);
  CHECK(message.find('\a') == std::string::npos);
  CHECK_THAT(message, Contains("..."));
  CHECK(message.size() < 1000);
}

// ---- The host services ------------------------------------------------------------------------

TEST_CASE("the host a plugin receives: log, should_stop and the trial seed", "[loader][host]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  SECTION("log, with a level, escaped") {
    host_log().str("");
    auto config = yaml("log: \"hello from C\\e[0m\"");
    AbiDomain domain(plugin, *config, host());
    // The line names the plugin instance, and the trial while one runs.
    CHECK(host_log().str() == "plugin mra.test.c_domain: warning: hello from C\\x1b[0m\n");
    host_log().str("");
    host().set_trial_label("MRA* problem 3");
    AbiDomain in_trial(plugin, *config, host());
    host().set_trial_label("");
    CHECK(host_log().str() ==
          "plugin mra.test.c_domain (MRA* problem 3): warning: hello from C\\x1b[0m\n");
    std::ostringstream quiet;
    HostServices errors_only(&quiet, MRA_LOG_ERROR);
    AbiDomain other(plugin, *config, errors_only);
    CHECK(quiet.str().empty());
  }
  SECTION("should_stop cancels a long call") {
    auto config = yaml("length: 10");
    AbiDomain domain(plugin, *config, host());
    auto problems = yaml("{start: [1], goal: [2], wait_for_stop: true}");
    host().request_stop(true);
    CHECK_THROWS_WITH(domain.load_problems(*problems), EndsWith("problems: cancelled by the host"));
    host().request_stop(false);
  }
  SECTION("should_stop from another thread") {
    auto config = yaml("length: 10");
    AbiDomain domain(plugin, *config, host());
    auto problems = yaml("{start: [1], goal: [2], wait_for_stop: true}");
    std::thread stopper([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      host().request_stop(true);
    });
    CHECK_THROWS_WITH(domain.load_problems(*problems), Contains("cancelled by the host"));
    stopper.join();
    host().request_stop(false);
  }
  SECTION("the trial seed") {
    auto config = yaml("length: 10");
    AbiDomain domain(plugin, *config, host());
    auto problems = yaml("{start: [1], goal: [2], seed_in_goal_text: true}");
    REQUIRE(domain.load_problems(*problems) == 1);
    host().set_trial_seed(42);
    CHECK(domain.problem(0).goal_text == "x=2 (seed 42)");
    host().set_trial_seed(7);
    CHECK(domain.problem(0).goal_text == "x=2 (seed 7)");
  }
  SECTION("the host's identity and budget") {
    const mra_host* raw = host().raw();
    CHECK(raw->struct_size == sizeof(mra_host));
    CHECK(std::string(raw->name) == "mra");
    CHECK(std::string(raw->version).find('.') != std::string::npos);
    CHECK(raw->memory_budget_bytes == (1u << 30));
    CHECK(raw->get_extension(raw, "mra.no_such_extension/1") == nullptr);
  }
}

// ---- Searches through the ABI -------------------------------------------------------------------

TEST_CASE("A* over the C domain finds the optimal path", "[loader][search]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  auto config = yaml("length: 40");
  AbiDomain domain(plugin, *config, host());
  auto problems = yaml("{start: [3, 30, 11, 0, 7], goal: [17, 2, 11, 39, 8]}");
  REQUIRE(domain.load_problems(*problems) == 5);
  MultiResolutionSearch<AbiDomain> search(domain);
  const PlannerSpec spec = PlannerSpec::weighted_a(0, 1.0);
  for (uint32_t i = 0; i < 5; ++i) {
    AbiDomain::Problem p = domain.problem(i);
    domain.set_problem(i);
    const uint32_t out_of_space = out_of_space_expansions(plugin);
    SearchResult result = search.solve(spec, p.start.data(), nullptr);
    CHECK(out_of_space_expansions(plugin) == out_of_space);
    INFO("problem " << i << ": " << result.error);
    REQUIRE(result.status == SearchStatus::kSolved);
    CHECK(result.cost == Approx(p.reference_cost));
    check_path(domain, spec, result, p.start[0]);
  }
}

TEST_CASE("MRA* over the C domain with the round_robin scheduler plugin", "[loader][search]") {
  Plugin domain_plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  Plugin scheduler_plugin = Plugin::load(MRA_TEST_ROUND_ROBIN);
  REQUIRE(scheduler_plugin.id() == "round_robin");
  auto config = yaml("{length: 64, heuristics: 2}");
  AbiDomain domain(domain_plugin, *config, host());
  auto empty = yaml();
  AbiScheduler scheduler(scheduler_plugin, *empty, host(), 7);
  CHECK_FALSE(scheduler.wants_feedback());
  auto problems = yaml("{start: [0, 2, 41, 10, 5, 62], goal: [63, 40, 3, 11, 5, 1]}");
  REQUIRE(domain.load_problems(*problems) == 6);
  MultiResolutionSearch<AbiDomain> search(domain);
  // Queues on heuristic 1 (inadmissible): the anchor on heuristic 0 keeps the w2 bound.
  const PlannerSpec spec = PlannerSpec::mra({0, 1}, 2.0, 2.0, 1);
  for (uint32_t i = 0; i < 6; ++i) {
    domain.set_problem(i);
    const AbiDomain::Problem p = domain.problem(i);
    const uint32_t out_of_space = out_of_space_expansions(domain_plugin);
    SearchResult result = search.solve(spec, p.start.data(), &scheduler);
    CHECK(out_of_space_expansions(domain_plugin) == out_of_space);  // queues respect spaces
    INFO(p.start[0] << " -> " << p.goal_text << ": " << result.error);
    REQUIRE(result.status == SearchStatus::kSolved);
    CHECK(result.cost <= 2.0 * p.reference_cost + 1e-9);
    CHECK(result.cost >= p.reference_cost - 1e-9);
    REQUIRE(result.expansions.size() == 3);
    check_path(domain, spec, result, p.start[0]);
  }
}

TEST_CASE("instances of one plugin search concurrently on different threads", "[loader][search]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_DOMAIN);
  std::atomic<int> solved{0};
  auto work = [&](int32_t offset) {
    auto config = yaml("length: 200");
    AbiDomain domain(plugin, *config, host());
    auto problems = yaml("{start: [" + std::to_string(offset) + "], goal: [150]}");
    REQUIRE(domain.load_problems(*problems) == 1);
    domain.set_problem(0);
    MultiResolutionSearch<AbiDomain> search(domain);
    for (int k = 0; k < 10; ++k) {
      SearchResult r = search.solve(PlannerSpec::weighted_a(0, 1.0), &offset, nullptr);
      if (r.status == SearchStatus::kSolved && r.cost == double(150 - offset)) ++solved;
    }
  };
  std::thread t1(work, 0), t2(work, 7);
  t1.join();
  t2.join();
  CHECK(solved == 20);
}

// ---- AbiScheduler -------------------------------------------------------------------------------

TEST_CASE("AbiScheduler drives the C scheduler and the round_robin plugin", "[loader][scheduler]") {
  const double inf = std::numeric_limits<double>::infinity();
  for (const char* path : {MRA_TEST_C_SCHEDULER, MRA_TEST_ROUND_ROBIN}) {
    INFO(path);
    Plugin plugin = Plugin::load(path);
    std::vector<mra_queue_stats> stats(
        3, mra_queue_stats{sizeof(mra_queue_stats), 0, 1, 0, 1.0, 1.0, 0, 0, inf});
    auto config = yaml();
    AbiScheduler scheduler(plugin, *config, host(), 1);
    scheduler.reset(SearchInfoFor(3));
    CHECK(scheduler.choose(stats.data(), 3) == 0);
    CHECK(scheduler.choose(stats.data(), 3) == 1);
    stats[2].size = 0;
    CHECK(scheduler.choose(stats.data(), 3) == 0);  // skips the empty queue 2
    for (auto& s : stats) s.size = 0;
    CHECK_THROWS_WITH(
        scheduler.choose(stats.data(), 3),
        Contains("scheduler '" + plugin.id() + "' (" + plugin.path() + "): choose: ") &&
            Contains("every queue is empty"));
    auto bad = yaml("mode: fast");
    CHECK_THROWS_WITH(AbiScheduler(plugin, *bad, host(), 1), Contains("unknown key 'mode'"));
  }
}

TEST_CASE("AbiScheduler: last_error, feedback and vtable refusals", "[loader][scheduler]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_SCHEDULER);
  std::vector<mra_queue_stats> stats(
      2, mra_queue_stats{sizeof(mra_queue_stats), 0, 1, 0, 1.0, 1.0, 0, 0, 1.0});
  {
    auto config = yaml("fail_choose: true");
    AbiScheduler scheduler(plugin, *config, host(), 1);
    scheduler.reset(SearchInfoFor(2));
    CHECK_THROWS_WITH(scheduler.choose(stats.data(), 2),
                      EndsWith("choose: fixture: choose fails on purpose"));
  }
  {
    auto config = yaml("feedback: true");
    AbiScheduler scheduler(plugin, *config, host(), 1);
    CHECK(scheduler.wants_feedback());
    scheduler.reset(SearchInfoFor(2));
    scheduler.feedback(scheduler.choose(stats.data(), 2), stats.data(), 2);
  }
  for (const char* slot : {"reset", "choose", "last_error", "destroy"}) {
    INFO(slot);
    auto config = yaml(std::string("vtable: ") + slot);
    CHECK_THROWS_WITH(AbiScheduler(plugin, *config, host(), 1),
                      Contains("scheduler 'mra.test.c_scheduler'") &&
                          Contains(std::string("vtable has no ") + slot + " (NULL)"));
  }
  auto size_8 = yaml("vtable: size_8");
  CHECK_THROWS_WITH(AbiScheduler(plugin, *size_8, host(), 1),
                    Contains("vtable struct_size 8 is smaller than the ABI 3.0 vtable"));
}

TEST_CASE("AbiScheduler::reset passes the search info through, names included",
          "[loader][scheduler]") {
  Plugin plugin = Plugin::load(MRA_TEST_C_SCHEDULER);
  auto config = yaml("log_reset: true");
  AbiScheduler scheduler(plugin, *config, host(), 1, "scheduler 'c' of planner 'MRA* test'");
  // Through the engine: the domain's names, the queues' weights, w2 and the variant.
  auto domain = line("heuristics: 2", "{start: [2], goal: [20]}");
  MultiResolutionSearch<AbiDomain> search(*domain);
  const int32_t start = 2;
  const PlannerSpec spec = PlannerSpec::mra_queues({{0, 0}, {1, 1}}, 2.5, 3.0);
  host_log().str("");
  SearchResult r = search.solve(spec, &start, &scheduler);
  REQUIRE(r.status == SearchStatus::kSolved);
  CHECK_THAT(host_log().str(),
             Contains("plugin scheduler 'c' of planner 'MRA* test': warning: reset: 2 queues, "
                      "w2 3, variant alg1: q0 resolution '1' (0) heuristic 'distance' (0) "
                      "weight 2.5; q1 resolution '2' (1) heuristic 'double' (1) weight 2.5"));
}

TEST_CASE("host extensions are matched by exact id, drafts included", "[loader][extension]") {
  HostServices services;
  static const int draft_table = 1, settled_table = 2;
  services.set_extension("mra.test_ext/1-draft", &draft_table, nullptr);
  services.set_extension("mra.test_ext/1", &settled_table, nullptr);
  for (const mra_host* h : {services.raw(), services.instance("some plugin")}) {
    CHECK(h->get_extension(h, "mra.test_ext/1-draft") == &draft_table);
    CHECK(h->get_extension(h, "mra.test_ext/1") == &settled_table);
    CHECK(h->get_extension(h, "mra.test_ext/1-draf") == nullptr);
    CHECK(h->get_extension(h, "mra.test_ext/1-draft2") == nullptr);
    CHECK(h->get_extension(h, "mra.test_ext/") == nullptr);
    CHECK(h->get_extension(h, "MRA.TEST_EXT/1") == nullptr);
    CHECK(h->get_extension(h, nullptr) == nullptr);
  }
}

TEST_CASE("plugins of the wrong kind are refused by the wrappers", "[loader][scheduler]") {
  auto config = yaml();
  CHECK_THROWS_WITH(AbiDomain(Plugin::load(MRA_TEST_C_SCHEDULER), *config, host()),
                    Contains("is a scheduler plugin, not a domain plugin"));
  CHECK_THROWS_WITH(AbiScheduler(Plugin::load(MRA_TEST_C_DOMAIN), *config, host(), 1),
                    Contains("is a domain plugin, not a scheduler plugin"));
}

// ---- Probing and discovery
// ------------------------------------------------------------------------

TEST_CASE("probe_plugin reads the entry in a child process", "[loader][discover]") {
  PluginInfo info = mra::loader::probe_plugin(MRA_TEST_C_DOMAIN);
  INFO(info.problem);
  REQUIRE(info.ok());
  CHECK(info.path == reported(MRA_TEST_C_DOMAIN));
  REQUIRE(info.plugins.size() == 1);
  CHECK(info.plugins[0].id == "mra.test.c_domain");
  CHECK(info.plugins[0].version == "0.3.1");
  CHECK(info.plugins[0].kind == PluginKind::kDomain);
  CHECK(info.plugins[0].kind_name() == "domain");
  CHECK(info.plugins[0].params.size() == 11);
  CHECK(info.abi_major == MRA_ABI_VERSION_MAJOR);
  CHECK(info.abi_minor == MRA_ABI_VERSION_MINOR);
  CHECK_THAT(info.plugins[0].description, Contains("plain C"));
}

TEST_CASE("a constructor that aborts, hangs or exits costs only its own file",
          "[loader][discover]") {
  const std::string dir = kFixtureDir + "/constructors";
  SECTION("aborts") {
    PluginInfo info = mra::loader::probe_plugin(dir + "/fixture_aborting.so");
    CHECK_THAT(info.problem, Contains("signal 6") && Contains("abort"));
  }
  SECTION("hangs: killed after the timeout") {
    const auto t0 = std::chrono::steady_clock::now();
    PluginInfo info = mra::loader::probe_plugin(dir + "/fixture_hanging.so", 0.3);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3));
    CHECK_THAT(info.problem, Contains("timed out after 0.3 s"));
  }
  SECTION("exits") {
    PluginInfo info = mra::loader::probe_plugin(dir + "/fixture_exiting.so");
    CHECK_THAT(info.problem, Contains("exit with status 3"));
  }
  SECTION("resolving another id never runs them here") {
    TempDir plugins;
    fs::copy_file(dir + "/fixture_aborting.so", plugins.path() / "a_aborting.so");
    fs::copy_file(MRA_TEST_C_DOMAIN, plugins.path() / "b_line.so");
    // Were the aborting file loaded into this process, the test program would die here.
    Plugin p = mra::loader::find_plugin("mra.test.c_domain", "", {plugins.path().string()},
                                        PluginKind::kDomain);
    CHECK(p.path() == plugins.file("b_line.so"));
    std::vector<PluginInfo> all = mra::loader::discover_plugins({plugins.path().string()});
    REQUIRE(all.size() == 2);
    CHECK_FALSE(all[0].ok());
    CHECK(all[0].path == plugins.file("a_aborting.so"));
    CHECK_THAT(all[0].problem, Contains("signal 6"));
    CHECK(all[1].ok());
  }
}

TEST_CASE("two files with one id are an error naming both, unless a path is given",
          "[loader][discover]") {
  TempDir one, two;
  fs::copy_file(MRA_TEST_C_DOMAIN, one.path() / "line.so");
  fs::copy_file(MRA_TEST_C_DOMAIN, two.path() / "line_copy.so");
  const std::vector<std::string> dirs = {one.path().string(), two.path().string()};
  CHECK_THROWS_WITH(mra::loader::find_plugin("mra.test.c_domain", "", dirs, PluginKind::kDomain),
                    Contains("domain plugin id 'mra.test.c_domain' is ambiguous") &&
                        Contains(one.file("line.so")) && Contains(two.file("line_copy.so")));
  // Naming the file resolves it.
  Plugin p = mra::loader::find_plugin(two.file("line_copy.so"), "", dirs, PluginKind::kDomain);
  CHECK(p.path() == two.file("line_copy.so"));
  // One file reached twice (a directory listed twice, a symlink to it) is one plugin.
  fs::create_symlink(one.path() / "line.so", one.path() / "link.so");
  Plugin q = mra::loader::find_plugin(
      "mra.test.c_domain", "", {one.path().string(), one.path().string()}, PluginKind::kDomain);
  CHECK(q.path() == one.file("line.so"));
}

TEST_CASE("discover_plugins lists broken files as broken, with the reason", "[loader][discover]") {
  TempDir dir;
  fs::copy_file(MRA_TEST_C_DOMAIN, dir.path() / "b_line.so");
  fs::copy_file(MRA_TEST_ABI1, dir.path() / "c_abi1.so");
  std::ofstream(dir.path() / "a_garbage.so") << "garbage";
  std::ofstream(dir.path() / "README.txt") << "not a plugin, not even looked at";
  fs::create_symlink(dir.path() / "d_loop.so", dir.path() / "d_loop.so");
  std::vector<PluginInfo> all =
      mra::loader::discover_plugins({dir.path().string(), "/nonexistent/mra/plugins"});
  REQUIRE(all.size() == 4);
  CHECK(all[0].path == dir.file("a_garbage.so"));
  CHECK_THAT(all[0].problem, Contains("cannot load shared object"));
  CHECK(all[1].ok());
  REQUIRE(all[1].plugins.size() == 1);
  CHECK(all[1].plugins[0].id == "mra.test.c_domain");
  CHECK(all[2].refused_id == "mra.test.abi1");
  CHECK_THAT(all[2].problem, Contains("plugin ABI 1.0"));
  CHECK(all[3].path == dir.file("d_loop.so"));
  CHECK_THAT(all[3].problem, Contains("symbolic links"));
  CHECK(mra::loader::discover_plugins({}).empty());
}

TEST_CASE("find_plugin resolves ids and paths", "[loader][find]") {
  const std::vector<std::string> dirs = {kFixtureDir, kBundledDir};
  SECTION("by id") {
    Plugin p = mra::loader::find_plugin("mra.test.c_domain", "", dirs, PluginKind::kDomain);
    CHECK(p.path() == reported(MRA_TEST_C_DOMAIN));
    Plugin s = mra::loader::find_plugin("round_robin", "", dirs, PluginKind::kScheduler);
    CHECK(s.path() == reported(MRA_TEST_ROUND_ROBIN));
  }
  SECTION("by a path relative to the experiment directory") {
    Plugin p =
        mra::loader::find_plugin("fixture_c_domain.so", kFixtureDir, {}, PluginKind::kDomain);
    CHECK(p.id() == "mra.test.c_domain");
    const std::string parent = fs::path(kFixtureDir).parent_path().string();
    Plugin q =
        mra::loader::find_plugin("fixtures/fixture_c_domain.so", parent, {}, PluginKind::kDomain);
    CHECK(q.path() == reported(MRA_TEST_C_DOMAIN));
  }
  SECTION("an unknown id names the id, where it looked and what could not be read") {
    CHECK_THROWS_WITH(
        mra::loader::find_plugin("com.example.nope", "", {kFixtureDir}, PluginKind::kDomain),
        Contains("no domain plugin with id 'com.example.nope'") && Contains(kFixtureDir) &&
            Contains("could not be read"));
    CHECK_THROWS_WITH(mra::loader::find_plugin("com.example.nope", "", {}, PluginKind::kScheduler),
                      Contains("no scheduler plugin with id 'com.example.nope'"));
  }
  SECTION("an id whose only file is refused says why") {
    CHECK_THROWS_WITH(
        mra::loader::find_plugin("mra.test.abi1", "", {kFixtureDir}, PluginKind::kDomain),
        Contains(reported(MRA_TEST_ABI1)) && Contains("'mra.test.abi1' cannot be loaded") &&
            Contains("plugin ABI 1.0"));
  }
  SECTION("the wrong kind") {
    CHECK_THROWS_WITH(
        mra::loader::find_plugin("mra.test.c_domain", "", dirs, PluginKind::kScheduler),
        Contains("no scheduler plugin with id 'mra.test.c_domain'") &&
            Contains(reported(MRA_TEST_C_DOMAIN) + " has a domain plugin 'mra.test.c_domain', not "
                                                   "a scheduler plugin"));
    CHECK_THROWS_WITH(mra::loader::find_plugin("round_robin", "", dirs, PluginKind::kDomain),
                      Contains("has a scheduler plugin 'round_robin', not a domain plugin"));
    CHECK_THROWS_WITH(mra::loader::find_plugin(MRA_TEST_ROUND_ROBIN, "", dirs, PluginKind::kDomain),
                      Contains(reported(MRA_TEST_ROUND_ROBIN)) &&
                          Contains("holds no domain plugin (it holds scheduler 'round_robin')"));
  }
  SECTION("a missing path") {
    CHECK_THROWS_WITH(mra::loader::find_plugin("missing.so", kFixtureDir, {}, PluginKind::kDomain),
                      Contains(kFixtureDir + "/missing.so") && Contains("cannot open"));
  }
}

TEST_CASE("plugin_search_dirs honours MRA_PLUGIN_PATH before the bundled directory",
          "[loader][env]") {
  const std::string bundled = fs::path(kBundledDir).lexically_normal().string();
  SECTION("unset") {
    ScopedEnv env("MRA_PLUGIN_PATH", nullptr);
    CHECK(mra::loader::plugin_search_dirs() == std::vector<std::string>{bundled});
  }
  SECTION("several entries, in order, made absolute and normal, empty ones skipped") {
    ScopedEnv env("MRA_PLUGIN_PATH", "/opt/a::/opt/b/../c:relative/dir:");
    std::vector<std::string> expected = {
        "/opt/a", "/opt/c", (fs::current_path() / "relative" / "dir").lexically_normal().string(),
        bundled};
    CHECK(mra::loader::plugin_search_dirs() == expected);
  }
  SECTION("find_plugin finds a plugin through it") {
    ScopedEnv env("MRA_PLUGIN_PATH", kFixtureDir.c_str());
    std::vector<std::string> dirs = mra::loader::plugin_search_dirs();
    REQUIRE(dirs.front() == reported(kFixtureDir));
    Plugin p = mra::loader::find_plugin("mra.test.c_domain", "", dirs, PluginKind::kDomain);
    CHECK(p.path() == reported(MRA_TEST_C_DOMAIN));
  }
}

TEST_CASE("status_name names every status", "[loader]") {
  CHECK(std::string(mra::loader::status_name(MRA_OK)) == "ok");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_INVALID_ARGUMENT)) == "invalid argument");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_NOT_FOUND)) == "not found");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_IO)) == "I/O error");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_BUFFER_TOO_SMALL)) == "buffer too small");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_UNSUPPORTED)) == "unsupported");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_INTERNAL)) == "internal error");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_CANCELLED)) == "cancelled");
  CHECK(std::string(mra::loader::status_name(MRA_ERROR_OUT_OF_MEMORY)) == "out of memory");
  CHECK(std::string(mra::loader::status_name(42)) == "unknown status");
}
