#!/usr/bin/env python3
"""How accurate must sensing be for the bundled tape dispenser? For each sensor accuracy, the quality
of the configured grasp and of the best candidate re-ranked at that accuracy, as one table (the study
that took a shell loop over CLI runs and a script to tabulate their JSON). The re-ranked best is
re-evaluated on fresh pose errors (another seed): the ranking's own estimate of its winner is biased up.

    PYTHONPATH=build/python python3 examples/sensing_study.py [configs/default.yaml]
"""
import sys

import pushgrasp

config = sys.argv[1] if len(sys.argv) > 1 else "configs/default.yaml"
base = pushgrasp.load_scenario(config)
d = base.part.diameter
candidates = pushgrasp.candidates(base)

print(f"{base.part.name}: diameter {d:.1f} {base.units}, {candidates.kept} candidates")
print(f"{'position_std':>12} {'orient_deg':>10} {'configured grasp':>24} {'re-ranked':>10} {'its quality (fresh)':>24}")
for position_std in [0.05 * d, 0.1 * d, 0.2 * d, 0.4 * d]:
    for orientation_std_deg in [5, 15, 30]:
        scenario = pushgrasp.load_scenario(config, overrides={
            "uncertainty.position_std": position_std, "uncertainty.orientation_std_deg": orientation_std_deg})
        fixed = pushgrasp.evaluate(scenario, samples=500, keep_samples=False)
        ranked = pushgrasp.rank(scenario, candidates=candidates, budget=3000)
        best = next(c for c in candidates.candidates if c.id == ranked.recommended)
        scenario.grasp = pushgrasp.Grasp(center=tuple(best.center), angle_deg=best.angle_deg, opening=best.opening)
        fresh = pushgrasp.evaluate(scenario, samples=500, seed=base.seed + 1, keep_samples=False)
        print(f"{position_std:12.2f} {orientation_std_deg:10.0f} "
              f"{fixed.quality:8.3f} [{fixed.ci_low:.3f}, {fixed.ci_high:.3f}] {best.id:>10} "
              f"{fresh.quality:8.3f} [{fresh.ci_low:.3f}, {fresh.ci_high:.3f}]")
