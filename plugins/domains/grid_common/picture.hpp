// Pictures of a grid domain's search, seen from above: the finest (x, y) grid scaled down to fit
// `png_max_size`, the expanded states in their queue's colour, the path and the endpoints, written
// as PNG. The domains differ only in how a grid cell is coloured.
#pragma once

#include <mra/abi/ext/render_png.h>
#include <mra/sdk/config.hpp>
#include <mra/sdk/ext/render_png.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace mra::grid_common {

struct Rgb {
  uint8_t r, g, b;
};

// The RGB buffer of a picture is 3 * side^2 bytes; 16384 is already 768 MB.
constexpr long long kMaxPngSide = 16384;

// The `png_max_size` key (the longest side of a picture); throws mra::sdk::Error naming it.
int64_t parse_png_max_size(const mra::sdk::Config& config, int64_t fallback);

class Canvas {
 public:
  Canvas(int64_t width, int64_t height)
      : width_(width), height_(height), pixels_(static_cast<size_t>(width * height * 3), 0) {}

  void set(int64_t x, int64_t y, Rgb c) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    uint8_t* p = &pixels_[static_cast<size_t>((y * width_ + x) * 3)];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  void square(int64_t cx, int64_t cy, int64_t half, Rgb c);
  void disc(int64_t cx, int64_t cy, int64_t radius, Rgb c);
  // Bresenham, stamping a disc per step for thickness.
  void line(int64_t x0, int64_t y0, int64_t x1, int64_t y1, int64_t radius, Rgb c);
  const uint8_t* data() const { return pixels_.data(); }

 private:
  int64_t width_, height_;
  std::vector<uint8_t> pixels_;
};

class Picture {
 public:
  // Checks the request (throws mra::sdk::Error "render_png ...") and sizes the picture of a
  // grid_w x grid_h finest grid to a longest side of at most max_side pixels. The request must
  // outlive the picture.
  Picture(const mra_render_request& request, int64_t grid_w, int64_t grid_h, int64_t max_side);

  // Gives every pixel the colour of the finest cell it shows: colour(x, y) -> Rgb.
  template <class Colour>
  void paint_grid(Colour&& colour);
  // Over the grid: the expanded states, the path and, when both are given, the start and the
  // goal. States are `state_words` coordinates, x and y first.
  void draw_search(uint32_t state_words, const int32_t* start, const int32_t* goal);
  // Throws mra::sdk::Error "cannot write PNG file ...". A picture at least kMinLegendWidth
  // wide gets a strip below the map with a title (picture/title.hpp: the planner, the problem,
  // the expansions, the path's length) and a legend (each queue's colour, start, goal, path); a
  // narrower one has no room for text and is the map alone. The file's metadata holds the
  // title either way.
  void write() const;
  static constexpr int64_t kMinLegendWidth = 240;

 private:
  int64_t pixel_x(int32_t x) const { return int64_t{x} * image_w_ / grid_w_; }
  int64_t pixel_y(int32_t y) const { return int64_t{y} * image_h_ / grid_h_; }

  const mra_render_request& request_;
  std::string path_;
  int64_t grid_w_, grid_h_, image_w_, image_h_;
  Canvas canvas_;
};

template <class Colour>
void Picture::paint_grid(Colour&& colour) {
  for (int64_t py = 0; py < image_h_; ++py) {
    const int32_t y = static_cast<int32_t>(py * grid_h_ / image_h_);
    for (int64_t px = 0; px < image_w_; ++px) {
      const int32_t x = static_cast<int32_t>(px * grid_w_ / image_w_);
      canvas_.set(px, py, colour(x, y));
    }
  }
}

}  // namespace mra::grid_common
