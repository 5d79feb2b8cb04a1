part:
  name: square
  vertices: [[0, 0], [50, 0], [50, 50], [0, 50]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {center: [25, 25], angle_deg: 30, opening: 120}
uncertainty: {position_std: 5, orientation_std_deg: 10}
evaluation: {samples: 10, seed: 3}
