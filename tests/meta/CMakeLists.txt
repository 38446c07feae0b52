# Checks of the suite itself: every ctest entry carries a label and every Catch2 entry selects
# at least one test case (a name that matches nothing would otherwise pass without running).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME meta.every_entry_runs_a_case
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ctest_entries.py
          ${CMAKE_CTEST_COMMAND} ${CMAKE_BINARY_DIR})
set_tests_properties(meta.every_entry_runs_a_case PROPERTIES LABELS "meta" TIMEOUT 300)

# The user-facing text names only what exists (paths, configs, links, mra commands), names no
# work periods or people, and keeps the benchmark pages short.
# With the host and load_configs, also: every quoted `mra COMMAND` uses only options its --help
# lists, and every quoted configs/....yaml loads as the host reads it.
add_executable(load_configs load_configs.cpp)
target_link_libraries(load_configs PRIVATE mra_host)
# An experiment names its planner kinds by plugin id, which the host resolves: the configs need
# every bundled plugin built.
foreach(plugin grid2d grid3d pr2arm arm engine qdtree wa_ad ompl_planners round_robin dts
               passing_round_robin)
  if(TARGET ${plugin})
    add_dependencies(load_configs ${plugin})
  endif()
endforeach()
add_test(NAME meta.docs_name_what_exists
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${CMAKE_SOURCE_DIR}
          --mra $<TARGET_FILE:mra> --load-configs $<TARGET_FILE:load_configs>)
set_tests_properties(meta.docs_name_what_exists PROPERTIES LABELS "meta;docs" TIMEOUT 60)
