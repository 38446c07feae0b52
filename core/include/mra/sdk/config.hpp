// Typed, validated access to a plugin's configuration tree (mra_config in abi/common.h) for
// plugin authors. Header-only.
//
// A Config is a view of one node of the host's tree, valid only during the call that received
// the tree (create, load_problems): read what you need there and keep copies, not views.
// Every error it throws is an mra::sdk::Error carrying the node at fault, so the host can print
// the file and line of that node, not just of the plugin's section.
#pragma once

#include <mra/abi/common.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace mra::sdk {

// The one exception type plugin code throws for bad input. The SDK turns it into a status code
// and the instance's last_error, so the message must be one self-contained line. `node`, when
// set, is the configuration node the error is about.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, const mra_config_node* node = nullptr,
                 mra_status status = MRA_ERROR_INVALID_ARGUMENT)
      : std::runtime_error(message), node_(node), status_(status) {}
  const mra_config_node* node() const { return node_; }
  mra_status status() const { return status_; }

 private:
  const mra_config_node* node_;
  mra_status status_;
};

// A call that answered MRA_ERROR_OUT_OF_MEMORY, with its message: a std::bad_alloc, so that it
// ends a solve as a memory failure however it is caught, and keeps its words across the ABI.
class OutOfMemory : public std::bad_alloc {
 public:
  explicit OutOfMemory(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

class Config {
 public:
  // An absent node: has() is false for every key and every getter returns its fallback.
  Config() = default;
  explicit Config(const mra_config& config)
      : node_(config.root), base_dir_(config.base_dir ? config.base_dir : "") {}
  Config(const mra_config_node* node, std::string base_dir, std::string path = "")
      : node_(node), base_dir_(std::move(base_dir)), path_(std::move(path)) {}

  // ---- What this node is ---------------------------------------------------------------------
  bool present() const { return node_ != nullptr; }
  bool is_null() const { return !node_ || node_->kind == MRA_CONFIG_NULL; }
  bool is_scalar() const { return node_ && node_->kind == MRA_CONFIG_SCALAR; }
  bool is_sequence() const { return node_ && node_->kind == MRA_CONFIG_SEQUENCE; }
  bool is_mapping() const { return node_ && node_->kind == MRA_CONFIG_MAPPING; }
  const mra_config_node* node() const { return node_; }
  // The node an error about this value belongs to: the node itself, or for an absent key the
  // mapping it is missing from.
  const mra_config_node* nearest_node() const { return node_ ? node_ : parent_; }
  // Where the node sits, for messages: "upscale.size[1]", or "" for the root.
  const std::string& path() const { return path_; }
  const std::string& base_dir() const { return base_dir_; }
  size_t size() const { return node_ ? node_->child_count : 0; }

  // Throws an Error about this node (or, for an absent node, about its parent).
  [[noreturn]] void fail(const std::string& what) const {
    throw Error((path_.empty() ? std::string() : "key '" + path_ + "': ") + what,
                node_ ? node_ : parent_);
  }

  // ---- Children ------------------------------------------------------------------------------
  // The value under `key` of a mapping, or an absent Config. A null node has no keys.
  Config get(const std::string& key) const {
    if (node_ && node_->kind != MRA_CONFIG_MAPPING && node_->kind != MRA_CONFIG_NULL)
      fail("expected a mapping");
    Config child;
    child.base_dir_ = base_dir_;
    child.path_ = path_.empty() ? key : path_ + "." + key;
    child.parent_ = node_ ? node_ : parent_;
    for (size_t i = 0; node_ && i < node_->child_count; ++i)
      if (node_->children[i]->key && key == node_->children[i]->key) {
        child.node_ = node_->children[i];
        break;
      }
    return child;
  }
  bool has(const std::string& key) const { return get(key).present(); }
  Config require(const std::string& key) const {
    Config child = get(key);
    if (!child.present()) throw Error("missing required key '" + child.path_ + "'", child.parent_);
    return child;
  }
  // Item `i` of a sequence, or value `i` of a mapping (in file order).
  Config at(size_t i) const {
    if (!node_ || i >= node_->child_count) fail("has no item " + std::to_string(i));
    const mra_config_node* c = node_->children[i];
    std::string p = node_->kind == MRA_CONFIG_MAPPING && c->key
                        ? (path_.empty() ? c->key : path_ + "." + c->key)
                        : path_ + "[" + std::to_string(i) + "]";
    return Config(c, base_dir_, std::move(p));
  }
  // The key of a mapping's child, "" otherwise.
  std::string key() const { return node_ && node_->key ? node_->key : ""; }
  // The items of a sequence; an absent or null node is an empty list.
  std::vector<Config> items() const {
    if (is_null()) return {};
    if (!is_sequence()) fail("expected a list");
    std::vector<Config> out;
    for (size_t i = 0; i < size(); ++i) out.push_back(at(i));
    return out;
  }

  // Throws an Error at the first key of this mapping that is not in `known`. Catching typos
  // early is the point: a misspelt optional key would otherwise be silently ignored.
  void reject_unknown_keys(std::initializer_list<const char*> known) const {
    if (is_null()) return;
    if (!is_mapping()) fail("expected a mapping");
    for (size_t i = 0; i < size(); ++i) {
      const char* k = node_->children[i]->key ? node_->children[i]->key : "";
      bool found = false;
      for (const char* name : known) found = found || std::strcmp(k, name) == 0;
      if (!found) {
        std::string list;
        for (const char* name : known) list += (list.empty() ? "" : ", ") + std::string(name);
        throw Error("unknown key '" + (path_.empty() ? std::string(k) : path_ + "." + k) + "'" +
                        (list.empty() ? " (this section takes no keys)"
                                      : " (expected one of: " + list + ")"),
                    node_->children[i]);
      }
    }
  }

  // ---- Scalars -------------------------------------------------------------------------------
  std::string as_string() const {
    if (!is_scalar()) fail(std::string("expected a scalar, got ") + kind_name());
    return node_->scalar;
  }
  long long as_int() const {
    std::string text = as_string();
    errno = 0;
    char* end = nullptr;
    long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || errno != 0 || *end != '\0') fail("expected an integer, got '" + text + "'");
    return v;
  }
  // A finite number: "nan" and "inf" are refused, since no setting of ours means them.
  double as_double() const {
    std::string text = as_string();
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(text.c_str(), &end);
    if (text.empty() || errno != 0 || *end != '\0' || !std::isfinite(v))
      fail("expected a finite number, got '" + text + "'");
    return v;
  }
  bool as_bool() const {
    std::string v = as_string();
    if (v == "true" || v == "yes" || v == "1") return true;
    if (v == "false" || v == "no" || v == "0") return false;
    fail("expected true or false, got '" + v + "'");
  }
  // A path, made absolute against the experiment file's directory.
  std::string as_path() const { return resolve(as_string()); }
  std::vector<long long> as_int_list() const {
    std::vector<long long> out;
    for (const Config& item : items()) out.push_back(item.as_int());
    return out;
  }
  std::vector<double> as_double_list() const {
    std::vector<double> out;
    for (const Config& item : items()) out.push_back(item.as_double());
    return out;
  }
  std::vector<std::string> as_string_list() const {
    std::vector<std::string> out;
    for (const Config& item : items()) out.push_back(item.as_string());
    return out;
  }

  // ---- Shortcuts for optional keys: an absent or null value gives the fallback -----------------
  std::string get_string(const std::string& key, const std::string& fallback) const {
    Config c = get(key);
    return c.is_null() ? fallback : c.as_string();
  }
  long long get_int(const std::string& key, long long fallback) const {
    Config c = get(key);
    return c.is_null() ? fallback : c.as_int();
  }
  double get_double(const std::string& key, double fallback) const {
    Config c = get(key);
    return c.is_null() ? fallback : c.as_double();
  }
  bool get_bool(const std::string& key, bool fallback) const {
    Config c = get(key);
    return c.is_null() ? fallback : c.as_bool();
  }
  std::string require_string(const std::string& key) const { return require(key).as_string(); }
  std::string require_path(const std::string& key) const { return require(key).as_path(); }

  std::string resolve(const std::string& path) const {
    if (path.empty() || path[0] == '/' || base_dir_.empty()) return path;
    return base_dir_ + "/" + path;
  }

 private:
  const char* kind_name() const {
    if (!node_) return "nothing";
    switch (node_->kind) {
      case MRA_CONFIG_NULL: return "nothing";
      case MRA_CONFIG_SEQUENCE: return "a list";
      case MRA_CONFIG_MAPPING: return "a mapping";
      default: return "a scalar";
    }
  }

  const mra_config_node* node_ = nullptr;
  const mra_config_node* parent_ = nullptr;  // for errors about an absent key
  std::string base_dir_;
  std::string path_;
};

}  // namespace mra::sdk
