# The paper's other baselines (docs/baselines.md): the geometry under them (the grid domains'
# exact segment checks, QDTree's quadtree) and the planner kinds through the host's runner, with
# the real grid2d and grid3d plugins, the loader's C fixture (a domain without extensions) and
# one end-to-end `mra run`.
add_executable(test_baselines_geometry test_geometry.cpp)
target_link_libraries(test_baselines_geometry PRIVATE mra_host mra_grid2d_domain
                      mra_grid3d_domain mra_test_support Catch2::Catch2WithMain)
catch_discover_tests(test_baselines_geometry PROPERTIES LABELS "baselines")

add_executable(test_baselines_planners test_planners.cpp)
target_link_libraries(test_baselines_planners PRIVATE mra_host mra_test_support
                      Catch2::Catch2WithMain)
target_compile_definitions(test_baselines_planners PRIVATE
  MRA_BIN="$<TARGET_FILE:mra>"
  MRA_GRID2D_PLUGIN="$<TARGET_FILE:grid2d>"
  MRA_GRID3D_PLUGIN="$<TARGET_FILE:grid3d>"
  MRA_FIXTURE_C_DOMAIN="$<TARGET_FILE:loader_fixture_c_domain>")
add_dependencies(test_baselines_planners mra grid2d grid3d round_robin loader_fixture_c_domain)
# Without OMPL the sampling kinds refuse to run: only the cases that need no OMPL are run.
if(MRA_HAVE_OMPL)
  catch_discover_tests(test_baselines_planners PROPERTIES LABELS "baselines")
else()
  catch_discover_tests(test_baselines_planners TEST_SPEC "~[ompl]" PROPERTIES LABELS "baselines")
endif()
