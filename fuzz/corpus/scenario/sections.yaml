part:
  name: square
  vertices: [[0, 0], [50, 0], [50, 50], [0, 50]]
gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}
grasp: {center: [25, 25], angle_deg: 30, opening: 120}
uncertainty: {position_std: 5, orientation_std_deg: 10}
evaluation: {samples: 10, seed: 3}
simulation: {accuracy: reference, step_scale: 2, max_steps: 100}
candidates: {angle_step_deg: 30, offsets: 3, clearance: 5}
planner: {policy: lucb, budget: 1000, certify: true, epsilon: 0.05, delta: 0.1, batch: 8}
refine: {algorithm: LN_BOBYQA, max_evaluations: 10, samples: 50, angle_deg_bounds: [-5, 5]}
plan: {refine: true, validation_samples: 2000, top: 3}
