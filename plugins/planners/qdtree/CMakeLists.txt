# QDTree as a planner plugin. The quadtree is a library of its own, so the geometry tests
# (tests/baselines/test_geometry.cpp) check it directly.
add_library(mra_quadtree STATIC quadtree.cpp)
target_include_directories(mra_quadtree PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(mra_quadtree PROPERTIES POSITION_INDEPENDENT_CODE ON)

mra_add_plugin(qdtree qdtree.cpp)
target_link_libraries(qdtree PRIVATE mra_quadtree)
