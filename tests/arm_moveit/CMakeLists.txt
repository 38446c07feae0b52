# The MoveIt file reader (plugins/domains/arm/moveit): every MotionBenchMaker Panda problem and
# MoveIt scene in the shared data, exact values of known files, each malformed input's one-line
# error, and write/read round trips.
add_executable(test_arm_moveit test_data.cpp test_errors.cpp test_round_trip.cpp)
target_link_libraries(test_arm_moveit PRIVATE mra_moveit_files mra_test_support
                      Catch2::Catch2WithMain)
target_compile_definitions(test_arm_moveit PRIVATE MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}")
mra_catch_tests(test_arm_moveit LABELS "arm")
