# The paper's sensing-accuracy experiment (Kehoe et al. 2014, Fig. 2) on the bundled tape dispenser:
# quality of one grasp over 10 position stds (0.055·d to 1.11·d, d = the part's diameter) × 10
# orientation stds (5° to 60°), 100 samples each — 10,000 push-grasps as one parallel job. Run it with
#
#   pushgrasp sweep configs/experiments/paper_sweep.yaml --out out/paper_sweep
#
# (add --estimator pdf_weighted for the paper's estimator; docs/sweep.md shows and discusses the result).
# The grid is the sweep command's default; the uncertainty below is only what `evaluate` would use.
units: mm                       # mm or m; every length below is in this unit
part:
  file: ../parts/tape_dispenser.yaml   # relative to this file
gripper:
  jaw_length: 60                # along the jaw face
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5                 # jaw-part Coulomb coefficient
grasp:
  center: [75, 30]              # in the part frame
  angle_deg: 0                  # closing-axis direction in the part frame
  opening: 180
uncertainty:
  position_std: 10              # across the closing axis
  orientation_std_deg: 10
  along_axis_std: 0             # the paper samples only δy and δθ
evaluation:
  samples: 100                  # the paper's samples per grid cell
  seed: 1
