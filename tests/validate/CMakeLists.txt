# `mra validate` against deliberately broken plugins and the bundled ones.
#
# The broken fixtures come from two small C sources compiled once per bug (see the comments at
# their tops). They are built like plugins (MODULE, no prefix, hidden visibility,
# --no-undefined, the version script) but with plain add_library, into a test-local directory,
# never installed. extra_export is linked without the version script, or its extra symbols would
# be hidden and there would be nothing for the exports check to find.
set(MRA_VALIDATE_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)

# mra_validate_fixture(<name> <source> [NO_VERSION_SCRIPT] [DEFINITIONS <def>...])
function(mra_validate_fixture name source)
  cmake_parse_arguments(FIX "NO_VERSION_SCRIPT" "" "DEFINITIONS" ${ARGN})
  add_library(validate_${name} MODULE ${source})
  set_target_properties(validate_${name} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${MRA_VALIDATE_FIXTURE_DIR}
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    LINKER_LANGUAGE C
    C_VISIBILITY_PRESET hidden)
  target_include_directories(validate_${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_compile_options(validate_${name} PRIVATE -pedantic)
  target_compile_definitions(validate_${name} PRIVATE ${FIX_DEFINITIONS})
  target_link_options(validate_${name} PRIVATE -Wl,--no-undefined)
  if(NOT FIX_NO_VERSION_SCRIPT)
    target_link_options(validate_${name} PRIVATE -Wl,--version-script=${MRA_PLUGIN_VERSION_SCRIPT})
    set_property(TARGET validate_${name} APPEND PROPERTY LINK_DEPENDS ${MRA_PLUGIN_VERSION_SCRIPT})
  endif()
  set_property(GLOBAL APPEND PROPERTY MRA_VALIDATE_FIXTURES validate_${name})
endfunction()

set(line_source ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/broken_line.c)
set(scheduler_source ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/broken_scheduler.c)
mra_validate_fixture(good_line ${line_source})
mra_validate_fixture(wrong_version ${line_source} DEFINITIONS BROKEN_WRONG_VERSION)
mra_validate_fixture(extra_export ${line_source} NO_VERSION_SCRIPT DEFINITIONS BROKEN_EXTRA_EXPORT)
mra_validate_fixture(overrun ${line_source} DEFINITIONS BROKEN_OVERRUN)
mra_validate_fixture(hang_small_buffer ${line_source} DEFINITIONS BROKEN_HANG_SMALL_BUFFER)
mra_validate_fixture(nondeterministic ${line_source} DEFINITIONS BROKEN_NONDETERMINISTIC)
mra_validate_fixture(zero_cost ${line_source} DEFINITIONS BROKEN_ZERO_COST)
mra_validate_fixture(bad_mask ${line_source} DEFINITIONS BROKEN_BAD_MASK)
mra_validate_fixture(nonzero_goal_h ${line_source} DEFINITIONS BROKEN_NONZERO_GOAL_H)
mra_validate_fixture(inconsistent_h ${line_source} DEFINITIONS BROKEN_INCONSISTENT_H)
mra_validate_fixture(crash_expand ${line_source} DEFINITIONS BROKEN_CRASH_EXPAND)
mra_validate_fixture(slow_expand ${line_source} DEFINITIONS SLOW_EXPAND)
mra_validate_fixture(count_loads ${line_source} DEFINITIONS COUNT_LOADS)
mra_validate_fixture(hidden_entry ${line_source} DEFINITIONS BROKEN_HIDDEN_ENTRY)
mra_validate_fixture(null_last_error ${line_source} DEFINITIONS BROKEN_NULL_LAST_ERROR)
mra_validate_fixture(silent_errors ${line_source} DEFINITIONS BROKEN_SILENT_ERRORS)
mra_validate_fixture(nan_h1 ${line_source} DEFINITIONS BROKEN_NAN_H1)
mra_validate_fixture(mask0_nongoal ${line_source} DEFINITIONS BROKEN_MASK0_NONGOAL)
mra_validate_fixture(claimed_coarse ${line_source} DEFINITIONS BROKEN_CLAIMED_COARSE)
mra_validate_fixture(start_nowhere ${line_source} DEFINITIONS BROKEN_START_NOWHERE)
mra_validate_fixture(good_scheduler ${scheduler_source})
mra_validate_fixture(first_queue ${scheduler_source} DEFINITIONS BROKEN_FIRST_QUEUE)
mra_validate_fixture(global_rng ${scheduler_source} DEFINITIONS BROKEN_GLOBAL_RNG)
mra_validate_fixture(feedback_status ${scheduler_source} DEFINITIONS BROKEN_FEEDBACK_STATUS)
# The plain-C template domain, built here the same way (the sdk test builds it out of tree).
mra_validate_fixture(template_room ${PROJECT_SOURCE_DIR}/plugins/template/domain_c/room.c)

add_executable(test_validate test_validate.cpp)
target_link_libraries(test_validate PRIVATE Catch2::Catch2WithMain)
target_compile_definitions(test_validate PRIVATE
  MRA_BIN="$<TARGET_FILE:mra>"
  MRA_VALIDATE_FIXTURE_DIR="${MRA_VALIDATE_FIXTURE_DIR}"
  MRA_VALIDATE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  MRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MRA_GRID2D_PLUGIN="$<TARGET_FILE:grid2d>"
  MRA_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:round_robin>"
  # The loader's line domain: a region goal reached by a snap successor of space mask 0.
  MRA_LOADER_LINE_PLUGIN="$<TARGET_FILE:loader_fixture_c_domain>"
  MRA_LOADER_PAIR_PLUGIN="$<TARGET_FILE:loader_fixture_domain_and_scheduler>"
  MRA_ENGINE_PLUGIN="$<TARGET_FILE:engine>")
get_property(fixtures GLOBAL PROPERTY MRA_VALIDATE_FIXTURES)
add_dependencies(test_validate mra grid2d round_robin engine loader_fixture_c_domain
                 loader_fixture_domain_and_scheduler ${fixtures})
# Other bundled plugins, when this tree has them.
foreach(bundled dts pr2arm)
  if(TARGET ${bundled})
    string(TOUPPER ${bundled} upper)
    target_compile_definitions(test_validate PRIVATE MRA_${upper}_PLUGIN="$<TARGET_FILE:${bundled}>")
    add_dependencies(test_validate ${bundled})
  endif()
endforeach()
mra_catch_tests(test_validate TEST_PREFIX "validate/" LABELS "validate")
