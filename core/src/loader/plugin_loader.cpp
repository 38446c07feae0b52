#include <mra/loader/plugin_loader.hpp>

#include "probe_cache.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <tuple>

#ifndef MRA_HOST_VERSION
#define MRA_HOST_VERSION "0.0.0"
#endif

namespace fs = std::filesystem;

namespace mra::loader {

namespace {

// Plugin texts (ids, messages, goal texts) are echoed to terminals and records: they are capped
// and every byte outside printable ASCII is escaped, so a plugin cannot inject control sequences.
constexpr size_t kMaxText = 400;
constexpr size_t kMessageCapacity = 1024;

std::string escaped(const char* text, size_t length, size_t cap = kMaxText) {
  std::string out;
  for (size_t i = 0; i < length; ++i) {
    if (out.size() >= cap) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out;
}

std::string escaped(const std::string& text, size_t cap = kMaxText) {
  return escaped(text.data(), text.size(), cap);
}

// A C string from a plugin, read at most `cap + 1` bytes deep (the plugin may not terminate it).
std::string plugin_text(const char* text, size_t cap = kMaxText) {
  if (!text) return "";
  size_t n = 0;
  while (n <= cap && text[n] != '\0') ++n;
  return escaped(text, n, cap);
}

// Paths are ours, but a directory may hold any byte in a name.
std::string quoted_path(const std::string& path) { return escaped(path, 4096); }

std::string absolute_path(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  return ec ? path : p.lexically_normal().string();
}

std::string format_double(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// A message buffer a plugin writes into; read back NUL-terminated whatever the plugin did.
class MessageBuffer {
 public:
  explicit MessageBuffer(size_t capacity = kMessageCapacity) : data_(capacity, '\0') {}
  mra_message_buffer view() { return mra_message_buffer{data_.data(), data_.size()}; }
  std::string text() {
    data_.back() = '\0';
    return plugin_text(data_.data(), kMaxText);
  }

 private:
  std::vector<char> data_;
};

bool tree_contains(const mra_config_node* root, const mra_config_node* node, uint32_t depth = 0) {
  if (!root || depth > 256) return false;
  if (root == node) return true;
  for (uint32_t i = 0; i < root->child_count; ++i)
    if (tree_contains(root->children[i], node, depth + 1)) return true;
  return false;
}

// The node a plugin named, if it lies in the tree it was given; a pointer elsewhere would be
// dereferenced by whoever prints ConfigTree::where().
const mra_config_node* checked_node(const mra_config_node* node, const mra_config_node* root) {
  return node && tree_contains(root, node) ? node : nullptr;
}

std::string status_text(mra_status status) {
  return std::string(status_name(status)) + " (" + std::to_string(status) + ")";
}

// What a failed call says: the plugin's own message, or the status when it wrote none (a message
// already says what is wrong; "(invalid argument (1))" after it only repeats it).
std::string failure_text(const std::string& message, mra_status status) {
  return message.empty() ? status_text(status) : message;
}

// ---- Entry and descriptor checks, shared by the in-process load and the child-process probe --

// What a probe (or a load) read from a file's entry symbol.
struct EntryFields {
  uint32_t struct_size = 0, abi_major = 0, abi_minor = 0, min_host_minor = 0;
  bool has_get_factory = false;
  std::string old_id;  // the id of an entry of ABI 1.x or 2.x, to name it in the refusal
};

constexpr size_t kEntrySize30 = offsetof(mra_plugin_entry, get_factory) + sizeof(void*);
// Where older majors kept their id (LP64): 1.0 after four words, 2.0 after five (and padding).
constexpr size_t kEntry10IdOffset = 4 * sizeof(uint32_t);
constexpr size_t kEntry20IdOffset = 6 * sizeof(uint32_t);
constexpr size_t kDescriptorSize30 = offsetof(mra_plugin_descriptor, params) + sizeof(void*);
constexpr size_t kParamSize30 = offsetof(mra_param_info, description) + sizeof(void*);
// Bounds on what factories may list: the host copies every descriptor into each record.
constexpr uint32_t kMaxPluginsPerKind = 256;
constexpr uint32_t kMaxParams = 256;

std::string versions_text(const EntryFields& e) {
  return "plugin ABI " + std::to_string(e.abi_major) + "." + std::to_string(e.abi_minor) +
         ", host ABI " + std::to_string(MRA_ABI_VERSION_MAJOR) + "." +
         std::to_string(MRA_ABI_VERSION_MINOR);
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 128) return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'))
      return false;
  return !(id.size() > 3 && id.compare(id.size() - 3, 3, ".so") == 0);
}

// Empty when the entry is one this host loads; else why not (without the path).
std::string entry_problem(const EntryFields& e) {
  if (e.abi_major != MRA_ABI_VERSION_MAJOR)
    return "built against another ABI major version (" + versions_text(e) +
           "): rebuild it against ABI " + std::to_string(MRA_ABI_VERSION_MAJOR) + ".x";
  if (e.struct_size < kEntrySize30)
    return "malformed entry: struct_size " + std::to_string(e.struct_size) +
           " is smaller than the ABI 3.0 entry (" + std::to_string(kEntrySize30) + " bytes)";
  if (e.min_host_minor > e.abi_minor)
    return "malformed entry: min_host_minor " + std::to_string(e.min_host_minor) +
           " is newer than abi_minor " + std::to_string(e.abi_minor);
  if (e.min_host_minor > MRA_ABI_VERSION_MINOR)
    return "needs a newer host: it needs ABI " + std::to_string(MRA_ABI_VERSION_MAJOR) + "." +
           std::to_string(e.min_host_minor) + " or later (" + versions_text(e) + ")";
  if (!e.has_get_factory) return "malformed entry: get_factory is NULL";
  return "";
}

EntryFields fields_of(const mra_plugin_entry& entry) {
  EntryFields e;
  e.struct_size = entry.struct_size;
  e.abi_major = entry.abi_major;
  e.abi_minor = entry.abi_minor;
  if (e.abi_major != MRA_ABI_VERSION_MAJOR || e.struct_size < kEntrySize30) return e;
  e.min_host_minor = entry.min_host_minor;
  e.has_get_factory = entry.get_factory != nullptr;
  return e;
}

const char* kEntryHint =
    "declare it with MRA_PLUGIN_EXPORT from <mra/abi/plugin.h> (or build with mra_add_plugin)";

std::string no_entry_problem() {
  return std::string("not an mra plugin: it does not export the entry symbol '") +
         MRA_PLUGIN_ENTRY_SYMBOL + "': " + kEntryHint;
}

const PluginKind kKinds[] = {PluginKind::kDomain, PluginKind::kScheduler, PluginKind::kPlanner};

const char* factory_id(PluginKind kind) {
  switch (kind) {
    case PluginKind::kDomain: return MRA_DOMAIN_FACTORY_ID;
    case PluginKind::kScheduler: return MRA_SCHEDULER_FACTORY_ID;
    case PluginKind::kPlanner: return MRA_PLANNER_FACTORY_ID;
  }
  return "";
}

// ---- The report of a library: tagged, length-prefixed fields --------------------------------
// The probe child writes it to a pipe; an in-process load writes the same to a string and reads
// it back with the same parser, so both see exactly the same checks.
constexpr char kProbeMagic[8] = {'M', 'R', 'A', 'P', 'R', 'O', 'B', '3'};
enum ProbeTag : uint32_t {
  kTagLoadFailed = 1,  // text: dlerror()
  kTagNoEntry = 2,
  kTagStructSize = 3,
  kTagMajor,
  kTagMinor,
  kTagMinHostMinor,
  kTagOldId,
  kTagGetFactory,
  kTagInitStatus,    // u32: what init returned
  kTagInitMessage,   // text: what it wrote
  kTagFactory = 20,  // u32: the kind; the fields below describe it
  kTagFactoryStructSize,
  kTagFactoryFunctions,  // u32: bit 0 count, 1 get_descriptor, 2 create (not NULL)
  kTagCount,
  kTagDescriptor,  // u32: 1 present, 0 NULL; the fields below describe it
  kTagDescStructSize,
  kTagDescId,
  kTagDescName,
  kTagDescVersion,
  kTagDescDescription,
  kTagParamCount,
  kTagParams,  // u32: the params array is not NULL
  kTagParam,   // u32: 1 present, 0 NULL; the fields below describe it
  kTagParamStructSize,
  kTagParamKind,
  kTagParamFlags,
  kTagParamKey,
  kTagParamDefault,
  kTagParamDescription,
  kTagEnd = 99,
};
constexpr size_t kMaxProbeBytes = 1 << 22;
constexpr size_t kMaxProbeText = 512;

// A pipe (the probe child: write() only, no allocation) or a string (in process).
class ReportSink {
 public:
  explicit ReportSink(int fd) : fd_(fd) {}
  explicit ReportSink(std::string* out) : out_(out) {}
  void write(const void* data, size_t size) {
    const char* p = static_cast<const char*>(data);
    if (out_) {
      out_->append(p, size);
      return;
    }
    while (size > 0) {
      const ssize_t n = ::write(fd_, p, size);
      if (n < 0) {
        if (errno == EINTR) continue;
        ::_exit(3);
      }
      p += n;
      size -= size_t(n);
    }
  }
  void field(uint32_t tag, const void* data, uint32_t size) {
    write(&tag, sizeof tag);
    write(&size, sizeof size);
    if (size) write(data, size);
  }
  void u32(uint32_t tag, uint32_t value) { field(tag, &value, 4); }
  // A NULL text writes nothing: the reader sees it absent.
  void text(uint32_t tag, const char* text) {
    if (!text) return;
    uint32_t n = 0;
    while (n < kMaxProbeText && text[n] != '\0') ++n;
    field(tag, text, n);
  }

 private:
  int fd_ = -1;
  std::string* out_ = nullptr;
};

// All three factory structs begin struct_size, count, get_descriptor, create.
template <class Factory>
void describe_factory(const Factory* f, ReportSink& sink) {
  sink.u32(kTagFactoryStructSize, f->struct_size);
  if (f->struct_size < offsetof(Factory, create) + sizeof(void*)) return;
  const uint32_t functions =
      (f->count ? 1u : 0u) | (f->get_descriptor ? 2u : 0u) | (f->create ? 4u : 0u);
  sink.u32(kTagFactoryFunctions, functions);
  if (functions != 7u) return;
  const uint32_t count = f->count(f);
  sink.u32(kTagCount, count);
  if (count > kMaxPluginsPerKind) return;
  for (uint32_t i = 0; i < count; ++i) {
    const mra_plugin_descriptor* d = f->get_descriptor(f, i);
    sink.u32(kTagDescriptor, d ? 1u : 0u);
    if (!d) continue;
    sink.u32(kTagDescStructSize, d->struct_size);
    if (d->struct_size < kDescriptorSize30) continue;
    sink.text(kTagDescId, d->id);
    sink.text(kTagDescName, d->name);
    sink.text(kTagDescVersion, d->version);
    sink.text(kTagDescDescription, d->description);
    sink.u32(kTagParamCount, d->param_count);
    if (d->param_count == 0 || d->param_count > kMaxParams) continue;
    sink.u32(kTagParams, d->params ? 1u : 0u);
    if (!d->params) continue;
    for (uint32_t j = 0; j < d->param_count; ++j) {
      const mra_param_info* p = d->params[j];
      sink.u32(kTagParam, p ? 1u : 0u);
      if (!p) continue;
      sink.u32(kTagParamStructSize, p->struct_size);
      if (p->struct_size < kParamSize30) continue;
      sink.u32(kTagParamKind, p->kind);
      sink.u32(kTagParamFlags, p->flags);
      sink.text(kTagParamKey, p->key);
      sink.text(kTagParamDefault, p->default_value);
      sink.text(kTagParamDescription, p->description);
    }
  }
}

// Every factory of an initialised library.
void describe_library(const mra_plugin_entry& entry, ReportSink& sink) {
  for (PluginKind kind : kKinds) {
    const void* f = entry.get_factory(factory_id(kind));
    if (!f) continue;
    sink.u32(kTagFactory, uint32_t(kind));
    switch (kind) {
      case PluginKind::kDomain:
        describe_factory(static_cast<const mra_domain_factory*>(f), sink);
        break;
      case PluginKind::kScheduler:
        describe_factory(static_cast<const mra_scheduler_factory*>(f), sink);
        break;
      case PluginKind::kPlanner:
        describe_factory(static_cast<const mra_planner_factory*>(f), sink);
        break;
    }
  }
}

// What a report says, field by field; absent texts are NULL pointers of the plugin.
struct RawParam {
  bool present = false, has_size = false, has_key = false;
  uint32_t struct_size = 0, kind = 0, flags = 0;
  std::string key, default_value, description;
};
struct RawDescriptor {
  bool present = false, has_size = false, has_id = false, has_name = false, has_version = false;
  bool has_params = false, params_present = false;
  uint32_t struct_size = 0, param_count = 0;
  std::string id, name, version, description;
  std::vector<RawParam> params;
};
struct RawFactory {
  uint32_t kind = 0, struct_size = 0, functions = 0, count = 0;
  bool has_functions = false, has_count = false;
  std::vector<RawDescriptor> descriptors;
};
struct Report {
  EntryFields entry;
  bool have_major = false, have_size = false, loaded = true, no_entry = false, complete = false;
  bool read_entry = false, init_ran = false;
  uint32_t init_status = MRA_OK;
  std::string load_error, init_message;
  std::vector<RawFactory> factories;
};

// Reads the tags of `data` from `at` into `r`; false when they are garbage.
bool parse_report(const std::string& data, size_t at, Report& r) {
  while (at + 8 <= data.size()) {
    uint32_t tag, size;
    std::memcpy(&tag, data.data() + at, 4);
    std::memcpy(&size, data.data() + at + 4, 4);
    at += 8;
    if (size > kMaxProbeText || at + size > data.size()) return false;
    const std::string value = data.substr(at, size);
    at += size;
    uint32_t u = 0;
    if (size == 4) std::memcpy(&u, value.data(), 4);
    RawFactory* f = r.factories.empty() ? nullptr : &r.factories.back();
    RawDescriptor* d = f && !f->descriptors.empty() ? &f->descriptors.back() : nullptr;
    RawParam* p = d && !d->params.empty() ? &d->params.back() : nullptr;
    if (tag >= kTagFactoryStructSize && tag < kTagEnd && !f) return false;
    if (tag >= kTagDescStructSize && tag < kTagEnd && tag != kTagDescriptor && !d) return false;
    if (tag >= kTagParamStructSize && tag < kTagEnd && !p) return false;
    switch (tag) {
      case kTagLoadFailed: r.loaded = false, r.load_error = escaped(value); break;
      case kTagNoEntry: r.no_entry = true; break;
      case kTagStructSize:
        r.entry.struct_size = u, r.have_size = size == 4, r.read_entry = true;
        break;
      case kTagMajor: r.entry.abi_major = u, r.have_major = size == 4; break;
      case kTagMinor: r.entry.abi_minor = u; break;
      case kTagMinHostMinor: r.entry.min_host_minor = u; break;
      case kTagOldId: r.entry.old_id = escaped(value, 200); break;
      case kTagGetFactory: r.entry.has_get_factory = u != 0; break;
      case kTagInitStatus: r.init_ran = true, r.init_status = u; break;
      case kTagInitMessage: r.init_message = escaped(value); break;
      case kTagFactory: r.factories.emplace_back().kind = u; break;
      case kTagFactoryStructSize: f->struct_size = u; break;
      case kTagFactoryFunctions: f->functions = u, f->has_functions = true; break;
      case kTagCount: f->count = u, f->has_count = true; break;
      case kTagDescriptor: f->descriptors.emplace_back().present = u != 0; break;
      case kTagDescStructSize: d->struct_size = u, d->has_size = true; break;
      case kTagDescId: d->id = escaped(value, 200), d->has_id = true; break;
      case kTagDescName: d->name = escaped(value), d->has_name = true; break;
      case kTagDescVersion: d->version = escaped(value), d->has_version = true; break;
      case kTagDescDescription: d->description = escaped(value); break;
      case kTagParamCount: d->param_count = u; break;
      case kTagParams: d->has_params = true, d->params_present = u != 0; break;
      case kTagParam: d->params.emplace_back().present = u != 0; break;
      case kTagParamStructSize: p->struct_size = u, p->has_size = true; break;
      case kTagParamKind: p->kind = u; break;
      case kTagParamFlags: p->flags = u; break;
      case kTagParamKey: p->key = escaped(value, 200), p->has_key = true; break;
      case kTagParamDefault: p->default_value = escaped(value); break;
      case kTagParamDescription: p->description = escaped(value); break;
      case kTagEnd: r.complete = true; return true;
      default: return false;
    }
  }
  return true;
}

std::string init_problem(uint32_t status, const std::string& message) {
  return "init failed: " + failure_text(message, mra_status(status));
}

// The checked descriptors of `factories` into `out`; empty when all is well, else the one
// problem (without the path).
std::string descriptors_problem(const std::vector<RawFactory>& factories,
                                std::vector<PluginDescriptor>& out) {
  out.clear();
  std::map<std::string, PluginKind> ids;
  for (const RawFactory& f : factories) {
    const PluginKind kind = PluginKind(f.kind);
    const std::string k = kind_name(kind);
    const std::string factory = "malformed " + k + " factory: ";
    if (f.struct_size < offsetof(mra_domain_factory, create) + sizeof(void*))
      return factory + "struct_size " + std::to_string(f.struct_size) + " does not cover create";
    if (!f.has_functions) return factory + "incomplete report";
    if (!(f.functions & 1u)) return factory + "count is NULL";
    if (!(f.functions & 2u)) return factory + "get_descriptor is NULL";
    if (!(f.functions & 4u)) return factory + "create is NULL";
    if (!f.has_count) return factory + "incomplete report";
    if (f.count > kMaxPluginsPerKind)
      return factory + "count " + std::to_string(f.count) + " is over " +
             std::to_string(kMaxPluginsPerKind);
    if (f.descriptors.size() != f.count) return factory + "incomplete report";
    for (size_t i = 0; i < f.descriptors.size(); ++i) {
      const RawDescriptor& d = f.descriptors[i];
      std::string at = "malformed descriptor: " + k + " " + std::to_string(i);
      if (!d.present) return at + " is NULL";
      if (d.struct_size < kDescriptorSize30)
        return at + ": struct_size " + std::to_string(d.struct_size) +
               " is smaller than ABI 3.0's (" + std::to_string(kDescriptorSize30) + " bytes)";
      if (!d.has_id) return at + ": id is NULL";
      if (!valid_id(d.id))
        return at + ": id '" + d.id + "' is not 1..128 of [A-Za-z0-9._-] (and does not end in .so)";
      at = "malformed descriptor: " + k + " '" + d.id + "'";
      if (!d.has_name) return at + ": name is NULL";
      if (!d.has_version) return at + ": version is NULL";
      if (d.param_count > kMaxParams)
        return at + ": param_count " + std::to_string(d.param_count) + " is over " +
               std::to_string(kMaxParams);
      if (d.param_count > 0 && !d.params_present)
        return at + ": params is NULL but param_count is " + std::to_string(d.param_count);
      if (d.params.size() != d.param_count) return at + ": incomplete report";
      auto [seen, fresh] = ids.emplace(d.id, kind);
      if (!fresh)
        return "malformed descriptors: plugin id '" + d.id + "' is listed twice (" +
               kind_name(seen->second) + " and " + k + "); ids are unique in a library";
      PluginDescriptor desc;
      desc.kind = kind;
      desc.id = d.id;
      desc.name = d.name;
      desc.version = d.version;
      desc.description = d.description;
      std::set<std::string> keys;
      for (size_t j = 0; j < d.params.size(); ++j) {
        const RawParam& p = d.params[j];
        const std::string param = at + ": param " + std::to_string(j);
        if (!p.present) return param + " is NULL";
        if (p.struct_size < kParamSize30)
          return param + ": struct_size " + std::to_string(p.struct_size) +
                 " is smaller than ABI 3.0's (" + std::to_string(kParamSize30) + " bytes)";
        if (!p.has_key || p.key.empty()) return param + ": key is NULL or empty";
        const std::string key = at + ": key '" + p.key + "'";
        if (p.kind < MRA_PARAM_NUMBER || p.kind > MRA_PARAM_TREE)
          return key + " has unknown kind " + std::to_string(p.kind) + " (MRA_PARAM_*: 1..6)";
        if ((p.flags & MRA_PARAM_FLAG_SWEEP) && p.kind > MRA_PARAM_STRING)
          return key + " is a " + param_kind_name(p.kind) +
                 " key with the sweep flag (only number, integer, boolean and string keys sweep)";
        if (!keys.insert(p.key).second) return key + " is listed twice";
        desc.params.push_back(ParamInfo{p.kind, p.flags, p.key, p.default_value, p.description});
      }
      out.push_back(std::move(desc));
    }
  }
  if (out.empty()) return "holds no plugins: every factory is absent or lists none";
  return "";
}

// The file's info from a complete report: its problem, or its plugins.
void info_of(const Report& r, PluginInfo& info) {
  info.abi_major = r.entry.abi_major;
  info.abi_minor = r.entry.abi_minor;
  info.min_host_minor = r.entry.min_host_minor;
  if (!r.loaded) {
    info.problem = "cannot load shared object: " + r.load_error;
    return;
  }
  if (r.no_entry) {
    info.problem = no_entry_problem();
    return;
  }
  info.refused_id = r.entry.old_id;
  info.problem = entry_problem(r.entry);
  if (!info.problem.empty()) return;
  if (r.init_ran && r.init_status != MRA_OK) {
    info.problem = init_problem(r.init_status, r.init_message);
    return;
  }
  info.problem = descriptors_problem(r.factories, info.plugins);
  if (!info.problem.empty()) info.plugins.clear();
}

// FNV-1a, 64 bits.
std::string fnv1a_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PluginError(quoted_path(path) + ": cannot read the file to hash it");
  uint64_t h = 0xcbf29ce484222325ull;
  char chunk[65536];
  while (in) {
    in.read(chunk, sizeof chunk);
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(chunk[i]);
      h *= 0x100000001b3ull;
    }
  }
  if (in.bad()) throw PluginError(quoted_path(path) + ": cannot read the file to hash it");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// Boost.DLL wraps dlerror()'s text: "boost::dll::shared_library::load() failed (dlerror system
// message: TEXT): Bad file descriptor". TEXT is what the user needs.
std::string dl_message(const std::string& what) {
  const std::string marker = "dlerror system message: ";
  const size_t at = what.find(marker);
  const size_t end = what.rfind("): ");
  if (at == std::string::npos || end == std::string::npos || end < at) return what;
  return what.substr(at + marker.size(), end - at - marker.size());
}

struct FileKey {
  dev_t dev = 0;
  ino_t ino = 0;
  bool operator<(const FileKey& o) const { return dev != o.dev ? dev < o.dev : ino < o.ino; }
  bool operator==(const FileKey& o) const { return dev == o.dev && ino == o.ino; }
};

}  // namespace

// ---- LoadedLibrary: one per file per process ------------------------------------------------

class LoadedLibrary {
 public:
  ~LoadedLibrary() {
    if (initialised && entry && entry->deinit) entry->deinit();
    // boost::dll::shared_library unloads in its own destructor, after deinit.
  }
  boost::dll::shared_library library;
  const mra_plugin_entry* entry = nullptr;
  std::shared_ptr<const PluginInfo> info;  // its plugins, checked at load
  bool initialised = false;
};

namespace {

// Held while a library is looked up, loaded and initialised, and while one is deinitialised and
// unloaded, so that init of a reload never overlaps deinit of the old load. Recursive: a
// refused load drops its half-made library, whose deleter takes the lock again.
std::recursive_mutex& library_mutex() {
  static std::recursive_mutex m;
  return m;
}

std::shared_ptr<LoadedLibrary> new_library() {
  return std::shared_ptr<LoadedLibrary>(new LoadedLibrary, [](LoadedLibrary* library) {
    std::lock_guard<std::recursive_mutex> lock(library_mutex());
    delete library;
  });
}
// Loaded libraries by file identity: loading a file twice shares the library, so init runs
// once per load and deinit once when the last owner goes.
std::map<FileKey, std::weak_ptr<LoadedLibrary>>& library_registry() {
  static std::map<FileKey, std::weak_ptr<LoadedLibrary>> libraries;
  return libraries;
}

}  // namespace

const char* status_name(mra_status status) {
  switch (status) {
    case MRA_OK: return "ok";
    case MRA_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case MRA_ERROR_NOT_FOUND: return "not found";
    case MRA_ERROR_IO: return "I/O error";
    case MRA_ERROR_BUFFER_TOO_SMALL: return "buffer too small";
    case MRA_ERROR_UNSUPPORTED: return "unsupported";
    case MRA_ERROR_INTERNAL: return "internal error";
    case MRA_ERROR_CANCELLED: return "cancelled";
    case MRA_ERROR_OUT_OF_MEMORY: return "out of memory";
    default: return "unknown status";
  }
}

// ---- HostServices -----------------------------------------------------------------------------

HostServices::HostServices(std::ostream* log, int32_t max_level, uint64_t memory_budget_bytes)
    : log_(log), max_level_(max_level) {
  anonymous_.host.memory_budget_bytes = memory_budget_bytes;
  fill(anonymous_, "");
}

void HostServices::fill(Instance& instance, const std::string& source) const {
  instance.services = this;
  instance.source = source;
  instance.host.struct_size = sizeof(mra_host);
  instance.host.host_data = &instance;
  instance.host.name = "mra";
  instance.host.version = MRA_HOST_VERSION;
  instance.host.memory_budget_bytes = anonymous_.host.memory_budget_bytes;
  instance.host.log = &log_thunk;
  instance.host.should_stop = &should_stop_thunk;
  instance.host.trial_seed = &seed_thunk;
  instance.host.get_extension = &extension_thunk;
}

const mra_host* HostServices::instance(const std::string& source) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::unique_ptr<Instance>& slot = instances_[source];
  if (!slot) {
    slot = std::make_unique<Instance>();
    fill(*slot, source);
  }
  return &slot->host;
}

void HostServices::set_trial_label(const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  trial_label_ = label;
}

void HostServices::log_thunk(const mra_host* host, int32_t level, const char* message) noexcept {
  if (!host || !host->host_data) return;
  const auto* instance = static_cast<const Instance*>(host->host_data);
  const HostServices* self = instance->services;
  if (!self->log_ || level > self->max_level_.load()) return;
  static const char* const kLevels[] = {"error", "warning", "info", "debug"};
  const char* name = kLevels[level < MRA_LOG_ERROR   ? MRA_LOG_ERROR
                             : level > MRA_LOG_DEBUG ? MRA_LOG_DEBUG
                                                     : level];
  // [any-thread]: one line at a time. A line that cannot be built or written (no memory, a
  // failing stream) is dropped: the plugin's call goes on.
  try {
    std::lock_guard<std::mutex> lock(self->mutex_);
    std::string line = "plugin";
    if (!instance->source.empty()) line += " " + plugin_text(instance->source.c_str(), 200);
    if (!self->trial_label_.empty()) line += " (" + self->trial_label_ + ")";
    line += std::string(": ") + name + ": " + plugin_text(message) + "\n";
    *self->log_ << line << std::flush;
  } catch (...) {
  }
}

int32_t HostServices::should_stop_thunk(const mra_host* host) noexcept {
  if (!host || !host->host_data) return 0;
  return static_cast<const Instance*>(host->host_data)->services->stop_.load() ? 1 : 0;
}

uint64_t HostServices::seed_thunk(const mra_host* host) noexcept {
  if (!host || !host->host_data) return 0;
  return static_cast<const Instance*>(host->host_data)->services->seed_.load();
}

const void* HostServices::extension_thunk(const mra_host* host, const char* id) noexcept {
  if (!host || !id) return nullptr;
  const HostServices& services = *static_cast<const Instance*>(host->host_data)->services;
  std::lock_guard<std::mutex> lock(services.mutex_);
  const auto found = services.extensions_.find(id);
  return found == services.extensions_.end() ? nullptr : found->second.first;
}

void HostServices::set_extension(const std::string& id, const void* table, void* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (table)
    extensions_[id] = {table, context};
  else
    extensions_.erase(id);
}

void* HostServices::extension_context(const mra_host* host, const char* id) {
  if (!host || !id || !host->host_data) return nullptr;
  const HostServices& services = *static_cast<const Instance*>(host->host_data)->services;
  std::lock_guard<std::mutex> lock(services.mutex_);
  const auto found = services.extensions_.find(id);
  return found == services.extensions_.end() ? nullptr : found->second.second;
}

std::string HostServices::source_of(const mra_host* host) {
  if (!host || !host->host_data) return "";
  return static_cast<const Instance*>(host->host_data)->source;
}

// ---- Plugin -------------------------------------------------------------------------------------

namespace {

// Chooses the plugin of `kind` (any kind when null) with `id` ("" for the only one) among
// `plugins`; throws naming `where` when there is none, or several and no id.
size_t choose_plugin(const std::vector<PluginDescriptor>& plugins, const PluginKind* kind,
                     const std::string& id, const std::string& where) {
  const std::string what = kind ? std::string(kind_name(*kind)) + " plugin" : "plugin";
  std::vector<size_t> candidates;
  std::string listed;
  for (size_t i = 0; i < plugins.size(); ++i) {
    if (kind && plugins[i].kind != *kind) continue;
    if (!id.empty() && plugins[i].id != id) continue;
    candidates.push_back(i);
    listed += (listed.empty() ? "'" : ", '") + plugins[i].id + "'";
  }
  if (candidates.size() == 1) return candidates[0];
  if (!id.empty()) {
    std::string held;
    for (const PluginDescriptor& p : plugins)
      held += (held.empty() ? "" : ", ") + p.kind_name() + " '" + p.id + "'";
    throw PluginError(where + ": holds no " + what + " '" + escaped(id, 200) + "' (it holds " +
                      held + ")");
  }
  if (candidates.empty()) {
    std::string held;
    for (const PluginDescriptor& p : plugins)
      held += (held.empty() ? "" : ", ") + p.kind_name() + " '" + p.id + "'";
    throw PluginError(where + ": holds no " + what + " (it holds " + held + ")");
  }
  throw PluginError(where + ": holds " + std::to_string(candidates.size()) + " " + what + "s (" +
                    listed + "): name one as FILE#ID");
}

}  // namespace

const char* kind_name(PluginKind kind) {
  switch (kind) {
    case PluginKind::kDomain: return "domain";
    case PluginKind::kScheduler: return "scheduler";
    case PluginKind::kPlanner: return "planner";
  }
  return "unknown";
}

const char* param_kind_name(uint32_t kind) {
  switch (kind) {
    case MRA_PARAM_NUMBER: return "number";
    case MRA_PARAM_INTEGER: return "integer";
    case MRA_PARAM_BOOLEAN: return "boolean";
    case MRA_PARAM_STRING: return "string";
    case MRA_PARAM_LIST: return "list";
    case MRA_PARAM_TREE: return "tree";
    default: return "unknown";
  }
}

const PluginDescriptor* PluginInfo::find(PluginKind kind, const std::string& id) const {
  for (const PluginDescriptor& p : plugins)
    if (p.kind == kind && p.id == id) return &p;
  return nullptr;
}

Plugin Plugin::load(const std::string& path, const std::string& id) {
  Plugin plugin = open(path);
  plugin.chosen_ = choose_plugin(plugin.plugins(), nullptr, id, quoted_path(plugin.path_));
  return plugin;
}

Plugin Plugin::load(const std::string& path, PluginKind kind, const std::string& id) {
  Plugin plugin = open(path);
  plugin.chosen_ = choose_plugin(plugin.plugins(), &kind, id, quoted_path(plugin.path_));
  return plugin;
}

Plugin Plugin::open(const std::string& path_in) {
  const std::string path = absolute_path(path_in);
  const std::string where = quoted_path(path);
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw PluginError(where + ": cannot open plugin file: " + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw PluginError(where + ": not a regular file");
  const FileKey key{info.st_dev, info.st_ino};

  std::shared_ptr<LoadedLibrary> library;
  {
    std::lock_guard<std::recursive_mutex> lock(library_mutex());
    auto& registry = library_registry();
    auto found = registry.find(key);
    if (found != registry.end()) library = found->second.lock();
    if (!library) {
      std::shared_ptr<LoadedLibrary> fresh = new_library();
      try {
        fresh->library.load(boost::dll::fs::path(path),
                            boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
      } catch (const std::exception& e) {
        throw PluginError(where + ": cannot load shared object: " + escaped(dl_message(e.what())));
      }
      if (!fresh->library.has(MRA_PLUGIN_ENTRY_SYMBOL))
        throw PluginError(where + ": " + no_entry_problem());
      const mra_plugin_entry* entry =
          &fresh->library.get<const mra_plugin_entry>(MRA_PLUGIN_ENTRY_SYMBOL);
      // dlopen matches loaded objects by name too: a file replaced on disk under a loaded name
      // gives the image already loaded, which must not be initialised twice.
      for (auto& [other_key, weak] : registry)
        if (auto other = weak.lock(); other && other->entry == entry) library = other;
      if (!library) {
        const std::string problem = entry_problem(fields_of(*entry));
        if (!problem.empty()) throw PluginError(where + ": " + problem);
        fresh->entry = entry;
        if (entry->init) {
          MessageBuffer message;
          const mra_status status = entry->init(path.c_str(), message.view());
          // A failed init: nothing else of the library is called, not deinit.
          if (status != MRA_OK)
            throw PluginError(where + ": " + init_problem(uint32_t(status), message.text()));
        }
        fresh->initialised = true;
        // Every factory and descriptor, read and checked as the probe reads them: a library
        // that cannot describe itself is refused at load, not at its first use (dropping it
        // here still deinitialises it).
        std::string data;
        ReportSink sink(&data);
        describe_library(*entry, sink);
        sink.field(kTagEnd, nullptr, 0);
        Report report;
        report.entry = fields_of(*entry);
        auto described = std::make_shared<PluginInfo>();
        described->path = path;
        if (!parse_report(data, 0, report) || !report.complete)
          throw PluginError(where + ": its descriptors cannot be read (a text over " +
                            std::to_string(kMaxProbeText) + " bytes?)");
        info_of(report, *described);
        if (!described->ok()) throw PluginError(where + ": " + described->problem);
        fresh->info = std::move(described);
        library = std::move(fresh);
      }
      registry[key] = library;
    }
  }
  Plugin plugin;
  plugin.entry_ = library->entry;
  plugin.info_ = library->info;
  plugin.library_ = std::move(library);
  plugin.path_ = path;
  plugin.hash_ = fnv1a_file(path);
  return plugin;
}

const void* Plugin::factory_of(PluginKind kind) const {
  const std::string who = quoted_path(path_) + ": plugin '" + id() + "'";
  if (this->kind() != kind)
    throw PluginError(who + " is a " + kind_name() + " plugin, not a " + loader::kind_name(kind) +
                      " plugin");
  // Checked at load; a library that answers differently now is refused all the same.
  const void* f = entry_->get_factory(factory_id(kind));
  if (!f) throw PluginError(who + ": get_factory no longer offers " + factory_id(kind));
  return f;
}

const mra_domain_factory& Plugin::domain_factory() const {
  return *static_cast<const mra_domain_factory*>(factory_of(PluginKind::kDomain));
}
const mra_scheduler_factory& Plugin::scheduler_factory() const {
  return *static_cast<const mra_scheduler_factory*>(factory_of(PluginKind::kScheduler));
}
const mra_planner_factory& Plugin::planner_factory() const {
  return *static_cast<const mra_planner_factory*>(factory_of(PluginKind::kPlanner));
}

// ---- AbiDomain ------------------------------------------------------------------------------

namespace {

// Bounds on what get_info may claim: the host allocates max_successors * (state_words + heuristics)
// values per search, so an absurd claim must not become an allocation.
constexpr uint32_t kMaxStateWords = 4096;
constexpr uint32_t kMaxSuccessors = 1u << 20;
constexpr uint64_t kMaxBatchWords = 1ull << 26;

#define MRA_DOMAIN_SLOT(name)                                                                \
  {                                                                                          \
#name, offsetof(mra_domain, name), [](const mra_domain& d) { return d.name != nullptr; } \
  }

// Throws naming `plugin` when a freshly created instance's vtable cannot be used: struct_size
// short of the ABI 3.0 vtable, or a required slot NULL. The vtable is checked before any call
// through it; without a usable destroy a refused instance can only be leaked.
template <class Vtable, class Slot, size_t N>
void refuse_unusable_vtable(Vtable* created, size_t vtable_size, const Slot (&slots)[N],
                            const std::string& plugin) {
  std::string problem;
  if (created->struct_size < vtable_size) {
    problem = "vtable struct_size " + std::to_string(created->struct_size) +
              " is smaller than the ABI 3.0 vtable (" + std::to_string(vtable_size) + " bytes)";
  } else {
    for (const Slot& slot : slots)
      if (!slot.present(*created)) {
        problem = std::string("vtable has no ") + slot.name + " (NULL)";
        break;
      }
  }
  if (problem.empty()) return;
  if (created->struct_size >= vtable_size && created->destroy) created->destroy(created);
  throw PluginError(plugin + ": " + problem);
}

struct DomainSlot {
  const char* name;
  size_t offset;
  bool (*present)(const mra_domain&);
};
const DomainSlot kDomainSlots[] = {
    MRA_DOMAIN_SLOT(get_info),      MRA_DOMAIN_SLOT(load_problems), MRA_DOMAIN_SLOT(problem_get),
    MRA_DOMAIN_SLOT(set_problem),   MRA_DOMAIN_SLOT(expand),        MRA_DOMAIN_SLOT(evaluate),
    MRA_DOMAIN_SLOT(state_to_text), MRA_DOMAIN_SLOT(last_error),    MRA_DOMAIN_SLOT(destroy),
};
#undef MRA_DOMAIN_SLOT

constexpr size_t kDomainVtableSize = offsetof(mra_domain, destroy) + sizeof(void*);

std::vector<std::string> names_of(const char* const* names, uint32_t count, const char* what,
                                  std::string& problem) {
  std::vector<std::string> out;
  if (!names) {
    problem = std::string(what) + " is NULL";
    return out;
  }
  std::set<std::string> seen;
  for (uint32_t i = 0; i < count; ++i) {
    if (!names[i] || !*names[i]) {
      problem = std::string(what) + "[" + std::to_string(i) + "] is NULL or empty";
      return out;
    }
    out.push_back(plugin_text(names[i], 64));
    if (!seen.insert(out.back()).second) {
      problem = std::string(what) + " has '" + out.back() + "' twice";
      return out;
    }
  }
  return out;
}

}  // namespace

AbiDomain::AbiDomain(const Plugin& plugin, const ConfigTree& config, const HostServices& host)
    : plugin_(plugin) {
  const mra_domain_factory& factory = plugin.domain_factory();
  const mra_config view = config.view();
  MessageBuffer message;
  mra_error error{sizeof(mra_error), message.view(), nullptr};
  mra_domain* created = nullptr;
  const mra_status status = factory.create(&factory, host.instance(plugin.id()),
                                           plugin.id().c_str(), &view, &created, &error);
  if (status != MRA_OK) {
    // A plugin that returned an instance with a failure keeps it: the contract says *out is NULL,
    // and nothing says destroy is safe on it.
    const std::string text = message.text();
    throw PluginError(name() + ": create: " + (text.empty() ? status_text(status) : text),
                      checked_node(error.node, config.root()));
  }
  if (!created) throw PluginError(name() + ": create returned MRA_OK but no instance");

  // The vtable is checked before any call through it; without a usable destroy the instance
  // can only be leaked.
  refuse_unusable_vtable(created, kDomainVtableSize, kDomainSlots, name());
  domain_ = created;

  // A throwing constructor runs no destructor: release the instance before reporting.
  try {
    info_.struct_size = sizeof(info_);
    mra_domain_info info{};
    info.struct_size = sizeof(info);
    const mra_status s = domain_->get_info(domain_, &info);
    if (s != MRA_OK) fail("get_info", s);
    info.struct_size = sizeof(info);
    auto refuse = [&](const std::string& what) {
      throw PluginError(name() + ": get_info: " + what);
    };
    if (info.state_words < 1 || info.state_words > kMaxStateWords)
      refuse("state_words " + std::to_string(info.state_words) + " is not in 1.." +
             std::to_string(kMaxStateWords));
    if (info.resolution_count < 1 || info.resolution_count > MRA_MAX_RESOLUTIONS)
      refuse("resolution_count " + std::to_string(info.resolution_count) + " is not in 1.." +
             std::to_string(MRA_MAX_RESOLUTIONS));
    if (info.heuristic_count < 1 || info.heuristic_count > MRA_MAX_HEURISTICS)
      refuse("heuristic_count " + std::to_string(info.heuristic_count) + " is not in 1.." +
             std::to_string(MRA_MAX_HEURISTICS));
    if (info.max_successors < 1 || info.max_successors > kMaxSuccessors ||
        uint64_t(info.max_successors) * (info.state_words + info.heuristic_count) > kMaxBatchWords)
      refuse("max_successors " + std::to_string(info.max_successors) + " is not in 1.." +
             std::to_string(kMaxSuccessors) + " (or the batch would be too large)");
    std::string names_problem;
    resolution_names_ =
        names_of(info.resolution_names, info.resolution_count, "resolution_names", names_problem);
    if (names_problem.empty())
      heuristic_names_ =
          names_of(info.heuristic_names, info.heuristic_count, "heuristic_names", names_problem);
    if (!names_problem.empty()) refuse(names_problem);
    info_ = info;
    space_mask_limit_ =
        info_.resolution_count >= 32 ? 0xffffffffu : (1u << info_.resolution_count) - 1u;
    if (domain_->get_extension) {
      auto* ext = static_cast<const mra_dense_index_extension*>(
          domain_->get_extension(domain_, MRA_EXTENSION_DENSE_INDEX));
      if (ext && ext->struct_size >= offsetof(mra_dense_index_extension, get_box) + sizeof(void*) &&
          ext->get_box)
        dense_index_ = ext;
      auto* lazy = static_cast<const mra_lazy_edges_extension*>(
          domain_->get_extension(domain_, MRA_EXTENSION_LAZY_EDGES_DRAFT));
      if (lazy &&
          lazy->struct_size >= offsetof(mra_lazy_edges_extension, edge_valid) + sizeof(void*) &&
          lazy->is_lazy && lazy->edge_valid)
        lazy_edges_ = lazy;
    }
  } catch (...) {
    domain_->destroy(domain_);
    domain_ = nullptr;
    throw;
  }
}

AbiDomain::~AbiDomain() {
  if (domain_) domain_->destroy(domain_);
}

std::string AbiDomain::name() const {
  return "domain '" + plugin_.id() + "' (" + quoted_path(plugin_.path()) + ")";
}

std::string AbiDomain::last_error_text(const mra_config_node* tree,
                                       const mra_config_node** node) const {
  MessageBuffer message;
  mra_error error{sizeof(mra_error), message.view(), nullptr};
  domain_->last_error(domain_, &error);
  if (node) *node = checked_node(error.node, tree);
  return message.text();
}

void AbiDomain::fail(const std::string& call, mra_status status,
                     const mra_config_node* tree) const {
  const mra_config_node* node = nullptr;
  const std::string text = last_error_text(tree, &node);
  const std::string message = name() + ": " + call + ": " + failure_text(text, status);
  if (status == MRA_ERROR_OUT_OF_MEMORY) throw PluginOutOfMemory(message);
  throw PluginError(message, node);
}

void AbiDomain::fail(const char* call, mra_status status) const {
  fail(std::string(call), status, nullptr);
}

std::string AbiDomain::words_text(const int32_t* state) const {
  std::string text = "[";
  for (uint32_t i = 0; i < info_.state_words && i < 16; ++i)
    text += (i ? ", " : "") + std::to_string(state[i]);
  return text + (info_.state_words > 16 ? ", ...]" : "]");
}

void AbiDomain::bad_value(const char* call, const int32_t* state, const std::string& what) const {
  throw PluginError(name() + ": " + call + "(" + state_to_text(state) + "): " + what);
}

void AbiDomain::bad_expand(const int32_t* state, uint32_t resolution,
                           const std::string& what) const {
  throw PluginError(name() + ": expand(" + state_to_text(state) + ", resolution " +
                    std::to_string(resolution) + "): " + what);
}

void AbiDomain::expand(const int32_t* state, uint32_t resolution, mra_successor_batch& out) const {
  if (out.heuristic_count != info_.heuristic_count)
    throw PluginError(name() + ": host error: the successor batch holds " +
                      std::to_string(out.heuristic_count) + " heuristics per successor, the " +
                      "domain offers " + std::to_string(info_.heuristic_count));
  const mra_successor_batch before = out;
  const mra_status status = domain_->expand(domain_, state, resolution, &out);
  if (status != MRA_OK)
    fail("expand(" + state_to_text(state) + ", resolution " + std::to_string(resolution) + ")",
         status, nullptr);
  if (out.capacity != before.capacity || out.states != before.states || out.costs != before.costs ||
      out.heuristics != before.heuristics || out.space_masks != before.space_masks ||
      out.flags != before.flags || out.heuristic_count != before.heuristic_count ||
      out.struct_size != before.struct_size) {
    out = before;
    bad_expand(state, resolution, "the domain changed the batch's capacity or arrays");
  }
  if (out.count > out.capacity) {
    const uint32_t count = out.count;
    out.count = before.count;
    bad_expand(state, resolution,
               "count " + std::to_string(count) + " is past the batch capacity " +
                   std::to_string(out.capacity));
  }
  if (out.count < before.count) {
    out.count = before.count;
    bad_expand(state, resolution, "the domain lowered the batch's count");
  }
  const uint32_t hc = info_.heuristic_count;
  // The common case, every value good, in one branch-free pass; only a bad batch is walked
  // again to say which value is bad.
  bool good = true;
  uint32_t masks = 0;
  for (uint32_t i = before.count; i < out.count; ++i) {
    good &= (out.costs[i] > 0.0) & (out.costs[i] < HUGE_VAL);
    masks |= out.space_masks[i];
  }
  for (size_t k = size_t(before.count) * hc; k < size_t(out.count) * hc; ++k)
    good &= (out.heuristics[k] >= 0.0) & (out.heuristics[k] < HUGE_VAL);
  if (good && (masks & ~space_mask_limit_) == 0) return;
  for (uint32_t i = before.count; i < out.count; ++i) {
    const double cost = out.costs[i];
    if (!(cost > 0.0 && cost < HUGE_VAL))
      bad_expand(state, resolution,
                 "successor " + std::to_string(i) + " has cost " + format_double(cost) +
                     " (costs must be finite and > 0)");
    const double* h = out.heuristics + size_t(i) * hc;
    for (uint32_t k = 0; k < hc; ++k)
      if (!(h[k] >= 0.0 && h[k] < HUGE_VAL))
        bad_expand(state, resolution,
                   "successor " + std::to_string(i) + " has heuristic " + std::to_string(k) +
                       " = " + format_double(h[k]) + " (heuristics must be finite and >= 0)");
    if (out.space_masks[i] & ~space_mask_limit_)
      bad_expand(state, resolution,
                 "successor " + std::to_string(i) + " has space mask " +
                     std::to_string(out.space_masks[i]) + " with bits past resolution_count " +
                     std::to_string(info_.resolution_count));
  }
}

void AbiDomain::evaluate(const int32_t* state, double* h, uint32_t* space_mask,
                         uint32_t* flags) const {
  const mra_status status = domain_->evaluate(domain_, state, 1, h, space_mask, flags);
  if (status != MRA_OK) fail("evaluate(" + state_to_text(state) + ")", status, nullptr);
  for (uint32_t k = 0; k < info_.heuristic_count; ++k)
    if (!(h[k] >= 0.0 && h[k] < HUGE_VAL))
      bad_value("evaluate", state,
                "heuristic " + std::to_string(k) + " = " + format_double(h[k]) +
                    " (heuristics must be finite and >= 0)");
  if (*space_mask & ~space_mask_limit_)
    bad_value("evaluate", state,
              "space mask " + std::to_string(*space_mask) + " has bits past resolution_count " +
                  std::to_string(info_.resolution_count));
}

bool AbiDomain::dense_box(int32_t* lower, uint32_t* extent) const {
  if (!dense_index_) return false;
  const mra_status status = dense_index_->get_box(domain_, lower, extent);
  if (status == MRA_ERROR_UNSUPPORTED) return false;
  if (status != MRA_OK) fail("get_box", status);
  return true;
}

std::vector<std::string> AbiDomain::resolution_names() const { return resolution_names_; }
std::vector<std::string> AbiDomain::heuristic_names() const { return heuristic_names_; }

uint32_t AbiDomain::load_problems(const ConfigTree& problems) {
  const mra_config view = problems.view();
  uint32_t count = 0;
  const mra_status status = domain_->load_problems(domain_, &view, &count);
  if (status != MRA_OK) fail("load_problems", status, problems.root());
  problem_count_ = count;
  return count;
}

AbiDomain::Problem AbiDomain::problem(uint32_t index) const {
  const std::string call = "problem_get(" + std::to_string(index) + ")";
  if (index >= problem_count_)
    throw PluginError(name() + ": " + call + ": host error: only " +
                      std::to_string(problem_count_) + " problems are loaded");
  Problem p;
  p.start.assign(info_.state_words, 0);
  MessageBuffer goal(256);
  mra_problem c{sizeof(mra_problem), p.start.data(), -1.0, goal.view()};
  const mra_status status = domain_->problem_get(domain_, index, &c);
  if (status != MRA_OK) fail(call, status, nullptr);
  if (std::isnan(c.reference_cost) || std::isinf(c.reference_cost))
    throw PluginError(name() + ": " + call + ": reference_cost is " +
                      format_double(c.reference_cost) + " (finite, or negative when unknown)");
  p.reference_cost = c.reference_cost < 0.0 ? -1.0 : c.reference_cost;
  p.goal_text = goal.text();
  return p;
}

void AbiDomain::set_problem(uint32_t index) {
  const std::string call = "set_problem(" + std::to_string(index) + ")";
  if (index >= problem_count_)
    throw PluginError(name() + ": " + call + ": host error: only " +
                      std::to_string(problem_count_) + " problems are loaded");
  const mra_status status = domain_->set_problem(domain_, index);
  if (status != MRA_OK) fail(call, status, nullptr);
}

std::string AbiDomain::state_to_text(const int32_t* state) const {
  MessageBuffer text(256);
  if (domain_->state_to_text(domain_, state, text.view()) != MRA_OK) return words_text(state);
  std::string s = text.text();
  return s.empty() ? words_text(state) : s;
}

const mra_render_png_extension* AbiDomain::render_extension() const {
  if (!domain_->get_extension) return nullptr;
  auto* ext = static_cast<const mra_render_png_extension*>(
      domain_->get_extension(domain_, MRA_EXTENSION_RENDER_PNG));
  return ext && ext->struct_size >= offsetof(mra_render_png_extension, render) + sizeof(void*) &&
                 ext->render
             ? ext
             : nullptr;
}

void AbiDomain::render_png(const mra_render_request& request) const {
  const mra_render_png_extension* ext = render_extension();
  if (!ext)
    throw PluginError(name() + " cannot render pictures (no " + MRA_EXTENSION_RENDER_PNG + ")");
  const mra_status status = ext->render(domain_, &request);
  if (status != MRA_OK) fail("render", status);
}

namespace {
const mra_trajectory_file_extension* trajectory_file_extension(const mra_domain* domain) {
  if (!domain->get_extension) return nullptr;
  auto* ext = static_cast<const mra_trajectory_file_extension*>(
      domain->get_extension(domain, MRA_EXTENSION_TRAJECTORY_FILE_DRAFT));
  return ext &&
                 ext->struct_size >=
                     offsetof(mra_trajectory_file_extension, write) + sizeof(void*) &&
                 ext->write
             ? ext
             : nullptr;
}
}  // namespace

bool AbiDomain::lazy_edges() const {
  if (!lazy_edges_) return false;
  uint32_t lazy = 0;
  const mra_status status = lazy_edges_->is_lazy(domain_, &lazy);
  if (status != MRA_OK) fail("lazy_edges is_lazy", status);
  return lazy != 0;
}

bool AbiDomain::edge_valid(const int32_t* from, const int32_t* to) const {
  if (!lazy_edges_) throw PluginError(name() + " does not offer " + MRA_EXTENSION_LAZY_EDGES_DRAFT);
  uint32_t valid = 0;
  const mra_status status = lazy_edges_->edge_valid(domain_, from, to, &valid);
  if (status != MRA_OK) fail("lazy_edges edge_valid", status);
  return valid != 0;
}

bool AbiDomain::can_write_trajectory_file() const {
  return trajectory_file_extension(domain_) != nullptr;
}

void AbiDomain::write_trajectory_file(const mra_trajectory_request& request) const {
  const mra_trajectory_file_extension* ext = trajectory_file_extension(domain_);
  if (!ext)
    throw PluginError(name() + " cannot write trajectory files (no " +
                      MRA_EXTENSION_TRAJECTORY_FILE_DRAFT + ")");
  const mra_status status = ext->write(domain_, &request);
  if (status != MRA_OK) fail("trajectory_file write", status);
}

const mra_post_process_extension* AbiDomain::post_process_extension() const {
  if (!domain_->get_extension) return nullptr;
  auto* ext = static_cast<const mra_post_process_extension*>(
      domain_->get_extension(domain_, MRA_EXTENSION_POST_PROCESS));
  return ext && ext->struct_size >= offsetof(mra_post_process_extension, process) + sizeof(void*) &&
                 ext->process
             ? ext
             : nullptr;
}

bool AbiDomain::can_post_process() const { return post_process_extension() != nullptr; }

bool AbiDomain::can_process_points() const {
  // process_points was appended: an older plugin's shorter struct ends before it.
  const mra_post_process_extension* ext = post_process_extension();
  return ext &&
         ext->struct_size >= offsetof(mra_post_process_extension, process_points) + sizeof(void*) &&
         ext->process_points;
}

void AbiDomain::check_processed(const char* call, uint32_t returned, uint32_t given,
                                double cost) const {
  if (returned == 0 || returned > given)
    throw PluginError(name() + ": " + call + ": returned " + std::to_string(returned) +
                      " states for a path of " + std::to_string(given));
  if (!std::isfinite(cost) || cost < 0)
    throw PluginError(name() + ": " + call + ": returned a cost that is not finite and >= 0");
}

AbiDomain::Processed AbiDomain::post_process(const std::vector<int32_t>& path, uint32_t path_count,
                                             uint64_t seed) const {
  const mra_post_process_extension* ext = post_process_extension();
  if (!ext)
    throw PluginError(name() + " cannot post-process paths (no " + MRA_EXTENSION_POST_PROCESS +
                      ")");
  const size_t words = info_.state_words;
  if (path_count == 0 || path.size() != size_t(path_count) * words)
    throw PluginError(name() + ": post_process: the path has " + std::to_string(path.size()) +
                      " words, not " + std::to_string(path_count) + " states");
  Processed out;
  out.states.assign(size_t(path_count) * info_.state_words, 0);
  mra_post_process_request request{
      sizeof(mra_post_process_request), path.data(), path_count, seed, out.states.data(), 0, -1.0};
  const mra_status status = ext->process(domain_, &request);
  if (status != MRA_OK) fail("post_process", status);
  check_processed("post_process", request.processed_count, path_count, request.processed_cost);
  out.count = request.processed_count;
  out.cost = request.processed_cost;
  out.states.resize(size_t(out.count) * words);
  // The processed path must still solve the problem: the same start, a goal at its end.
  if (!std::equal(path.begin(), path.begin() + long(words), out.states.begin()))
    throw PluginError(name() + ": post_process: the processed path does not begin at the start");
  std::vector<double> h(std::max<uint32_t>(1, heuristic_count()));
  uint32_t mask = 0, flags = 0;
  evaluate(out.states.data() + (out.count - 1) * words, h.data(), &mask, &flags);
  if (!(flags & MRA_STATE_FLAG_GOAL))
    throw PluginError(name() + ": post_process: the processed path does not end at a goal");
  return out;
}

AbiDomain::ProcessedPoints AbiDomain::process_points(const std::vector<double>& points,
                                                     uint32_t dimension, uint64_t seed) const {
  if (!can_process_points())
    throw PluginError(name() + " cannot post-process continuous paths (no process_points in " +
                      MRA_EXTENSION_POST_PROCESS + ")");
  if (dimension == 0 || points.empty() || points.size() % dimension != 0)
    throw PluginError(name() + ": process_points: the path has " + std::to_string(points.size()) +
                      " values, not a whole number of " + std::to_string(dimension) +
                      "-dimensional points");
  const uint32_t count = uint32_t(points.size() / dimension);
  ProcessedPoints out;
  out.points.assign(points.size(), 0.0);
  mra_post_process_points_request request{
      sizeof(request), points.data(), count, dimension, seed, out.points.data(), 0, -1.0};
  const mra_status status = post_process_extension()->process_points(domain_, &request);
  if (status != MRA_OK) fail("process_points", status);
  check_processed("process_points", request.processed_count, count, request.processed_cost);
  out.count = request.processed_count;
  out.cost = request.processed_cost;
  out.points.resize(size_t(out.count) * dimension);
  return out;
}

std::vector<std::pair<std::string, double>> AbiDomain::trial_stats() const {
  if (!domain_->get_extension) return {};
  auto* ext = static_cast<const mra_trial_stats_extension*>(
      domain_->get_extension(domain_, MRA_EXTENSION_TRIAL_STATS));
  if (!ext) return {};
  if (ext->struct_size < offsetof(mra_trial_stats_extension, read) + sizeof(void*) || !ext->read ||
      !ext->stat_names || ext->stat_count == 0 || ext->stat_count > 64)
    throw PluginError(name() + ": " + MRA_EXTENSION_TRIAL_STATS +
                      " is malformed (struct_size, read, stat_names, or a stat_count outside "
                      "1..64)");
  std::vector<double> values(ext->stat_count, 0.0);
  const mra_status status = ext->read(domain_, values.data());
  if (status != MRA_OK) fail("trial_stats", status);
  std::vector<std::pair<std::string, double>> out;
  for (uint32_t i = 0; i < ext->stat_count; ++i) {
    std::string stat = ext->stat_names[i] ? ext->stat_names[i] : "";
    const bool ok =
        !stat.empty() && stat.size() <= 64 && std::all_of(stat.begin(), stat.end(), [](char c) {
          return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
        });
    if (!ok)
      throw PluginError(name() + ": trial_stats: stat " + std::to_string(i) +
                        " has no valid name (lowercase letters, digits, '_')");
    if (!std::isfinite(values[i]))
      throw PluginError(name() + ": trial_stats: '" + stat + "' is not finite");
    for (const auto& [seen, value] : out)
      if (seen == stat) throw PluginError(name() + ": trial_stats: '" + stat + "' is named twice");
    out.emplace_back(std::move(stat), values[i]);
  }
  return out;
}

// ---- AbiScheduler -------------------------------------------------------------------------

namespace {

#define MRA_SCHEDULER_SLOT(name)                                    \
  {                                                                 \
#name, [](const mra_scheduler& s) { return s.name != nullptr; } \
  }
struct SchedulerSlot {
  const char* name;
  bool (*present)(const mra_scheduler&);
};
const SchedulerSlot kSchedulerSlots[] = {
    MRA_SCHEDULER_SLOT(reset),
    MRA_SCHEDULER_SLOT(choose),
    MRA_SCHEDULER_SLOT(last_error),
    MRA_SCHEDULER_SLOT(destroy),
};
#undef MRA_SCHEDULER_SLOT

constexpr size_t kSchedulerVtableSize = offsetof(mra_scheduler, destroy) + sizeof(void*);

}  // namespace

AbiScheduler::AbiScheduler(const Plugin& plugin, const ConfigTree& config, const HostServices& host,
                           uint64_t seed, const std::string& source)
    : plugin_(plugin) {
  const mra_scheduler_factory& factory = plugin.scheduler_factory();
  const mra_config view = config.view();
  MessageBuffer message;
  mra_error error{sizeof(mra_error), message.view(), nullptr};
  mra_scheduler* created = nullptr;
  const mra_status status =
      factory.create(&factory, host.instance(source.empty() ? plugin.id() : source),
                     plugin.id().c_str(), &view, seed, &created, &error);
  if (status != MRA_OK) {
    const std::string text = message.text();
    throw PluginError(name() + ": create: " + (text.empty() ? status_text(status) : text),
                      checked_node(error.node, config.root()));
  }
  if (!created) throw PluginError(name() + ": create returned MRA_OK but no instance");
  refuse_unusable_vtable(created, kSchedulerVtableSize, kSchedulerSlots, name());
  scheduler_ = created;
}

AbiScheduler::~AbiScheduler() {
  if (scheduler_) scheduler_->destroy(scheduler_);
}

std::string AbiScheduler::name() const {
  return "scheduler '" + plugin_.id() + "' (" + quoted_path(plugin_.path()) + ")";
}

void AbiScheduler::fail(const char* call, mra_status status) const {
  MessageBuffer message;
  mra_error error{sizeof(mra_error), message.view(), nullptr};
  scheduler_->last_error(scheduler_, &error);
  const std::string text = message.text();
  const std::string what = name() + ": " + call + ": " + failure_text(text, status);
  if (status == MRA_ERROR_OUT_OF_MEMORY) throw PluginOutOfMemory(what);
  throw PluginError(what);
}

void AbiScheduler::reset(const mra_search_info& search) {
  const mra_status status = scheduler_->reset(scheduler_, &search);
  if (status != MRA_OK) fail("reset", status);
}

uint32_t AbiScheduler::choose(const mra_queue_stats* stats, uint32_t queue_count) {
  uint32_t chosen = 0;
  const mra_status status = scheduler_->choose(scheduler_, stats, queue_count, &chosen);
  if (status != MRA_OK) fail("choose", status);
  return chosen;
}

void AbiScheduler::feedback(uint32_t queue, const mra_queue_stats* stats, uint32_t queue_count) {
  if (!scheduler_->feedback) return;
  const mra_status status = scheduler_->feedback(scheduler_, queue, stats, queue_count);
  if (status != MRA_OK) fail("feedback", status);
}

// ---- Probing in a child process --------------------------------------------------------------

namespace {

[[noreturn]] void probe_child(const char* path, int report_fd, int error_fd) {
  const int null_fd = ::open("/dev/null", O_RDWR);
  if (null_fd >= 0) {
    ::dup2(null_fd, 0);
    ::dup2(null_fd, 1);
  }
  ::dup2(error_fd, 2);
  // Nothing of the parent's (a results file, a socket) is left for a constructor to write into.
  long max_fd = ::sysconf(_SC_OPEN_MAX);
  if (max_fd < 0 || max_fd > 65536) max_fd = 65536;
  for (int fd = 3; fd < max_fd; ++fd)
    if (fd != report_fd) ::close(fd);
  ReportSink sink(report_fd);
  sink.write(kProbeMagic, sizeof kProbeMagic);
  void* handle = ::dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    sink.text(kTagLoadFailed, why ? why : "dlopen failed");
    sink.field(kTagEnd, nullptr, 0);
    ::_exit(0);
  }
  void* symbol = ::dlsym(handle, MRA_PLUGIN_ENTRY_SYMBOL);
  if (!symbol) {
    sink.field(kTagNoEntry, nullptr, 0);
    sink.field(kTagEnd, nullptr, 0);
    ::_exit(0);
  }
  const auto* raw = static_cast<const unsigned char*>(symbol);
  uint32_t words[4];
  std::memcpy(words, raw, sizeof words);  // struct_size, abi_major, abi_minor, word 3
  sink.u32(kTagStructSize, words[0]);
  sink.u32(kTagMajor, words[1]);
  sink.u32(kTagMinor, words[2]);
  const size_t old_id_offset = words[1] == 1 ? kEntry10IdOffset : kEntry20IdOffset;
  if ((words[1] == 1 || words[1] == 2) && words[0] >= old_id_offset + sizeof(void*)) {
    // An entry of an older major: only its id, to name it in the refusal.
    const char* id;
    std::memcpy(&id, raw + old_id_offset, sizeof id);
    sink.text(kTagOldId, id);
  } else if (words[1] == MRA_ABI_VERSION_MAJOR && words[0] >= kEntrySize30) {
    const auto* entry = static_cast<const mra_plugin_entry*>(symbol);
    sink.u32(kTagMinHostMinor, entry->min_host_minor);
    sink.u32(kTagGetFactory, entry->get_factory ? 1u : 0u);
    // The library is initialised, as the life cycle asks before get_factory, only when this
    // host would load it. The child exits without deinit.
    if (entry_problem(fields_of(*entry)).empty()) {
      mra_status status = MRA_OK;
      if (entry->init) {
        static char message[1024];
        status = entry->init(path, mra_message_buffer{message, sizeof message});
        message[sizeof message - 1] = '\0';
        sink.u32(kTagInitStatus, uint32_t(status));
        if (status != MRA_OK) sink.text(kTagInitMessage, message);
      }
      if (status == MRA_OK) describe_library(*entry, sink);
    }
  }
  sink.field(kTagEnd, nullptr, 0);
  ::_exit(0);
}

// Parent side: parses the child's report into `info`; false when it is garbage.
bool parse_probe(const std::string& data, PluginInfo& info, bool& complete, bool& read_entry) {
  complete = false;
  read_entry = false;
  if (data.size() < sizeof kProbeMagic || std::memcmp(data.data(), kProbeMagic, 8) != 0)
    return false;
  Report r;
  const bool parsed = parse_report(data, sizeof kProbeMagic, r);
  read_entry = r.read_entry;
  if (!parsed) return false;
  complete = r.complete;
  if (!complete) return true;
  if (r.loaded && !r.no_entry && (!r.have_major || !r.have_size)) return false;
  info_of(r, info);
  return true;
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return escaped(line, 200);
}

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
}

bool (*g_probe_stop)() = nullptr;

bool probe_stopped() { return g_probe_stop && g_probe_stop(); }

PluginInfo probe_uncached(const std::string& path, double timeout_seconds) {
  PluginInfo info;
  info.path = path;
  int report[2], errors[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    info.problem = std::string("cannot probe: pipe: ") + std::strerror(errno);
    return info;
  }
  if (::pipe2(errors, O_CLOEXEC) != 0) {
    ::close(report[0]);
    ::close(report[1]);
    info.problem = std::string("cannot probe: pipe: ") + std::strerror(errno);
    return info;
  }
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {report[0], report[1], errors[0], errors[1]}) ::close(fd);
    info.problem = std::string("cannot probe: fork: ") + std::strerror(errno);
    return info;
  }
  if (pid == 0) {
    // A probe whose constructor hangs dies with its prober (a SIGKILL leaves no orphan).
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(0);
    ::close(report[0]);
    ::close(errors[0]);
    probe_child(path.c_str(), report[1], errors[1]);
  }
  ::close(report[1]);
  ::close(errors[1]);

  std::string data, stderr_text;
  bool report_open = true, errors_open = true, timed_out = false, child_done = false,
       stopped = false;
  int wait_status = 0;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(timeout_seconds));
  char chunk[4096];
  while (report_open || errors_open) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      timed_out = true;
      break;
    }
    if (probe_stopped()) {
      stopped = true;
      break;
    }
    const int wait_ms = int(std::min<long long>(
        100, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count() + 1));
    pollfd fds[2] = {{report[0], POLLIN, 0}, {errors[0], POLLIN, 0}};
    const int ready = ::poll(fds, 2, wait_ms);
    if (ready < 0 && errno != EINTR) break;
    for (int k = 0; k < 2; ++k) {
      bool& open = k == 0 ? report_open : errors_open;
      if (!open || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[k].fd, chunk, sizeof chunk);
      if (n <= 0) {
        if (n < 0 && errno == EINTR) continue;
        open = false;
        continue;
      }
      std::string& sink = k == 0 ? data : stderr_text;
      if (sink.size() < kMaxProbeBytes) sink.append(chunk, size_t(n));
    }
    // A grandchild may hold the pipes open after the child is gone.
    if (!child_done && ::waitpid(pid, &wait_status, WNOHANG) == pid) child_done = true;
    if (child_done && ready == 0) break;
  }
  if (!child_done) {
    if (timed_out || stopped) ::kill(pid, SIGKILL);
    while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
    }
  }
  ::close(report[0]);
  ::close(errors[0]);

  const std::string said = first_line(stderr_text);
  const std::string tail = said.empty() ? "" : " (it wrote: " + said + ")";
  // Interrupted, or the child died of a signal sent from outside (Ctrl-C reaches the whole
  // group): that says nothing of the file.
  const bool outside = WIFSIGNALED(wait_status) &&
                       (WTERMSIG(wait_status) == SIGINT || WTERMSIG(wait_status) == SIGTERM ||
                        WTERMSIG(wait_status) == SIGHUP);
  if (stopped || probe_stopped() || (child_done && outside)) {
    info.unsafe = true;
    info.problem = "probe interrupted";
    return info;
  }
  if (timed_out) {
    info.unsafe = true;
    info.problem = "probe timed out after " + format_double(timeout_seconds) +
                   " s while loading it (a constructor that never returns?)";
    return info;
  }
  bool complete = false, read_entry = false;
  const bool parsed = parse_probe(data, info, complete, read_entry);
  if (parsed && complete) return info;
  info.unsafe = true;
  if (WIFSIGNALED(wait_status) && read_entry)
    info.problem = "reading its entry, init or descriptors killed the probe with " +
                   signal_text(WTERMSIG(wait_status)) +
                   " (an init that crashes, or an id, version or description that is not a "
                   "string?)" +
                   tail;
  else if (WIFSIGNALED(wait_status))
    info.problem = "loading it killed the probe with " + signal_text(WTERMSIG(wait_status)) +
                   " (a constructor that crashes or aborts?)" + tail;
  else if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) != 0)
    info.problem = "loading it made the probe exit with status " +
                   std::to_string(WEXITSTATUS(wait_status)) + tail;
  else if (!parsed)
    info.problem = "the probe returned garbage" + tail;
  else
    info.problem =
        "loading it ended the probe before it reported (a constructor that exits?)" + tail;
  return info;
}

// Reads `size` bytes at `offset` of `fd`; false when the file is shorter.
bool read_at(int fd, void* out, size_t size, uint64_t offset) {
  auto* p = static_cast<char*>(out);
  while (size > 0) {
    const ssize_t n = ::pread(fd, p, size, off_t(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, size -= size_t(n), offset += uint64_t(n);
  }
  return true;
}

// Whether `path` is an ELF shared object of this machine whose dynamic symbol table, read from
// the file, defines no entry symbol: a library that is no plugin, known without running its
// constructors (a plugin path may hold thousands of them). False whenever unsure (no section
// headers, another class or byte order, anything malformed): then the file is probed.
bool elf_lacks_entry(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return false;
  const uint64_t file_size = uint64_t(st.st_size);
  Elf64_Ehdr eh{};
  if (!read_at(fd, &eh, sizeof eh, 0) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 ||
      eh.e_ident[EI_CLASS] != ELFCLASS64 ||
      eh.e_ident[EI_DATA] !=
          (__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB) ||
      eh.e_type != ET_DYN || eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shnum == 0 ||
      eh.e_shnum > 65000 || eh.e_shoff > file_size ||
      uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr) > file_size - eh.e_shoff)
    return false;
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  if (!read_at(fd, sections.data(), sections.size() * sizeof(Elf64_Shdr), eh.e_shoff)) return false;
  const std::string wanted = MRA_PLUGIN_ENTRY_SYMBOL;
  bool have_dynsym = false;
  for (const Elf64_Shdr& sh : sections) {
    if (sh.sh_type != SHT_DYNSYM) continue;
    if (have_dynsym || sh.sh_entsize != sizeof(Elf64_Sym) || sh.sh_link >= sections.size() ||
        sh.sh_offset > file_size || sh.sh_size > file_size - sh.sh_offset ||
        sh.sh_size > (64u << 20))
      return false;
    have_dynsym = true;
    const Elf64_Shdr& strtab = sections[sh.sh_link];
    if (strtab.sh_type != SHT_STRTAB || strtab.sh_offset > file_size ||
        strtab.sh_size > file_size - strtab.sh_offset || strtab.sh_size > (64u << 20))
      return false;
    std::vector<Elf64_Sym> symbols(sh.sh_size / sizeof(Elf64_Sym));
    std::string names(strtab.sh_size, '\0');
    if (!read_at(fd, symbols.data(), symbols.size() * sizeof(Elf64_Sym), sh.sh_offset) ||
        !read_at(fd, names.data(), names.size(), strtab.sh_offset))
      return false;
    for (const Elf64_Sym& sym : symbols) {
      if (sym.st_name >= names.size()) return false;
      if (std::strcmp(names.c_str() + sym.st_name, wanted.c_str()) == 0) return false;
    }
  }
  return have_dynsym;
}

struct ProbeKey {
  std::string path;
  dev_t dev;
  ino_t ino;
  off_t size;
  int64_t mtime_ns, ctime_ns;
  bool operator<(const ProbeKey& o) const {
    return std::tie(path, dev, ino, size, mtime_ns, ctime_ns) <
           std::tie(o.path, o.dev, o.ino, o.size, o.mtime_ns, o.ctime_ns);
  }
};

}  // namespace

PluginInfo probe_plugin(const std::string& path_in, double timeout_seconds) {
  const std::string path = absolute_path(path_in);
  PluginInfo info;
  info.path = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    info.problem = std::string("cannot open: ") + std::strerror(errno);
    return info;
  }
  if (!S_ISREG(st.st_mode)) {
    info.problem = "not a regular file";
    return info;
  }
  // The same unchanged file is probed once per process (a run resolves several ids).
  const ProbeKey key{path,
                     st.st_dev,
                     st.st_ino,
                     st.st_size,
                     int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec,
                     int64_t(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec};
  static std::mutex cache_mutex;
  static std::map<ProbeKey, PluginInfo> cache;
  {
    std::lock_guard<std::mutex> lock(cache_mutex);
    auto found = cache.find(key);
    if (found != cache.end()) return found->second;
  }
  if (elf_lacks_entry(path)) {
    info.problem = no_entry_problem();
  } else if (auto remembered = probe_cache::find(path, st, timeout_seconds)) {
    // A file that crashed, exited or hung its probe moments ago (in the run's other process, in
    // the last `mra` command) does it again: not probed once more for its whole timeout.
    info.unsafe = true;
    info.problem = *remembered;
  } else {
    info = probe_uncached(path, timeout_seconds);
    // An interrupted probe says nothing of the file.
    if (info.unsafe && info.problem != "probe interrupted")
      probe_cache::remember(path, st, timeout_seconds, info.problem);
  }
  // A failed fork or pipe is the machine's, not the file's: not remembered.
  if (info.problem.rfind("cannot probe", 0) != 0 && info.problem != "probe interrupted") {
    std::lock_guard<std::mutex> lock(cache_mutex);
    cache[key] = info;
  }
  return info;
}

void set_probe_stop(bool (*stop)()) { g_probe_stop = stop; }

// ---- Discovery ----------------------------------------------------------------------------

std::vector<std::string> plugin_search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("MRA_PLUGIN_PATH")) {
    std::stringstream in(env);
    std::string dir;
    while (std::getline(in, dir, ':'))
      if (!dir.empty()) dirs.push_back(absolute_path(dir));
  }
  boost::dll::fs::error_code ec;
  fs::path exe = boost::dll::program_location(ec);
  if (!ec)
    dirs.push_back(
        (exe.parent_path().parent_path() / "lib" / "mra" / "plugins").lexically_normal().string());
  return dirs;
}

std::vector<PluginInfo> discover_plugins(const std::vector<std::string>& dirs) {
  std::vector<PluginInfo> found;
  std::set<FileKey> seen;
  for (const std::string& dir_in : dirs) {
    const std::string dir = absolute_path(dir_in);
    std::error_code ec;
    if (!fs::exists(dir, ec)) continue;  // a search directory may legitimately be absent
    if (!fs::is_directory(dir, ec)) {
      PluginInfo bad;
      bad.path = dir;
      bad.problem = "plugin search path entry is not a directory";
      found.push_back(bad);
      continue;
    }
    std::vector<std::string> files;
    fs::directory_iterator it(dir, ec), end;
    if (ec) {
      PluginInfo bad;
      bad.path = dir;
      bad.problem = "cannot list the plugin directory: " + ec.message();
      found.push_back(bad);
      continue;
    }
    for (; it != end; it.increment(ec)) {
      if (ec) break;
      if (it->path().extension() == ".so") files.push_back(it->path().string());
    }
    if (ec) {
      PluginInfo bad;
      bad.path = dir;
      bad.problem = "cannot list the plugin directory: " + ec.message();
      found.push_back(bad);
    }
    std::sort(files.begin(), files.end());  // a stable order makes `mra plugins` diffable
    for (const std::string& file : files) {
      struct stat st {};
      if (::stat(file.c_str(), &st) == 0) {
        // One file reachable twice (a directory listed twice, a symlink) is one plugin.
        if (!seen.insert(FileKey{st.st_dev, st.st_ino}).second) continue;
      }
      found.push_back(probe_plugin(file));
    }
  }
  return found;
}

std::pair<std::string, std::string> split_plugin_reference(const std::string& value) {
  const size_t hash = value.rfind('#');
  if (hash == std::string::npos) return {value, ""};
  return {value.substr(0, hash), value.substr(hash + 1)};
}

Plugin find_plugin(const std::string& id_or_path, const std::string& base_dir,
                   const std::vector<std::string>& dirs, PluginKind expected_kind) {
  const char* kind = kind_name(expected_kind);
  const auto [file, chosen_id] = split_plugin_reference(id_or_path);
  const bool is_path = !chosen_id.empty() || file.find('/') != std::string::npos ||
                       (file.size() > 3 && file.compare(file.size() - 3, 3, ".so") == 0);
  if (is_path) {
    if (file.empty())
      throw PluginError("plugin '" + escaped(id_or_path, 200) + "': no file before '#'");
    fs::path p(file);
    if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
    // A file named by path is probed first too: its constructors and init run in a child.
    const PluginInfo probed = probe_plugin(p.string());
    if (probed.unsafe) throw PluginError(quoted_path(probed.path) + ": " + probed.problem);
    return Plugin::load(p.string(), expected_kind, chosen_id);
  }
  const std::string id = escaped(id_or_path, 200);
  std::vector<const PluginInfo*> matches, refused;
  size_t broken = 0;
  std::string first_broken;
  const std::vector<PluginInfo> found = discover_plugins(dirs);
  for (const PluginInfo& info : found) {
    if (info.ok()) {
      if (info.find(expected_kind, id_or_path)) matches.push_back(&info);
    } else if (info.refused_id == id_or_path) {
      refused.push_back(&info);
    } else if (broken++ == 0) {
      first_broken = quoted_path(info.path) + ": " + info.problem;
    }
  }
  if (matches.size() > 1) {
    std::string paths;
    for (const PluginInfo* m : matches) paths += (paths.empty() ? "" : ", ") + quoted_path(m->path);
    throw PluginError(std::string(kind) + " plugin id '" + id +
                      "' is ambiguous: " + std::to_string(matches.size()) + " files offer it (" +
                      paths + "); remove one from the plugin path or name the file by its path");
  }
  if (matches.empty()) {
    if (!refused.empty())
      throw PluginError(quoted_path(refused[0]->path) + ": plugin '" + id +
                        "' cannot be loaded: " + refused[0]->problem);
    std::string other;
    for (const PluginInfo& info : found)
      for (const PluginDescriptor& p : info.plugins)
        if (p.id == id_or_path && other.empty())
          other = "; " + quoted_path(info.path) + " has a " + p.kind_name() + " plugin '" + id +
                  "', not a " + kind + " plugin";
    std::string searched;
    for (const std::string& d : dirs) searched += (searched.empty() ? "" : ":") + quoted_path(d);
    std::string message = std::string("no ") + kind + " plugin with id '" + id + "' (searched " +
                          searched + "; set MRA_PLUGIN_PATH or give a path)" + other;
    if (broken > 0)
      message += "; " + std::to_string(broken) + " file" + (broken > 1 ? "s" : "") +
                 " could not be read, e.g. " + first_broken;
    throw PluginError(message);
  }
  try {
    return Plugin::load(matches[0]->path, expected_kind, id_or_path);
  } catch (const PluginError& e) {
    // The file probed as holding the id, but not once loaded.
    if (std::string(e.what()).find(": holds no ") == std::string::npos) throw;
    throw PluginError(quoted_path(matches[0]->path) + ": the file changed while it was loaded " +
                      "(it no longer holds the " + kind + " plugin '" + id + "')");
  }
}

}  // namespace mra::loader
