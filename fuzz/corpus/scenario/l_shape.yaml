# The L-shape, closed along x through its centroid (38.33, 28.33).
units: mm
part:
  file: parts/l_shape.yaml
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5
grasp:
  center: [38.333, 28.333]              # the part's centroid
  angle_deg: 0
  opening: 160
uncertainty:
  position_std: 10
  orientation_std_deg: 10
  along_axis_std: 0
evaluation:
  samples: 100
  seed: 1
