# Issue 13, case 1: the bundled tape dispenser grasped at (75, 60) mm, 180°, at the paper's smallest
# uncertainty (0.055·d, 5°).
units: mm
part:
  file: ../../configs/parts/tape_dispenser.yaml
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5
grasp:
  center: [75, 60]
  angle_deg: 180
  opening: 180
uncertainty:
  position_std: 8.3
  orientation_std_deg: 5
  along_axis_std: 0
evaluation:
  samples: 400
  seed: 1
