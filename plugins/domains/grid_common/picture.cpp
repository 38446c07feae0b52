#include "grid_common/picture.hpp"

#include "grid_common/text.hpp"
#include "picture/legend.hpp"
#include "picture/png_file.hpp"
#include "picture/title.hpp"

#include <cairo.h>
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mra::grid_common {

namespace {
// cairo, and with it pixman, is not unload-safe: pixman's load-time tables have no destructor,
// so unloading it with a grid plugin drops the only pointers to them (LeakSanitizer: 12,384
// bytes in 6 objects at exit). A plugin that draws with cairo pins it for the life of the
// process, as the arm plugins do; the plugin itself still unloads.
[[maybe_unused]] const bool kCairoPinned =
    dlopen("libcairo.so.2", RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE) != nullptr;
}  // namespace

using mra::sdk::Error;

namespace {

// Light, mutually distinct tints, so that expansions stay behind the saturated blue path and the
// green and red endpoints. Queue 0 (the anchor) gets the most neutral one. One palette for every
// grid domain, so their pictures read alike.
constexpr Rgb kQueueColors[8] = {{250, 200, 90},  {120, 200, 250}, {170, 230, 130},
                                 {235, 150, 235}, {250, 140, 120}, {160, 160, 250},
                                 {120, 225, 210}, {205, 175, 125}};
constexpr Rgb kPath = {20, 60, 230};
constexpr Rgb kStart = {0, 170, 0};
constexpr Rgb kGoal = {220, 0, 0};

mra::picture::Colour colour(Rgb c) { return mra::picture::from_bytes(c.r, c.g, c.b); }

using CairoSurface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Cairo = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

// The picture's size: the grid's, shrunk to a longest side of max_side.
int64_t fit(int64_t side, int64_t longest, int64_t max_side) {
  return longest > max_side ? std::max<int64_t>(1, side * max_side / longest) : side;
}

const mra_render_request& checked(const mra_render_request& request) {
  // A host older than the appended continuous path sends the shorter request.
  if (request.struct_size < mra::sdk::kRenderRequestBaseSize)
    throw Error("render_png: request struct_size " + std::to_string(request.struct_size) +
                " is smaller than " + std::to_string(mra::sdk::kRenderRequestBaseSize));
  if (!request.path || !*request.path) throw Error("render_png: no output path");
  const std::string path = request.path;
  if (request.expanded_count > 0 && (!request.expanded_states || !request.expanded_queue))
    throw Error("render_png " + path_text(path) + ": expanded states or queues are NULL");
  if (request.path_count > 0 && !request.path_states)
    throw Error("render_png " + path_text(path) + ": path states are NULL");
  return request;
}

}  // namespace

int64_t parse_png_max_size(const mra::sdk::Config& config, int64_t fallback) {
  const int64_t size = config.get_int("png_max_size", fallback);
  if (size < 1 || size > kMaxPngSide)
    config.get("png_max_size")
        .fail("expected an integer in [1, " + std::to_string(kMaxPngSide) + "], got " +
              std::to_string(size));
  return size;
}

void Canvas::square(int64_t cx, int64_t cy, int64_t half, Rgb c) {
  for (int64_t y = cy - half; y <= cy + half; ++y)
    for (int64_t x = cx - half; x <= cx + half; ++x) set(x, y, c);
}

void Canvas::disc(int64_t cx, int64_t cy, int64_t radius, Rgb c) {
  for (int64_t y = -radius; y <= radius; ++y)
    for (int64_t x = -radius; x <= radius; ++x)
      if (x * x + y * y <= radius * radius) set(cx + x, cy + y, c);
}

void Canvas::line(int64_t x0, int64_t y0, int64_t x1, int64_t y1, int64_t radius, Rgb c) {
  const int64_t dx = std::llabs(x1 - x0), dy = -std::llabs(y1 - y0);
  const int64_t sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int64_t err = dx + dy;
  for (;;) {
    disc(x0, y0, radius, c);
    if (x0 == x1 && y0 == y1) break;
    const int64_t e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

Picture::Picture(const mra_render_request& request, int64_t grid_w, int64_t grid_h,
                 int64_t max_side)
    : request_(checked(request)),
      path_(request.path),
      grid_w_(grid_w),
      grid_h_(grid_h),
      image_w_(fit(grid_w, std::max(grid_w, grid_h), max_side)),
      image_h_(fit(grid_h, std::max(grid_w, grid_h), max_side)),
      canvas_(image_w_, image_h_) {}

void Picture::draw_search(uint32_t state_words, const int32_t* start, const int32_t* goal) {
  const mra_render_request& request = request_;
  const int64_t image_longest = std::max(image_w_, image_h_);
  for (uint32_t i = 0; i < request.expanded_count; ++i) {
    const int32_t* s = request.expanded_states + size_t{state_words} * i;
    canvas_.set(pixel_x(s[0]), pixel_y(s[1]), kQueueColors[request.expanded_queue[i] % 8]);
  }
  const int64_t path_radius = std::max<int64_t>(1, image_longest / 300);
  for (uint32_t i = 0; i + 1 < request.path_count; ++i) {
    const int32_t* a = request.path_states + size_t{state_words} * i;
    const int32_t* b = a + state_words;
    canvas_.line(pixel_x(a[0]), pixel_y(a[1]), pixel_x(b[0]), pixel_y(b[1]), path_radius, kPath);
  }
  if (request.path_count == 1)
    canvas_.disc(pixel_x(request.path_states[0]), pixel_y(request.path_states[1]), path_radius,
                 kPath);
  // A continuous path: its points are in cell units (a cell's centre at x + 0.5).
  const mra::sdk::RenderPoints points = mra::sdk::render_points(request);
  if (points.dimension >= 2) {
    auto cell = [](double v, int64_t side) {
      return static_cast<int32_t>(std::clamp<double>(std::floor(v), 0.0, double(side - 1)));
    };
    for (uint32_t i = 0; i < points.count; ++i) {
      const double* a = points.points + size_t{points.dimension} * i;
      const double* b = i + 1 < points.count ? a + points.dimension : a;
      canvas_.line(pixel_x(cell(a[0], grid_w_)), pixel_y(cell(a[1], grid_h_)),
                   pixel_x(cell(b[0], grid_w_)), pixel_y(cell(b[1], grid_h_)), path_radius, kPath);
    }
  }
  if (start && goal) {
    const int64_t half = std::max<int64_t>(2, image_longest / 120);
    canvas_.square(pixel_x(start[0]), pixel_y(start[1]), half, kStart);
    canvas_.square(pixel_x(goal[0]), pixel_y(goal[1]), half, kGoal);
  }
}

void Picture::write() const {
  // A picture at least kMinLegendWidth wide gets the strip; a narrower one is the map alone.
  const std::string title = mra::picture::title(request_);
  std::unique_ptr<mra::picture::Strip> strip;
  if (image_w_ >= kMinLegendWidth) {
    std::vector<mra::picture::LegendEntry> entries;
    const uint32_t queues = std::max<uint32_t>(1, std::min<uint32_t>(request_.queue_count, 8));
    for (uint32_t q = 0; q < queues; ++q)
      entries.push_back({colour(kQueueColors[q]), mra::picture::queue_name(q, queues)});
    entries.push_back({colour(kStart), "start"});
    entries.push_back({colour(kGoal), "goal"});
    entries.push_back({colour(kPath), "path", mra::picture::Mark::kLine});
    strip = std::make_unique<mra::picture::Strip>(title, std::move(entries), double(image_w_));
  }
  const int width = int(image_w_);
  const int height = int(image_h_ + (strip ? int64_t(std::ceil(strip->height())) : 0));
  CairoSurface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
                       cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error("cannot draw PNG file " + path_text(path_) + ": " +
                cairo_status_to_string(cairo_surface_status(surface.get())));
  // The map, pixel for pixel, then the strip below it.
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  const uint8_t* rgb = canvas_.data();
  for (int64_t y = 0; y < image_h_; ++y) {
    auto* row = reinterpret_cast<uint32_t*>(data + y * stride);
    for (int64_t x = 0; x < image_w_; ++x) {
      const uint8_t* p = rgb + (y * image_w_ + x) * 3;
      row[x] = (uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | uint32_t{p[2]};
    }
  }
  cairo_surface_mark_dirty(surface.get());
  if (strip) {
    Cairo cr(cairo_create(surface.get()), cairo_destroy);
    strip->draw(cr.get(), double(image_h_));
    cairo_surface_flush(surface.get());
  }
  const std::string failed = mra::picture::write_png(surface.get(), path_, title);
  if (!failed.empty())
    throw Error("cannot write PNG file " + path_text(path_) + ": " + failed, nullptr, MRA_ERROR_IO);
}

}  // namespace mra::grid_common
