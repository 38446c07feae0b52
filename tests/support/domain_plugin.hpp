// A domain plugin through its C ABI (3.0), as the host sees it: the library opened with dlopen,
// its entry and domain factory, and the checks every bundled domain plugin must pass the same
// way. Configurations are YAML trees (support/domain_config.hpp). The consumer links the dl
// library, mra::config_tree and Catch2.
#pragma once

#include <dlfcn.h>
#include <mra/abi/ext/render_png.h>
#include <mra/abi/plugin.h>
#include <support/domain_config.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mra::test {

// The shared object at `path`, loaded RTLD_NOW | RTLD_LOCAL and closed at the end of the scope.
class PluginLibrary {
 public:
  explicit PluginLibrary(const char* path) : handle_(dlopen(path, RTLD_NOW | RTLD_LOCAL)) {}
  ~PluginLibrary() {
    if (handle_) dlclose(handle_);
  }
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  void* handle() const { return handle_; }
  const mra_plugin_entry* entry() const {
    return static_cast<const mra_plugin_entry*>(dlsym(handle_, MRA_PLUGIN_ENTRY_SYMBOL));
  }

 private:
  void* handle_;
};

inline const mra_domain_factory& require_domain_factory(const mra_plugin_entry& entry) {
  const auto* factory =
      static_cast<const mra_domain_factory*>(entry.get_factory(MRA_DOMAIN_FACTORY_ID));
  REQUIRE(factory != nullptr);
  CHECK(entry.get_factory("mra.domain_factory/2") == nullptr);
  REQUIRE(factory->count != nullptr);
  REQUIRE(factory->get_descriptor != nullptr);
  REQUIRE(factory->create != nullptr);
  return *factory;
}

// The descriptor of the factory's only plugin.
inline const mra_plugin_descriptor& only_descriptor(const mra_domain_factory& factory) {
  REQUIRE(factory.count(&factory) == 1u);
  const mra_plugin_descriptor* d = factory.get_descriptor(&factory, 0);
  REQUIRE(d != nullptr);
  REQUIRE(d->id != nullptr);
  return *d;
}

// The library's entry, an ABI 3.x library of the one domain plugin `id`.
inline const mra_plugin_entry& require_domain_entry(const PluginLibrary& library,
                                                    const std::string& id) {
  REQUIRE(library.handle() != nullptr);
  const mra_plugin_entry* entry = library.entry();
  REQUIRE(entry != nullptr);
  CHECK(entry->abi_major == MRA_ABI_VERSION_MAJOR);
  CHECK(entry->min_host_minor <= entry->abi_minor);
  CHECK(std::string(only_descriptor(require_domain_factory(*entry)).id) == id);
  CHECK(entry->get_factory(MRA_SCHEDULER_FACTORY_ID) == nullptr);
  return *entry;
}

// create of the factory's only plugin.
inline mra_status create_domain(const mra_domain_factory& factory, const mra_host* host,
                                const mra_config* config, mra_domain** out, mra_error* error) {
  return factory.create(&factory, host, only_descriptor(factory).id, config, out, error);
}

// An error record whose message buffer is its own.
struct ErrorText {
  ErrorText() { raw.message = mra_message_buffer{text, sizeof text}; }
  ErrorText(const ErrorText&) = delete;
  ErrorText& operator=(const ErrorText&) = delete;
  std::string message() const { return text; }
  char text[512] = "";
  mra_error raw{sizeof(mra_error), {nullptr, 0}, nullptr};
};

// The instance's last_error.
inline std::string last_error(const mra_domain* domain, const mra_config_node** node = nullptr) {
  ErrorText error;
  domain->last_error(domain, &error.raw);
  if (node) *node = error.raw.node;
  return error.message();
}

// create (with a NULL host) on a config with the misspelt key `resolution` fails, leaves no
// instance, and names the key and its node (line 2 of the YAML).
inline void check_create_refuses_misspelt_key(const mra_domain_factory& factory, const char* map,
                                              const std::string& base_dir) {
  const YamlConfig config(std::string("map: ") + map + "\nresolution: [1, 3]\n", base_dir);
  const mra_config view = config.view();
  mra_domain sentinel{};
  mra_domain* domain = &sentinel;  // create must reset it to NULL
  ErrorText error;
  CHECK(create_domain(factory, nullptr, &view, &domain, &error.raw) == MRA_ERROR_INVALID_ARGUMENT);
  CHECK(domain == nullptr);
  CHECK_THAT(error.message(), Catch::Matchers::Contains("unknown key 'resolution'"));
  REQUIRE(error.raw.node != nullptr);
  CHECK(std::string(error.raw.node->key) == "resolution");
  CHECK(error.raw.node->line == 2);
}

// An instance on {map: <map>, resolutions: <resolutions>} (a YAML list), created with `host`
// (NULL is allowed); the caller destroys it.
inline mra_domain* require_create(const mra_domain_factory& factory, const mra_host* host,
                                  const char* map, const char* resolutions,
                                  const std::string& base_dir) {
  const YamlConfig config(std::string("map: ") + map + "\nresolutions: " + resolutions + "\n",
                          base_dir);
  const mra_config view = config.view();
  mra_domain* domain = nullptr;
  ErrorText error;
  const mra_status status = create_domain(factory, host, &view, &domain, &error.raw);
  INFO(error.message());
  REQUIRE(status == MRA_OK);
  REQUIRE(domain != nullptr);
  return domain;
}

inline mra_domain_info require_info(const mra_domain* domain) {
  mra_domain_info info{};
  info.struct_size = sizeof info;
  REQUIRE(domain->get_info(domain, &info) == MRA_OK);
  return info;
}

// load_problems `yaml`; returns the status and sets `count`.
inline mra_status load_problems(const mra_domain* domain, const YamlConfig& problems,
                                uint32_t& count) {
  const mra_config view = problems.view();
  count = 0;
  return domain->load_problems(domain, &view, &count);
}

// Problem `index` read back: its start (state_words words), goal text and reference cost.
struct AbiProblem {
  std::vector<int32_t> start;
  std::string goal_text;
  double reference_cost = 0.0;
};
inline mra_status get_problem(const mra_domain* domain, uint32_t index, uint32_t state_words,
                              AbiProblem& out) {
  out.start.assign(state_words, -7);
  char goal[64] = "";
  mra_problem problem{sizeof(mra_problem), out.start.data(), 0.0, {goal, sizeof goal}};
  const mra_status status = domain->problem_get(domain, index, &problem);
  out.goal_text = goal;
  out.reference_cost = problem.reference_cost;
  return status;
}

// load_problems of {kind: random, count: 4}: four problems without a reference cost, each with
// a start and a goal text, valid for set_problem; and no fifth.
inline void check_random_problems(const mra_domain* domain, const std::string& base_dir,
                                  uint32_t state_words) {
  const YamlConfig problems("{kind: random, count: 4}", base_dir);
  uint32_t count = 0;
  REQUIRE(load_problems(domain, problems, count) == MRA_OK);
  CHECK(count == 4);
  for (uint32_t i = 0; i < 4; ++i) {
    AbiProblem p;
    REQUIRE(get_problem(domain, i, state_words, p) == MRA_OK);
    CHECK(p.reference_cost < 0);
    CHECK(p.start != std::vector<int32_t>(state_words, -7));
    CHECK(p.goal_text.size() > 2);
    CHECK(p.goal_text.front() == '(');
    CHECK(domain->set_problem(domain, i) == MRA_OK);
  }
  AbiProblem none;
  CHECK(get_problem(domain, 4, state_words, none) == MRA_ERROR_INVALID_ARGUMENT);
  CHECK(domain->set_problem(domain, 4) == MRA_ERROR_INVALID_ARGUMENT);
  CHECK_THAT(last_error(domain), Catch::Matchers::Contains("no problem 4"));
}

// load_problems of a `kind: list` whose second item's goal is `bad_goal` (a YAML list, off the
// grid) fails, names that item's goal, and points last_error's node at its line (4).
inline void check_bad_list_names_its_node(const mra_domain* domain, const std::string& good,
                                          const std::string& bad_goal,
                                          const std::string& expected) {
  const YamlConfig problems("kind: list\nproblems:\n  - {start: " + good + ", goal: " + good +
                                "}\n  - {start: " + good + ", goal: " + bad_goal + "}\n",
                            "", "problems.yaml");
  uint32_t count = 99;
  CHECK(load_problems(domain, problems, count) == MRA_ERROR_INVALID_ARGUMENT);
  const mra_config_node* node = nullptr;
  const std::string message = last_error(domain, &node);
  CHECK_THAT(message,
             Catch::Matchers::Contains("problems[1].goal") && Catch::Matchers::Contains(expected));
  REQUIRE(node != nullptr);
  CHECK(node->line == 4);
  CHECK(std::string(node->file) == "problems.yaml");
  CHECK(std::string(node->key) == "goal");
}

// state_to_text writes `expected` for `state`; the domain offers pictures and nothing unknown.
inline void check_text_and_extensions(const mra_domain* domain, const int32_t* state,
                                      const std::string& expected) {
  char text[32];
  REQUIRE(domain->state_to_text(domain, state, mra_message_buffer{text, sizeof text}) == MRA_OK);
  CHECK(std::string(text) == expected);
  CHECK(domain->get_extension(domain, MRA_EXTENSION_RENDER_PNG) != nullptr);
  CHECK(domain->get_extension(domain, "mra.nothing/1") == nullptr);
}

// A request to draw the current problem into `out` (kept alive by the caller): the expansions
// `expanded` by the queues `queues` (of `queue_count`) and the path `path`, each state
// `state_words` words.
inline mra_render_request render_request(const std::string& out,
                                         const std::vector<int32_t>& expanded,
                                         const std::vector<uint32_t>& queues, uint32_t queue_count,
                                         const std::vector<int32_t>& path, uint32_t state_words) {
  mra_render_request request{};
  request.struct_size = sizeof request;
  request.path = out.c_str();
  request.expanded_states = expanded.data();
  request.expanded_queue = queues.data();
  request.expanded_count = uint32_t(queues.size());
  request.queue_count = queue_count;
  request.path_states = path.data();
  request.path_count = uint32_t(path.size() / state_words);
  return request;
}

}  // namespace mra::test
