#!/usr/bin/env python3
"""How accurate must sensing be for the bundled tape dispenser? One `pushgrasp.tradeoff` call re-plans the
best grasp at every accuracy level (a camera's position error: the same along and across the closing axis),
prints it beside the grasp planned at the most accurate level (the cost of not re-planning), and answers the
inverse question: the largest error, along the ray of the configured stds, at which the best grasp's
validated lower bound still reaches 0.95. The CLI's `pushgrasp tradeoff` writes the same tradeoff.json.

    PYTHONPATH=build/python python3 examples/sensing_study.py [configs/default.yaml]
"""
import sys

import pushgrasp

config = sys.argv[1] if len(sys.argv) > 1 else "configs/default.yaml"
scenario = pushgrasp.load_scenario(config, overrides={"uncertainty.isotropic": True})
d = scenario.part.diameter
study = pushgrasp.tradeoff(scenario, positions=[round(f * d, 2) for f in (0.05, 0.1, 0.2, 0.4)],
                           orientations_deg=[5, 15, 30], targets=[0.95], budget=1000, validation_samples=500)

print(f"{study.part}: diameter {d:.1f} {study.units}, {study.candidates} candidates; "
      f"fixed grasp {study.fixed.id} (the most accurate level's best)")
print(f"{'position_std':>12} {'orient_deg':>10} {'best':>6} {'re-planned quality':>24} {'fixed grasp':>24}")
for level in study.levels:
    print(f"{level.position_std:12.2f} {level.orientation_std_deg:10.0f} {level.best.id:>6} "
          f"{level.quality:8.3f} [{level.ci_low:.3f}, {level.ci_high:.3f}] "
          f"{level.fixed.quality:8.3f} [{level.fixed.ci_low:.3f}, {level.fixed.ci_high:.3f}]")
for target in study.targets:
    if target.reachable:
        print(f"quality >= {target.target} (lower bound) up to {target.position_std:.2f} {study.units} / "
              f"{target.orientation_std_deg:.1f} deg with grasp {target.best.id}: "
              f"{target.quality:.3f} [{target.ci_low:.3f}, {target.ci_high:.3f}]")
    else:
        print(f"quality >= {target.target} is not reached even at the smallest scale searched")
