# Issue 30's case for the breaking-scale benchmark (bench/tiebreak_bench.py): the notched L bracket of
# bench/heldout/notched_bracket.yaml planned at 3 mm / 5°, where 11 grasps tied at 1.000 and the old
# tie-break picked one that falls to 0.954 at 8 mm / 10°.
units: mm
part:
  name: notched_bracket
  vertices: [[0, 0], [35, 0], [35, 5], [45, 5], [45, 0], [80, 0], [80, 15], [15, 15], [15, 60], [0, 60]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {angle_deg: 0}
uncertainty: {position_std: 3, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
