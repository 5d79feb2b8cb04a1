# Invented for the breaking-scale benchmark (bench/tiebreak_bench.py), never tuned on: a trapezoid
# plate, 90 mm base, 35 mm tall, with a 10 x 10 mm notch in its top off centre.
units: mm
part:
  name: notched_trapezoid
  vertices: [[0, 0], [90, 0], [70, 35], [40, 35], [40, 25], [30, 25], [30, 35], [15, 35]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {angle_deg: 0}
uncertainty: {position_std: 4, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
