# Quick start for MotionBenchMaker's Panda: the first two problems of each of its five scenarios
# (bookshelf_small, bookshelf_tall, box, table_pick, table_under_pick), MRA* and RRT-Connect,
# 5 s per trial; runs in a few seconds. The spherized Panda against the scenes' primitives;
# configs/mbm/panda_<scenario>.yaml run all 100 problems of one scenario with five planners.
# Run: build/bin/mra run configs/mbm/quickstart.yaml
name: mbm_quickstart
seed: 1
time_limit: 5
output: ../../results/mbm_quickstart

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
  folder:
    - ../../../shared/data/mbm/panda/problems/bookshelf_small
    - ../../../shared/data/mbm/panda/problems/bookshelf_tall
    - ../../../shared/data/mbm/panda/problems/box
    - ../../../shared/data/mbm/panda/problems/table_pick
    - ../../../shared/data/mbm/panda/problems/table_under_pick
  count: 2                          # per folder: request0001 and request0002
  in_collision: skip

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"], heuristics: [bfs3d_pose_joints, bfs3d_pose], scheduler: dts}
  - {label: RRT-C, algorithm: rrt_connect}

reference: MRA*
