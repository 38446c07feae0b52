# Anytime planning on the MRA* paper's 2D Map1 (the Moving AI map Expedition upscaled to 10000x10000,
# resolutions 1, 7 and 21, 100 random problems on the coarsest lattice): ARA* against AMRA*, with
# the one-shot planners they start as (WA-High at ARA*'s first epsilon, MRA* at AMRA*'s first w1,
# w2) and A* for the optimum. tests/bench/run_anytime.sh runs it (or a subset) and tabulates it.
# Reads ../shared/data (never copied).
name: anytime_2d_map1
seed: 1
time_limit: 60
output: ../../results/anytime_2d_map1

domain:
  plugin: grid2d
  config:
    map: ../../../shared/data/movingai/sc1/Expedition.map
    size: [10000, 10000]
    resolutions: [1, 7, 21]

problems: {kind: random, count: 100, seed: 1, lattice: coarsest}

planners:
  - {label: ARA*, algorithm: ara, epsilon: 3, epsilon_decrement: 0.5}
  # AMRA*: w1 drops to 1 after the first iteration while w2 falls slowly (as the authors' halving
  # schedules reach w1 = 1 first): at w1 = 1 the coarse queues search their lattices optimally and
  # improve the path cheaply; with both falling by 0.5 no iteration before the last improved it.
  - {label: AMRA*, algorithm: amra, w1: [3, 1], w2: [3, 2, 1.2, 1.1, 1],
     resolutions: [1, 7, 21], scheduler: round_robin}
  # The first iteration of this one is MRA* exactly (anchor g + h0; bound w2).
  - {label: AMRA* flat, algorithm: amra, w1: [3, 1], w2: [3, 2, 1.2, 1.1, 1],
     inflate_anchor: false, resolutions: [1, 7, 21], scheduler: round_robin}
  - {label: MRA*, algorithm: mra, w1: 3, w2: 3, resolutions: [1, 7, 21], scheduler: round_robin}
  - {label: WA-High, algorithm: wa, weight: 3, resolutions: [1]}
  - {label: A*, algorithm: astar}

reference: MRA*
