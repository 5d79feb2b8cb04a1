# The 60 x 60 square, closed along x through its centre.
units: mm
part:
  file: parts/square.yaml
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5
grasp:
  center: [30, 30]              # the part's centroid
  angle_deg: 0
  opening: 120
uncertainty:
  position_std: 10
  orientation_std_deg: 10
  along_axis_std: 0
evaluation:
  samples: 100
  seed: 1
