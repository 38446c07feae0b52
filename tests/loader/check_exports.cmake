# cmake -DNM=<nm> -DREADELF=<readelf> -DFILES=<a.so|b.so|...> -DMISSPELT=<so> -DC_ONLY=<so>
#       -P check_exports.cmake
#
# Each file in FILES must export exactly one defined dynamic symbol, `mra_entry` (the version
# script core/cmake/plugin.map hides everything else). MISSPELT, the fixture whose entry is
# misspelt, must export symbols but not `mra_entry` (proving the loader's refusal is about the
# name). C_ONLY must not need the C++ runtime.
cmake_minimum_required(VERSION 3.16)

function(defined_dynamic_symbols file out)
  execute_process(COMMAND ${NM} -D --defined-only ${file}
    OUTPUT_VARIABLE text ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} -D --defined-only ${file} failed (${rc}): ${err}")
  endif()
  string(REPLACE "\n" ";" lines "${text}")
  set(symbols)
  foreach(line IN LISTS lines)
    # "0000000000003d20 D mra_entry" (a versioned symbol would read "name@@VERSION")
    if(line MATCHES "^[0-9a-fA-F]* *[A-Za-z] +(.+)$")
      list(APPEND symbols "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  set(${out} "${symbols}" PARENT_SCOPE)
endfunction()

set(failures 0)
string(REPLACE "|" ";" files "${FILES}")
foreach(file IN LISTS files)
  if(NOT EXISTS "${file}")
    message(SEND_ERROR "${file}: missing (build the plugins first)")
    math(EXPR failures "${failures} + 1")
    continue()
  endif()
  defined_dynamic_symbols("${file}" symbols)
  if(NOT symbols STREQUAL "mra_entry")
    string(REPLACE ";" ", " shown "${symbols}")
    message(SEND_ERROR "${file}: exports [${shown}], expected exactly [mra_entry]")
    math(EXPR failures "${failures} + 1")
  else()
    message(STATUS "${file}: exports only mra_entry")
  endif()
endforeach()

if(MISSPELT)
  defined_dynamic_symbols("${MISSPELT}" symbols)
  if(NOT "mra_entry_renamed" IN_LIST symbols OR "mra_entry" IN_LIST symbols)
    message(SEND_ERROR "${MISSPELT}: expected mra_entry_renamed and no mra_entry, got [${symbols}]")
    math(EXPR failures "${failures} + 1")
  endif()
endif()

if(C_ONLY AND READELF)
  execute_process(COMMAND ${READELF} -d ${C_ONLY} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(SEND_ERROR "${READELF} -d ${C_ONLY} failed")
    math(EXPR failures "${failures} + 1")
  elseif(dynamic MATCHES "NEEDED[^\n]*libstdc\\+\\+")
    message(SEND_ERROR "${C_ONLY}: the plain C plugin needs libstdc++")
    math(EXPR failures "${failures} + 1")
  endif()
endif()

if(failures GREATER 0)
  message(FATAL_ERROR "${failures} export check(s) failed")
endif()
