#!/usr/bin/env python3
"""How accurate must sensing be for the bundled tape dispenser? For each sensor accuracy, the quality
of the configured grasp and of the best candidate re-ranked at that accuracy, as one table (the study
that took a shell loop over CLI runs and a script to tabulate their JSON).

    PYTHONPATH=build/python python3 examples/sensing_study.py [configs/default.yaml]
"""
import sys

import pushgrasp

config = sys.argv[1] if len(sys.argv) > 1 else "configs/default.yaml"
base = pushgrasp.load_scenario(config)
d = base.part.diameter
candidates = pushgrasp.candidates(base)

print(f"{base.part.name}: diameter {d:.1f} {base.units}, {candidates.kept} candidates")
print(f"{'position_std':>12} {'orient_deg':>10} {'configured grasp':>24} {'best re-ranked':>10} {'its quality':>24}")
for position_std in [0.05 * d, 0.1 * d, 0.2 * d, 0.4 * d]:
    for orientation_std_deg in [5, 15, 30]:
        scenario = pushgrasp.load_scenario(config, overrides={
            "uncertainty.position_std": position_std, "uncertainty.orientation_std_deg": orientation_std_deg})
        fixed = pushgrasp.evaluate(scenario, samples=500, keep_samples=False)
        ranked = pushgrasp.rank(scenario, candidates=candidates, budget=3000)
        best = ranked.ranking[0]
        print(f"{position_std:12.2f} {orientation_std_deg:10.0f} "
              f"{fixed.quality:8.3f} [{fixed.ci_low:.3f}, {fixed.ci_high:.3f}] {best.id:>10} "
              f"{best.mean:8.3f} [{best.ci_low:.3f}, {best.ci_high:.3f}]")
