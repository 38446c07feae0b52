# cmake -P script; see CMakeLists.txt. Fails (FATAL_ERROR) on the first step that does not work.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file bin/mra include/mra/abi/plugin.h include/mra/abi/ext/render_png.h
             include/mra/sdk/plugin.hpp include/mra/sdk/host.hpp include/mra/sdk/config.hpp
             lib/cmake/mra/mraConfig.cmake lib/mra/plugins/grid2d.so
             include/mra/sdk/planner.hpp include/mra/search/search.hpp
             share/mra/templates/domain_c/room.c share/mra/templates/scheduler_cpp/greedy.cpp
             share/mra/templates/planner_cpp/gbfs.cpp lib/mra/plugins/engine.so)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install lacks ${file}")
  endif()
endforeach()

# Each template is its own project, built from its installed copy (what the docs point at):
# only the installed package is on the search path, and the C template is compiled as C alone
# (its project enables no C++).
foreach(template domain_c scheduler_cpp planner_cpp)
  run(${CMAKE_COMMAND} -S ${prefix}/share/mra/templates/${template} -B ${WORK_DIR}/${template}
      -G "${GENERATOR}" -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/${template})
endforeach()
set(room ${WORK_DIR}/domain_c/template_room.so)
set(greedy ${WORK_DIR}/scheduler_cpp/template_greedy.so)
set(gbfs ${WORK_DIR}/planner_cpp/template_gbfs.so)

# The installed host lists them when MRA_PLUGIN_PATH names their folders.
set(ENV{MRA_PLUGIN_PATH} "${WORK_DIR}/domain_c:${WORK_DIR}/scheduler_cpp:${WORK_DIR}/planner_cpp")
run(${prefix}/bin/mra plugins)
foreach(id template.room template.greedy_h template.gbfs grid2d round_robin mra astar)
  if(NOT last_output MATCHES "${id}")
    message(FATAL_ERROR "mra plugins does not list ${id}:\n${last_output}")
  endif()
endforeach()
if(NOT last_output MATCHES "planner[^\n]*template.gbfs")
  message(FATAL_ERROR "mra plugins does not list template.gbfs as a planner:\n${last_output}")
endif()

function(expect_trials output count)
  file(STRINGS ${output}/trials.jsonl lines)
  list(LENGTH lines n)
  if(NOT n EQUAL ${count})
    message(FATAL_ERROR "${output}: ${n} trials, expected ${count}")
  endif()
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "\"status\":\"solved\"")
      message(FATAL_ERROR "${output}: a trial was not solved: ${line}")
    endif()
  endforeach()
endfunction()

# The C domain (by path) with MRA* and the bundled scheduler, and with the C++ template
# scheduler (by id), through the installed host.
file(WRITE ${WORK_DIR}/room.yaml "
domain:
  plugin: ${room}
  config: {width: 40, height: 25}
problems: {kind: random, count: 4, seed: 3}
time_limit: 10
planners:
  - {label: MRA*, algorithm: mra, w1: 2, w2: 2, resolutions: ['1', '3']}
  - {label: MRA*-greedy, algorithm: mra, w1: 2, w2: 2, scheduler: template.greedy_h}
  - {label: A*, algorithm: astar}
  - {label: GBFS, algorithm: template.gbfs, resolution: '1'}
  - {label: GBFS-by-path, algorithm: ${gbfs}, heuristic: weighted}
")
run(${prefix}/bin/mra run ${WORK_DIR}/room.yaml --output ${WORK_DIR}/room-out --quiet)
expect_trials(${WORK_DIR}/room-out 20)
# The out-of-tree planner's records name it, its version and every setting, defaults included.
file(STRINGS ${WORK_DIR}/room-out/trials.jsonl gbfs_lines REGEX "\"planner\":\"GBFS\"")
list(GET gbfs_lines 0 gbfs_line)
foreach(part "\"planner_plugin\":\"template.gbfs\"" "\"planner_version\":\"0.1.0\""
             "\"settings\":{\"resolution\":\"1\",\"max_expansions\":0}" "\"planner_stats\":{\"reached\":")
  string(FIND "${gbfs_line}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "a GBFS record lacks ${part}:\n${gbfs_line}")
  endif()
endforeach()
run(${prefix}/bin/mra report ${WORK_DIR}/room-out --no-plots)
file(READ ${WORK_DIR}/room-out/report/report.md report_text)
if(NOT report_text MATCHES "GBFS-by-path")
  message(FATAL_ERROR "the report does not show the GBFS planners:\n${report_text}")
endif()

# The installed validator passes both templates.
run(${prefix}/bin/mra validate ${room} --experiment ${WORK_DIR}/room.yaml)
if(NOT last_output MATCHES "passed, 0 warned, 0 failed")
  message(FATAL_ERROR "mra validate of the C template:\n${last_output}")
endif()
run(${prefix}/bin/mra validate ${greedy})
if(NOT last_output MATCHES "passed, 0 warned, 0 failed")
  message(FATAL_ERROR "mra validate of the C++ template:\n${last_output}")
endif()
run(${prefix}/bin/mra validate ${gbfs} --experiment ${WORK_DIR}/room.yaml)
if(NOT last_output MATCHES "passed, 0 warned, 0 failed")
  message(FATAL_ERROR "mra validate of the planner template:\n${last_output}")
endif()

# The C++ template scheduler (by path) driving the bundled grid2d domain.
file(WRITE ${WORK_DIR}/map.map "type octile\nheight 20\nwidth 30\nmap\n")
foreach(row RANGE 19)
  file(APPEND ${WORK_DIR}/map.map "..............................\n")
endforeach()
file(WRITE ${WORK_DIR}/grid.yaml "
domain:
  plugin: grid2d
  config: {map: map.map, resolutions: [1, 3]}
problems: {kind: random, count: 3, seed: 5}
planners:
  - {label: MRA*-greedy, algorithm: mra, scheduler: ${greedy}}
")
run(${prefix}/bin/mra run ${WORK_DIR}/grid.yaml --output ${WORK_DIR}/grid-out --quiet)
expect_trials(${WORK_DIR}/grid-out 3)
message(STATUS "templates built out of tree and ran through the installed host")
