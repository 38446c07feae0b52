# Industrial (after the paper's Fig. 7 and Cohen, Chitta & Likhachev, IJRR 2014): pipes and
# beams around the right arm. Horizontal pipes cross the workspace at three heights, a diagonal
# pipe and a vertical riser cut it further, an I-beam runs overhead on two columns, and a pump
# with a tank sits on the floor. Frame: base_footprint (x ahead, z up); the right shoulder is at
# (-0.05, -0.188, 0.79).
name: industrial
frame: base_footprint
objects:
  - name: pipe_high
    cylinder: {radius: 0.05, length: 2.4}
    position: [0.50, -0.30, 1.12]
    rpy: [1.5708, 0, 0]
  - name: pipe_middle
    cylinder: {radius: 0.07, length: 2.4}
    position: [0.68, -0.30, 0.68]
    rpy: [1.5708, 0, 0]
  - name: pipe_low
    cylinder: {radius: 0.06, length: 2.4}
    position: [0.50, -0.30, 0.38]
    rpy: [1.5708, 0, 0]
  - name: pipe_diagonal
    cylinder: {radius: 0.045, length: 1.3}
    position: [0.62, -0.45, 0.95]
    rpy: [0.9, 0.5, 0]
  - name: riser
    cylinder: {radius: 0.07, length: 2.0}
    position: [0.55, -0.72, 1.00]
  - {name: valve, sphere: 0.07, position: [0.55, -0.60, 0.68]}
  - {name: beam_web,     box: [0.03, 2.40, 0.16], position: [0.60, -0.30, 1.50]}
  - {name: beam_flange,  box: [0.16, 2.40, 0.02], position: [0.60, -0.30, 1.41]}
  - {name: column_left,  box: [0.12, 0.12, 1.50], position: [0.90, 0.35, 0.75]}
  - {name: column_right, box: [0.12, 0.12, 1.50], position: [0.90, -0.95, 0.75]}
  - {name: pump,         box: [0.30, 0.30, 0.25], position: [0.62, 0.05, 0.125]}
  - name: tank
    cylinder: {radius: 0.18, length: 0.90}
    position: [0.85, -0.45, 0.45]
