// Typed, validated access to an mra_config for plugin authors. Header-only.
#pragma once

#include <mra/abi/common.h>

#include <cerrno>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mra::sdk {

// The one exception type plugin code throws for bad input. The SDK turns it into a status code
// and copies what() into the host's error buffer, so the message must be one self-contained line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// A copy of a flattened configuration (see mra_config in abi/common.h). Copying keeps the
// plugin independent of the host's buffers, whose lifetime ends with the create call.
class Config {
 public:
  Config() = default;
  explicit Config(const mra_config& config) : base_dir_(config.base_dir ? config.base_dir : "") {
    for (uint32_t i = 0; i < config.count; ++i)
      entries_.emplace_back(config.entries[i].key, config.entries[i].value);
  }
  Config(std::vector<std::pair<std::string, std::string>> entries, std::string base_dir)
      : entries_(std::move(entries)), base_dir_(std::move(base_dir)) {}

  bool has(const std::string& key) const { return find(key) != nullptr; }
  const std::string& base_dir() const { return base_dir_; }
  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }

  // Throws Error naming the first key that is not in `known`. Catching typos early is the
  // point: a misspelt optional key would otherwise be silently ignored.
  void reject_unknown_keys(std::initializer_list<const char*> known) const {
    for (const auto& entry : entries_) {
      bool found = false;
      for (const char* k : known) found = found || entry.first == k;
      if (!found) throw Error("unknown key '" + entry.first + "'");
    }
  }

  const std::string& require(const std::string& key) const {
    const std::string* value = find(key);
    if (!value) throw Error("missing required key '" + key + "'");
    return *value;
  }
  std::string get_string(const std::string& key, const std::string& fallback) const {
    const std::string* value = find(key);
    return value ? *value : fallback;
  }

  // A path value, made absolute against the experiment file's directory.
  std::string require_path(const std::string& key) const { return resolve(require(key)); }
  std::string resolve(const std::string& path) const {
    if (path.empty() || path[0] == '/' || base_dir_.empty()) return path;
    return base_dir_ + "/" + path;
  }

  double get_double(const std::string& key, double fallback) const {
    const std::string* value = find(key);
    return value ? parse_double(key, *value) : fallback;
  }
  long long get_int(const std::string& key, long long fallback) const {
    const std::string* value = find(key);
    return value ? parse_int(key, *value) : fallback;
  }
  bool get_bool(const std::string& key, bool fallback) const {
    const std::string* value = find(key);
    if (!value) return fallback;
    if (*value == "true" || *value == "yes" || *value == "1") return true;
    if (*value == "false" || *value == "no" || *value == "0") return false;
    throw Error("key '" + key + "': expected true or false, got '" + *value + "'");
  }
  std::vector<long long> get_int_list(const std::string& key) const {
    std::vector<long long> out;
    const std::string& value = require(key);
    for (const std::string& item : split_list(value)) out.push_back(parse_int(key, item));
    return out;
  }

  static std::vector<std::string> split_list(const std::string& value) {
    std::vector<std::string> items;
    std::string current;
    for (char c : value + ",") {
      if (c == ',') {
        items.push_back(trim(current));
        current.clear();
      } else {
        current += c;
      }
    }
    if (items.size() == 1 && items[0].empty()) items.clear();
    return items;
  }

  static long long parse_int(const std::string& key, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || errno != 0 || *end != '\0')
      throw Error("key '" + key + "': expected an integer, got '" + text + "'");
    return v;
  }
  static double parse_double(const std::string& key, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(text.c_str(), &end);
    if (text.empty() || errno != 0 || *end != '\0')
      throw Error("key '" + key + "': expected a number, got '" + text + "'");
    return v;
  }

 private:
  static std::string trim(const std::string& s) {
    size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  const std::string* find(const std::string& key) const {
    for (const auto& entry : entries_)
      if (entry.first == key) return &entry.second;
    return nullptr;
  }

  std::vector<std::pair<std::string, std::string>> entries_;
  std::string base_dir_;
};

}  // namespace mra::sdk
