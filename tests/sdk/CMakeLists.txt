# The SDK as a third party sees it: install this build, build the two templates out of tree
# against the installed package only, and run an experiment with each through the installed host.
add_test(NAME sdk_templates_out_of_tree
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/templates_out_of_tree.cmake)
set_tests_properties(sdk_templates_out_of_tree PROPERTIES LABELS sdk TIMEOUT 300)

# The library machinery of the SDK compiled into a test program (which then exports mra_entry).
add_executable(test_sdk_library test_sdk_library.cpp)
target_link_libraries(test_sdk_library PRIVATE mra::plugin_api Catch2::Catch2WithMain)
mra_catch_tests(test_sdk_library TEST_PREFIX "sdk/" LABELS "sdk")
