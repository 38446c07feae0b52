# mra_add_plugin(<target> [NO_INSTALL] <sources>...)
#
# Builds an mra plugin: a MODULE library <target>.so, linked with --no-undefined (a missing
# symbol fails the build, not the load) and a version script that exports only the entry symbol
# `mra_entry`. Used in this tree and, through find_package(mra), by third-party plugins.
#
# In this tree the plugin goes to ${MRA_PLUGIN_OUTPUT_DIR}, where the host finds it; elsewhere
# it stays in the current binary directory unless MRA_PLUGIN_OUTPUT_DIR is set. It installs to
# lib/mra/plugins (override with MRA_PLUGIN_INSTALL_DIR) unless NO_INSTALL is given.
set(MRA_PLUGIN_VERSION_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/plugin.map)

function(mra_add_plugin target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NO_INSTALL" "" "")
  add_library(${target} MODULE ${arg_UNPARSED_ARGUMENTS})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(MRA_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MRA_PLUGIN_OUTPUT_DIR})
  endif()
  target_link_libraries(${target} PRIVATE mra::plugin_api)
  target_link_options(${target} PRIVATE
    -Wl,--no-undefined -Wl,--version-script=${MRA_PLUGIN_VERSION_SCRIPT})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${MRA_PLUGIN_VERSION_SCRIPT})
  if(NOT arg_NO_INSTALL)
    if(NOT MRA_PLUGIN_INSTALL_DIR)
      set(MRA_PLUGIN_INSTALL_DIR lib/mra/plugins)
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION ${MRA_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
