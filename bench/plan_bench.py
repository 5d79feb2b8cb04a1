#!/usr/bin/env python3
"""`pushgrasp plan` (issue 6): wall time per stage of the quick start's plan (medians of several runs),
and what the NLopt refinement buys on fresh samples, per algorithm, on two scenarios where it has room.
Writes its section of bench/RESULTS.md and the table of docs/plan.md.

    python3 bench/plan_bench.py --binary build/bin/pushgrasp      # or: cmake --build build --target bench_plan
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import time

from results_md import replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- plan-bench:begin (written by bench/plan_bench.py) -->"
END = "<!-- plan-bench:end -->"
DOC_BEGIN = "<!-- plan-refine:begin (written by bench/plan_bench.py) -->"
DOC_END = "<!-- plan-refine:end -->"

ALGORITHMS = ["LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA", "GN_DIRECT_L"]
SCENARIOS = [
    ("rectangle, position_std 30 mm", "rectangle.yaml", ["uncertainty.position_std=30"]),
    ("tape dispenser, 25 mm / 20°", "default.yaml",
     ["uncertainty.position_std=25", "uncertainty.orientation_std_deg=20"]),
]


def plan(binary, config, sets=(), extra=()):
    args = [binary, "plan", os.path.join(ROOT, "configs", config), "--json", *extra]
    for s in sets:
        args += ["--set", s]
    start = time.perf_counter()
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return json.loads(out), time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    parser.add_argument("--doc", default=os.path.join(ROOT, "docs", "plan.md"))
    args = parser.parse_args()
    load = os.getloadavg()

    # The quick start: plan on the bundled default part, every core.
    runs = [plan(args.binary, "default.yaml") for _ in range(args.runs)]
    stages = ["rank", "refine", "validate", "total"]
    median = {s: statistics.median(r["seconds"][s] for r, _ in runs) for s in stages}
    process = statistics.median(w for _, w in runs)
    first = runs[0][0]

    # Refinement per algorithm.
    rows = []
    for label, config, sets in SCENARIOS:
        for algorithm in ALGORITHMS:
            j, _ = plan(args.binary, config, [*sets, f"refine.algorithm={algorithm}"])
            r = j["refinement"]
            rows.append(f"| {label} | {algorithm} | {j['recommended']['id']} {j['recommended']['quality']:.4f} "
                        f"| {r['grasp']['quality']:.4f} | {r['grasp']['quality'] - j['recommended']['quality']:+.4f} "
                        f"| {'yes' if r['won'] else 'no'} | {r['start_objective']:.4f} → {r['best_objective']:.4f} "
                        f"| {r['evaluations']} ({r['stop']}) | {j['seconds']['refine']:.2f} |")
    table = "\n".join([
        DOC_BEGIN,
        "| scenario | algorithm | recommended (fresh) | refined (fresh) | gain | returned | objective (search) | evaluations | refine s |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        DOC_END,
    ])

    text = "\n".join([
        BEGIN,
        "## `pushgrasp plan` (issue 6)",
        "",
        f"Measured {datetime.date.today()} by `python3 bench/plan_bench.py` on {os.cpu_count()} cores "
        f"(load average {load[0]:.2f} when it started). Release build, every core.",
        "",
        f"`plan configs/default.yaml` (the quick start; {first['candidates']} candidates, ranking budget "
        f"{first['samples']['rank']} samples, {first['samples']['total']} samples in all), {args.runs} runs, "
        "medians of the CLI's own stage timings:",
        "",
        "| stage | median s | samples |",
        "|---|---|---|",
        *[f"| {s} | {median[s]:.2f} | {first['samples'][s]} |" for s in stages],
        f"| whole process | {process:.2f} | |",
        "",
        f"Target: the quick start's plan in under 30 s on this machine: {process:.1f} s, "
        f"{'met' if process < 30 else 'missed'}. Best grasp {first['best']['id']}, quality "
        f"{first['best']['quality']:.4f} [{first['best']['ci_low']:.4f}, {first['best']['ci_high']:.4f}] on "
        f"{first['best']['samples']} fresh samples.",
        "",
        "What the refinement buys, per NLopt algorithm (defaults otherwise; qualities on the 2,000 fresh "
        "validation samples, the objective on the refinement's own fixed errors):",
        "",
        table,
        END,
    ])
    replace_section(args.out, BEGIN, END, text)
    replace_section(args.doc, DOC_BEGIN, DOC_END, table)
    print(text)


if __name__ == "__main__":
    main()
