# Anytime planning on the PR2 arm's narrow_passage scene (the domain of configs/pr2arm/narrow_passage.yaml):
# AMRA* from MRA*'s weights down to 1 against MRA* and ARA*. Reads ../shared/data (never copied).
name: anytime_pr2arm_narrow_passage
seed: 1
time_limit: 60
output: ../../results/anytime_pr2arm_narrow_passage

domain:
  plugin: pr2arm
  config:
    urdf: ../../../shared/data/pr2/pr2_description/urdf/robot.xml
    packages: {moveit_resources_pr2_description: ../../../shared/data/pr2/pr2_description}
    fixed_joints: pr2_default       # torso down, head ahead, the left arm folded at its side
    scene: ../pr2arm/scenes/narrow_passage.yaml
    # The SMPL sphere model, as the paper's SMPL planner used; `meshes` checks Bullet convex hulls
    # of the URDF's meshes instead.
    collision:
      robot_model: spheres
      spheres: ../../../shared/data/pr2/sbpl_collision_models/smpl_collision_model_pr2.yaml
      padding: 0.028                # >= the largest sweep radius (1.045 m, the spheres' surfaces)
                                    # x motion_step / 2: no collision between the samples of a
                                    # motion can be missed
    resolutions: [3, 9, 27]         # degrees; the paper's M_high, M_middle, M_low
    motion_step: 3                  # degrees between collision checks along an edge
    heuristics: [pose_distance, bfs3d_pose_joints, bfs3d_pose, bfs3d_pose_elbow]
    goal_joints_weight: 0.1         # bfs3d_pose_joints = bfs3d_pose + 0.1 x the joint distance to
                                    # the nearest free IK solution of the goal pose
    elbow_weight: 1                 # bfs3d_pose_elbow = bfs3d_pose + 1 x the elbow's workspace
                                    # distance to the nearest goal solution's elbow / 0.821 m,
                                    # with the tip within elbow_radius (0.3 m) of the goal
    orientation_weight: 0.5         # bfs3d_pose = bfs3d + 0.5 x the orientation error (radians)
    # The tip frame's Dijkstra keeps 12 cm from the scene: room for the forearm (its largest
    # sphere 7.5 cm, plus the padding) along the path it guides the wrist on. Of 4-16 cm it needs
    # the fewest expansions over the four scenes; 16 cm closes the bookshelf's compartments.
    workspace: {voxel_size: 0.02, inflation: 0.12}
    goal_tolerance: {position: 0.015, orientation: 0.05}
    snap: {distance: 0.3}

problems:
  kind: random
  count: 70
  seed: 1
  min_distance: 0.3                 # metres between the start's and the goal's tip
  start_region: {min: [-1.0, -1.5, 0.55], max: [0.45, 1.0, 1.20]}  # tips in front of the wall, near the slot's height
  goal_region: {min: [0.62, -0.60, 0.60], max: [0.95, 0.20, 1.10]}  # tips behind it

planners:
  # AMRA*: the anchor on pose_distance (heuristic 0) and one queue per resolution and bfs3d
  # heuristic, from MRA*'s weights (w1 20, w2 25) down to 1. The anchor is not inflated and DTS
  # draws MRA*'s random numbers (seed_label), so the first iteration is the MRA* below exactly
  # (bound w2); with its own seed DTS would choose other queues.
  - {label: AMRA*-flat, algorithm: amra, inflate_anchor: false, seed_label: MRA*,
     w1: [20, 10, 5, 3, 2, 1.5, 1], w2: [25, 10, 5, 3, 2, 1.5, 1],
     resolutions: ["3", "9", "27"], heuristics: [bfs3d_pose, bfs3d_pose_joints, bfs3d_pose_elbow],
     scheduler: dts}
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"],
     heuristics: [bfs3d_pose, bfs3d_pose_joints, bfs3d_pose_elbow], scheduler: dts}
  # ARA* on the finest resolution and the bfs3d heuristic (inadmissible: no bound is claimed).
  - {label: ARA*, algorithm: ara, epsilon: [25, 10, 5, 3, 2, 1.5, 1], resolutions: ["3"],
     heuristic: bfs3d_pose}
reference: MRA*
