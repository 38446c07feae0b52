# Benchmarks print tables; they are never timed tests. Run: tests/bench/run_grid2d.sh
add_executable(bench_grid2d bench_grid2d.cpp)
target_link_libraries(bench_grid2d PRIVATE mra::search mra::loader mra_grid2d_domain)
target_compile_definitions(bench_grid2d PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_GRID2D_PLUGIN="$<TARGET_FILE:grid2d>"
  MRA_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:round_robin>")
add_dependencies(bench_grid2d grid2d round_robin)

# Search speed at scale (issue 8). Run: tests/bench/run_speed.sh
add_executable(bench_speed bench_speed.cpp)
target_link_libraries(bench_speed PRIVATE mra::search mra::loader mra_grid2d_domain)
target_compile_definitions(bench_speed PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_GRID2D_PLUGIN="$<TARGET_FILE:grid2d>"
  MRA_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:round_robin>"
  MRA_PASSING_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:passing_round_robin>")
add_dependencies(bench_speed grid2d round_robin passing_round_robin)

# The arm robot models (the PR2's and the Panda's): FK, state and edge checks, us per
# configuration and per edge. Run: build/bin/bench_arm_model
add_executable(bench_arm_model bench_arm_model.cpp)
target_link_libraries(bench_arm_model PRIVATE mra_arm_model mra_arm_domain)
target_include_directories(bench_arm_model PRIVATE ${CMAKE_SOURCE_DIR}/tests/pr2arm_model
                           ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(bench_arm_model PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_PR2ARM_FIXTURES="${CMAKE_SOURCE_DIR}/tests/pr2arm_model/fixtures"
  MRA_PR2ARM_SCENES="${CMAKE_SOURCE_DIR}/configs/pr2arm/scenes")
