// Defines a plugin library's one exported entry symbol from SDK-bound C++ classes (ABI 3.0).
//
// A library may hold any number of plugins of any kinds:
//
//   MRA_SDK_PLUGINS(
//       mra::sdk::domain<MyDomain>({"com.example.room", "Room", "1.0.0", "What it plans in",
//                                   {{MRA_PARAM_STRING, "map", "", "the map file"},
//                                    {MRA_PARAM_INTEGER, "cells", "8", "cells per side", true}}}),
//       mra::sdk::scheduler<MySched>({"com.example.greedy", "Greedy", "1.0.0", "How it chooses"}))
//
// and a library of one plugin may still say
//
//   MRA_SDK_DOMAIN_PLUGIN(MyDomain, "com.example.my_domain", "1.0.0", "What it plans in")
//   MRA_SDK_SCHEDULER_PLUGIN(MyScheduler, "com.example.my_sched", "1.0.0", "How it chooses")
//
// Use exactly one of these macros in exactly one source file of the library. A PluginSpec is
// {id, name, version, description, params}; each param is {kind (MRA_PARAM_*), key, default as
// YAML text ("" for none), description, sweep}. A plugin class may also list its keys itself in
// `static std::vector<mra::sdk::Param> params();`, appended after the spec's. The SDK owns the
// descriptors and their C arrays for the library's lifetime; the factories list them and create
// by plugin id (MRA_ERROR_NOT_FOUND for an id the library does not hold). The entry declares
// min_host_minor = 0: the SDK's bindings use nothing past ABI 3.0.
//
// Another kind's binding plugs in through make_entry: any binding whose static create has one of
// the signatures DomainCreate, SchedulerCreate or PlannerCreate below becomes an entry of that
// kind's factory, e.g. `make_entry<T>(spec, &PlannerBinding<T>::create)`.
#pragma once

#include <mra/abi/plugin.h>
#include <mra/sdk/domain.hpp>
#include <mra/sdk/planner.hpp>
#include <mra/sdk/scheduler.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace mra::sdk {

// One configuration key of a plugin, as its descriptor lists it.
// (Constructors rather than aggregates, so that the optional trailing members can be left out
// under -Wextra.)
struct Param {
  Param(uint32_t kind_in, std::string key_in, std::string default_in, std::string description_in,
        bool sweep_in = false)
      : kind(kind_in),
        key(std::move(key_in)),
        default_value(std::move(default_in)),
        description(std::move(description_in)),
        sweep(sweep_in) {}
  uint32_t kind;  // MRA_PARAM_*
  std::string key;
  std::string default_value;  // YAML text; "" when it has none (or is required)
  std::string description;    // one line
  bool sweep;                 // a sequence given for the key sweeps it (MRA_PARAM_FLAG_SWEEP)
};

// What a library says of one plugin: {id, name, version, description[, params]}.
struct PluginSpec {
  PluginSpec(std::string id_in, std::string name_in, std::string version_in,
             std::string description_in, std::vector<Param> params_in = {})
      : id(std::move(id_in)),
        name(std::move(name_in)),
        version(std::move(version_in)),
        description(std::move(description_in)),
        params(std::move(params_in)) {}
  std::string id;
  std::string name;  // "" means the id
  std::string version;
  std::string description;
  std::vector<Param> params;
};

// A plugin descriptor and the storage its C pointers point into; never moved once built.
class Descriptor {
 public:
  explicit Descriptor(PluginSpec spec) : spec_(std::move(spec)) {
    if (spec_.name.empty()) spec_.name = spec_.id;
    infos_.reserve(spec_.params.size());
    for (const Param& p : spec_.params)
      infos_.push_back(mra_param_info{sizeof(mra_param_info), p.kind,
                                      p.sweep ? MRA_PARAM_FLAG_SWEEP : 0u, 0u, p.key.c_str(),
                                      p.default_value.c_str(), p.description.c_str()});
    for (const mra_param_info& info : infos_) pointers_.push_back(&info);
    c_ = mra_plugin_descriptor{sizeof(mra_plugin_descriptor),
                               spec_.id.c_str(),
                               spec_.name.c_str(),
                               spec_.version.c_str(),
                               spec_.description.c_str(),
                               static_cast<uint32_t>(pointers_.size()),
                               pointers_.empty() ? nullptr : pointers_.data()};
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;

  const mra_plugin_descriptor& c() const { return c_; }
  const std::string& id() const { return spec_.id; }

 private:
  PluginSpec spec_;
  std::vector<mra_param_info> infos_;
  std::vector<const mra_param_info*> pointers_;
  mra_plugin_descriptor c_{};
};

// The create functions of the bindings, without the factory and the plugin id: the kind of an
// entry is the signature of its create.
using DomainCreate = mra_status(const mra_host*, const mra_config*, mra_domain**, mra_error*);
using SchedulerCreate = mra_status(const mra_host*, const mra_config*, uint64_t, mra_scheduler**,
                                   mra_error*);
using PlannerCreate = mra_status(const mra_host*, const mra_config*, const mra_domain*,
                                 mra_planner**, mra_error*);

// One plugin of a library: its descriptor and its binding's create.
template <class Create>
struct PluginEntry {
  std::shared_ptr<const Descriptor> descriptor;
  Create* create = nullptr;
};

template <class T, class = void>
struct has_params : std::false_type {};
template <class T>
struct has_params<T, std::void_t<decltype(T::params())>> : std::true_type {};

// An entry of class T's binding: the spec's params, then T::params() when T has it.
template <class T, class Create>
PluginEntry<Create> make_entry(PluginSpec spec, Create* create) {
  if constexpr (has_params<T>::value)
    for (const Param& p : T::params()) spec.params.push_back(p);
  return PluginEntry<Create>{std::make_shared<const Descriptor>(std::move(spec)), create};
}

template <class T>
PluginEntry<DomainCreate> domain(PluginSpec spec) {
  return make_entry<T>(std::move(spec), &DomainBinding<T>::create);
}
template <class T>
PluginEntry<SchedulerCreate> scheduler(PluginSpec spec) {
  return make_entry<T>(std::move(spec), &SchedulerBinding<T>::create);
}
template <class T>
PluginEntry<PlannerCreate> planner(PluginSpec spec) {
  return make_entry<T>(std::move(spec), &PlannerBinding<T>::create);
}

// The C factory struct and id of each kind.
template <class Create>
struct KindOf;
template <>
struct KindOf<DomainCreate> {
  using Factory = mra_domain_factory;
  static constexpr const char* kFactoryId = MRA_DOMAIN_FACTORY_ID;
};
template <>
struct KindOf<SchedulerCreate> {
  using Factory = mra_scheduler_factory;
  static constexpr const char* kFactoryId = MRA_SCHEDULER_FACTORY_ID;
};
template <>
struct KindOf<PlannerCreate> {
  using Factory = mra_planner_factory;
  static constexpr const char* kFactoryId = MRA_PLANNER_FACTORY_ID;
};

// The factory of one kind over the library's entries of that kind.
template <class Create>
class FactoryHolder;
template <class... Rest>
class FactoryHolder<mra_status(const mra_host*, Rest...)> {
  using Create = mra_status(const mra_host*, Rest...);
  using Factory = typename KindOf<Create>::Factory;

 public:
  FactoryHolder() : raw_{Factory{sizeof(Factory), &count, &get_descriptor, &create}, this} {}
  FactoryHolder(const FactoryHolder&) = delete;
  FactoryHolder& operator=(const FactoryHolder&) = delete;

  void add(PluginEntry<Create> entry) { entries_.push_back(std::move(entry)); }
  // NULL when the library holds no plugin of this kind.
  const void* find(const char* factory_id) const {
    if (entries_.empty() || std::strcmp(factory_id, KindOf<Create>::kFactoryId) != 0)
      return nullptr;
    return &raw_.c;
  }

 private:
  // Standard layout with the C struct first: a factory pointer is a pointer to this.
  struct Raw {
    Factory c;
    const FactoryHolder* holder;
  };
  static_assert(std::is_standard_layout<Raw>::value, "the factory must lead its holder");
  static const FactoryHolder& self(const Factory* f) {
    return *reinterpret_cast<const Raw*>(f)->holder;
  }

  static uint32_t count(const Factory* f) {
    return f ? static_cast<uint32_t>(self(f).entries_.size()) : 0u;
  }
  static const mra_plugin_descriptor* get_descriptor(const Factory* f, uint32_t index) {
    if (!f || index >= self(f).entries_.size()) return nullptr;
    return &self(f).entries_[index].descriptor->c();
  }
  static mra_status create(const Factory* f, const mra_host* host, const char* plugin_id,
                           Rest... rest) {
    if (f && plugin_id)
      for (const PluginEntry<Create>& entry : self(f).entries_)
        if (entry.descriptor->id() == plugin_id) return entry.create(host, rest...);
    // The last two arguments of every create are `out` and `error`.
    auto args = std::forward_as_tuple(rest...);
    auto out = std::get<sizeof...(Rest) - 2>(args);
    if (out) *out = nullptr;
    ErrorRecord record;
    guarded(record, [&] {
      record.message = std::string("no plugin '") + (plugin_id ? plugin_id : "(NULL)") +
                       "' of this kind in the library";
    });
    record.copy_to(std::get<sizeof...(Rest) - 1>(args));
    return MRA_ERROR_NOT_FOUND;
  }

  Raw raw_;
  std::vector<PluginEntry<Create>> entries_;
};

// Every plugin of one library, by kind.
class Library {
 public:
  template <class... Entries>
  explicit Library(Entries&&... entries) {
    (add(std::forward<Entries>(entries)), ...);
  }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  // The factory registered under `factory_id`, or NULL. [any-thread]
  const void* factory(const char* factory_id) const {
    if (!factory_id) return nullptr;
    const void* found = nullptr;
    std::apply(
        [&](const auto&... holder) { ((found = found ? found : holder.find(factory_id)), ...); },
        holders_);
    return found;
  }

 private:
  template <class Create>
  void add(PluginEntry<Create> entry) {
    std::get<FactoryHolder<Create>>(holders_).add(std::move(entry));
  }
  std::tuple<FactoryHolder<DomainCreate>, FactoryHolder<SchedulerCreate>,
             FactoryHolder<PlannerCreate>>
      holders_;
};

}  // namespace mra::sdk

// The library is built on the first get_factory (in the probe, after init); a failure to build
// it (out of memory) offers no factory rather than unwinding into the host.
#define MRA_SDK_PLUGINS(...)                                                                 \
  namespace {                                                                                \
  const void* mra_sdk_get_factory(const char* factory_id) noexcept {                         \
    try {                                                                                    \
      static const ::mra::sdk::Library library(__VA_ARGS__);                                 \
      return library.factory(factory_id);                                                    \
    } catch (...) {                                                                          \
      return nullptr;                                                                        \
    }                                                                                        \
  }                                                                                          \
  }                                                                                          \
  extern "C" MRA_PLUGIN_EXPORT const mra_plugin_entry mra_entry = {sizeof(mra_plugin_entry), \
                                                                   MRA_ABI_VERSION_MAJOR,    \
                                                                   MRA_ABI_VERSION_MINOR,    \
                                                                   0u,                       \
                                                                   nullptr,                  \
                                                                   nullptr,                  \
                                                                   &mra_sdk_get_factory};

#define MRA_SDK_DOMAIN_PLUGIN(TYPE, ID, VERSION, DESCRIPTION) \
  MRA_SDK_PLUGINS(::mra::sdk::domain<TYPE>({ID, ID, VERSION, DESCRIPTION}))

#define MRA_SDK_SCHEDULER_PLUGIN(TYPE, ID, VERSION, DESCRIPTION) \
  MRA_SDK_PLUGINS(::mra::sdk::scheduler<TYPE>({ID, ID, VERSION, DESCRIPTION}))
