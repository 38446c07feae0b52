#include "picture/png_file.hpp"

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace mra::picture {
namespace {

// CRC-32 (ISO 3309, reflected polynomial 0xEDB88320) over a chunk's type and data, as PNG asks.
uint32_t crc32(const unsigned char* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void put_u32(std::vector<unsigned char>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>(v >> shift));
}

// An uncompressed iTXt chunk: keyword, NUL, compression flag and method 0, empty language tag and
// translated keyword (each NUL-terminated), then the UTF-8 text.
std::vector<unsigned char> itxt_chunk(const std::string& keyword, const std::string& text) {
  std::vector<unsigned char> body = {'i', 'T', 'X', 't'};
  body.insert(body.end(), keyword.begin(), keyword.end());
  for (int zero = 0; zero < 5; ++zero) body.push_back(0);
  body.insert(body.end(), text.begin(), text.end());
  std::vector<unsigned char> chunk;
  put_u32(chunk, static_cast<uint32_t>(body.size() - 4));
  chunk.insert(chunk.end(), body.begin(), body.end());
  put_u32(chunk, crc32(body.data(), body.size()));
  return chunk;
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::vector<unsigned char>*>(closure);
  out->insert(out->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string write_png(cairo_surface_t* surface, const std::string& path, const std::string& title) {
  std::vector<unsigned char> png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append, &png);
  if (status != CAIRO_STATUS_SUCCESS) return cairo_status_to_string(status);
  // The signature (8 bytes), then IHDR (13 bytes of data, 12 of length, type and CRC): text
  // chunks may follow it anywhere before IEND, and a reader finds the title first.
  constexpr size_t kAfterHeader = 8 + 12 + 13;
  if (png.size() < kAfterHeader || std::memcmp(png.data() + 12, "IHDR", 4) != 0)
    return "cairo wrote no PNG header";
  const std::vector<unsigned char> chunk = itxt_chunk("Title", title);
  png.insert(png.begin() + kAfterHeader, chunk.begin(), chunk.end());
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return std::strerror(errno);
  const bool written = std::fwrite(png.data(), 1, png.size(), file) == png.size();
  const int error = errno;
  if (std::fclose(file) != 0 || !written) return std::strerror(written ? errno : error);
  return "";
}

}  // namespace mra::picture
