// The ABI headers as strict C++17 (-std=c++17 -Wall -Wextra -pedantic -Werror, plus the warnings
// a C++ host typically enables on C headers): the same layout assertions as the C11 check, so C
// and C++ are proven to agree, plus C++-only properties the loader and the SDK rely on (standard
// layout and trivially copyable structs, exact field types, aggregate initialisation in order).
#include <mra/abi/ext/render_png.h>
#include <mra/abi/plugin.h>

#include "abi_layout.h"

#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>

int mra_abi_alone_common_cxx();
int mra_abi_alone_domain_cxx();
int mra_abi_alone_scheduler_cxx();
int mra_abi_alone_plugin_cxx();
int mra_abi_alone_render_png_cxx();

static_assert(__cplusplus == 201703L, "this check must be compiled as C++17 (-std=c++17)");

namespace {

template <class T>
constexpr bool c_compatible() {
  return std::is_standard_layout<T>::value && std::is_trivially_copyable<T>::value &&
         std::is_trivially_default_constructible<T>::value;
}
static_assert(c_compatible<mra_config_node>(), "C-compatible struct");
static_assert(c_compatible<mra_config>(), "C-compatible struct");
static_assert(c_compatible<mra_message_buffer>(), "C-compatible struct");
static_assert(c_compatible<mra_error>(), "C-compatible struct");
static_assert(c_compatible<mra_host>(), "C-compatible struct");
static_assert(c_compatible<mra_domain_info>(), "C-compatible struct");
static_assert(c_compatible<mra_successor_batch>(), "C-compatible struct");
static_assert(c_compatible<mra_problem>(), "C-compatible struct");
static_assert(c_compatible<mra_domain>(), "C-compatible struct");
static_assert(c_compatible<mra_domain_factory>(), "C-compatible struct");
static_assert(c_compatible<mra_render_request>(), "C-compatible struct");
static_assert(c_compatible<mra_render_png_extension>(), "C-compatible struct");
static_assert(c_compatible<mra_queue_stats>(), "C-compatible struct");
static_assert(c_compatible<mra_scheduler>(), "C-compatible struct");
static_assert(c_compatible<mra_scheduler_factory>(), "C-compatible struct");
static_assert(c_compatible<mra_plugin_entry>(), "C-compatible struct");
static_assert(c_compatible<mra_param_info>(), "C-compatible struct");
static_assert(c_compatible<mra_plugin_descriptor>(), "C-compatible struct");
static_assert(c_compatible<mra_queue_info>(), "C-compatible struct");
static_assert(c_compatible<mra_search_info>(), "C-compatible struct");
static_assert(c_compatible<mra_planner_info>(), "C-compatible struct");
static_assert(c_compatible<mra_termination>(), "C-compatible struct");
static_assert(c_compatible<mra_planner_output>(), "C-compatible struct");
static_assert(c_compatible<mra_planner>(), "C-compatible struct");
static_assert(c_compatible<mra_planner_factory>(), "C-compatible struct");
static_assert(c_compatible<mra_host_schedulers>(), "C-compatible struct");

template <class A, class B>
constexpr bool same() {
  return std::is_same<A, B>::value;
}
static_assert(same<mra_status, int32_t>(), "mra_status is int32_t");
static_assert(same<decltype(mra_plugin_entry::get_factory), const void* (*)(const char*)>(),
              "get_factory signature");
static_assert(
    same<decltype(mra_plugin_entry::init), mra_status (*)(const char*, mra_message_buffer)>(),
    "init signature");
static_assert(same<decltype(mra_plugin_entry::deinit), void (*)()>(), "deinit signature");
static_assert(same<decltype(mra_host::log), void (*)(const mra_host*, int32_t, const char*)>(),
              "log signature");
static_assert(same<decltype(mra_host::should_stop), int32_t (*)(const mra_host*)>(),
              "should_stop signature");
static_assert(same<decltype(mra_host::trial_seed), uint64_t (*)(const mra_host*)>(),
              "trial_seed signature");
static_assert(same<decltype(mra_config_node::children), const mra_config_node* const*>(),
              "children type");
static_assert(same<decltype(mra_domain::load_problems),
                   mra_status (*)(const mra_domain*, const mra_config*, uint32_t*)>(),
              "load_problems signature");
static_assert(
    same<decltype(mra_domain::set_problem), mra_status (*)(const mra_domain*, uint32_t)>(),
    "set_problem signature");
static_assert(same<decltype(mra_domain::expand), mra_status (*)(const mra_domain*, const int32_t*,
                                                                uint32_t, mra_successor_batch*)>(),
              "expand signature");
static_assert(
    same<decltype(mra_domain::evaluate), mra_status (*)(const mra_domain*, const int32_t*, uint32_t,
                                                        double*, uint32_t*, uint32_t*)>(),
    "evaluate signature");
static_assert(same<decltype(mra_domain::last_error), void (*)(const mra_domain*, mra_error*)>(),
              "domain last_error signature");
static_assert(same<decltype(mra_domain_factory::create),
                   mra_status (*)(const mra_domain_factory*, const mra_host*, const char*,
                                  const mra_config*, mra_domain**, mra_error*)>(),
              "domain create signature");
static_assert(same<decltype(mra_domain_factory::count), uint32_t (*)(const mra_domain_factory*)>(),
              "domain count signature");
static_assert(same<decltype(mra_domain_factory::get_descriptor),
                   const mra_plugin_descriptor* (*)(const mra_domain_factory*, uint32_t)>(),
              "domain get_descriptor signature");
static_assert(same<decltype(mra_scheduler_factory::create),
                   mra_status (*)(const mra_scheduler_factory*, const mra_host*, const char*,
                                  const mra_config*, uint64_t, mra_scheduler**, mra_error*)>(),
              "scheduler create signature");
static_assert(
    same<decltype(mra_planner_factory::create),
         mra_status (*)(const mra_planner_factory*, const mra_host*, const char*, const mra_config*,
                        const mra_domain*, mra_planner**, mra_error*)>(),
    "planner create signature");
static_assert(same<decltype(mra_scheduler::reset),
                   mra_status (*)(const mra_scheduler*, const mra_search_info*)>(),
              "reset signature");
static_assert(same<decltype(mra_param_info::key), const char*>() &&
                  same<decltype(mra_plugin_descriptor::params), const mra_param_info* const*>(),
              "descriptor field types");
static_assert(
    same<decltype(mra_scheduler::choose),
         mra_status (*)(const mra_scheduler*, const mra_queue_stats*, uint32_t, uint32_t*)>(),
    "choose signature");
static_assert(
    same<decltype(mra_scheduler::last_error), void (*)(const mra_scheduler*, mra_error*)>(),
    "scheduler last_error signature");
static_assert(same<decltype(mra_render_request::label), const char*>(), "render label type");
static_assert(same<decltype(mra_render_png_extension::render),
                   mra_status (*)(const mra_domain*, const mra_render_request*)>(),
              "render signature");
static_assert(same<decltype(mra_successor_batch::space_masks), uint32_t*>() &&
                  sizeof(uint32_t) * 8 == MRA_MAX_RESOLUTIONS,
              "a space mask holds one bit per resolution");

// The macros are usable in constant expressions.
constexpr uint32_t kKinds[] = {MRA_PARAM_NUMBER, MRA_PARAM_INTEGER};
constexpr mra_status kStatuses[] = {MRA_OK,
                                    MRA_ERROR_INVALID_ARGUMENT,
                                    MRA_ERROR_NOT_FOUND,
                                    MRA_ERROR_IO,
                                    MRA_ERROR_BUFFER_TOO_SMALL,
                                    MRA_ERROR_UNSUPPORTED,
                                    MRA_ERROR_INTERNAL,
                                    MRA_ERROR_CANCELLED,
                                    MRA_ERROR_OUT_OF_MEMORY};
static_assert(kKinds[1] == 2u && kStatuses[8] == 8, "constants");

int failures = 0;
#define EXPECT(cond)                                                                \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                                   \
    }                                                                               \
  } while (false)

// A scheduler vtable built the way a C++ plugin without the SDK would.
const char* last_message = "";
mra_status reset(const mra_scheduler*, const mra_search_info* search) {
  return search && search->queue_count && std::strcmp(search->queues[0].heuristic_name, "h") == 0
             ? MRA_OK
             : MRA_ERROR_INVALID_ARGUMENT;
}
mra_status choose(const mra_scheduler*, const mra_queue_stats* stats, uint32_t n,
                  uint32_t* chosen) {
  for (uint32_t q = 0; q < n; ++q)
    if (stats[q].size > 0) {
      *chosen = q;
      return MRA_OK;
    }
  last_message = "every queue is empty";
  return MRA_ERROR_INTERNAL;
}
void last_error(const mra_scheduler*, mra_error* error) {
  std::snprintf(error->message.data, error->message.capacity, "%s", last_message);
  error->node = nullptr;
}
void destroy(const mra_scheduler*) {}
mra_scheduler scheduler = {sizeof(mra_scheduler), nullptr, &reset, &choose, nullptr,
                           &last_error,           &destroy};

const mra_param_info param = {
    sizeof(mra_param_info),       MRA_PARAM_NUMBER, MRA_PARAM_FLAG_SWEEP, 0, "bias", "0.5",
    "how much it prefers queue 0"};
const mra_param_info* const params[] = {&param};
const mra_plugin_descriptor descriptor = {sizeof(mra_plugin_descriptor),
                                          "abi_cxx17_check",
                                          "C++17 check",
                                          "0.0.0",
                                          "C++17 compile check",
                                          1,
                                          params};
uint32_t count(const mra_scheduler_factory*) { return 1; }
const mra_plugin_descriptor* get_descriptor(const mra_scheduler_factory*, uint32_t index) {
  return index == 0 ? &descriptor : nullptr;
}
mra_status create(const mra_scheduler_factory*, const mra_host* host, const char* id,
                  const mra_config* config, uint64_t seed, mra_scheduler** out, mra_error* error) {
  *out = nullptr;
  if (!id || std::strcmp(id, descriptor.id) != 0) return MRA_ERROR_NOT_FOUND;
  if (!host || seed != host->trial_seed(host)) return MRA_ERROR_INVALID_ARGUMENT;
  const mra_config_node* root = config->root;
  if (root->kind == MRA_CONFIG_MAPPING && root->child_count > 0) {
    std::snprintf(error->message.data, error->message.capacity, "unknown key '%s'",
                  root->children[0]->key);
    error->node = root->children[0];
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  *out = &scheduler;
  return MRA_OK;
}
const mra_scheduler_factory factory = {sizeof(mra_scheduler_factory), &count, &get_descriptor,
                                       &create};
const void* get_factory(const char* id) {
  return std::strcmp(id, MRA_SCHEDULER_FACTORY_ID) == 0 ? &factory : nullptr;
}
const mra_plugin_entry entry = {sizeof(mra_plugin_entry),
                                MRA_ABI_VERSION_MAJOR,
                                MRA_ABI_VERSION_MINOR,
                                0,
                                nullptr,
                                nullptr,
                                &get_factory};

void host_log(const mra_host*, int32_t, const char*) {}
int32_t host_should_stop(const mra_host*) { return 0; }
uint64_t host_seed(const mra_host*) { return 7; }
const void* host_extension(const mra_host*, const char*) { return nullptr; }
const mra_host host = {sizeof(mra_host), nullptr,           "abi_cxx17_check", "0.0.0",        0,
                       &host_log,        &host_should_stop, &host_seed,        &host_extension};

}  // namespace

int main() {
  EXPECT(mra_abi_alone_common_cxx() == 0);
  EXPECT(mra_abi_alone_domain_cxx() == 0);
  EXPECT(mra_abi_alone_scheduler_cxx() == 0);
  EXPECT(mra_abi_alone_plugin_cxx() == 0);
  EXPECT(mra_abi_alone_render_png_cxx() == 0);
  EXPECT(std::strcmp(MRA_PLUGIN_ENTRY_SYMBOL, "mra_entry") == 0);

  char text[64] = {};
  mra_config_node key{
      sizeof(mra_config_node), MRA_CONFIG_SCALAR, "1", "seed", 0, nullptr, "x.yaml", 4, 3};
  const mra_config_node* children[] = {&key};
  mra_config_node mapping{
      sizeof(mra_config_node), MRA_CONFIG_MAPPING, "", nullptr, 1, children, "x.yaml", 3, 1};
  mra_config_node null_node{
      sizeof(mra_config_node), MRA_CONFIG_NULL, "", nullptr, 0, nullptr, "x.yaml", 0, 0};
  mra_config config{sizeof(mra_config), &mapping, ""};
  mra_error error{sizeof(mra_error), mra_message_buffer{text, sizeof text}, nullptr};
  auto* f = static_cast<const mra_scheduler_factory*>(entry.get_factory(MRA_SCHEDULER_FACTORY_ID));
  EXPECT(f != nullptr && entry.get_factory(MRA_DOMAIN_FACTORY_ID) == nullptr);
  EXPECT(entry.init == nullptr && entry.deinit == nullptr);  // both optional
  mra_scheduler* s = nullptr;
  EXPECT(f->count(f) == 1 && f->get_descriptor(f, 0) == &descriptor &&
         f->get_descriptor(f, 1) == nullptr);
  EXPECT(f->create(f, &host, "abi_cxx17_check", &config, 7, &s, &error) ==
         MRA_ERROR_INVALID_ARGUMENT);
  EXPECT(s == nullptr && std::strcmp(text, "unknown key 'seed'") == 0 && error.node == &key);
  config.root = &null_node;
  EXPECT(f->create(f, &host, "no_such_plugin", &config, 7, &s, &error) == MRA_ERROR_NOT_FOUND);
  EXPECT(f->create(f, &host, "abi_cxx17_check", &config, 7, &s, &error) == MRA_OK && s);

  const double inf = std::numeric_limits<double>::infinity();
  mra_queue_stats stats[] = {{sizeof(mra_queue_stats), 0, 0, 0, inf, inf, 0, 0, inf},
                             {sizeof(mra_queue_stats), 1, 3, 1, 2.5, 1.0, 1, 0, 7.5}};
  uint32_t chosen = 99;
  const mra_queue_info queues[] = {{sizeof(mra_queue_info), 0, 0, 0, 2.0, "1", "h"},
                                   {sizeof(mra_queue_info), 1, 0, 0, 2.0, "7", "h"}};
  const mra_search_info search = {sizeof(mra_search_info), 2, queues, 3.0, "alg1"};
  EXPECT(s->reset(s, &search) == MRA_OK);
  EXPECT(s->choose(s, stats, 2, &chosen) == MRA_OK && chosen == 1);
  EXPECT(s->feedback == nullptr);
  stats[1].size = 0;
  EXPECT(s->choose(s, stats, 2, &chosen) == MRA_ERROR_INTERNAL);
  s->last_error(s, &error);
  EXPECT(std::strcmp(text, "every queue is empty") == 0 && error.node == nullptr);
  s->destroy(s);

  // Value-initialised growable structs: every field zero, so a reader of a newer minor sees 0.
  mra_domain_info info{};
  info.struct_size = sizeof info;
  EXPECT(info.state_words == 0 && info.resolution_names == nullptr);
  mra_successor_batch batch{};
  EXPECT(batch.count == 0 && batch.heuristic_count == 0 && batch.states == nullptr);
  mra_plugin_entry zero{};
  EXPECT(zero.init == nullptr && zero.min_host_minor == 0);

  if (failures == 0)
    std::printf("ABI headers OK as C++17 (ABI %d.%d)\n", MRA_ABI_VERSION_MAJOR,
                MRA_ABI_VERSION_MINOR);
  return failures == 0 ? 0 : 1;
}
