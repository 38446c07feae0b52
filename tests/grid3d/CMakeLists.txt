# grid3d tests: the Grid3D class compiled in (domain unit tests, and the search engine over it
# with the round-robin scheduler loaded as a real plugin), and once the plugin through the C ABI.
if(NOT DEFINED MRA_SHARED_DATA_DIR)
  get_filename_component(MRA_SHARED_DATA_DIR ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
endif()

# PNG: the render test decodes the picture it asked for.
add_executable(test_grid3d_domain test_grid3d_domain.cpp)
target_link_libraries(test_grid3d_domain PRIVATE mra_grid3d_domain mra_test_support PNG::PNG
                      Catch2::Catch2WithMain ${CMAKE_DL_LIBS})
target_compile_definitions(test_grid3d_domain PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_GRID3D_PLUGIN_PATH="$<TARGET_FILE:grid3d>")
add_dependencies(test_grid3d_domain grid3d)
mra_catch_tests(test_grid3d_domain LABELS "grid3d")

add_executable(test_grid3d_search test_grid3d_search.cpp)
target_link_libraries(test_grid3d_search PRIVATE mra::search mra::loader mra_grid3d_domain
                      mra_test_support Catch2::Catch2WithMain)
target_compile_definitions(test_grid3d_search PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:round_robin>")
add_dependencies(test_grid3d_search round_robin)
mra_catch_tests(test_grid3d_search LABELS "grid3d")
