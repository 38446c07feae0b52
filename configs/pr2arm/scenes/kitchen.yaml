# Kitchen (after the paper's Fig. 7 and Cohen, Chitta & Likhachev, IJRR 2014): a counter with
# base cabinets in front of the robot, wall cabinets above it (open-fronted, with a middle
# shelf and a divider), the wall behind, a fridge to the right, and a kettle and a bowl on the
# counter. Heights are for a PR2 with its torso down (right shoulder at z = 0.79): the counter
# top at 0.74 m, the wall cabinets from 1.15 m. Frame: base_footprint (x ahead, z up).
name: kitchen
frame: base_footprint
objects:
  - {name: counter_top,      box: [0.50, 1.80, 0.04], position: [0.70, -0.30, 0.72]}
  - {name: base_cabinets,    box: [0.45, 1.80, 0.70], position: [0.725, -0.30, 0.35]}
  - {name: wall,             box: [0.05, 2.40, 2.20], position: [0.975, -0.30, 1.10]}
  - {name: cabinet_bottom,   box: [0.35, 1.10, 0.03], position: [0.775, -0.30, 1.165]}
  - {name: cabinet_shelf,    box: [0.35, 1.10, 0.03], position: [0.775, -0.30, 1.415]}
  - {name: cabinet_top,      box: [0.35, 1.10, 0.03], position: [0.775, -0.30, 1.665]}
  - {name: cabinet_left,     box: [0.35, 0.03, 0.53], position: [0.775, 0.235, 1.415]}
  - {name: cabinet_right,    box: [0.35, 0.03, 0.53], position: [0.775, -0.835, 1.415]}
  - {name: cabinet_divider,  box: [0.35, 0.03, 0.53], position: [0.775, -0.300, 1.415]}
  - {name: fridge,           box: [0.70, 0.60, 1.80], position: [0.65, -1.25, 0.90]}
  - name: kettle
    cylinder: {radius: 0.08, length: 0.22}
    position: [0.62, -0.02, 0.85]
  - {name: bowl, sphere: 0.08, position: [0.62, -0.58, 0.80]}
