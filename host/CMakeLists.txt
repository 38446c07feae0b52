# The `mra` host: CLI (main.cpp), experiment files (experiment.*), trial running and path
# checking (runner.*: resolve, trial, campaign; planners/ the planner kinds; process/ the child
# processes trials and validation checks run in), and results (results.*). The library is separate so tests can drive it.
add_library(mra_host STATIC src/experiment.cpp src/results.cpp src/runner.cpp src/text.cpp
  src/validate.cpp src/resolve.cpp src/trial.cpp src/campaign.cpp src/process/child.cpp src/process/step_guard.cpp
  src/planners/plugin_planner.cpp src/merge.cpp src/fingerprint.cpp
  src/planners/continuous_space.cpp)
target_include_directories(mra_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mra_host PUBLIC mra::loader yaml-cpp)
# Manifests and path lines are read back as JSON; data files are fingerprinted by SHA-256.
target_link_libraries(mra_host PRIVATE OpenSSL::Crypto)
target_include_directories(mra_host SYSTEM PRIVATE
  $<TARGET_PROPERTY:nlohmann_json::nlohmann_json,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(mra_host PRIVATE MRA_VERSION="${PROJECT_VERSION}")

add_executable(mra src/main.cpp)
target_link_libraries(mra PRIVATE mra_host Boost::program_options)
# `mra --version` names the commit it was configured from ("unknown" outside git).
execute_process(COMMAND git describe --always --dirty
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE mra_commit
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE mra_commit_status)
if(NOT mra_commit_status EQUAL 0 OR mra_commit STREQUAL "")
  set(mra_commit unknown)
endif()
set(MRA_COMMIT ${mra_commit} CACHE INTERNAL "the commit mra --version names")
target_compile_definitions(mra PRIVATE MRA_VERSION="${PROJECT_VERSION}" MRA_COMMIT="${mra_commit}")
install(TARGETS mra RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `mra validate`, by concern: child processes, the checks, the report (validate.cpp drives them).
target_sources(mra_host PRIVATE src/validate/child.cpp src/validate/plugin_checks.cpp
  src/validate/domain_checks.cpp src/validate/scheduler_checks.cpp src/validate/planner_checks.cpp
  src/validate/report.cpp)

# `mra report`: tables, plots (scripts/report_plots.py, copied to share/mra/scripts in the build
# and install trees), OMPL logs.
target_sources(mra_host PRIVATE src/report/report.cpp src/report/stats.cpp
  src/report/planner_table.cpp src/report/anytime.cpp)
set(mra_report_script ${PROJECT_SOURCE_DIR}/scripts/report_plots.py)
set_source_files_properties(src/report/report.cpp PROPERTIES COMPILE_DEFINITIONS
  "MRA_REPORT_VERSION=\"${PROJECT_VERSION}\";MRA_REPORT_SOURCE_SCRIPT=\"${mra_report_script}\"")
configure_file(${mra_report_script} ${CMAKE_BINARY_DIR}/share/mra/scripts/report_plots.py COPYONLY)
install(FILES ${mra_report_script} DESTINATION ${CMAKE_INSTALL_DATADIR}/mra/scripts)

# Bash completion (share/bash-completion/completions/mra) and the man page (share/man/man1/mra.1),
# written by the built mra from its option tables; installed as component `shell` too.
set(mra_completion ${CMAKE_BINARY_DIR}/share/bash-completion/completions/mra)
set(mra_man ${CMAKE_BINARY_DIR}/share/man/man1/mra.1)
add_custom_command(OUTPUT ${mra_completion} ${mra_man}
  COMMAND ${CMAKE_COMMAND} -DMRA=$<TARGET_FILE:mra> -DCOMPLETION=${mra_completion}
          -DMAN=${mra_man} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_shell_files.cmake
  DEPENDS mra ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_shell_files.cmake VERBATIM)
add_custom_target(mra_shell_files ALL DEPENDS ${mra_completion} ${mra_man})
install(FILES ${mra_completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  COMPONENT shell)
install(FILES ${mra_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT shell)
