// The ABI headers as strict C++17 (-std=c++17 -Wall -Wextra -pedantic -Werror, plus the warnings
// a C++ host typically enables on C headers): the same layout assertions as the C11 check, so C
// and C++ are proven to agree, plus C++-only properties the loader and the SDK rely on (standard
// layout and trivially copyable structs, exact field types, aggregate initialisation in order).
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

static_assert(__cplusplus == 201703L, "this check must be compiled as C++17 (-std=c++17)");

namespace {

template <class T>
constexpr bool c_compatible() {
  return std::is_standard_layout<T>::value && std::is_trivially_copyable<T>::value &&
         std::is_trivially_default_constructible<T>::value;
}
static_assert(c_compatible<mra_config_entry>(), "C-compatible struct");
static_assert(c_compatible<mra_config>(), "C-compatible struct");
static_assert(c_compatible<mra_message_buffer>(), "C-compatible struct");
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

static_assert(std::is_same<mra_status, int32_t>::value, "mra_status is int32_t");
static_assert(
    std::is_same<decltype(mra_plugin_entry::get_factory), const void* (*)(const char*)>::value,
    "get_factory signature");
static_assert(std::is_same<decltype(mra_domain::expand),
                           mra_status (*)(const mra_domain*, const int32_t*, uint32_t,
                                          mra_successor_batch*)>::value,
              "expand signature");
static_assert(std::is_same<decltype(mra_domain::evaluate),
                           mra_status (*)(const mra_domain*, const int32_t*, uint32_t, double*,
                                          uint32_t*, uint32_t*)>::value,
              "evaluate signature");
static_assert(
    std::is_same<decltype(mra_domain_factory::create),
                 mra_status (*)(const mra_config*, mra_domain**, mra_message_buffer)>::value,
    "domain create signature");
static_assert(std::is_same<decltype(mra_scheduler_factory::create),
                           mra_status (*)(const mra_config*, uint64_t, mra_scheduler**,
                                          mra_message_buffer)>::value,
              "scheduler create signature");
static_assert(std::is_same<decltype(mra_scheduler::choose),
                           mra_status (*)(const mra_scheduler*, const mra_queue_stats*, uint32_t,
                                          uint32_t*)>::value,
              "choose signature");
static_assert(std::is_same<decltype(mra_successor_batch::space_masks), uint32_t*>::value &&
                  sizeof(uint32_t) * 8 == MRA_MAX_RESOLUTIONS,
              "a space mask holds one bit per resolution");

// The macros are usable in constant expressions.
constexpr uint32_t kKinds[] = {MRA_PLUGIN_KIND_DOMAIN, MRA_PLUGIN_KIND_SCHEDULER};
constexpr mra_status kStatuses[] = {MRA_OK,
                                    MRA_ERROR_INVALID_ARGUMENT,
                                    MRA_ERROR_NOT_FOUND,
                                    MRA_ERROR_IO,
                                    MRA_ERROR_BUFFER_TOO_SMALL,
                                    MRA_ERROR_UNSUPPORTED,
                                    MRA_ERROR_INTERNAL};
static_assert(kKinds[1] == 2u && kStatuses[6] == 6, "constants");

int failures = 0;
#define EXPECT(cond)                                                                \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                                   \
    }                                                                               \
  } while (false)

// A scheduler vtable built the way a C++ plugin without the SDK would.
mra_status reset(const mra_scheduler*, uint32_t n) {
  return n ? MRA_OK : MRA_ERROR_INVALID_ARGUMENT;
}
mra_status choose(const mra_scheduler*, const mra_queue_stats* stats, uint32_t n,
                  uint32_t* chosen) {
  for (uint32_t q = 0; q < n; ++q)
    if (stats[q].size > 0) {
      *chosen = q;
      return MRA_OK;
    }
  return MRA_ERROR_INTERNAL;
}
void destroy(const mra_scheduler*) {}
mra_scheduler scheduler = {sizeof(mra_scheduler), nullptr, &reset, &choose, nullptr, &destroy};

mra_status create(const mra_config* config, uint64_t, mra_scheduler** out,
                  mra_message_buffer error) {
  if (config->count > 0) {
    std::snprintf(error.data, error.capacity, "unknown key '%s'", config->entries[0].key);
    *out = nullptr;
    return MRA_ERROR_INVALID_ARGUMENT;
  }
  *out = &scheduler;
  return MRA_OK;
}
const mra_scheduler_factory factory = {sizeof(mra_scheduler_factory), &create};
const void* get_factory(const char* id) {
  return std::strcmp(id, MRA_SCHEDULER_FACTORY_ID) == 0 ? &factory : nullptr;
}
const mra_plugin_entry entry = {sizeof(mra_plugin_entry), MRA_ABI_VERSION_MAJOR,
                                MRA_ABI_VERSION_MINOR,    MRA_PLUGIN_KIND_SCHEDULER,
                                "abi_cxx17_check",        "0.0.0",
                                "C++17 compile check",    &get_factory};

}  // namespace

int main() {
  EXPECT(mra_abi_alone_common_cxx() == 0);
  EXPECT(mra_abi_alone_domain_cxx() == 0);
  EXPECT(mra_abi_alone_scheduler_cxx() == 0);
  EXPECT(mra_abi_alone_plugin_cxx() == 0);
  EXPECT(std::strcmp(MRA_PLUGIN_ENTRY_SYMBOL, "mra_entry") == 0);

  char text[64] = {};
  mra_config_entry entries[] = {{"seed", "1"}};
  mra_config config = {sizeof(mra_config), 0, entries, ""};
  auto* f = static_cast<const mra_scheduler_factory*>(entry.get_factory(MRA_SCHEDULER_FACTORY_ID));
  EXPECT(f != nullptr && entry.get_factory(MRA_DOMAIN_FACTORY_ID) == nullptr);
  mra_scheduler* s = nullptr;
  config.count = 1;
  EXPECT(f->create(&config, 7, &s, mra_message_buffer{text, sizeof text}) ==
         MRA_ERROR_INVALID_ARGUMENT);
  EXPECT(s == nullptr && std::strcmp(text, "unknown key 'seed'") == 0);
  config.count = 0;
  EXPECT(f->create(&config, 7, &s, mra_message_buffer{text, sizeof text}) == MRA_OK && s);

  const double inf = std::numeric_limits<double>::infinity();
  mra_queue_stats stats[] = {{sizeof(mra_queue_stats), 0, 0, 0, inf, inf},
                             {sizeof(mra_queue_stats), 1, 3, 1, 2.5, 1.0}};
  uint32_t chosen = 99;
  EXPECT(s->reset(s, 2) == MRA_OK);
  EXPECT(s->choose(s, stats, 2, &chosen) == MRA_OK && chosen == 1);
  EXPECT(s->feedback == nullptr);
  s->destroy(s);

  // Value-initialised growable structs: every field zero, so a reader of a newer minor sees 0.
  mra_domain_info info{};
  info.struct_size = sizeof info;
  EXPECT(info.state_words == 0 && info.resolution_names == nullptr);
  mra_successor_batch batch{};
  EXPECT(batch.count == 0 && batch.states == nullptr);

  if (failures == 0)
    std::printf("ABI headers OK as C++17 (ABI %d.%d)\n", MRA_ABI_VERSION_MAJOR,
                MRA_ABI_VERSION_MINOR);
  return failures == 0 ? 0 : 1;
}
