# Bookshelf (after the paper's Fig. 7 and Cohen, Chitta & Likhachev, IJRR 2014): a shelf of
# eight compartments 0.32 m high and 0.57 m wide in front of the right arm, its front face 0.45 m
# ahead of the robot. Board layout after SBPL's example.env (a PR2 bookshelf as boxes), re-placed
# so the compartments lie within the right wrist's reach with the torso down, and given a middle
# divider so every opening is narrow. Frame: base_footprint (x ahead, z up); the right shoulder is
# at (-0.05, -0.188, 0.79).
name: bookshelf
frame: base_footprint
objects:
  - {name: left_side,   box: [0.35, 0.03, 1.43], position: [0.625, 0.285, 0.715]}
  - {name: right_side,  box: [0.35, 0.03, 1.43], position: [0.625, -0.885, 0.715]}
  - {name: divider,     box: [0.35, 0.03, 1.43], position: [0.625, -0.300, 0.715]}
  - {name: back,        box: [0.03, 1.20, 1.43], position: [0.815, -0.300, 0.715]}
  - {name: bottom,      box: [0.35, 1.20, 0.03], position: [0.625, -0.300, 0.015]}
  - {name: shelf_1,     box: [0.35, 1.20, 0.03], position: [0.625, -0.300, 0.365]}
  - {name: shelf_2,     box: [0.35, 1.20, 0.03], position: [0.625, -0.300, 0.715]}
  - {name: shelf_3,     box: [0.35, 1.20, 0.03], position: [0.625, -0.300, 1.065]}
  - {name: top,         box: [0.35, 1.20, 0.03], position: [0.625, -0.300, 1.415]}
  # Books: the compartments are not empty.
  - {name: books_a,     box: [0.22, 0.12, 0.24], position: [0.69, 0.17, 0.85]}
  - {name: books_b,     box: [0.22, 0.09, 0.22], position: [0.69, -0.78, 0.49]}
  - {name: box_file,    box: [0.25, 0.14, 0.20], position: [0.68, -0.45, 1.18]}
