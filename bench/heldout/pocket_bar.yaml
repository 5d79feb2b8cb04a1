# Held-out part for the tie-break benchmark (bench/choice_bench.py), never tuned on: a 120 x 30 bar
# with a 30 mm wide, 20 mm deep pocket cut into one long side.
units: mm
part:
  name: pocket_bar
  vertices: [[0, 0], [120, 0], [120, 30], [75, 30], [75, 10], [45, 10], [45, 30], [0, 30]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {angle_deg: 0}
uncertainty: {position_std: 4, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
