# The paper's other baselines beside MRA* on the generated 1024x1024 map: RRT-Connect and RRT*
# through OMPL (mra.continuous_space/1) and QDTree (mra.grid_occupancy/1). Small: 10 problems.
# Run: build/bin/mra run configs/baselines/grid2d_baselines.yaml
name: grid2d_baselines
seed: 1
time_limit: 30
output: ../../results/grid2d_baselines

domain:
  plugin: grid2d
  config:
    map: ../maps/quickstart.map
    resolutions: [1, 7, 21]

problems:
  kind: random
  count: 10
  seed: 7
  lattice: coarsest

planners:
  - {label: MRA*, algorithm: mra, w1: 3, w2: 3, resolutions: [1, 7, 21]}
  - {label: RRT-Connect, algorithm: rrt_connect}
  - {label: RRT*, algorithm: rrt_star}          # first solution, as in the paper
  - {label: QDTree, algorithm: qdtree, weight: 3}

reference: MRA*
