# Invented for the lift table (bench/lift_table.cc): a 160 x 16 bar gripped across its width 45 mm
# from its centre, so that the weight hangs off the grip line; under wide uncertainty its end slips
# between the jaw tips.
units: mm
part:
  name: long_bar
  vertices: [[0, 0], [160, 0], [160, 16], [0, 16]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {center: [125, 8], angle_deg: 90, opening: 60}
uncertainty: {position_std: 5, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
