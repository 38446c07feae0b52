# The paper's 7D experiment (Du, Islam & Likhachev, AAAI 2020, "7D Space Planning Results",
# Table 2) in our kitchen scene: a counter with base and wall cabinets, a fridge, a kettle and a bowl
# (scenes/kitchen.yaml; docs/pr2arm.md says how it was built). The PR2's right arm, 7 joints,
# on the 3/9/27-degree joint lattice with the IK snap; MRA* with w1 = 20, w2 = 25 and the DTS
# scheduler as in the paper, MRA* with round-robin beside it, and WA-MR with w = 25; 70 seeded
# random problems. Reads the PR2 model from ../shared/data (never copied).
#
# Every inadmissible queue orders by the workspace Dijkstra heuristic plus the tip's orientation
# error (bfs3d_pose; the paper's bfs3d guides the position only, and without the orientation
# term most searches stall with the tip at the goal and the wrist turned wrong, docs/pr2arm.md);
# the anchor orders by heuristic 0, the admissible pose_distance, so the cost bound w2 (25 x the
# anchor space's optimum) holds. To run the anchor on the inadmissible heuristic too (the
# paper's setting, with no bound), list heuristics: [bfs3d_pose, pose_distance] in the domain
# config; for the paper's position-only heuristic, [tip_distance, bfs3d] and bfs3d.
#
# Run: build/bin/mra run configs/pr2arm/kitchen.yaml
name: pr2arm_kitchen
seed: 1
time_limit: 10
output: /tmp/armheur/out-k_gj1

domain:
  plugin: pr2arm
  config:
    urdf: ../../../shared/data/pr2/pr2_description/urdf/robot.xml
    packages: {moveit_resources_pr2_description: ../../../shared/data/pr2/pr2_description}
    fixed_joints: pr2_default       # torso down, head ahead, the left arm folded at its side
    scene: scenes/kitchen.yaml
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
    heuristics: [pose_distance, bfs3d_pose, goal_joints]
    orientation_weight: 0.5         # bfs3d_pose = bfs3d + 0.5 x the orientation error (radians)
    workspace: {voxel_size: 0.02, inflation: 0.04}
    goal_tolerance: {position: 0.015, orientation: 0.05}
    snap: {distance: 0.3}

problems:
  kind: list
  problems:
    - {start: [-54, 0, -27, -108, 0, -27, 162], goal: {position: [0.2770, -0.5678, 0.2379], rpy: [-2.7414, -0.1548, 2.7280]}}  # problem 22
    - {start: [-54, 27, 27, -108, 81, -27, 0], goal: {position: [0.2841, -0.7259, 0.4582], rpy: [2.0242, -2.6333, 2.4577]}}  # problem 23
    - {start: [-54, 27, 27, -108, 0, -81, 162], goal: {position: [0.3322, -0.6425, 0.5777], rpy: [0.6094, 1.8094, 1.1798]}}  # problem 32
    - {start: [-54, 27, -189, -27, 27, -54, 0], goal: {position: [0.1068, -0.9032, 1.0709], rpy: [1.6592, 2.6870, 0.5501]}}  # problem 37
    - {start: [-54, 27, 0, -81, 0, -54, 108], goal: {position: [0.1522, -0.7131, 0.5885], rpy: [1.5325, 0.5626, 0.4570]}}  # problem 40
    - {start: [-54, 0, 0, -81, -81, -108, -108], goal: {position: [0.0927, -0.8063, 0.5277], rpy: [-2.6558, -0.0483, 2.8870]}}  # problem 43
    - {start: [-54, 0, 0, -108, 81, -108, -135], goal: {position: [0.2414, -0.4915, 0.6024], rpy: [1.0955, 2.3987, 2.4412]}}  # problem 65

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, queues: [{resolution: "3", heuristic: bfs3d_pose}, {resolution: "9", heuristic: bfs3d_pose}, {resolution: "27", heuristic: bfs3d_pose}, {resolution: "3", heuristic: goal_joints}], scheduler: dts}

reference: MRA*
