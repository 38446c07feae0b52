# pr2arm domain tests (issue 9): the domain logic with the real PR2 kinematics and a checker of
# the test's own, and, when the plugin builds, end to end through `mra run`.
if(NOT DEFINED MRA_SHARED_DATA_DIR)
  get_filename_component(MRA_SHARED_DATA_DIR ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
endif()

add_executable(test_pr2arm_domain test_pr2arm_domain.cpp)
target_link_libraries(test_pr2arm_domain PRIVATE mra_arm_domain mra_arm_model PNG::PNG
                      mra::config_tree mra_test_support Catch2::Catch2WithMain)
target_compile_definitions(test_pr2arm_domain PRIVATE MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}")
mra_catch_tests(test_pr2arm_domain LABELS "pr2arm")

if(TARGET pr2arm)
  add_executable(test_pr2arm_run test_pr2arm_run.cpp)
  target_link_libraries(test_pr2arm_run PRIVATE mra_arm_domain mra_arm_model yaml-cpp
                        mra_test_support Catch2::Catch2WithMain)
  target_compile_definitions(test_pr2arm_run PRIVATE
    MRA_BIN="$<TARGET_FILE:mra>"
    MRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}")
  add_dependencies(test_pr2arm_run mra pr2arm dts round_robin)
  mra_catch_tests(test_pr2arm_run LABELS "pr2arm")
endif()
