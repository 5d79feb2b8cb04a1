# Invented for the lift table (bench/lift_table.cc): a 90 x 90 square turned 45°, gripped near its
# lower corner with friction 1.2, so that the jaw tips pinch the corner with the centroid 39 mm
# past the jaws (the issue's "45° corner pinched").
units: mm
part:
  name: corner
  vertices: [[0, 0], [63.64, 63.64], [0, 127.28], [-63.64, 63.64]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 1.2}
grasp: {center: [0, -5], angle_deg: 0, opening: 120}
uncertainty: {position_std: 5, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
