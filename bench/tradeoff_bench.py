#!/usr/bin/env python3
"""`pushgrasp tradeoff` (issue 15): the paper's 10 x 10 grid with re-planning on the default part and the
inverse query for 0.99, timed in one run; then the claimed best quality of >= 10 levels checked against a
fresh `evaluate` of the printed grasp at that level (another seed, so other pose errors), on the default
part and on the held-out L-shape. Writes its section of bench/RESULTS.md.

    python3 bench/tradeoff_bench.py --binary build/bin/pushgrasp      # or: cmake --build build --target bench_tradeoff
"""
import argparse
import datetime
import json
import os
import resource
import subprocess
import tempfile
import time

from results_md import replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- tradeoff-bench:begin (written by bench/tradeoff_bench.py) -->"
END = "<!-- tradeoff-bench:end -->"
FRESH_SEED = 1001  # not the tradeoff's seed: fresh pose errors
FRESH_SAMPLES = 4000
# What the one recorded run showed (kept with the table; rewrite it if a rerun says otherwise).
NOTE = (" The best grasp's qualities are reported on fresh samples that took part in no choice (`kReportStream`)."
        " Before that, reported on the validation samples that chose the winner, 21 of 24 claims sat above the"
        " fresh estimate and 3 missed it by 0.03-0.05: through the common random numbers, a grasp handed on by"
        " the warm start had been selected on nearly the same samples at the levels before. The fixed grasp's,"
        " where it is not the best, are the validation samples it lost with (docs/tradeoff.md).")


def run(args):
    """Runs a command; returns (stdout, wall seconds, CPU seconds of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return out, wall, cpu


def tradeoff(binary, config, out, extra):
    _, wall, cpu = run([binary, "tradeoff", os.path.join(ROOT, "configs", config), "--out", out, *extra])
    with open(os.path.join(out, "tradeoff.json")) as f:
        return json.load(f), wall, cpu


def fresh(binary, config, level, b):
    out, _, _ = run([binary, "evaluate", os.path.join(ROOT, "configs", config), "--json", "--samples",
                     str(FRESH_SAMPLES), "--seed", str(FRESH_SEED),
                     "--set", f"grasp.center=[{b['center'][0]!r}, {b['center'][1]!r}]",
                     "--set", f"grasp.angle_deg={b['angle_deg']!r}", "--set", f"grasp.opening={b['opening']!r}",
                     "--set", f"uncertainty.position_std={level['position_std']!r}",
                     "--set", f"uncertainty.orientation_std_deg={level['orientation_std_deg']!r}"])
    return json.loads(out)


def inside(claim, f):
    return claim["ci_low"] <= f["quality"] <= claim["ci_high"]


def check(binary, config, result, every):
    """(level, fresh of the best, fresh of the fixed grasp) at every `every`-th level."""
    rows = []
    for k in range(0, len(result["levels"]), every):
        level = result["levels"][k]
        f = fresh(binary, config, level, level["best"])
        fixed = f if level["best"]["id"] == result["fixed"]["id"] else fresh(binary, config, level, result["fixed"])
        rows.append((level, f, fixed))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    args = parser.parse_args()
    load = os.getloadavg()
    cores = os.cpu_count()
    with tempfile.TemporaryDirectory() as tmp:
        grid, wall, cpu = tradeoff(args.binary, "default.yaml", os.path.join(tmp, "default"), ["--target", "0.99"])
        default_rows = check(args.binary, "default.yaml", grid, 9)
        held, held_wall, held_cpu = tradeoff(args.binary, "l_shape.yaml", os.path.join(tmp, "l_shape"),
                                             ["--positions", "5:60:4", "--orientations-deg", "5:60:3"])
        held_rows = check(args.binary, "l_shape.yaml", held, 1)

    target = grid["targets"][0]
    lines = [BEGIN, "## `pushgrasp tradeoff` (issue 15)", ""]
    lines.append(f"Measured {datetime.date.today()} by `python3 bench/tradeoff_bench.py` on {cores} cores "
                 f"(load average {load[0]:.2f} when it started). Release build, every core. One run each: "
                 "the machine was shared with other jobs, so the wall times are upper bounds; the CPU time "
                 "(user + system of the process) divided by the cores is what an idle machine would take.")
    lines.append("")
    lines.append("| run | levels | samples | wall s | CPU s | CPU s / cores |")
    lines.append("|---|---|---|---|---|---|")
    lines.append(f"| `tradeoff configs/default.yaml --target 0.99` (paper's 10 x 10 grid, re-planned; "
                 f"{grid['candidates']} candidates, {grid['budget_per_level']} ranking pulls and "
                 f"{grid['validation_samples']} validation samples per contender per level) | {len(grid['levels'])} | "
                 f"{grid['samples']} | {wall:.1f} | {cpu:.1f} | {cpu / cores:.1f} |")
    lines.append(f"| held out: `tradeoff configs/l_shape.yaml` on a 4 x 3 grid | {len(held['levels'])} | "
                 f"{held['samples']} | {held_wall:.1f} | {held_cpu:.1f} | {held_cpu / cores:.1f} |")
    lines.append("")
    lines.append(f"The grid's levels took {grid['seconds']:.1f} s of the wall time (target: <= 60 s on 2 cores); "
                 f"the inverse query for 0.99 took {target['seconds']:.1f} s ({target['plans']} plans; target: "
                 f"<= 20 s): largest ray scale {target['scale']:.4g} of the configured uncertainty "
                 f"(position std {target.get('position_std', float('nan')):.4g} mm, orientation std "
                 f"{target.get('orientation_std_deg', float('nan')):.4g} deg), grasp {target['best']['id']}, "
                 f"quality {target['quality']:.4f} [{target['ci_low']:.4f}, {target['ci_high']:.4f}]."
                 if target["reachable"] else "The inverse query for 0.99 found no scale.")
    lines.append("")
    lines.append(f"Claims against a fresh `evaluate` of the printed grasp at its level ({FRESH_SAMPLES} samples, "
                 f"seed {FRESH_SEED}): is the fresh estimate inside the claimed 95% interval?")
    lines.append("")
    lines.append("| part | level | position std | orientation std [deg] | grasp | claimed [95%] | fresh | inside "
                 "| fixed grasp's claim [95%] | fresh | inside |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
    all_rows = default_rows + held_rows
    for part, rows in (("tape dispenser", default_rows), ("L-shape (held out)", held_rows)):
        for level, f, fixed in rows:
            c = level["fixed"]
            lines.append(f"| {part} | {level['name']} | {level['position_std']:.4g} | "
                         f"{level['orientation_std_deg']:.4g} | {level['best']['id']} | {level['quality']:.4f} "
                         f"[{level['ci_low']:.4f}, {level['ci_high']:.4f}] | {f['quality']:.4f} | "
                         f"{'yes' if inside(level, f) else 'no'} | {c['quality']:.4f} [{c['ci_low']:.4f}, "
                         f"{c['ci_high']:.4f}] | {fixed['quality']:.4f} | {'yes' if inside(c, fixed) else 'no'} |")
    total = len(all_rows)
    lines.append("")
    lines.append(f"Best grasp: {sum(inside(l, f) for l, f, _ in all_rows)} of {total} fresh estimates lie inside the "
                 f"claimed intervals (95% intervals: about {0.05 * total:.1f} of {total} would miss by chance); "
                 f"{sum(l['quality'] > f['quality'] for l, f, _ in all_rows)} of {total} claims lie above the fresh "
                 f"estimate. Fixed grasp: {sum(inside(l['fixed'], x) for l, _, x in all_rows)} of {total} inside, "
                 f"{sum(l['fixed']['quality'] > x['quality'] for l, _, x in all_rows)} above." + NOTE)
    lines.append(END)
    replace_section(args.out, BEGIN, END, "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
