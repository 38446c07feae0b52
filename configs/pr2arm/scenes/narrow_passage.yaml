# Narrow passage (after the paper's Fig. 7 and Cohen, Chitta & Likhachev, IJRR 2014): a wall
# 0.50 m ahead of the robot with one slot, 0.30 m wide and 0.26 m high, in front of the right
# shoulder; behind it a table with a box on it. Reaching anything behind the wall means passing
# the gripper and the forearm through the slot. Built as four boxes around the slot. Frame:
# base_footprint (x ahead, z up); the right shoulder is at (-0.05, -0.188, 0.79).
name: narrow_passage
frame: base_footprint
objects:
  # The slot spans y in [-0.34, -0.04] and z in [0.72, 0.98].
  - {name: wall_below, box: [0.04, 2.00, 0.72], position: [0.52, -0.20, 0.36]}
  - {name: wall_above, box: [0.04, 2.00, 0.82], position: [0.52, -0.20, 1.39]}
  - {name: wall_left,  box: [0.04, 0.84, 0.26], position: [0.52, 0.38, 0.85]}
  - {name: wall_right, box: [0.04, 0.86, 0.26], position: [0.52, -0.77, 0.85]}
  - {name: table,      box: [0.40, 1.00, 0.04], position: [0.80, -0.20, 0.62]}
  - {name: crate,      box: [0.16, 0.20, 0.14], position: [0.85, 0.05, 0.71]}
