# RRT-Connect and RRT* (rrt_connect, rrt_star) through OMPL, as one planner plugin library: the
# only part of the build that links OMPL (Debian libompl-dev 1.5, which also needs
# libboost-serialization-dev and libboost-filesystem-dev). Optional: without OMPL the plugin is
# not built and experiments naming rrt_connect or rrt_star fail with "no plugin". Only OMPL's own
# directories are added, as SYSTEM (its headers warn under -Wpedantic); its config also lists
# /usr/include, which as -isystem would break libstdc++'s #include_next.
option(MRA_WITH_OMPL "Build the OMPL planner plugins (rrt_connect, rrt_star) when OMPL is found" ON)
if(MRA_WITH_OMPL)
  find_package(ompl CONFIG QUIET)
endif()
if(MRA_WITH_OMPL AND OMPL_FOUND)
  message(STATUS "OMPL ${OMPL_VERSION} found: planner plugins rrt_connect and rrt_star enabled")
  mra_add_plugin(ompl_planners ompl_planners.cpp)
  set(mra_ompl_includes ${OMPL_INCLUDE_DIRS})
  list(REMOVE_ITEM mra_ompl_includes /usr/include)
  target_include_directories(ompl_planners SYSTEM PRIVATE ${mra_ompl_includes})
  target_link_libraries(ompl_planners PRIVATE ${OMPL_LIBRARIES})
  set(MRA_HAVE_OMPL ON CACHE INTERNAL "Whether the OMPL planner plugins are built")
else()
  message(STATUS "OMPL not found (or MRA_WITH_OMPL=OFF): planner plugins rrt_connect and "
                 "rrt_star are not built; install libompl-dev for them")
  set(MRA_HAVE_OMPL OFF CACHE INTERNAL "Whether the OMPL planner plugins are built")
endif()
