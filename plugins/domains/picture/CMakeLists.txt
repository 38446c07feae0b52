# What the domains' pictures share (mra.render_png/1): the strip below a picture with its title
# and legend, drawn with cairo, the title's words, and the PNG file with the title in its
# metadata. A static library (PIC, like the whole tree) linked into the grid and arm domains.
# Included as "picture/<name>.hpp".
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(mra_picture STATIC
  legend.cpp legend.hpp
  png_file.cpp png_file.hpp
  title.cpp title.hpp)
target_include_directories(mra_picture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mra_picture PUBLIC mra::plugin_api PkgConfig::CAIRO)
