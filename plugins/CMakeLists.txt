add_subdirectory(domains/grid2d)
add_subdirectory(domains/grid3d)
add_subdirectory(schedulers/round_robin)
add_subdirectory(schedulers/dts)
