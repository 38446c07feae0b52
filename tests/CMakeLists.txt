# The test suite: Catch2 v2 (Debian's prebuilt Catch2WithMain) through ctest.
find_package(Catch2 2 REQUIRED)
include(Catch)

# Public benchmark data lives beside the repository and is never copied into it; tests that
# need it skip when it is absent.
get_filename_component(MRA_SHARED_DATA_DIR ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)

foreach(part support abi loader grid2d search host sdk dts grid3d validate report paper maps format
    baselines pr2arm_model pr2arm arm_moveit arm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

if(MRA_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
