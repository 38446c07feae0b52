# mra::plugin_api: the C ABI headers (include/mra/abi) and the header-only C++ SDK
# (include/mra/sdk). This is all a plugin author links against.
add_library(mra_plugin_api INTERFACE)
add_library(mra::plugin_api ALIAS mra_plugin_api)
target_include_directories(mra_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# mra::search: the search engine, header-only templates over a domain concept.
add_library(mra_search INTERFACE)
add_library(mra::search ALIAS mra_search)
target_link_libraries(mra_search INTERFACE mra::plugin_api)

# mra::loader: loads plugin shared objects (Boost.DLL) and adapts their vtables.
add_library(mra_loader STATIC src/loader/plugin_loader.cpp)
add_library(mra::loader ALIAS mra_loader)
target_link_libraries(mra_loader PUBLIC mra::search PRIVATE Boost::headers ${CMAKE_DL_LIBS})
target_compile_definitions(mra_loader PRIVATE BOOST_DLL_USE_STD_FS)
