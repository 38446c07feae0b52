# MotionBenchMaker's Panda, scenario 'bookshelf_tall': its 100 problems (MoveIt planning scenes and
# motion plan requests with joint goals, ../shared/data/mbm/panda/problems/bookshelf_tall), the spherized
# Panda against the scenes' primitives, every planner on the same collision checker. 10 s per
# trial. docs/arm.md explains every domain key and how these values were chosen.
# Run: build/bin/mra run configs/mbm/panda_bookshelf_tall.yaml   (tests/bench/run_mbm.sh runs all five)
name: panda_bookshelf_tall
seed: 1
time_limit: 10
output: ../../results/mbm_panda_bookshelf_tall

domain:
  plugin: arm
  config:
    urdf: ../../../shared/data/mbm/panda/panda.urdf
    packages: {meshes: ../../../shared/data/mbm/panda/meshes}
    srdf: ../../../shared/data/mbm/panda/panda.srdf
    group: panda_arm                # the SRDF's chain panda_link0 -> panda_link8, 7 joints
    collision:
      robot_model: meshes           # the collision URDF's elements as they are: here spheres
      urdf: ../../../shared/data/mbm/panda/panda_spherized.urdf
      padding: 0                    # MotionBenchMaker's starts and goals touch within mm
    resolutions: [3, 9, 27]         # degrees
    motion_step: 1                  # degrees between collision checks along a motion
    heuristics: [goal_joints, bfs3d_pose_joints, bfs3d_pose]
    workspace: {voxel_size: 0.06, inflation: 0.06, min: [-1, -1, -1], max: [1, 1, 1.5]}
    snap: {joint_distance: 5.0}     # radians (Manhattan) from the goal: try the straight motion

problems:
  kind: moveit
  folder: ../../../shared/data/mbm/panda/problems/bookshelf_tall
  in_collision: skip                # leave out (and log) a start or goal the spheres find touching

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"], heuristics: [bfs3d_pose_joints, bfs3d_pose], scheduler: dts}
  - {label: WA-MR, algorithm: wa_mr, weight: 25, resolutions: ["3", "9", "27"], heuristic: bfs3d_pose_joints}
  - {label: WA*, algorithm: wa, weight: 25, resolutions: ["3"], heuristic: bfs3d_pose_joints}
  - {label: RRT-C, algorithm: rrt_connect}
  - {label: RRT*, algorithm: rrt_star}

reference: MRA*
