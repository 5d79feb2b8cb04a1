# Issue 13, case 4: jaw 2's lower tip on a sloping edge (26.6° from the closing axis' normal) while
# the left edge lies flush on jaw 1.
units: mm
part:
  name: trapezoid
  vertices: [[0, 0], [60, 0], [30, 60], [0, 60]]
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.8
grasp:
  center: [30, 45]
  angle_deg: 0
  opening: 100
