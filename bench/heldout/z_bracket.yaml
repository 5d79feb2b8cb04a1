# Invented for the breaking-scale benchmark (bench/tiebreak_bench.py), never tuned on: a Z bracket,
# 40 mm and 40 mm flanges 10 mm thick joined by a 10 mm web 60 mm tall.
units: mm
part:
  name: z_bracket
  vertices: [[0, 0], [40, 0], [40, 50], [70, 50], [70, 60], [30, 60], [30, 10], [0, 10]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {angle_deg: 0}
uncertainty: {position_std: 4, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
