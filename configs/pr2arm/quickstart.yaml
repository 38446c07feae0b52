# Quick start for the PR2 arm: 4 seeded random problems in the bookshelf scene, MRA* (w1 = 20,
# w2 = 25, DTS) and WA-MR (w = 25) as in the paper's 7D experiment, 5 s per trial; runs in under
# a minute. Reads the PR2 model from ../shared/data (never copied).
# Run: build/bin/mra run configs/pr2arm/quickstart.yaml
name: pr2arm_quickstart
seed: 1
time_limit: 5
output: ../../results/pr2arm_quickstart

domain:
  plugin: pr2arm
  config:
    urdf: ../../../shared/data/pr2/pr2_description/urdf/robot.xml
    packages: {moveit_resources_pr2_description: ../../../shared/data/pr2/pr2_description}
    fixed_joints: pr2_default
    scene: scenes/bookshelf.yaml
    # The SMPL sphere model, as the paper's SMPL planner used; `meshes` checks Bullet convex hulls
    # of the URDF's meshes instead.
    collision:
      robot_model: spheres
      spheres: ../../../shared/data/pr2/sbpl_collision_models/smpl_collision_model_pr2.yaml
      padding: 0.028                # >= the largest sweep radius (1.045 m, the spheres' surfaces)
                                    # x motion_step / 2: no collision between the samples of a
                                    # motion can be missed
    resolutions: [3, 9, 27]
    heuristics: [pose_distance, bfs3d_pose]
    orientation_weight: 0.5         # bfs3d_pose = bfs3d + 0.5 x the orientation error (radians)

problems:
  kind: random
  count: 4
  seed: 1
  min_distance: 0.3
  start_region: {min: [-1.0, -1.5, 0.0], max: [0.44, 1.0, 2.0]}   # tips in front of the shelf
  goal_region: {min: [0.47, -0.88, 0.0], max: [0.80, 0.28, 1.42]}   # and inside it

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"], heuristics: [bfs3d_pose], scheduler: dts}
  - {label: WA-MR, algorithm: wa_mr, weight: 25, resolutions: ["3", "9", "27"], heuristic: bfs3d_pose}

reference: MRA*
pictures:
  planners: [MRA*]
  problems: [0]
