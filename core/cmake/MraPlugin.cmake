# mra_add_plugin(<target> <sources>...)
# Builds an mra plugin: a MODULE library named <target>.so in the plugin directory, linked with
# --no-undefined (a missing symbol fails the build, not the load) and a version script that
# exports only the entry symbol `mra_entry`.
set(MRA_PLUGIN_VERSION_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/plugin.map)

function(mra_add_plugin target)
  add_library(${target} MODULE ${ARGN})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${MRA_PLUGIN_OUTPUT_DIR}
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${target} PRIVATE mra::plugin_api)
  target_link_options(${target} PRIVATE
    -Wl,--no-undefined -Wl,--version-script=${MRA_PLUGIN_VERSION_SCRIPT})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${MRA_PLUGIN_VERSION_SCRIPT})
  install(TARGETS ${target} LIBRARY DESTINATION ${MRA_PLUGIN_SUBDIR})
endfunction()
