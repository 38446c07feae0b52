# mra::plugin_api: the C ABI headers (include/mra/abi) and the header-only C++ SDK
# (include/mra/sdk). This is all a plugin author links against.
add_library(mra_plugin_api INTERFACE)
add_library(mra::plugin_api ALIAS mra_plugin_api)
set_target_properties(mra_plugin_api PROPERTIES EXPORT_NAME plugin_api)
target_include_directories(mra_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# mra::search: the search engine, header-only templates over a domain concept.
add_library(mra_search INTERFACE)
add_library(mra::search ALIAS mra_search)
target_link_libraries(mra_search INTERFACE mra::plugin_api)

# mra::config_tree: the host side of the configuration tree (YAML -> mra_config_node).
add_library(mra_config_tree STATIC src/config/config_tree.cpp)
add_library(mra::config_tree ALIAS mra_config_tree)
target_include_directories(mra_config_tree PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mra_config_tree PUBLIC mra::plugin_api PRIVATE yaml-cpp)

# mra::loader: loads plugin shared objects (Boost.DLL) and adapts their vtables.
add_library(mra_loader STATIC src/loader/plugin_loader.cpp src/loader/probe_cache.cpp src/loader/planner_adapter.cpp
  src/loader/extensions.cpp)
add_library(mra::loader ALIAS mra_loader)
target_link_libraries(mra_loader PUBLIC mra::search mra::config_tree PRIVATE Boost::headers ${CMAKE_DL_LIBS})
target_compile_definitions(mra_loader PRIVATE BOOST_DLL_USE_STD_FS MRA_HOST_VERSION="${PROJECT_VERSION}")

# ---- The SDK package: headers, mra::plugin_api and mra_add_plugin() for find_package(mra) ----
include(CMakePackageConfigHelpers)
file(STRINGS include/mra/abi/common.h abi_lines REGEX "#define MRA_ABI_VERSION_(MAJOR|MINOR) ")
string(REGEX MATCH "MAJOR ([0-9]+)" _ "${abi_lines}")
set(MRA_ABI_VERSION_MAJOR ${CMAKE_MATCH_1})
string(REGEX MATCH "MINOR ([0-9]+)" _ "${abi_lines}")
set(MRA_ABI_VERSION_MINOR ${CMAKE_MATCH_1})
set(MRA_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mra)

install(DIRECTORY include/mra/abi include/mra/sdk include/mra/search DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mra)
# The plugin templates, which docs/writing-a-*.md tell third parties to copy.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plugins/template/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mra/templates)
install(TARGETS mra_plugin_api EXPORT mraTargets)
install(EXPORT mraTargets NAMESPACE mra:: DESTINATION ${MRA_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/mraConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mraConfig.cmake
  INSTALL_DESTINATION ${MRA_CMAKE_INSTALL_DIR})
# The plugin ABI, not the host, decides compatibility: a plugin built against 1.x loads in any
# 1.y host with y >= x, so the package is compatible within the same major version.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mraConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mraConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mraConfigVersion.cmake
              cmake/MraPlugin.cmake cmake/plugin.map
        DESTINATION ${MRA_CMAKE_INSTALL_DIR})
