#include "grid_common/text.hpp"

#include <mra/sdk/config.hpp>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace mra::grid_common {

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

void strip_line_end(std::string& line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

bool parse_integer(const std::string& text, long long& value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtoll(text.c_str(), &end, 10);
  return errno == 0 && *end == '\0' && !std::isspace(static_cast<unsigned char>(text[0]));
}

bool parse_real(const std::string& text, double& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && *end == '\0' && std::isfinite(value);
}

std::ifstream open_input(const std::string& path, const char* what) {
  std::error_code ignored;
  std::ifstream in(path, std::ios::binary);
  // A directory opens fine as a stream and then reads as an empty file; say what it is.
  if (!in || std::filesystem::is_directory(path, ignored))
    throw mra::sdk::Error(std::string("cannot open ") + what + " file " + in_quotes(path));
  return in;
}

std::string line_prefix(const char* what, const std::string& path) {
  return std::string(what) + " file " + in_quotes(path) + ", line ";
}

}  // namespace mra::grid_common
