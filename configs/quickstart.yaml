# Quick start: MRA* against the paper's search baselines on a 1024x1024 map that this project
# generates itself (scripts/make_quickstart_map.py), with narrow passages and cul-de-sacs.
# Needs nothing from ../shared.  Run: scripts/demo.sh   (or: build/bin/mra run configs/quickstart.yaml)
name: quickstart
seed: 1
time_limit: 30            # seconds per trial
output: ../results/quickstart   # relative to this file

domain:
  plugin: grid2d
  config:
    map: maps/quickstart.map
    resolutions: [1, 7, 21]

problems:
  kind: random
  count: 30
  seed: 7
  lattice: coarsest       # starts and goals on the coarsest lattice, as AMRA* draws them

planners:
  - {label: MRA*, algorithm: mra, w1: 3, w2: 3, resolutions: [1, 7, 21], scheduler: round_robin}
  - {label: WA-High, algorithm: wa, weight: 3, resolutions: [1]}
  - {label: WA-Low, algorithm: wa, weight: 3, resolutions: [21]}
  - {label: WA-MR, algorithm: wa_mr, weight: 3, resolutions: [1, 7, 21]}
  - {label: A*, algorithm: astar, resolutions: [1]}

reference: MRA*
pictures:
  planners: [MRA*, WA-High]
  problems: [0]
