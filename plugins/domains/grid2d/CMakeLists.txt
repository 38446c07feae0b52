# The Grid2D class as a static library, so the search engine and the tests can compile it in
# directly (expand is inline in grid2d.hpp), and the grid2d plugin that binds it to the C ABI.
add_library(mra_grid2d_domain STATIC grid2d.cpp grid2d.hpp continuous.cpp)
target_include_directories(mra_grid2d_domain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mra_grid2d_domain PUBLIC mra::plugin_api mra_grid_common)

mra_add_plugin(grid2d plugin.cpp)
target_link_libraries(grid2d PRIVATE mra_grid2d_domain)
