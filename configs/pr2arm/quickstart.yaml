# Quick start for the PR2 arm: 6 seeded random problems in the bookshelf scene, MRA* (w1 = 20,
# w2 = 25, DTS) and WA-MR (w = 25) as in the paper's 7D experiment, 20 s per trial; runs in under
# a minute. Reads the PR2 model from ../shared/data (never copied).
# Run: build/bin/mra run configs/pr2arm/quickstart.yaml
name: pr2arm_quickstart
seed: 1
time_limit: 20
output: ../../results/pr2arm_quickstart

domain:
  plugin: pr2arm
  config:
    urdf: ../../../shared/data/pr2/pr2_description/urdf/robot.xml
    packages: {moveit_resources_pr2_description: ../../../shared/data/pr2/pr2_description}
    fixed_joints: pr2_tucked
    scene: scenes/bookshelf.yaml
    collision: {robot_model: meshes}
    resolutions: [3, 9, 27]
    heuristics: [tip_distance, bfs3d]

problems:
  kind: random
  count: 6
  seed: 1
  min_distance: 0.3

planners:
  - {label: MRA*, algorithm: mra, w1: 20, w2: 25, resolutions: ["3", "9", "27"], heuristics: [bfs3d], scheduler: dts}
  - {label: WA-MR, algorithm: wa_mr, weight: 25, resolutions: ["3", "9", "27"], heuristic: bfs3d}

reference: MRA*
pictures:
  planners: [MRA*]
  problems: [0]
