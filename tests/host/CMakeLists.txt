# End-to-end tests of the `mra` binary: every case writes its own maps and experiment files into
# a fresh temporary directory, runs the real executable and checks its exit code, stdout, stderr
# and output files.

# Fixture shared objects, kept out of the bundled plugin directory so `mra plugins` never sees
# them unless a test points MRA_PLUGIN_PATH at a copy.
set(mra_host_fixtures no_entry abi_major_mismatch fail_create misbehaving no_entry_slow)
foreach(fixture ${mra_host_fixtures})
  add_library(mra_host_fixture_${fixture} MODULE fixtures/${fixture}.c)
  set_target_properties(mra_host_fixture_${fixture} PROPERTIES
    PREFIX ""
    OUTPUT_NAME fixture_${fixture}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
  target_link_libraries(mra_host_fixture_${fixture} PRIVATE mra::plugin_api)
endforeach()

add_executable(test_host_cli test_host_cli.cpp)
target_link_libraries(test_host_cli PRIVATE yaml-cpp mra_test_support Catch2::Catch2WithMain)
target_compile_definitions(test_host_cli PRIVATE
  MRA_BIN="$<TARGET_FILE:mra>"
  MRA_GRID2D_PLUGIN="$<TARGET_FILE:grid2d>"
  MRA_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:round_robin>"
  MRA_FIXTURE_NO_ENTRY="$<TARGET_FILE:mra_host_fixture_no_entry>"
  MRA_FIXTURE_NO_ENTRY_SLOW="$<TARGET_FILE:mra_host_fixture_no_entry_slow>"
  MRA_FIXTURE_ABI_MAJOR="$<TARGET_FILE:mra_host_fixture_abi_major_mismatch>"
  MRA_FIXTURE_FAIL_CREATE="$<TARGET_FILE:mra_host_fixture_fail_create>"
  MRA_FIXTURE_MISBEHAVING="$<TARGET_FILE:mra_host_fixture_misbehaving>"
  MRA_FIXTURE_C_DOMAIN="$<TARGET_FILE:loader_fixture_c_domain>"
  MRA_FIXTURE_ABORTING="$<TARGET_FILE:loader_fixture_aborting>"
  MRA_FIXTURE_HANGING="$<TARGET_FILE:loader_fixture_hanging>"
  MRA_FIXTURE_LONG_ID="$<TARGET_FILE:loader_fixture_long_id>"
  MRA_FIXTURE_DOMAIN_AND_SCHEDULER="$<TARGET_FILE:loader_fixture_domain_and_scheduler>"
  MRA_FIXTURE_DUPLICATE_ID="$<TARGET_FILE:loader_fixture_descriptors_duplicate_id>"
  MRA_EXPECTED_VERSION="${PROJECT_VERSION}"
  MRA_EXPECTED_COMMIT="${MRA_COMMIT}"
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}")
add_dependencies(test_host_cli mra grid2d engine round_robin loader_fixture_c_domain
                 loader_fixture_aborting loader_fixture_hanging loader_fixture_long_id
                 loader_fixture_domain_and_scheduler loader_fixture_descriptors_duplicate_id mra_maps)
foreach(fixture ${mra_host_fixtures})
  add_dependencies(test_host_cli mra_host_fixture_${fixture})
endforeach()
if(MRA_SANITIZE)
  target_compile_definitions(test_host_cli PRIVATE MRA_TEST_SANITIZED=1)
endif()
mra_catch_tests(test_host_cli LABELS "host")
