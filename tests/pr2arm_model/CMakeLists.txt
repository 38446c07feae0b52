# The pr2arm robot model (issue 9): kinematics against KDL, IK, scenes, Bullet collision.
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
# kdl_parser's pkg-config and CMake files pull in ROS's urdf and pluginlib; the library itself
# needs only urdfdom and KDL, so it is found directly.
find_library(MRA_KDL_PARSER_LIBRARY kdl_parser REQUIRED)

add_executable(test_pr2arm_model test_kinematics.cpp test_scene.cpp test_hostile_inputs.cpp
               test_collision.cpp test_workspace.cpp workspace_reference.hpp)
target_link_libraries(test_pr2arm_model PRIVATE mra_arm_model mra_arm_domain mra_test_support
                      ${MRA_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES}
                      Catch2::Catch2WithMain)
target_include_directories(test_pr2arm_model SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS}
                           ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(test_pr2arm_model PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_PR2ARM_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  MRA_PR2ARM_SCENES="${CMAKE_SOURCE_DIR}/configs/pr2arm/scenes")
mra_catch_tests(test_pr2arm_model LABELS "pr2arm_model")
