# Invented for the breaking-scale benchmark (bench/tiebreak_bench.py), never tuned on: a U channel,
# 60 x 40 mm outside, 10 mm walls.
units: mm
part:
  name: u_channel
  vertices: [[0, 0], [60, 0], [60, 40], [50, 40], [50, 10], [10, 10], [10, 40], [0, 40]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {angle_deg: 0}
uncertainty: {position_std: 4, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
