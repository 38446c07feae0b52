// Checks that apply to every plugin: its entry, its exported symbols (read from the ELF file
// itself, not through the dynamic loader), and its answers to ids it does not know.
#include "text.hpp"
#include "validate/checks.hpp"

#include <elf.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

namespace mra::host::validate {

const loader::HostServices& host_of(const Context& c) {
  // Built on first use, in the child that runs the check (the parent never needs one). Its
  // trial seed is the one every scheduler of the checks is created with, as in a trial.
  static loader::HostServices host(&std::cerr, MRA_LOG_WARNING, c.memory_budget);
  host.set_trial_seed(kValidationSeed);
  return host;
}

namespace {

const char* kExportHint =
    "declare it with MRA_PLUGIN_EXPORT from <mra/abi/plugin.h> (or build with mra_add_plugin)";

// A bounds-checked view of the file's bytes.
class Bytes {
 public:
  explicit Bytes(std::string data) : data_(std::move(data)) {}
  template <class T>
  bool read(uint64_t offset, T* out) const {
    if (offset > data_.size() || data_.size() - offset < sizeof(T)) return false;
    std::memcpy(out, data_.data() + offset, sizeof(T));
    return true;
  }
  // The NUL-terminated string at `offset` inside [begin, begin + size), or nullopt.
  std::optional<std::string> string_at(uint64_t begin, uint64_t size, uint64_t offset) const {
    if (begin > data_.size() || size > data_.size() - begin || offset >= size) return std::nullopt;
    const char* p = data_.data() + begin + offset;
    const void* nul = std::memchr(p, '\0', size - offset);
    if (!nul) return std::nullopt;
    return std::string(p, static_cast<const char*>(nul));
  }

 private:
  std::string data_;
};

}  // namespace

Verdict check_entry(const Context&, const loader::Plugin* plugin) {
  const mra_plugin_entry& e = plugin->entry();
  const loader::PluginDescriptor& p = plugin->descriptor();
  std::ostringstream d;
  d << "id '" << p.id << "', " << p.kind_name() << " plugin, version "
    << (p.version.empty() ? "(none)" : p.version) << ", " << p.params.size() << " param"
    << (p.params.size() == 1 ? "" : "s");
  if (plugin->plugins().size() > 1) d << " (one of " << plugin->plugins().size() << " in the file)";
  d << ", ABI " << e.abi_major << "." << e.abi_minor << " (needs a host of "
    << MRA_ABI_VERSION_MAJOR << "." << e.min_host_minor << " or later; this host is "
    << MRA_ABI_VERSION_MAJOR << "." << MRA_ABI_VERSION_MINOR << "); init "
    << (e.init ? "ran" : "not offered") << ", deinit " << (e.deinit ? "offered" : "not offered");
  Verdict v = pass(d.str());
  if (p.version.empty() || p.description.empty())
    v = warn(d.str() + "; the descriptor's version or description is empty");
  v.data["kind"] = p.kind_name();
  v.data["id"] = p.id;
  return v;
}

Verdict check_exports(const Context& c, const loader::Plugin*) {
  std::ifstream in(c.plugin_path, std::ios::binary);
  if (!in) return fail("cannot read the file");
  Bytes file{std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())};
  Elf64_Ehdr eh;
  if (!file.read(0, &eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    return fail("not an ELF file");
  if (eh.e_ident[EI_CLASS] != ELFCLASS64) return fail("not a 64-bit ELF file");
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  if (eh.e_ident[EI_DATA] != ELFDATA2LSB) return fail("not a little-endian ELF file");
#else
  if (eh.e_ident[EI_DATA] != ELFDATA2MSB) return fail("not a big-endian ELF file");
#endif
  if (eh.e_shoff == 0 || eh.e_shnum == 0 || eh.e_shentsize < sizeof(Elf64_Shdr))
    return warn("the file has no section headers, so its exports cannot be listed");
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  for (size_t i = 0; i < sections.size(); ++i)
    if (!file.read(eh.e_shoff + i * uint64_t{eh.e_shentsize}, &sections[i]))
      return fail("truncated ELF file (section headers)");

  const Elf64_Shdr* dynsym = nullptr;
  std::set<std::string> version_names;  // ld may define one SHN_ABS symbol per version node
  for (const Elf64_Shdr& s : sections) {
    if (s.sh_type == SHT_DYNSYM && !dynsym) dynsym = &s;
    if (s.sh_type == SHT_GNU_verdef && s.sh_link < sections.size()) {
      const Elf64_Shdr& strings = sections[s.sh_link];
      uint64_t at = s.sh_offset;
      for (uint64_t i = 0; i < s.sh_info; ++i) {
        Elf64_Verdef vd;
        Elf64_Verdaux aux;
        if (!file.read(at, &vd) || !file.read(at + vd.vd_aux, &aux)) break;
        if (auto name = file.string_at(strings.sh_offset, strings.sh_size, aux.vda_name))
          version_names.insert(*name);
        if (vd.vd_next == 0) break;
        at += vd.vd_next;
      }
    }
  }
  if (!dynsym)
    return fail(std::string("no .dynsym section: the file exports nothing, not even mra_entry: ") +
                kExportHint);
  if (dynsym->sh_link >= sections.size() || dynsym->sh_entsize < sizeof(Elf64_Sym))
    return fail("malformed .dynsym section");
  const Elf64_Shdr& strings = sections[dynsym->sh_link];

  bool has_entry = false;
  std::vector<std::string> extra;
  const uint64_t count = dynsym->sh_size / dynsym->sh_entsize;
  for (uint64_t i = 1; i < count; ++i) {  // entry 0 is the reserved null symbol
    Elf64_Sym sym;
    if (!file.read(dynsym->sh_offset + i * dynsym->sh_entsize, &sym))
      return fail("truncated ELF file (.dynsym)");
    unsigned bind = ELF64_ST_BIND(sym.st_info);
    unsigned visibility = ELF64_ST_VISIBILITY(sym.st_other);
    if (bind != STB_GLOBAL && bind != STB_WEAK && bind != STB_GNU_UNIQUE) continue;
    if (sym.st_shndx == SHN_UNDEF) continue;
    if (visibility == STV_HIDDEN || visibility == STV_INTERNAL) continue;
    std::optional<std::string> name =
        file.string_at(strings.sh_offset, strings.sh_size, sym.st_name);
    if (!name) return fail("malformed .dynsym section (symbol name out of range)");
    if (sym.st_shndx == SHN_ABS && version_names.count(*name)) continue;
    // AddressSanitizer adds an ODR indicator for each exported global; it is the build's, not
    // the plugin's.
    if (name->rfind("__odr_asan", 0) == 0) continue;
    if (*name == MRA_PLUGIN_ENTRY_SYMBOL)
      has_entry = true;
    else
      extra.push_back(printable(*name, 200));  // bytes of the file: made printable
  }
  std::sort(extra.begin(), extra.end());
  std::string listed;
  for (size_t i = 0; i < extra.size() && i < 5; ++i) listed += (i ? ", " : "") + extra[i];
  if (extra.size() > 5) listed += ", and " + std::to_string(extra.size() - 5) + " more";
  if (!has_entry && extra.empty())
    return fail(std::string("mra_entry is not exported; nothing is: ") + kExportHint);
  if (!has_entry)
    return fail("mra_entry is not exported; " + std::to_string(extra.size()) +
                " other symbol(s) are: " + listed + ": " + kExportHint);
  if (!extra.empty())
    return fail("exports " + std::to_string(extra.size()) +
                " symbol(s) besides mra_entry: " + listed +
                " (link with mra_add_plugin() or a version script that exports only mra_entry)");
  return pass("only mra_entry is exported");
}

Verdict check_unknown_ids(const Context& c, const loader::Plugin* plugin) {
  const mra_plugin_entry& e = plugin->entry();
  const bool is_domain = plugin->kind() == loader::PluginKind::kDomain;
  const char* kUnknown = "no.such.factory/1";
  {
    Crumb crumb(std::string("get_factory(\"") + kUnknown + "\")");
    if (e.get_factory(kUnknown))
      return fail(std::string("get_factory(\"") + kUnknown + "\") returned non-NULL");
  }
  // A factory id of an older major is unknown too: ids are matched exactly.
  const bool is_planner = plugin->kind() == loader::PluginKind::kPlanner;
  const char* older = is_domain    ? "mra.domain_factory/2"
                      : is_planner ? "mra.planner_factory/2"
                                   : "mra.scheduler_factory/2";
  {
    Crumb crumb(std::string("get_factory(\"") + older + "\")");
    if (e.get_factory(older))
      return fail(std::string("get_factory(\"") + older +
                  "\") returned non-NULL (an ABI 2 factory id: match ids exactly)");
  }
  // The factory's create answers an id it does not list with MRA_ERROR_NOT_FOUND.
  {
    const char* kNoPlugin = "no.such.plugin";
    char text[256] = "";
    mra_error error{sizeof(mra_error), mra_message_buffer{text, sizeof text}, nullptr};
    const loader::ConfigTree empty;
    const mra_config view = empty.view();
    mra_status status;
    Crumb crumb(std::string("create(\"") + kNoPlugin + "\")");
    if (is_domain) {
      const mra_domain_factory& f = plugin->domain_factory();
      mra_domain* out = nullptr;
      status = f.create(&f, host_of(c).raw(), kNoPlugin, &view, &out, &error);
      if (status == MRA_OK && out) out->destroy(out);
    } else if (is_planner) {
      // No domain: an id the factory does not list is refused before the domain is looked at.
      const mra_planner_factory& f = plugin->planner_factory();
      mra_planner* out = nullptr;
      status = f.create(&f, host_of(c).raw(), kNoPlugin, &view, nullptr, &out, &error);
      if (status == MRA_OK && out) out->destroy(out);
    } else {
      const mra_scheduler_factory& f = plugin->scheduler_factory();
      mra_scheduler* out = nullptr;
      status = f.create(&f, host_of(c).raw(), kNoPlugin, &view, kValidationSeed, &out, &error);
      if (status == MRA_OK && out) out->destroy(out);
    }
    if (status != MRA_ERROR_NOT_FOUND)
      return fail(std::string("create(\"") + kNoPlugin + "\"), an id the factory does not list, " +
                  "returned " + loader::status_name(status) + ", not MRA_ERROR_NOT_FOUND");
  }
  std::string detail = std::string("get_factory gives NULL for \"") + kUnknown + "\" and for \"" +
                       older + "\"; create of an unlisted id gives MRA_ERROR_NOT_FOUND";
  if (!is_domain) return pass(detail);
  std::unique_ptr<loader::AbiDomain> d;
  try {
    Crumb crumb("create or get_info");
    d = std::make_unique<loader::AbiDomain>(*plugin, *c.domain_config.tree, host_of(c));
  } catch (const loader::PluginError&) {
    return pass(detail + "; get_extension not checked (create failed, see below)");
  }
  if (!d->raw()->get_extension) return pass(detail + "; get_extension is NULL (no extensions)");
  const char* kUnknownExtension = "no.such.extension/1";
  {
    Crumb crumb(std::string("get_extension(\"") + kUnknownExtension + "\")");
    if (d->raw()->get_extension(d->raw(), kUnknownExtension))
      return fail(std::string("get_extension(\"") + kUnknownExtension + "\") returned non-NULL");
  }
  Crumb crumb("destroy");
  d.reset();
  return pass(detail + "; get_extension gives NULL for \"" + kUnknownExtension + "\"");
}

}  // namespace mra::host::validate
