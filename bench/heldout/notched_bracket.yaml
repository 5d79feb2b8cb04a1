# Held-out part for the tie-break benchmark (bench/choice_bench.py), never tuned on: an L bracket with
# 15 mm legs and a 10 x 5 mm notch under its foot.
units: mm
part:
  name: notched_bracket
  vertices: [[0, 0], [35, 0], [35, 5], [45, 5], [45, 0], [80, 0], [80, 15], [15, 15], [15, 60], [0, 60]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {angle_deg: 0}
uncertainty: {position_std: 4, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
