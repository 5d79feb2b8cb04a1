# The 120 x 40 rectangle, closed across its short side (jaw faces along its length).
units: mm
part:
  file: parts/rectangle.yaml
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5
grasp:
  center: [60, 20]              # the part's centroid
  angle_deg: 90
  opening: 100
uncertainty:
  position_std: 10
  orientation_std_deg: 10
  along_axis_std: 0
evaluation:
  samples: 100
  seed: 1
