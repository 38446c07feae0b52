# The Grid3D class as a static library, so the search engine and the tests can compile it in
# directly (expand is inline in grid3d.hpp), and the grid3d plugin that binds it to the C ABI.
add_library(mra_grid3d_domain STATIC grid3d.cpp grid3d.hpp continuous.cpp projection.cpp)
target_include_directories(mra_grid3d_domain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mra_grid3d_domain PUBLIC mra::plugin_api mra_grid_common)

mra_add_plugin(grid3d plugin.cpp)
target_link_libraries(grid3d PRIVATE mra_grid3d_domain)
