# Narrow passage (after the paper's Fig. 7 and Cohen, Chitta & Likhachev, IJRR 2014): a wall
# 0.55 m ahead of the robot (0.21 m in front of its base) with one slot, 0.44 m wide and 0.40 m
# high, in front of the right shoulder; behind it a table with a crate on it. Reaching anything
# behind the wall means passing the gripper and the forearm through the slot. Built as four
# boxes around the slot. Frame: base_footprint (x ahead, z up); the right shoulder is at
# (-0.05, -0.188, 0.79).
#
# The goals lie behind the wall 0.62-0.95 m ahead, so the elbow stays in front of it while the
# forearm and gripper thread the slot. A wall further ahead would put the goals at the wrist's
# full reach, where only a nearly straight arm with the elbow inside the slot gets there.
name: narrow_passage
frame: base_footprint
objects:
  # The slot spans y in [-0.41, 0.03] and z in [0.63, 1.03].
  - {name: wall_below, box: [0.04, 2.00, 0.63], position: [0.55, -0.20, 0.315]}
  - {name: wall_above, box: [0.04, 2.00, 0.77], position: [0.55, -0.20, 1.415]}
  - {name: wall_left,  box: [0.04, 0.77, 0.40], position: [0.55, 0.415, 0.83]}
  - {name: wall_right, box: [0.04, 0.79, 0.40], position: [0.55, -0.805, 0.83]}
  - {name: table,      box: [0.40, 1.00, 0.04], position: [0.79, -0.20, 0.56]}
  - {name: crate,      box: [0.16, 0.20, 0.14], position: [0.85, 0.10, 0.65]}
