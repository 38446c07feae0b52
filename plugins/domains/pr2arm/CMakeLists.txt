# pr2arm: the paper's 7-DoF PR2 arm. model/ is the robot (URDF, kinematics, Bullet collision,
# scenes) as a static library; domain/ is the lattice, heuristics and problems, and the plugin.
add_subdirectory(model)
add_subdirectory(domain)

# arm_trajectory: solved paths as MoveIt joint_trajectory YAML (tools/arm_trajectory.cpp).
add_executable(arm_trajectory tools/arm_trajectory.cpp)
target_link_libraries(arm_trajectory PRIVATE mra_moveit_files)
