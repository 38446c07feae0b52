# The paper's 7D experiment (Du, Islam & Likhachev, AAAI 2020, "7D Space Planning Results",
# Table 2) in our bookshelf scene: a shelf of eight narrow compartments
# (scenes/bookshelf.yaml; docs/pr2arm.md says how it was built). The PR2's right arm, 7 joints,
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
# Run: build/bin/mra run configs/pr2arm/bookshelf.yaml
name: pr2arm_bookshelf
seed: 1
time_limit: 10
output: /tmp/armheur/out-b_mix01

domain:
  plugin: pr2arm
  config:
    urdf: ../../../shared/data/pr2/pr2_description/urdf/robot.xml
    packages: {moveit_resources_pr2_description: ../../../shared/data/pr2/pr2_description}
    fixed_joints: pr2_default       # torso down, head ahead, the left arm folded at its side
    scene: scenes/bookshelf.yaml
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
    heuristics: [pose_distance, bfs3d_pose, bfs3d_pose_joints]
    goal_joints_weight: 0.1
    orientation_weight: 0.5         # bfs3d_pose = bfs3d + 0.5 x the orientation error (radians)
    workspace: {voxel_size: 0.02, inflation: 0.04}
    goal_tolerance: {position: 0.015, orientation: 0.05}
    snap: {distance: 0.3}

problems:
  kind: list
  problems:
    - {start: [-54, 0, 0, -81, -27, -81, 54], goal: {position: [0.4792, -0.4716, 0.5529], rpy: [2.0376, 0.5455, 0.2035]}}  # problem 1
    - {start: [-81, 0, 27, -27, 108, -108, 135], goal: {position: [0.5685, -0.6611, 0.8490], rpy: [-1.5938, -0.7152, 0.8347]}}  # problem 4
    - {start: [-54, 0, 27, -81, -162, -108, 135], goal: {position: [0.5962, -0.4688, 0.5370], rpy: [-3.0493, -2.7764, 2.3565]}}  # problem 7
    - {start: [-54, 0, 0, -81, 162, -27, 162], goal: {position: [0.6074, 0.1692, 0.5315], rpy: [2.9004, 2.8305, 1.6759]}}  # problem 13
    - {start: [-54, 27, 27, -81, 81, -108, 54], goal: {position: [0.5229, -0.4569, 0.4977], rpy: [-1.0828, -2.9201, 2.8457]}}  # problem 15
    - {start: [-54, 0, -162, -81, -162, -108, 162], goal: {position: [0.5761, -0.5977, 0.8712], rpy: [2.7103, 0.1477, 0.6490]}}  # problem 17
    - {start: [-54, 27, 27, -81, -27, -81, -135], goal: {position: [0.6308, -0.6096, 0.8174], rpy: [2.2363, -2.0987, 2.8606]}}  # problem 20
    - {start: [-81, 0, 0, -54, -108, -54, -54], goal: {position: [0.6120, 0.0170, 0.4780], rpy: [-0.0706, -1.0119, 0.0761]}}  # problem 33
    - {start: [-54, 0, -189, -54, 27, -81, -162], goal: {position: [0.5756, -0.6349, 0.9021], rpy: [1.9782, 2.8209, 2.6117]}}  # problem 35
    - {start: [-81, 0, -189, -108, -27, -54, 27], goal: {position: [0.5482, -0.6333, 0.5864], rpy: [1.8989, 0.7249, 0.0153]}}  # problem 37
    - {start: [-54, 0, 27, -54, 162, -54, 27], goal: {position: [0.5998, 0.1445, 0.5794], rpy: [2.9139, -2.9065, 2.1149]}}  # problem 41
    - {start: [-81, 0, 27, -27, -108, -81, 162], goal: {position: [0.5890, -0.6974, 0.8392], rpy: [-0.5841, -2.3118, 3.0135]}}  # problem 50
    - {start: [-81, 0, -189, -108, 54, -81, -81], goal: {position: [0.5610, -0.7041, 0.9536], rpy: [0.3386, 2.4785, 2.7335]}}  # problem 52
    - {start: [-54, 0, 0, -54, 81, -54, -81], goal: {position: [0.5884, -0.4308, 0.5792], rpy: [-0.1649, -2.9316, 2.2195]}}  # problem 54
    - {start: [-54, 0, -189, -54, -27, -108, -54], goal: {position: [0.5407, -0.5748, 0.9111], rpy: [0.0375, -0.0314, 0.3269]}}  # problem 57
    - {start: [-54, 27, 27, -81, 0, -27, 0], goal: {position: [0.4993, -0.4420, 0.5378], rpy: [2.2613, -3.1148, 1.6593]}}  # problem 59
    - {start: [-54, 27, -189, -81, -108, -81, 162], goal: {position: [0.5736, -0.6365, 0.9268], rpy: [-1.6662, 2.9295, 2.6346]}}  # problem 64
    - {start: [-81, 0, -189, -54, -135, -81, -162], goal: {position: [0.4845, -0.4865, 0.9086], rpy: [-0.9023, 0.5279, 0.5089]}}  # problem 66

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"], heuristics: [bfs3d_pose, bfs3d_pose_joints], scheduler: dts}

reference: MRA*
