# MoveIt's planning scene and motion plan request files (moveit_files.hpp) as a static,
# position-independent library: the arm plugin links it in.
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(mra_moveit_files STATIC moveit_files.hpp moveit_files.cpp)
set_target_properties(mra_moveit_files PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mra_moveit_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Imported targets, so their headers are SYSTEM includes.
target_link_libraries(mra_moveit_files PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
