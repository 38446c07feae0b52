#include "picture/legend.hpp"

#include <memory>

namespace mra::picture {
namespace {

using CairoSurface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Cairo = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

constexpr double kFontSize = 12, kLineHeight = 18, kPad = 6, kSwatch = 10;

void set_font(cairo_t* cr, cairo_font_weight_t weight) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, weight);
  cairo_set_font_size(cr, kFontSize);
}

void draw_mark(cairo_t* cr, const LegendEntry& e, double x, double base) {
  cairo_set_source_rgb(cr, e.colour.r, e.colour.g, e.colour.b);
  switch (e.mark) {
    case Mark::kLine:
      cairo_set_line_width(cr, 3);
      cairo_move_to(cr, x, base - kSwatch / 2 + 1);
      cairo_line_to(cr, x + kSwatch, base - kSwatch / 2 + 1);
      cairo_stroke(cr);
      break;
    case Mark::kCross:
      cairo_set_line_width(cr, 2.5);
      cairo_move_to(cr, x, base - kSwatch + 1);
      cairo_line_to(cr, x + kSwatch, base + 1);
      cairo_move_to(cr, x + kSwatch, base - kSwatch + 1);
      cairo_line_to(cr, x, base + 1);
      cairo_stroke(cr);
      break;
    case Mark::kSwatch:
      cairo_rectangle(cr, x, base - kSwatch + 1, kSwatch, kSwatch);
      cairo_fill(cr);
      break;
  }
}

}  // namespace

std::string queue_name(uint32_t queue, uint32_t queue_count) {
  if (queue_count <= 1) return "expanded";
  return queue == 0 ? "anchor queue 0" : "queue " + std::to_string(queue);
}

Strip::Strip(std::string title, std::vector<LegendEntry> entries, double width)
    : title_(std::move(title)), entries_(std::move(entries)), width_(width), rows_(1) {
  // Text extents need a context; a 1 x 1 surface serves.
  CairoSurface probe(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1), cairo_surface_destroy);
  Cairo cr(cairo_create(probe.get()), cairo_destroy);
  set_font(cr.get(), CAIRO_FONT_WEIGHT_NORMAL);
  double x = kPad;
  for (size_t i = 0; i < entries_.size(); ++i) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr.get(), entries_[i].text.c_str(), &ext);
    const double w = kSwatch + 4 + ext.x_advance + 14;
    if (x + w > width_ - kPad && !rows_.back().empty()) {
      rows_.emplace_back();
      x = kPad;
    }
    rows_.back().push_back({x, i});
    x += w;
  }
  height_ = kPad + kLineHeight * double(1 + rows_.size()) + kPad;
}

void Strip::draw(cairo_t* c, double top) const {
  cairo_save(c);
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_rectangle(c, 0, top, width_, height_);
  cairo_fill(c);
  cairo_set_source_rgb(c, 0.6, 0.6, 0.6);
  cairo_set_line_width(c, 1);
  cairo_move_to(c, 0, top + 0.5);
  cairo_line_to(c, width_, top + 0.5);
  cairo_stroke(c);
  set_font(c, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_source_rgb(c, 0, 0, 0);
  const double first = top + kPad;
  cairo_move_to(c, kPad, first + kFontSize);
  cairo_show_text(c, title_.c_str());
  set_font(c, CAIRO_FONT_WEIGHT_NORMAL);
  for (size_t r = 0; r < rows_.size(); ++r) {
    const double base = first + kLineHeight * double(r + 1) + kFontSize;
    for (const auto& [x, i] : rows_[r]) {
      draw_mark(c, entries_[i], x, base);
      cairo_set_source_rgb(c, 0, 0, 0);
      cairo_move_to(c, x + kSwatch + 4, base);
      cairo_show_text(c, entries_[i].text.c_str());
    }
  }
  cairo_restore(c);
}

}  // namespace mra::picture
