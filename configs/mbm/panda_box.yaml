name: panda_box
seed: 1
time_limit: 10
output: ../../results/mbm_panda_box

domain:
  plugin: arm
  config:
    urdf: ../../../shared/data/mbm/panda/panda.urdf
    packages: {meshes: ../../../shared/data/mbm/panda/meshes}
    srdf: ../../../shared/data/mbm/panda/panda.srdf
    group: panda_arm
    collision:
      urdf: ../../../shared/data/mbm/panda/panda_spherized.urdf
      padding: 0
    resolutions: [3, 9, 27]
    motion_step: 1
    heuristics: [goal_joints, bfs3d_pose_joints, bfs3d_pose]
    workspace: {voxel_size: 0.04, inflation: 0.04, min: [-1, -1, -1], max: [1, 1, 1.5]}
    snap: {joint_distance: 1.0}

problems:
  kind: moveit
  folder: ../../../shared/data/mbm/panda/problems/box
  count: 5

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"], heuristics: [bfs3d_pose_joints, bfs3d_pose], scheduler: dts}
  - {label: RRT-C, algorithm: rrt_connect}

reference: MRA*
