// The text a PNG file's metadata holds under a keyword (tEXt or uncompressed iTXt), read chunk by
// chunk: what the pictures write their title into.
#pragma once

#include <cstdint>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

namespace mra::test {

inline std::optional<std::string> png_text(const std::string& path, const std::string& keyword) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto be32 = [&](size_t at) {
    auto b = [&](size_t i) { return uint32_t{static_cast<unsigned char>(bytes[at + i])}; };
    return b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);
  };
  if (bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return std::nullopt;
  for (size_t at = 8; at + 12 <= bytes.size();) {
    const size_t length = be32(at);
    if (at + 12 + length > bytes.size()) break;
    const std::string type = bytes.substr(at + 4, 4);
    const std::string data = bytes.substr(at + 8, length);
    at += 12 + length;
    const size_t nul = data.find('\0');
    if (nul == std::string::npos || data.substr(0, nul) != keyword) continue;
    if (type == "tEXt") return data.substr(nul + 1);
    // iTXt: keyword, NUL, compression flag and method, language tag, NUL, translated keyword,
    // NUL, text. Only uncompressed text is read.
    if (type == "iTXt" && nul + 3 <= data.size() && data[nul + 1] == 0) {
      const size_t language_end = data.find('\0', nul + 3);
      if (language_end == std::string::npos) continue;
      const size_t translated_end = data.find('\0', language_end + 1);
      if (translated_end == std::string::npos) continue;
      return data.substr(translated_end + 1);
    }
  }
  return std::nullopt;
}

}  // namespace mra::test
