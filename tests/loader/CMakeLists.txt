# The plugin loader against real shared objects.
#
# Fixture plugins come from ONE C source, fixtures/line_domain.c, compiled several times with
# different definitions. They are built like mra_add_plugin builds plugins (MODULE, no prefix,
# hidden visibility, --no-undefined, the version script exporting only `mra_entry`) but with
# plain add_library so that they land in a test-local directory and are never installed, and
# with only the ABI headers on the include path, as C: the shape of an out-of-tree plugin.
set(MRA_LOADER_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
set(MRA_LOADER_FIXTURE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/line_domain.c)

# mra_loader_fixture(<name> [VERSION_SCRIPT] [DEFINITIONS <def>...])
# Target loader_fixture_<name>, file fixtures/fixture_<name>.so.
function(mra_loader_fixture fixture)
  cmake_parse_arguments(FIX "VERSION_SCRIPT" "" "DEFINITIONS" ${ARGN})
  set(name loader_fixture_${fixture})
  add_library(${name} MODULE ${MRA_LOADER_FIXTURE_SOURCE})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    OUTPUT_NAME fixture_${fixture}
    LIBRARY_OUTPUT_DIRECTORY ${MRA_LOADER_FIXTURE_DIR}
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    LINKER_LANGUAGE C
    C_VISIBILITY_PRESET hidden)
  # Deliberately not mra::plugin_api (which also carries the C++ SDK): the ABI headers only.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_compile_options(${name} PRIVATE -pedantic -Werror)
  target_compile_definitions(${name} PRIVATE ${FIX_DEFINITIONS})
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
  if(FIX_VERSION_SCRIPT)
    target_link_options(${name} PRIVATE -Wl,--version-script=${MRA_PLUGIN_VERSION_SCRIPT})
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${MRA_PLUGIN_VERSION_SCRIPT})
  endif()
endfunction()

mra_loader_fixture(c_domain VERSION_SCRIPT)
mra_loader_fixture(wrong_major VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.wrong_major" FIXTURE_ABI_MAJOR_DELTA=1)
mra_loader_fixture(newer_minor VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.newer_minor" FIXTURE_ABI_MINOR_DELTA=1)
# No version script here: the misspelt entry must stay visible, so that the file exports a
# symbol, just not the one the host looks for.
mra_loader_fixture(no_entry DEFINITIONS
  FIXTURE_ID="mra.test.no_entry" FIXTURE_NO_ENTRY)
mra_loader_fixture(failing_create VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.failing_create" FIXTURE_FAILING_CREATE)
mra_loader_fixture(bad_info VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.bad_info" FIXTURE_BAD_INFO=1)
mra_loader_fixture(failing_info VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.failing_info" FIXTURE_BAD_INFO=2)
mra_loader_fixture(unknown_kind VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.unknown_kind" FIXTURE_KIND=7)
mra_loader_fixture(truncated_entry VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.truncated_entry" FIXTURE_TRUNCATED_ENTRY)
set(MRA_LOADER_FIXTURES loader_fixture_c_domain loader_fixture_wrong_major
    loader_fixture_newer_minor loader_fixture_no_entry loader_fixture_failing_create
    loader_fixture_bad_info loader_fixture_failing_info loader_fixture_unknown_kind
    loader_fixture_truncated_entry)

# ---- test_loader (Catch2) ------------------------------------------------------------------
add_executable(test_loader test_loader.cpp)
target_link_libraries(test_loader PRIVATE mra::loader Catch2::Catch2WithMain Threads::Threads)
target_compile_definitions(test_loader PRIVATE
  MRA_TEST_FIXTURE_DIR="${MRA_LOADER_FIXTURE_DIR}"
  MRA_TEST_C_DOMAIN="$<TARGET_FILE:loader_fixture_c_domain>"
  MRA_TEST_WRONG_MAJOR="$<TARGET_FILE:loader_fixture_wrong_major>"
  MRA_TEST_NEWER_MINOR="$<TARGET_FILE:loader_fixture_newer_minor>"
  MRA_TEST_NO_ENTRY="$<TARGET_FILE:loader_fixture_no_entry>"
  MRA_TEST_FAILING_CREATE="$<TARGET_FILE:loader_fixture_failing_create>"
  MRA_TEST_BAD_INFO="$<TARGET_FILE:loader_fixture_bad_info>"
  MRA_TEST_FAILING_INFO="$<TARGET_FILE:loader_fixture_failing_info>"
  MRA_TEST_UNKNOWN_KIND="$<TARGET_FILE:loader_fixture_unknown_kind>"
  MRA_TEST_TRUNCATED_ENTRY="$<TARGET_FILE:loader_fixture_truncated_entry>"
  MRA_TEST_ROUND_ROBIN="$<TARGET_FILE:round_robin>"
  MRA_TEST_BUNDLED_DIR="${MRA_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_loader ${MRA_LOADER_FIXTURES} round_robin)
catch_discover_tests(test_loader TEST_PREFIX "loader/" PROPERTIES LABELS "loader")

# ---- exported symbols ------------------------------------------------------------------------
# Every plugin built with the version script exports exactly one symbol, `mra_entry`; the C
# fixture, plain C, needs no C++ runtime.
set(export_checked $<TARGET_FILE:round_robin> $<TARGET_FILE:loader_fixture_c_domain>)
if(TARGET grid2d)
  list(APPEND export_checked $<TARGET_FILE:grid2d>)
endif()
string(REPLACE ";" "|" export_checked "${export_checked}")
add_test(NAME loader_plugins_export_only_mra_entry
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DREADELF=${CMAKE_READELF}
          "-DFILES=${export_checked}"
          -DMISSPELT=$<TARGET_FILE:loader_fixture_no_entry>
          -DC_ONLY=$<TARGET_FILE:loader_fixture_c_domain>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.cmake)

# ---- the C fixture out of tree ---------------------------------------------------------------
# Compiles line_domain.c with nothing but the C compiler and a copy of the four ABI headers
# (what `make install` puts in include/mra/abi), as a third party would.
add_test(NAME loader_c_fixture_builds_out_of_tree
  COMMAND ${CMAKE_COMMAND} -DCC=${CMAKE_C_COMPILER} -DNM=${CMAKE_NM}
          -DABI_DIR=${PROJECT_SOURCE_DIR}/core/include/mra/abi
          -DSOURCE=${MRA_LOADER_FIXTURE_SOURCE}
          -DVERSION_SCRIPT=${MRA_PLUGIN_VERSION_SCRIPT}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/out_of_tree
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_out_of_tree.cmake)
set_tests_properties(loader_plugins_export_only_mra_entry loader_c_fixture_builds_out_of_tree
  PROPERTIES LABELS "loader")
