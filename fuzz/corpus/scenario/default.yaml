# The bundled default scenario (the quick start runs it): the tape dispenser grasped across its body.
units: mm                       # mm or m; every length below is in this unit
part:
  file: parts/tape_dispenser.yaml   # relative to this file
gripper:
  jaw_length: 60                # along the jaw face
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5                 # jaw-part Coulomb coefficient
grasp:
  center: [75, 30]              # in the part frame
  angle_deg: 0                  # closing-axis direction in the part frame
  opening: 180
uncertainty:
  position_std: 10              # across the closing axis
  orientation_std_deg: 10
  along_axis_std: 0
evaluation:
  samples: 100
  seed: 1
