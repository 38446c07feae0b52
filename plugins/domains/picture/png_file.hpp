// A cairo image surface written as a PNG file whose metadata carries the picture's title (an
// iTXt chunk, keyword "Title", UTF-8), so a viewer, a script or a test can read what the picture
// shows without reading its pixels.
#pragma once

#include <cairo.h>

#include <string>

namespace mra::picture {

// Writes `surface` to `path`; returns "" or what went wrong (cairo's or the system's words).
std::string write_png(cairo_surface_t* surface, const std::string& path, const std::string& title);

}  // namespace mra::picture
