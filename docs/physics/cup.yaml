# Issue 13, case 5: a U-shaped part grasped across its right arm with jaw 1 inside the cup; the left
# arm lies in the jaws' strip behind jaw 1's back face and is never touched.
units: mm
part:
  name: cup
  vertices: [[0, 0], [70, 0], [70, 80], [55, 80], [55, 15], [15, 15], [15, 80], [0, 80]]
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5
grasp:
  center: [62.5, 55]
  angle_deg: 0
  opening: 30
uncertainty:
  position_std: 3
  orientation_std_deg: 3
  along_axis_std: 0
evaluation:
  samples: 200
  seed: 1
