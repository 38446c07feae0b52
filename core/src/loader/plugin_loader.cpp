#include <mra/loader/plugin_loader.hpp>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace mra::loader {

class LoadedLibrary {
 public:
  boost::dll::shared_library library;
};

namespace {

std::string absolute_path(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  return ec ? path : p.lexically_normal().string();
}

mra_message_buffer buffer_of(std::string& storage) {
  storage.assign(1024, '\0');
  return mra_message_buffer{storage.data(), storage.size()};
}
std::string text_of(const std::string& storage) { return std::string(storage.c_str()); }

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
    default: return "unknown status";
  }
}

Plugin Plugin::load(const std::string& path_in) {
  std::string path = absolute_path(path_in);
  if (!fs::exists(path)) throw PluginError(path + ": no such plugin file");
  auto library = std::make_shared<LoadedLibrary>();
  try {
    library->library.load(boost::dll::fs::path(path), boost::dll::load_mode::rtld_now |
                                                          boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw PluginError(path + ": cannot load shared object: " + e.what());
  }
  if (!library->library.has(MRA_PLUGIN_ENTRY_SYMBOL))
    throw PluginError(path + ": not an mra plugin: it does not export the entry symbol '" +
                      std::string(MRA_PLUGIN_ENTRY_SYMBOL) + "'");
  const auto& entry = library->library.get<const mra_plugin_entry>(MRA_PLUGIN_ENTRY_SYMBOL);
  std::ostringstream versions;
  versions << "plugin ABI " << entry.abi_major << "." << entry.abi_minor << ", host ABI "
           << MRA_ABI_VERSION_MAJOR << "." << MRA_ABI_VERSION_MINOR;
  if (entry.abi_major != MRA_ABI_VERSION_MAJOR)
    throw PluginError(path + ": incompatible ABI major version (" + versions.str() + ")");
  if (entry.abi_minor > MRA_ABI_VERSION_MINOR)
    throw PluginError(path + ": plugin needs a newer host (" + versions.str() + ")");
  // Compare against the 1.0 layout, not sizeof: a later 1.x entry may grow, and this host must
  // keep loading plugins built against 1.0.
  constexpr size_t kEntrySize_1_0 = offsetof(mra_plugin_entry, get_factory) + sizeof(void*);
  if (entry.struct_size < kEntrySize_1_0 || !entry.id || !entry.get_factory)
    throw PluginError(path + ": malformed entry (struct_size, id or get_factory missing)");
  if (entry.kind != MRA_PLUGIN_KIND_DOMAIN && entry.kind != MRA_PLUGIN_KIND_SCHEDULER)
    throw PluginError(path + ": unknown plugin kind " + std::to_string(entry.kind));
  Plugin plugin;
  plugin.library_ = std::move(library);
  plugin.entry_ = &entry;
  plugin.path_ = path;
  return plugin;
}

std::string Plugin::kind_name() const {
  return entry_->kind == MRA_PLUGIN_KIND_DOMAIN ? "domain" : "scheduler";
}

const mra_domain_factory& Plugin::domain_factory() const {
  auto* f = static_cast<const mra_domain_factory*>(entry_->get_factory(MRA_DOMAIN_FACTORY_ID));
  if (!f || !f->create)
    throw PluginError(path_ + ": plugin '" + id() + "' is not a domain plugin (no " +
                      MRA_DOMAIN_FACTORY_ID + ")");
  return *f;
}

const mra_scheduler_factory& Plugin::scheduler_factory() const {
  auto* f =
      static_cast<const mra_scheduler_factory*>(entry_->get_factory(MRA_SCHEDULER_FACTORY_ID));
  if (!f || !f->create)
    throw PluginError(path_ + ": plugin '" + id() + "' is not a scheduler plugin (no " +
                      MRA_SCHEDULER_FACTORY_ID + ")");
  return *f;
}

mra_config ConfigEntries::view() const {
  c_entries_.clear();
  for (const auto& e : entries_) c_entries_.push_back(mra_config_entry{e.first.c_str(), e.second.c_str()});
  return mra_config{sizeof(mra_config), uint32_t(c_entries_.size()), c_entries_.data(),
                    base_dir_.c_str()};
}

// ---- AbiDomain ----------------------------------------------------------------------------

AbiDomain::AbiDomain(const Plugin& plugin, const ConfigEntries& config) : plugin_(plugin) {
  const mra_domain_factory& factory = plugin.domain_factory();
  mra_config view = config.view();
  std::string message;
  mra_status status = factory.create(&view, &domain_, buffer_of(message));
  if (status != MRA_OK || !domain_) {
    domain_ = nullptr;
    throw PluginError(text_of(message).empty() ? std::string("create failed: ") + status_name(status)
                                               : text_of(message));
  }
  // A throwing constructor runs no destructor: release the instance before reporting.
  try {
    info_.struct_size = sizeof(info_);
    status = domain_->get_info(domain_, &info_);
    if (status != MRA_OK) fail("get_info", status);
    if (info_.state_words == 0 || info_.resolution_count == 0 ||
        info_.resolution_count > MRA_MAX_RESOLUTIONS || info_.max_successors == 0)
      throw PluginError(plugin_.path() + ": get_info returned an invalid domain description");
  } catch (...) {
    domain_->destroy(domain_);
    domain_ = nullptr;
    throw;
  }
}

AbiDomain::~AbiDomain() {
  if (domain_) domain_->destroy(domain_);
}

void AbiDomain::fail(const char* call, mra_status status, const char* message) const {
  std::string text = std::string(call) + " failed: ";
  text += (message && *message) ? message : status_name(status);
  throw PluginError(text);
}

void AbiDomain::evaluate(const int32_t* state, double* h, uint32_t* space_mask,
                         uint32_t* flags) const {
  mra_status status = domain_->evaluate(domain_, state, 1, h, space_mask, flags);
  if (status != MRA_OK) fail("evaluate", status);
}

std::vector<std::string> AbiDomain::resolution_names() const {
  std::vector<std::string> names;
  for (uint32_t i = 0; i < info_.resolution_count; ++i)
    names.emplace_back(info_.resolution_names && info_.resolution_names[i]
                           ? info_.resolution_names[i]
                           : std::to_string(i));
  return names;
}

uint32_t AbiDomain::load_problems(const ConfigEntries& problems) {
  mra_config view = problems.view();
  std::string message;
  uint32_t count = 0;
  mra_status status = domain_->load_problems(domain_, &view, &count, buffer_of(message));
  if (status != MRA_OK) fail("loading problems", status, text_of(message).c_str());
  return count;
}

AbiDomain::Problem AbiDomain::problem(uint32_t index) const {
  Problem p;
  p.start.assign(info_.state_words, 0);
  p.goal.assign(info_.state_words, 0);
  mra_problem c{sizeof(mra_problem), p.start.data(), p.goal.data(), -1.0};
  mra_status status = domain_->problem_get(domain_, index, &c);
  if (status != MRA_OK) fail("problem_get", status);
  p.reference_cost = c.reference_cost;
  return p;
}

void AbiDomain::set_problem(const int32_t* start, const int32_t* goal) {
  std::string message;
  mra_status status = domain_->set_problem(domain_, start, goal, buffer_of(message));
  if (status != MRA_OK) fail("set_problem", status, text_of(message).c_str());
}

std::string AbiDomain::state_to_text(const int32_t* state) const {
  std::string text;
  if (domain_->state_to_text(domain_, state, buffer_of(text)) != MRA_OK) return "?";
  return text_of(text);
}

const mra_render_png_extension* AbiDomain::render_extension() const {
  if (!domain_->get_extension) return nullptr;
  auto* ext = static_cast<const mra_render_png_extension*>(
      domain_->get_extension(domain_, MRA_EXTENSION_RENDER_PNG));
  return ext && ext->struct_size >= sizeof(mra_render_png_extension) && ext->render ? ext
                                                                                     : nullptr;
}

void AbiDomain::render_png(const mra_render_request& request) const {
  const mra_render_png_extension* ext = render_extension();
  if (!ext) throw PluginError("domain '" + plugin_.id() + "' cannot render pictures");
  std::string message;
  mra_status status = ext->render(domain_, &request, buffer_of(message));
  if (status != MRA_OK) fail("render", status, text_of(message).c_str());
}

// ---- AbiScheduler -------------------------------------------------------------------------

AbiScheduler::AbiScheduler(const Plugin& plugin, const ConfigEntries& config, uint64_t seed)
    : plugin_(plugin) {
  const mra_scheduler_factory& factory = plugin.scheduler_factory();
  mra_config view = config.view();
  std::string message;
  mra_status status = factory.create(&view, seed, &scheduler_, buffer_of(message));
  if (status != MRA_OK || !scheduler_) {
    scheduler_ = nullptr;
    throw PluginError(text_of(message).empty() ? std::string("create failed: ") + status_name(status)
                                               : text_of(message));
  }
}

AbiScheduler::~AbiScheduler() {
  if (scheduler_) scheduler_->destroy(scheduler_);
}

void AbiScheduler::fail(const char* call, mra_status status) const {
  throw PluginError("scheduler '" + plugin_.id() + "' " + call + " failed: " + status_name(status));
}

void AbiScheduler::reset(uint32_t queue_count) {
  mra_status status = scheduler_->reset(scheduler_, queue_count);
  if (status != MRA_OK) fail("reset", status);
}

uint32_t AbiScheduler::choose(const mra_queue_stats* stats, uint32_t queue_count) {
  uint32_t chosen = 0;
  mra_status status = scheduler_->choose(scheduler_, stats, queue_count, &chosen);
  if (status != MRA_OK) fail("choose", status);
  return chosen;
}

void AbiScheduler::feedback(uint32_t queue, const mra_queue_stats* stats, uint32_t queue_count) {
  mra_status status = scheduler_->feedback(scheduler_, queue, stats, queue_count);
  if (status != MRA_OK) fail("feedback", status);
}

// ---- Discovery ----------------------------------------------------------------------------

std::vector<std::string> plugin_search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("MRA_PLUGIN_PATH")) {
    std::stringstream in(env);
    std::string dir;
    while (std::getline(in, dir, ':'))
      if (!dir.empty()) dirs.push_back(absolute_path(dir));
  }
  fs::path exe = boost::dll::program_location();
  dirs.push_back((exe.parent_path().parent_path() / "lib" / "mra" / "plugins").lexically_normal());
  return dirs;
}

std::vector<Plugin> discover_plugins(const std::vector<std::string>& dirs,
                                     std::vector<std::string>* problems) {
  std::vector<Plugin> plugins;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& item : fs::directory_iterator(dir, ec))
      if (item.path().extension() == ".so") files.push_back(item.path());
    std::sort(files.begin(), files.end());  // a stable order makes `mra plugins` diffable
    for (const fs::path& file : files) {
      try {
        plugins.push_back(Plugin::load(file.string()));
      } catch (const PluginError& e) {
        if (problems) problems->push_back(e.what());
      }
    }
  }
  return plugins;
}

Plugin find_plugin(const std::string& id_or_path, const std::string& base_dir,
                   const std::vector<std::string>& dirs, uint32_t expected_kind) {
  const char* kind = expected_kind == MRA_PLUGIN_KIND_DOMAIN ? "domain" : "scheduler";
  bool is_path = id_or_path.find('/') != std::string::npos ||
                 (id_or_path.size() > 3 && id_or_path.substr(id_or_path.size() - 3) == ".so");
  Plugin plugin;
  if (is_path) {
    fs::path p(id_or_path);
    if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
    plugin = Plugin::load(p.string());
  } else {
    bool found = false;
    for (Plugin& candidate : discover_plugins(dirs)) {
      if (candidate.id() == id_or_path) {
        plugin = candidate;
        found = true;
        break;
      }
    }
    if (!found) {
      std::string searched;
      for (const std::string& d : dirs) searched += (searched.empty() ? "" : ":") + d;
      throw PluginError(std::string("no ") + kind + " plugin with id '" + id_or_path +
                        "' (searched " + searched + "; set MRA_PLUGIN_PATH or give a path)");
    }
  }
  if (plugin.entry().kind != expected_kind)
    throw PluginError(plugin.path() + ": plugin '" + plugin.id() + "' is a " + plugin.kind_name() +
                      " plugin, expected a " + kind + " plugin");
  return plugin;
}

}  // namespace mra::loader
