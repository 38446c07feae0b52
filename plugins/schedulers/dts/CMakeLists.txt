# The DTS algorithm as a header-only target, so tests can check its belief updates exactly, and
# the dts plugin that binds it to the C ABI.
add_library(mra_dts_scheduler INTERFACE)
target_include_directories(mra_dts_scheduler INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mra_dts_scheduler INTERFACE mra::plugin_api)
# A seed must choose the same queues on every platform: forbid fusing a*b+c into one FMA, which
# rounds differently and which compilers do or do not emit depending on target and defaults.
target_compile_options(mra_dts_scheduler INTERFACE -ffp-contract=off)

mra_add_plugin(dts plugin.cpp)
target_link_libraries(dts PRIVATE mra_dts_scheduler)
