#!/usr/bin/env python3
"""Breaking-scale tie-break (issue 30): on bundled parts and parts invented for it (bench/heldout/,
never tuned on), each planned at its own uncertainty, the plan's pick before (--before, the robustness
rule) and after (--after, the breaking-scale rule), each pick's quality at twice every std against the
best tied grasp's there, and plan's CPU time on the default part (median of --repeats runs each).

Every tied grasp (choice.tied) is evaluated by the --after binary on 2,000 pose errors of seed 3 (a
seed no plan used) at 2x every std. The pick keeps >= 0.98 there wherever some tied grasp does: that
is what the table checks. Writes its section of bench/RESULTS.md.

    python3 bench/tiebreak_bench.py --before /work/bin-main/pushgrasp --after build/bin/pushgrasp
"""
import argparse
import datetime
import json
import os
import resource
import statistics
import subprocess

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- tiebreak-bench:begin (written by bench/tiebreak_bench.py) -->"
END = "<!-- tiebreak-bench:end -->"

SCENARIOS = [  # (name, config, invented)
    ("tape dispenser (default)", "configs/default.yaml", False),
    ("L-shape", "configs/l_shape.yaml", False),
    ("notched L bracket, 3 mm / 5° (issue 30)", "bench/heldout/notched_bracket_3mm.yaml", True),
    ("Z bracket", "bench/heldout/z_bracket.yaml", True),
    ("U channel", "bench/heldout/u_channel.yaml", True),
    ("notched trapezoid", "bench/heldout/notched_trapezoid.yaml", True),
]
KEEP = 0.98


def run(args):
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def cpu_seconds(args):
    """CPU time (user + system) of one run of `args`, and its JSON."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = run(args)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime, out


def at_twice(binary, config, grasp, u):
    sets = [f"grasp.center=[{grasp['center'][0]!r}, {grasp['center'][1]!r}]",
            f"grasp.angle_deg={grasp['angle_deg']!r}", f"grasp.opening={grasp['opening']!r}",
            f"uncertainty.position_std={2 * u['position_std']!r}",
            f"uncertainty.orientation_std_deg={2 * u['orientation_std_deg']!r}",
            f"uncertainty.along_axis_std={2 * u['along_axis_std']!r}"]
    args = [binary, "evaluate", os.path.join(ROOT, config), "--samples", "2000", "--seed", "3", "--threads", "2",
            "--json"]
    for s in sets:
        args += ["--set", s]
    return run(args)["mean"]


def grasps(plan):
    """Every validated grasp of a plan, by id."""
    found = {g["id"]: g["grasp"] for g in plan["top"]}
    found[plan["recommended"]["id"]] = plan["recommended"]["grasp"]
    if plan["refinement"]["ran"]:
        found[plan["refinement"]["grasp"]["id"]] = plan["refinement"]["grasp"]["grasp"]
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True, help="the binary before (main: the robustness rule)")
    parser.add_argument("--after", required=True)
    parser.add_argument("--repeats", type=int, default=3, help="plan runs per binary on the default part")
    parser.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    a = parser.parse_args()
    rows, kept, applicable = [], {"before": 0, "after": 0}, 0
    for name, config, invented in SCENARIOS:
        path = os.path.join(ROOT, config)
        u = run([a.after, "evaluate", path, "--samples", "1", "--json"])["uncertainty"]
        plans = {label: run([binary, "plan", path, "--threads", "2", "--json"])
                 for label, binary in (("before", a.before), ("after", a.after))}
        tied = plans["after"]["choice"]["tied"]
        geometry = grasps(plans["after"])
        q2 = {gid: at_twice(a.after, config, geometry[gid], u) for gid in tied}
        best_tied = max(tied, key=lambda gid: q2[gid])
        some = q2[best_tied] >= KEEP
        applicable += some
        cells = []
        for label in ("before", "after"):
            pick = plans[label]["best"]["id"]
            q = q2[pick] if pick in q2 else at_twice(a.after, config, plans[label]["best"]["grasp"], u)
            ok = q >= KEEP
            kept[label] += some and ok
            how = plans[label]["choice"].get("decided_by") or "no tie"
            extra = ""
            if label == "after":
                scales = {s["id"]: s["scale"] for s in plans[label]["choice"].get("breaking_scales", [])}
                if pick in scales:
                    extra = f", scale {scales[pick]:.3g}"
            cells.append(f"{pick} → {q:.4f}{' ✓' if ok else ''} ({how}{extra})")
        rows.append([name + (" *invented*" if invented else ""), len(tied),
                     f"{best_tied} {q2[best_tied]:.4f}", *cells])
        print(rows[-1], flush=True)

    seconds = {}
    for label, binary in (("before", a.before), ("after", a.after)):
        seconds[label] = [cpu_seconds([binary, "plan", os.path.join(ROOT, "configs/default.yaml"), "--threads", "2",
                                       "--json"])[0] for _ in range(a.repeats)]
        print(label, seconds[label], flush=True)
    median = {k: statistics.median(v) for k, v in seconds.items()}

    lines = [BEGIN, "", "## Breaking-scale tie-break (issue 30)", "",
             f"`python3 bench/tiebreak_bench.py --before {a.before} --after {a.after}` on {datetime.date.today()}, "
             f"{cpu_model()} (2 cores, shared with other jobs). Before: main's default rule (`robustness`); after: "
             "`breaking_scale` (target 0.98, 500 samples per scale, bisection to 5%), both with every other setting "
             "at its default. Each part is planned at its own uncertainty; every tied grasp (`choice.tied`, the same "
             "set before and after) is then evaluated at twice every std on 2,000 fresh pose errors (seed 3). "
             "Best tied: the tied grasp that holds most there; each pick's cell: its quality there, ✓ if ≥ 0.98, and "
             "what decided it. The settings were fixed before this run, not tuned on these parts.",
             "", "| part | tied | best tied at 2× | before: pick at 2× | after: pick at 2× |", "|---|---|---|---|---|"]
    lines += [f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]} |" for r in rows]
    lines += ["", f"Where some tied grasp keeps ≥ {KEEP} at twice the error ({applicable} of {len(rows)} parts), the pick "
              f"does: before {kept['before']} of {applicable}, after {kept['after']} of {applicable}.", "",
              f"`plan configs/default.yaml --threads 2`, CPU time (user + system), median of {a.repeats}: before "
              f"{median['before']:.2f} s ({', '.join(f'{s:.2f}' for s in seconds['before'])}), after "
              f"{median['after']:.2f} s ({', '.join(f'{s:.2f}' for s in seconds['after'])}): ratio "
              f"{median['after'] / median['before']:.2f}.", "", END]
    replace_section(a.results, BEGIN, END, "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
