# The triangle, closed along y through its centroid (50, 26.67): one jaw on the base, one on the apex.
units: mm
part:
  file: parts/triangle.yaml
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5
grasp:
  center: [50, 26.667]              # the part's centroid
  angle_deg: 90
  opening: 120
uncertainty:
  position_std: 10
  orientation_std_deg: 10
  along_axis_std: 0
evaluation:
  samples: 100
  seed: 1
