# Benchmarks print tables; they are never timed tests. Run: tests/bench/run_grid2d.sh
add_executable(bench_grid2d bench_grid2d.cpp)
target_link_libraries(bench_grid2d PRIVATE mra::search mra::loader mra_grid2d_domain)
target_compile_definitions(bench_grid2d PRIVATE
  MRA_SHARED_DATA_DIR="${MRA_SHARED_DATA_DIR}"
  MRA_GRID2D_PLUGIN="$<TARGET_FILE:grid2d>"
  MRA_ROUND_ROBIN_PLUGIN="$<TARGET_FILE:round_robin>")
add_dependencies(bench_grid2d grid2d round_robin)
