# What the grid domains share: the Bitset, the text and file helpers of their readers, the
# `resolutions` key, random and scenario problem sets, and the PNG pictures. A static library
# (PIC, like the whole tree) linked into mra_grid2d_domain and mra_grid3d_domain; the hot path
# stays inline in each domain's header. Included as "grid_common/<name>.hpp".
add_library(mra_grid_common STATIC
  bitset.cpp bitset.hpp
  picture.cpp picture.hpp
  problems.cpp problems.hpp
  resolutions.cpp resolutions.hpp
  text.cpp text.hpp)
target_include_directories(mra_grid_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# cairo draws the pictures, their title and legend (mra_picture, shared with the arm).
target_link_libraries(mra_grid_common PUBLIC mra::plugin_api PRIVATE mra_picture)
