// The strip below a picture: a bold title line, then the legend (each entry a colour mark and
// what it marks), entries laid left to right in rows as wide as the picture. Drawn with cairo so
// that grid and arm pictures read alike.
#pragma once

#include <cairo.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mra::picture {

struct Colour {
  double r, g, b;  // in [0, 1]
};
constexpr Colour from_bytes(uint8_t r, uint8_t g, uint8_t b) {
  return {r / 255.0, g / 255.0, b / 255.0};
}

enum class Mark { kSwatch, kLine, kCross };

struct LegendEntry {
  Colour colour;
  std::string text;
  Mark mark = Mark::kSwatch;
};

// A queue's name in a legend: "expanded" when the search had one queue, else "anchor queue 0",
// "queue 1", ...
std::string queue_name(uint32_t queue, uint32_t queue_count);

class Strip {
 public:
  // Lays the entries out for a picture `width` pixels wide.
  Strip(std::string title, std::vector<LegendEntry> entries, double width);
  double height() const { return height_; }
  // Draws the strip from row `top` down: white, a grey rule across the top, title, legend.
  void draw(cairo_t* cr, double top) const;

 private:
  std::string title_;
  std::vector<LegendEntry> entries_;
  double width_, height_ = 0;
  // Per row, each entry's left edge and index.
  std::vector<std::vector<std::pair<double, size_t>>> rows_;
};

}  // namespace mra::picture
