# Checks of the suite itself: every ctest entry carries a label and every Catch2 entry selects
# at least one test case (a name that matches nothing would otherwise pass without running).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME meta.every_entry_runs_a_case
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ctest_entries.py
          ${CMAKE_CTEST_COMMAND} ${CMAKE_BINARY_DIR})
set_tests_properties(meta.every_entry_runs_a_case PROPERTIES LABELS "meta" TIMEOUT 300)

# The user-facing text names only what exists (paths, configs, links, mra commands), names no
# work periods or people, and keeps the benchmark pages short.
add_test(NAME meta.docs_name_what_exists
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${CMAKE_SOURCE_DIR})
set_tests_properties(meta.docs_name_what_exists PROPERTIES LABELS "meta;docs" TIMEOUT 60)
