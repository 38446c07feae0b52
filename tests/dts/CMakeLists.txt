# The dts scheduler: its algorithm directly (exact belief updates, the samplers), and the built
# plugin through the C ABI, in MRA* searches over grid2d and in a run of the `mra` host.
add_executable(test_dts test_dts_belief.cpp test_dts_plugin.cpp test_dts_host.cpp)
target_link_libraries(test_dts PRIVATE mra_dts_scheduler mra::search mra::loader
                      mra_grid2d_domain mra_test_support yaml-cpp Catch2::Catch2WithMain)
target_compile_definitions(test_dts PRIVATE
  MRA_CONFIGS_DIR="${CMAKE_SOURCE_DIR}/configs"
  MRA_DTS_PLUGIN="$<TARGET_FILE:dts>"
  MRA_BIN="$<TARGET_FILE:mra>")
add_dependencies(test_dts dts mra grid2d mra_maps)  # mra_maps: the generated maps it reads
mra_catch_tests(test_dts TEST_PREFIX "dts/" LABELS "dts")

# Like every bundled plugin, dts.so exports `mra_entry` and nothing else.
add_test(NAME dts_plugin_exports_only_mra_entry
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DFILES=$<TARGET_FILE:dts>
          -P ${CMAKE_SOURCE_DIR}/tests/loader/check_exports.cmake)
set_tests_properties(dts_plugin_exports_only_mra_entry PROPERTIES LABELS "dts")
