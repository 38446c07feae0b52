# The paper's 7D experiment (Du, Islam & Likhachev, AAAI 2020, "7D Space Planning Results",
# Table 2) in our narrow_passage scene: a wall 0.55 m ahead with one 0.44 x 0.40 m slot; goals behind it
# (scenes/narrow_passage.yaml; docs/pr2arm.md says how it was built). The PR2's right arm, 7 joints,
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
# Run: build/bin/mra run configs/pr2arm/narrow_passage.yaml
name: pr2arm_narrow_passage
seed: 1
time_limit: 10
output: /tmp/armheur/out-n_bpj02

domain:
  plugin: pr2arm
  config:
    urdf: ../../../shared/data/pr2/pr2_description/urdf/robot.xml
    packages: {moveit_resources_pr2_description: ../../../shared/data/pr2/pr2_description}
    fixed_joints: pr2_default       # torso down, head ahead, the left arm folded at its side
    scene: scenes/narrow_passage.yaml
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
    heuristics: [pose_distance, bfs3d_pose_joints]
    goal_joints_weight: 0.2
    orientation_weight: 0.5         # bfs3d_pose = bfs3d + 0.5 x the orientation error (radians)
    workspace: {voxel_size: 0.02, inflation: 0.04}
    goal_tolerance: {position: 0.015, orientation: 0.05}
    snap: {distance: 0.3}

problems:
  kind: list
  problems:
    - {start: [-81, 0, 27, -81, 27, -81, 54], goal: {position: [0.6968, -0.1957, 0.6899], rpy: [0.1662, -2.9036, 1.7074]}}  # problem 2
    - {start: [-81, 0, 27, -27, 135, -27, -81], goal: {position: [0.7367, -0.3499, 0.8944], rpy: [1.3320, -1.7436, 0.3339]}}  # problem 20
    - {start: [-81, 0, 0, -81, -135, -108, 27], goal: {position: [0.7351, -0.3024, 0.9727], rpy: [1.2159, -1.9957, 2.1563]}}  # problem 23
    - {start: [-54, 27, 27, -108, 54, -81, 0], goal: {position: [0.7521, -0.2754, 0.7995], rpy: [1.9079, -1.0651, 2.1146]}}  # problem 29
    - {start: [27, 27, -27, -108, -108, -27, -27], goal: {position: [0.7286, -0.2796, 0.9588], rpy: [-1.2787, -0.1604, 1.5528]}}  # problem 40
    - {start: [27, 27, 0, -108, -27, -108, 135], goal: {position: [0.6850, -0.2234, 0.6824], rpy: [-1.5799, -0.0913, 1.5288]}}  # problem 41
    - {start: [27, 27, 0, -108, 54, -108, 108], goal: {position: [0.7604, -0.1887, 0.7482], rpy: [-2.8832, 0.4531, 0.1565]}}  # problem 43
    - {start: [-54, 0, 27, -27, -54, -108, 162], goal: {position: [0.7531, -0.1166, 0.8057], rpy: [1.8188, -0.4082, 0.5941]}}  # problem 46
    - {start: [27, 0, 27, -108, 54, -108, -108], goal: {position: [0.7422, -0.1226, 0.9665], rpy: [2.7902, -3.0279, 1.7781]}}  # problem 48
    - {start: [-54, 0, 0, -54, 162, -108, -135], goal: {position: [0.7098, -0.2772, 0.7111], rpy: [-0.5126, -0.2409, 1.8857]}}  # problem 49
    - {start: [27, 27, 0, -108, -108, -81, -135], goal: {position: [0.7061, -0.1681, 0.7566], rpy: [2.4755, 3.0318, 2.8836]}}  # problem 60
    - {start: [27, 0, -54, -81, -81, -81, -27], goal: {position: [0.7524, -0.2276, 0.8915], rpy: [-0.7480, -0.9808, 0.2696]}}  # problem 69

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"], heuristics: [bfs3d_pose_joints], scheduler: dts}

reference: MRA*
