# pr2arm: the paper's 7-DoF PR2 arm. model/ is the robot (URDF, kinematics, Bullet collision,
# scenes) as a static library; domain/ is the lattice, heuristics and problems, and the plugin.
add_subdirectory(model)
add_subdirectory(domain)
