# The MRA* paper's 2D experiment (Table 1, Map2): a StarCraft map from the Moving AI benchmarks
# upscaled to 10000x10000, resolutions 1, 7 and 21, w1 = w2 = 3, round-robin, 100 random
# problems drawn on the coarsest lattice, 120 s per trial. Reads ../shared/data (never copied).
name: paper_2d_map2
seed: 1
time_limit: 120
output: ../../results/paper_2d_map2

domain:
  plugin: grid2d
  config:
    map: ../../../shared/data/movingai/sc1/Octopus.map
    size: [10000, 10000]
    resolutions: [1, 7, 21]

problems: {kind: random, count: 100, seed: 1, lattice: coarsest}

planners:
  - {label: MRA*, algorithm: mra, w1: 3, w2: 3, resolutions: [1, 7, 21], scheduler: round_robin}
  - {label: WA-High, algorithm: wa, weight: 3, resolutions: [1]}
  - {label: WA-Low, algorithm: wa, weight: 3, resolutions: [21]}
  - {label: WA-MR, algorithm: wa_mr, weight: 3, resolutions: [1, 7, 21]}
  - {label: QDTree, algorithm: qdtree, weight: 3}   # the quadtree is its setup phase (setup_s)

reference: MRA*
pictures: {planners: [MRA*, WA-High], problems: [0, 1]}
