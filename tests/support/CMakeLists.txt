# Header-only helpers shared by the test suites, in namespace mra::test: temporary directories
# and map files, YAML configs and problem sets, a test host, successor batches and a reference
# A*, the C ABI of a domain plugin, checked searches, a round-robin scheduler compiled in and
# PNG readers.
# Included as <support/NAME.hpp>. The
# configs are parsed by the host's own ConfigTree, so every consumer links mra::config_tree;
# search.hpp also needs mra::search and mra::loader, domain_plugin.hpp libdl.
add_library(mra_test_support INTERFACE)
target_include_directories(mra_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mra_test_support INTERFACE mra::config_tree)
