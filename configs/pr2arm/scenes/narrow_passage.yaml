# Narrow passage (after the paper's Fig. 7 and Cohen, Chitta & Likhachev, IJRR 2014): a wall
# 0.40 m ahead of the robot (8 cm in front of its base) with one slot, 0.36 m wide and 0.30 m
# high, in front of the right shoulder; behind it a table with a crate on it. Reaching anything
# behind the wall means passing the gripper and the forearm through the slot. Built as four
# boxes around the slot. Frame: base_footprint (x ahead, z up); the right shoulder is at
# (-0.05, -0.188, 0.79).
name: narrow_passage
frame: base_footprint
objects:
  # The slot spans y in [-0.37, -0.01] and z in [0.68, 0.98].
  - {name: wall_below, box: [0.04, 2.00, 0.68], position: [0.42, -0.20, 0.34]}
  - {name: wall_above, box: [0.04, 2.00, 0.82], position: [0.42, -0.20, 1.39]}
  - {name: wall_left,  box: [0.04, 0.81, 0.30], position: [0.42, 0.395, 0.83]}
  - {name: wall_right, box: [0.04, 0.83, 0.30], position: [0.42, -0.785, 0.83]}
  - {name: table,      box: [0.40, 1.00, 0.04], position: [0.75, -0.20, 0.56]}
  - {name: crate,      box: [0.16, 0.20, 0.14], position: [0.80, 0.10, 0.65]}
