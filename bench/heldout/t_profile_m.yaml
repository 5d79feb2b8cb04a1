# Held-out part for the tie-break benchmark (bench/choice_bench.py), never tuned on: a T profile in
# metres, 100 x 20 mm flange, 20 x 60 mm web, chamfered where they meet.
units: m
part:
  name: t_profile
  vertices: [[-0.05, 0], [0.05, 0], [0.05, 0.02], [0.015, 0.02], [0.01, 0.025], [0.01, 0.08], [-0.01, 0.08],
             [-0.01, 0.025], [-0.015, 0.02], [-0.05, 0.02]]
gripper: {jaw_length: 0.06, jaw_thickness: 0.01, max_opening: 0.2, friction: 0.5}
grasp: {angle_deg: 0}
uncertainty: {position_std: 0.004, orientation_std_deg: 5, along_axis_std: 0}
evaluation: {samples: 100, seed: 1}
