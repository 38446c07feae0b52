# Header-only helpers shared by the test suites, in namespace mra::test: temporary directories
# and map files, domain configs and problem sets, successor batches and a reference A*, the
# C ABI of a domain plugin, and checked searches. Included as <support/NAME.hpp>; each header
# needs only what its consumer links already (Catch2, mra::search, mra::loader, libdl).
add_library(mra_test_support INTERFACE)
target_include_directories(mra_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
