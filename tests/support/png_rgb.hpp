// A PNG decoded as 8-bit RGB with libpng's simplified API: what the picture tests look at. The
// test target links libpng.
#pragma once

#include <png.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mra::test {

struct RgbImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> pixels;  // row-major, 3 bytes a pixel

  const uint8_t* at(uint32_t x, uint32_t y) const { return &pixels[(size_t{y} * width + x) * 3]; }
};

// The image, or nothing when the file is not a PNG libpng can decode.
inline std::optional<RgbImage> read_png_rgb(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return std::nullopt;
  image.format = PNG_FORMAT_RGB;
  RgbImage rgb;
  rgb.width = image.width;
  rgb.height = image.height;
  rgb.pixels.assign(PNG_IMAGE_SIZE(image), 0);
  const bool ok = png_image_finish_read(&image, nullptr, rgb.pixels.data(), 0, nullptr) != 0;
  png_image_free(&image);
  if (!ok) return std::nullopt;
  return rgb;
}

}  // namespace mra::test
