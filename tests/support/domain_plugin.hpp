// A domain plugin through its C ABI, as the host sees it: the library opened with dlopen, its
// entry and domain factory, and the checks every bundled domain plugin must pass the same way.
// The consumer links the dl library and Catch2.
#pragma once

#include <dlfcn.h>
#include <mra/abi/plugin.h>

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

// The library's entry, which must announce the domain plugin `id`.
inline const mra_plugin_entry& require_domain_entry(const PluginLibrary& library,
                                                    const std::string& id) {
  REQUIRE(library.handle() != nullptr);
  const mra_plugin_entry* entry = library.entry();
  REQUIRE(entry != nullptr);
  CHECK(entry->kind == MRA_PLUGIN_KIND_DOMAIN);
  CHECK(std::string(entry->id) == id);
  return *entry;
}

inline const mra_domain_factory& require_domain_factory(const mra_plugin_entry& entry) {
  const auto* factory =
      static_cast<const mra_domain_factory*>(entry.get_factory(MRA_DOMAIN_FACTORY_ID));
  REQUIRE(factory != nullptr);
  return *factory;
}

// create with the misspelt key `resolution` (for `resolutions`) fails, leaves no instance and
// names the key in `error`, whose text is `error_text`.
inline void check_create_refuses_misspelt_key(const mra_domain_factory& factory, const char* map,
                                              const std::string& base_dir, const char* error_text,
                                              mra_message_buffer error) {
  const mra_config_entry entries[] = {{"map", map}, {"resolution", "1,3"}};
  const mra_config config = {sizeof(mra_config), 2, entries, base_dir.c_str()};
  mra_domain* domain = nullptr;
  CHECK(factory.create(&config, &domain, error) == MRA_ERROR_INVALID_ARGUMENT);
  CHECK(domain == nullptr);
  CHECK_THAT(std::string(error_text), Catch::Matchers::Contains("unknown key 'resolution'"));
}

// An instance on {map: <map>, resolutions: <resolutions>}; the caller destroys it.
inline mra_domain* require_create(const mra_domain_factory& factory, const char* map,
                                  const char* resolutions, const std::string& base_dir,
                                  mra_message_buffer error) {
  const mra_config_entry entries[] = {{"map", map}, {"resolutions", resolutions}};
  const mra_config config = {sizeof(mra_config), 2, entries, base_dir.c_str()};
  mra_domain* domain = nullptr;
  REQUIRE(factory.create(&config, &domain, error) == MRA_OK);
  return domain;
}

inline mra_domain_info require_info(const mra_domain* domain) {
  mra_domain_info info{};
  info.struct_size = sizeof info;
  REQUIRE(domain->get_info(domain, &info) == MRA_OK);
  return info;
}

// load_problems of {kind: random, count: 4}: four problems, the last without a reference cost
// and valid for set_problem, and no fifth.
inline void check_random_problems(const mra_domain* domain, const std::string& base_dir,
                                  uint32_t state_words, mra_message_buffer error) {
  const mra_config_entry problem_entries[] = {{"kind", "random"}, {"count", "4"}};
  const mra_config problem_config = {sizeof(mra_config), 2, problem_entries, base_dir.c_str()};
  uint32_t count = 0;
  REQUIRE(domain->load_problems(domain, &problem_config, &count, error) == MRA_OK);
  CHECK(count == 4);
  std::vector<int32_t> problem_start(state_words), problem_goal(state_words);
  mra_problem problem = {sizeof(mra_problem), problem_start.data(), problem_goal.data(), 0.0};
  REQUIRE(domain->problem_get(domain, 3, &problem) == MRA_OK);
  CHECK(problem.reference_cost < 0);
  CHECK(domain->set_problem(domain, problem_start.data(), problem_goal.data(), error) == MRA_OK);
  CHECK(domain->problem_get(domain, 4, &problem) == MRA_ERROR_INVALID_ARGUMENT);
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
