# Search-engine tests: the engine compiled directly over the grid2d domain, plus the bundled
# round-robin scheduler loaded as a real plugin.
add_executable(test_search test_data_structures.cpp test_engine.cpp test_engine_step.cpp
                           test_anytime.cpp
                           test_dense_index.cpp test_variants.cpp)
target_link_libraries(test_search PRIVATE mra::search mra::loader mra_grid2d_domain
                      mra_test_support Catch2::Catch2WithMain)
target_compile_definitions(test_search PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_CONFIGS_DIR="${CMAKE_SOURCE_DIR}/configs"
  MRA_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:round_robin>"
  MRA_DTS_PLUGIN="$<TARGET_FILE:dts>"
  MRA_PASSING_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:passing_round_robin>"
  MRA_GRID2D_PLUGIN="$<TARGET_FILE:grid2d>"
  MRA_LINE_DOMAIN_PLUGIN="$<TARGET_FILE:loader_fixture_c_domain>")
# mra_maps: the generated configs/maps/ it reads, which a build of this target alone would lack.
add_dependencies(test_search round_robin dts passing_round_robin grid2d loader_fixture_c_domain mra_maps)
mra_catch_tests(test_search LABELS "search")

# Several heuristics and goals that are not states, on a domain defined in the test itself.
add_executable(test_search_heuristics test_heuristics_goals.cpp test_engine_checks.cpp)
target_link_libraries(test_search_heuristics PRIVATE mra::search mra_test_support Catch2::Catch2WithMain)
mra_catch_tests(test_search_heuristics TEST_PREFIX "search/" LABELS "search")

# Lazy edge evaluation against eager, on a walled grid defined in the test itself.
add_executable(test_search_lazy test_lazy_edges.cpp)
target_link_libraries(test_search_lazy PRIVATE mra::search mra_test_support Catch2::Catch2WithMain)
mra_catch_tests(test_search_lazy TEST_PREFIX "search/" LABELS search lazy)
