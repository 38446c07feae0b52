# The plugin loader against real shared objects.
#
# Fixture plugins are plain C against only the ABI headers: most come from ONE source,
# fixtures/line_domain.c, compiled several times with different definitions (see its top), plus
# a scheduler (c_scheduler.c) and a plugin of ABI 1.0 (abi1_domain.c). They are built like
# mra_add_plugin builds plugins (MODULE, no prefix, hidden visibility, --no-undefined, the
# version script exporting only `mra_entry`) but with plain add_library so that they land in a
# test-local directory and are never installed, as C: the shape of an out-of-tree plugin.
# Fixtures whose static constructor misbehaves go to a directory of their own, so that only the
# tests that mean to probe them ever do.
set(MRA_LOADER_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
set(MRA_LOADER_CONSTRUCTOR_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures/constructors)
set(MRA_LOADER_FIXTURE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/line_domain.c)

# mra_loader_fixture(<name> [SOURCE <file>...] [DIRECTORY <dir>] [INCLUDE <dir>]
#                    [VERSION_SCRIPT] [DEFINITIONS <def>...])
# Target loader_fixture_<name>, file fixture_<name>.so. INCLUDE replaces core/include (the
# frozen 3.0 headers).
set(MRA_LOADER_FIXTURES)
function(mra_loader_fixture fixture)
  cmake_parse_arguments(FIX "VERSION_SCRIPT" "DIRECTORY;INCLUDE" "SOURCE;DEFINITIONS" ${ARGN})
  if(NOT FIX_SOURCE)
    set(FIX_SOURCE ${MRA_LOADER_FIXTURE_SOURCE})
  endif()
  if(NOT FIX_DIRECTORY)
    set(FIX_DIRECTORY ${MRA_LOADER_FIXTURE_DIR})
  endif()
  if(NOT FIX_INCLUDE)
    set(FIX_INCLUDE ${PROJECT_SOURCE_DIR}/core/include)
  endif()
  set(name loader_fixture_${fixture})
  add_library(${name} MODULE ${FIX_SOURCE})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    OUTPUT_NAME fixture_${fixture}
    LIBRARY_OUTPUT_DIRECTORY ${FIX_DIRECTORY}
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    LINKER_LANGUAGE C
    C_VISIBILITY_PRESET hidden)
  # Deliberately not mra::plugin_api (which also carries the C++ SDK): the ABI headers only.
  target_include_directories(${name} PRIVATE ${FIX_INCLUDE})
  target_compile_options(${name} PRIVATE -pedantic -Werror)
  target_compile_definitions(${name} PRIVATE ${FIX_DEFINITIONS})
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
  if(FIX_VERSION_SCRIPT)
    target_link_options(${name} PRIVATE -Wl,--version-script=${MRA_PLUGIN_VERSION_SCRIPT})
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${MRA_PLUGIN_VERSION_SCRIPT})
  endif()
  set(MRA_LOADER_FIXTURES ${MRA_LOADER_FIXTURES} ${name} PARENT_SCOPE)
endfunction()

mra_loader_fixture(c_domain VERSION_SCRIPT)
mra_loader_fixture(c_scheduler VERSION_SCRIPT SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/c_scheduler.c)
# Versions: another major (3.x, and a real 1.0 plugin), a newer minor this host can serve and one
# it cannot, and an entry whose minors contradict each other.
mra_loader_fixture(wrong_major VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.wrong_major" FIXTURE_ABI_MAJOR_DELTA=1)
mra_loader_fixture(abi1 VERSION_SCRIPT SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/abi1_domain.c)
mra_loader_fixture(newer_minor_servable VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.newer_minor_servable" FIXTURE_ABI_MINOR_DELTA=1 FIXTURE_ENTRY_PADDING)
mra_loader_fixture(newer_minor VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.newer_minor" FIXTURE_ABI_MINOR_DELTA=1 FIXTURE_MIN_HOST_MINOR_DELTA=1)
mra_loader_fixture(contradictory_minor VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.contradictory_minor" FIXTURE_MIN_HOST_MINOR_DELTA=1)
# No version script here: the misspelt entry must stay visible, so that the file exports a
# symbol, just not the one the host looks for.
mra_loader_fixture(no_entry DEFINITIONS FIXTURE_ID="mra.test.no_entry" FIXTURE_NO_ENTRY)
mra_loader_fixture(failing_create VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.failing_create" FIXTURE_FAILING_CREATE)
mra_loader_fixture(failing_init VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.failing_init" FIXTURE_FAILING_INIT)
# Descriptors a host must refuse (FIXTURE_DESCRIPTORS, see line_domain.c).
set(MRA_LOADER_BAD_DESCRIPTORS
  duplicate_id null_id bad_param_kind null_param_key sweep_tree null_descriptor null_count)
set(defect 0)
foreach(name ${MRA_LOADER_BAD_DESCRIPTORS})
  math(EXPR defect "${defect} + 1")
  mra_loader_fixture(descriptors_${name} VERSION_SCRIPT DEFINITIONS
    FIXTURE_ID="mra.test.descriptors_${name}" FIXTURE_DESCRIPTORS=${defect})
endforeach()
# Libraries of several plugins: two domains; a domain and a scheduler.
mra_loader_fixture(two_domains VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.two_domains" FIXTURE_SECOND_DOMAIN)
mra_loader_fixture(domain_and_planner VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.with_planner" FIXTURE_WITH_PLANNER)
mra_loader_fixture(domain_and_scheduler VERSION_SCRIPT
  SOURCE ${MRA_LOADER_FIXTURE_SOURCE} ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/c_scheduler.c
  DEFINITIONS FIXTURE_ID="mra.test.pair_domain" FIXTURE_WITH_SCHEDULER C_SCHEDULER_IN_LIBRARY
  C_SCHEDULER_ID="mra.test.pair_scheduler")
# The promise of ABI 3.x: a plugin built against the 3.0 headers, as frozen in
# tests/abi/frozen_3_0 (never edited), loads on this host whatever 3.x minor it is.
mra_loader_fixture(frozen_3_0 VERSION_SCRIPT INCLUDE ${PROJECT_SOURCE_DIR}/tests/abi/frozen_3_0
  DEFINITIONS FIXTURE_ID="mra.test.frozen_3_0")
mra_loader_fixture(truncated_entry VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.truncated_entry" FIXTURE_TRUNCATED_ENTRY)
mra_loader_fixture(small_factory VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="mra.test.small_factory" FIXTURE_SMALL_FACTORY)
mra_loader_fixture(odd_id VERSION_SCRIPT DEFINITIONS FIXTURE_ODD_ID)
# A third party's reverse-DNS id, longer than `mra plugins`' default column.
mra_loader_fixture(long_id VERSION_SCRIPT DEFINITIONS
  FIXTURE_ID="org.thirdparty.car_lattice_with_trailer")
mra_loader_fixture(aborting VERSION_SCRIPT DIRECTORY ${MRA_LOADER_CONSTRUCTOR_DIR} DEFINITIONS
  FIXTURE_ID="mra.test.aborting" FIXTURE_CONSTRUCTOR=1)
mra_loader_fixture(hanging VERSION_SCRIPT DIRECTORY ${MRA_LOADER_CONSTRUCTOR_DIR} DEFINITIONS
  FIXTURE_ID="mra.test.hanging" FIXTURE_CONSTRUCTOR=2)
mra_loader_fixture(exiting VERSION_SCRIPT DIRECTORY ${MRA_LOADER_CONSTRUCTOR_DIR} DEFINITIONS
  FIXTURE_ID="mra.test.exiting" FIXTURE_CONSTRUCTOR=3)

# ---- test_loader (Catch2) ------------------------------------------------------------------
add_executable(test_loader test_loader.cpp)
target_link_libraries(test_loader PRIVATE mra::loader mra_test_support Catch2::Catch2WithMain
  Threads::Threads)
set(fixture_definitions)
foreach(target ${MRA_LOADER_FIXTURES})
  string(REPLACE "loader_fixture_" "" short ${target})
  string(TOUPPER ${short} upper)
  list(APPEND fixture_definitions MRA_TEST_${upper}="$<TARGET_FILE:${target}>")
endforeach()
target_compile_definitions(test_loader PRIVATE
  ${fixture_definitions}
  MRA_TEST_FIXTURE_DIR="${MRA_LOADER_FIXTURE_DIR}"
  MRA_TEST_ROUND_ROBIN="$<TARGET_FILE:round_robin>"
  MRA_TEST_BUNDLED_DIR="${MRA_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_loader ${MRA_LOADER_FIXTURES} round_robin)
mra_catch_tests(test_loader TEST_PREFIX "loader/" LABELS "loader")

# ---- exported symbols ------------------------------------------------------------------------
# Every plugin built with the version script exports exactly one symbol, `mra_entry`; the C
# fixture, plain C, needs no C++ runtime.
set(export_checked $<TARGET_FILE:round_robin> $<TARGET_FILE:loader_fixture_c_domain>
    $<TARGET_FILE:loader_fixture_c_scheduler>)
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
# Compiles line_domain.c with nothing but the C compiler and a copy of the ABI headers (what
# `make install` puts in include/mra/abi), as a third party would.
add_test(NAME loader_c_fixture_builds_out_of_tree
  COMMAND ${CMAKE_COMMAND} -DCC=${CMAKE_C_COMPILER} -DNM=${CMAKE_NM}
          -DABI_DIR=${PROJECT_SOURCE_DIR}/core/include/mra/abi
          -DSOURCE=${MRA_LOADER_FIXTURE_SOURCE}
          -DVERSION_SCRIPT=${MRA_PLUGIN_VERSION_SCRIPT}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/out_of_tree
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_out_of_tree.cmake)
set_tests_properties(loader_plugins_export_only_mra_entry loader_c_fixture_builds_out_of_tree
  PROPERTIES LABELS "loader")
