#!/usr/bin/env python3
"""Tie-breaks (issue 14): how often the plan's pick keeps >= 0.98 at twice the configured error,
before (a binary without tie-breaks) and after, on bundled parts and held-out parts invented for this
benchmark (bench/heldout/, never tuned on), each at its own uncertainty; and the plan's wall time on
the default part in the same run. Every pick is evaluated by the --after binary on 2,000 pose errors
of seed 3 (a seed no plan used) at 2x every std. Writes its section of bench/RESULTS.md.

    python3 bench/choice_bench.py --before OLD/pushgrasp --after build/bin/pushgrasp
    python3 bench/choice_bench.py --after build/bin/pushgrasp   # before: the same binary, plan.tie_break=none
"""
import argparse
import datetime
import json
import os
import subprocess

from results_md import replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- choice-bench:begin (written by bench/choice_bench.py) -->"
END = "<!-- choice-bench:end -->"

SCENARIOS = [  # (name, config, held out)
    ("tape dispenser (default)", "configs/default.yaml", False),
    ("L-shape", "configs/l_shape.yaml", False),
    ("notched bracket", "bench/heldout/notched_bracket.yaml", True),
    ("pocket bar", "bench/heldout/pocket_bar.yaml", True),
    ("T profile (m)", "bench/heldout/t_profile_m.yaml", True),
]


def run(args):
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def at_twice(binary, config, grasp, uncertainty):
    sets = [f"grasp.center=[{grasp['center'][0]!r}, {grasp['center'][1]!r}]",
            f"grasp.angle_deg={grasp['angle_deg']!r}", f"grasp.opening={grasp['opening']!r}",
            f"uncertainty.position_std={2 * uncertainty['position_std']!r}",
            f"uncertainty.orientation_std_deg={2 * uncertainty['orientation_std_deg']!r}",
            f"uncertainty.along_axis_std={2 * uncertainty['along_axis_std']!r}"]
    args = [binary, "evaluate", os.path.join(ROOT, config), "--samples", "2000", "--seed", "3", "--json"]
    for s in sets:
        args += ["--set", s]
    return run(args)["mean"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", help="a binary without tie-breaks (default: --after with plan.tie_break=none)")
    parser.add_argument("--after", required=True)
    parser.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    a = parser.parse_args()
    rows, seconds = [], {}
    for name, config, held_out in SCENARIOS:
        u = run([a.after, "evaluate", os.path.join(ROOT, config), "--samples", "1", "--json"])["uncertainty"]
        row = [name + (" *held out*" if held_out else "")]
        for label, binary in (("before", a.before or a.after), ("after", a.after)):
            untied = ["--set", "plan.tie_break=none"] if label == "before" and not a.before else []
            plan = run([binary, "plan", os.path.join(ROOT, config), "--json"] + untied)
            best = plan["best"]
            q2 = at_twice(a.after, config, best["grasp"], u)
            how = plan.get("choice", {}).get("decided_by") or "no tie-break"
            row.append(f"{best['id']} {best['quality']:.4f} → {q2:.4f}{' ✓' if q2 >= 0.98 else ''}"
                       + (f" ({how})" if label == "after" else ""))
            if config == "configs/default.yaml":
                seconds[label] = plan["seconds"]["total"]
            row.append(q2 >= 0.98)
        rows.append(row)
        print(row, flush=True)
    kept = {k: sum(r[i] for r in rows) for k, i in (("before", 2), ("after", 4))}
    lines = [BEGIN, "",
             f"`python3 bench/choice_bench.py` on {datetime.date.today()}, a loaded 2-core machine (other jobs ran)"
             + ("." if a.before else "; before: the same binary with `--set plan.tie_break=none` (no tie-break"
                " at validation, none in the refinement's objective)."),
             "Each cell: the plan's pick, its validated quality at the configured uncertainty → its quality at",
             "twice every std (2,000 fresh pose errors, seed 3), ✓ if ≥ 0.98; after: what decided the choice.",
             "The tie-break settings (factor 1.5, 1,000 samples, the key order) were fixed before this run,",
             "not tuned on any of these parts.",
             "", "| scenario | before (no tie-break) | after (tie-break) |", "|---|---|---|"]
    lines += [f"| {r[0]} | {r[1]} | {r[3]} |" for r in rows]
    lines += ["", f"Keeps ≥ 0.98 at twice the error: before {kept['before']} of {len(rows)}, after {kept['after']} "
              f"of {len(rows)}.", "",
              f"`plan` on the default part in the same run: before {seconds.get('before', 0):.2f} s, after "
              f"{seconds.get('after', 0):.2f} s (ratio {seconds.get('after', 0) / max(seconds.get('before', 1), 1e-9):.2f}; "
              "one run each, noisy).", "", END]
    replace_section(a.results, BEGIN, END, "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
