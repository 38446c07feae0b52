# Round-robin against Dynamic Thompson Sampling on the paper's 2D set (Map1 of configs/, 10000x10000).
name: bench_schedulers_2d
seed: 1
time_limit: 120
output: ../../results/bench/schedulers_2d
domain:
  plugin: grid2d
  config: {map: ../../../shared/data/movingai/sc1/Expedition.map, size: [10000, 10000], resolutions: [1, 7, 21]}
problems: {kind: random, count: 100, seed: 1, lattice: coarsest}
planners:
  - {label: MRA*-RR, algorithm: mra, w1: 3, w2: 3, scheduler: round_robin}
  - {label: MRA*-DTS, algorithm: mra, w1: 3, w2: 3, scheduler: dts, scheduler_config: {C: 10}}
reference: MRA*-RR
