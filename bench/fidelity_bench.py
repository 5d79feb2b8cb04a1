#!/usr/bin/env python3
"""Evaluator fidelity (issue 13): on every bundled scenario and on held-out parts, at narrow
(0.055·d, 5°) and wide (0.3·d, 30°) uncertainty, on common samples: how often the default simulation
agrees with the converged reference (`--accuracy reference`), how many outcomes change when every
numerical window is 4x longer and every tolerance 4x stricter (`simulation.window_scale=4`), and what
raising μ from 0.05 to 0.5 does to quality. Optionally the per-sample cost against an older binary.
Writes its section of bench/RESULTS.md.

    python3 bench/fidelity_bench.py --binary build/bin/pushgrasp --samples 200 --reference-samples 100 \\
        [--before /path/to/old/pushgrasp]
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- fidelity-bench:begin (written by bench/fidelity_bench.py) -->"
END = "<!-- fidelity-bench:end -->"

BUNDLED = ["default", "gear", "l_shape", "rectangle", "square", "triangle"]

# Held-out parts, invented for this benchmark (nothing was tuned on them): name, vertices, grasp
# centre (None: the centroid), closing-axis angle [deg], opening [mm].
HELD_OUT = [
    ("hexagon", [[0, 0], [50, -8], [85, 15], [80, 55], [30, 70], [-10, 35]], None, 20, 150),
    # A C: jaw 1 closes into the mouth onto the top arm; the bottom arm lies behind jaw 1.
    ("c_shape", [[0, 0], [80, 0], [80, 20], [25, 20], [25, 60], [80, 60], [80, 80], [0, 80]], [60, 70], 90, 60),
    ("hook", [[0, 0], [70, 0], [70, 70], [55, 70], [55, 15], [15, 15], [15, 35], [0, 35]], None, 0, 160),
    ("short_edge", [[0, 0], [90, 0], [92, 3], [60, 55], [5, 50]], None, 0, 160),
    ("near_square", [[0, 0], [60, 1.5], [59, 61], [-1, 60]], None, 45, 150),
    ("thin_bar", [[0, 0], [150, 0], [150, 12], [0, 12]], None, 90, 60),
    # Added for issue 13's window-scale leftovers (limiting equilibrium, docs/physics.md); nothing tuned on them.
    ("kite", [[0, 0], [70, -20], [110, 10], [60, 45]], None, 30, 160),
    ("chevron", [[0, 0], [45, 25], [90, 0], [90, 30], [45, 55], [0, 30]], None, 90, 100),
]


def diameter(vertices):
    return max(((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5 for a in vertices for b in vertices)


def centroid(v):
    a = cx = cy = 0.0
    for i in range(len(v)):
        x0, y0 = v[i]
        x1, y1 = v[(i + 1) % len(v)]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    return [cx / (3 * a), cy / (3 * a)]


def scenarios(tmp):
    """(name, config path, diameter) for the bundled configs and the held-out parts."""
    out = []
    for name in BUNDLED:
        path = os.path.join(ROOT, "configs", name + ".yaml")
        part = os.path.join(ROOT, "configs", "parts", ("tape_dispenser" if name == "default" else name) + ".yaml")
        with open(part) as f:
            text = f.read().split("vertices:", 1)[1]
        vertices = [[float(x), float(y)] for x, y in re.findall(r"\[\s*([-0-9.eE]+)\s*,\s*([-0-9.eE]+)\s*\]", text)]
        out.append((name, path, diameter(vertices)))
    for name, vertices, center, angle, opening in HELD_OUT:
        out.append((name, write_config(tmp, name, vertices, center, angle, opening), diameter(vertices)))
    return out


def write_config(tmp, name, vertices, center, angle, opening, extra=""):
    """A scenario file for a held-out part (grasp centre None: the centroid); `extra`: more YAML lines."""
    path = os.path.join(tmp, name + ".yaml")
    with open(path, "w") as f:
        f.write("units: mm\n")
        f.write(f"part:\n  name: {name}\n  vertices: {json.dumps(vertices)}\n")
        f.write("gripper:\n  jaw_length: 60\n  jaw_thickness: 10\n  max_opening: 200\n  friction: 0.5\n")
        f.write(f"grasp:\n  center: {json.dumps(center or centroid(vertices))}\n  angle_deg: {angle}\n"
                f"  opening: {opening}\n")
        f.write("evaluation:\n  samples: 100\n  seed: 1\n" + extra)
    return path


def evaluate_rows(binary, config, samples, sets, accuracy, tmp, tag, threads=2):
    """One `evaluate` run: its JSON and its --samples-out rows in index order."""
    csv_path = os.path.join(tmp, tag + ".csv")
    args = [binary, "evaluate", config, "--samples", str(samples), "--threads", str(threads), "--json",
            "--accuracy", accuracy, "--samples-out", csv_path]
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    with open(csv_path) as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["index"]))
    return json.loads(out), rows


def evaluate(binary, config, samples, sets, accuracy, tmp, tag):
    """One `evaluate` run: its JSON and the per-sample outcome list."""
    result, rows = evaluate_rows(binary, config, samples, sets, accuracy, tmp, tag)
    return result, [r["outcome"] for r in rows]


# friction_tolerance for the friction-needed run: below 1 (its valid range), far above any default.
PROBE_TOLERANCE = 0.99
# Upper ends of the bins of FrictionNeeded/μ − 1 over the samples that fail at tolerance 0.
EXCESS_BINS = [0.001, 0.01, 0.1, PROBE_TOLERANCE]


def friction_needed(binary, config, samples, sets, tmp, tag):
    """FrictionNeeded/μ − 1 of every sample that is not force closure at friction_tolerance 0
    (`inf`: more than PROBE_TOLERANCE, or no friction would do), from one run at PROBE_TOLERANCE:
    there such a sample is held with friction_margin = 1 − FrictionNeeded/μ <= 0, or still fails."""
    evaluate(binary, config, samples, sets + [f"simulation.friction_tolerance={PROBE_TOLERANCE}"], "default", tmp, tag)
    with open(os.path.join(tmp, tag + ".csv")) as f:
        rows = list(csv.DictReader(f))
    excess = []
    for r in rows:
        if r["outcome"] == "no_force_closure":
            excess.append(float("inf"))
        elif r["outcome"] == "force_closure" and float(r["friction_margin"]) <= 0:
            excess.append(-float(r["friction_margin"]))
    return excess


def bin_counts(excess):
    """Counts of `excess` per EXCESS_BINS bin, the last one beyond PROBE_TOLERANCE."""
    counts, low = [], -1.0
    for high in EXCESS_BINS + [float("inf")]:
        counts.append(sum(low < e <= high for e in excess))
        low = high
    return counts


def success(outcomes):
    return [o == "force_closure" for o in outcomes]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--before", help="an older pushgrasp binary for the per-sample cost ratio")
    parser.add_argument("--samples", type=int, default=200)
    parser.add_argument("--reference-samples", type=int, default=100)
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    parser.add_argument("--keep", help="keep every run's --samples-out CSV in this directory")
    args = parser.parse_args()

    rows, totals = [], {"n": 0, "agree": 0, "nref": 0, "w4_changed": 0, "nw": 0}
    worst_mu, worst_ref_q = [], []
    cost = []
    with tempfile.TemporaryDirectory() as tmp:
        if args.keep:
            os.makedirs(args.keep, exist_ok=True)
            tmp = args.keep
        for name, config, d in scenarios(tmp):
            for cell, (pos, ori) in {"narrow": (0.055, 5), "wide": (0.3, 30)}.items():
                unc = [f"uncertainty.position_std={pos * d:.6g}", f"uncertainty.orientation_std_deg={ori}"]
                tag = f"{name}_{cell}"
                base, base_o = evaluate(args.binary, config, args.samples, unc, "default", tmp, tag + "_d")
                w4, w4_o = evaluate(args.binary, config, args.samples, unc + ["simulation.window_scale=4"],
                                    "default", tmp, tag + "_w4")
                lo, lo_o = evaluate(args.binary, config, args.samples, unc + ["gripper.friction=0.05"], "default",
                                    tmp, tag + "_mu")
                hi, hi_o = evaluate(args.binary, config, args.samples, unc + ["gripper.friction=0.5"], "default",
                                    tmp, tag + "_mu5")
                n_ref = args.reference_samples
                ref, ref_o = evaluate(args.binary, config, n_ref, unc, "reference", tmp, tag + "_r")
                agree = sum(a == b for a, b in zip(success(base_o[:n_ref]), success(ref_o)))
                q_base_ref = sum(success(base_o[:n_ref])) / n_ref
                changed = sum(a != b for a, b in zip(base_o, w4_o))
                lost = sum(a and not b for a, b in zip(success(lo_o), success(hi_o)))
                excess = friction_needed(args.binary, config, args.samples, unc, tmp, tag + "_fn")
                row = {
                    "scenario": name, "cell": cell, "quality": base["quality"], "w4_quality": w4["quality"],
                    "w4_changed": changed, "ref_quality": ref["quality"], "default_quality_on_ref": q_base_ref,
                    "ref_agree": agree, "n_ref": n_ref, "q_mu005": lo["quality"], "q_mu05": hi["quality"],
                    "lost_mu": lost, "not_settled": base_o.count("not_settled"), "ref_not_settled": ref_o.count("not_settled"),
                    "excess_bins": bin_counts(excess),
                    "excess_between": sorted(e for e in excess if EXCESS_BINS[0] < e <= EXCESS_BINS[2]),
                }
                if args.before:
                    b, _ = evaluate(args.before, config, args.samples, unc, "default", tmp, tag + "_b")
                    a, _ = evaluate(args.binary, config, args.samples, unc, "default", tmp, tag + "_a")
                    row["cost_ratio"] = (a["seconds"] / b["seconds"]) if b["seconds"] > 0 else float("nan")
                    cost.append(row["cost_ratio"])
                rows.append(row)
                totals["n"] += args.samples
                totals["nref"] += n_ref
                totals["agree"] += agree
                totals["w4_changed"] += changed
                worst_mu.append(row["q_mu05"] - row["q_mu005"])
                worst_ref_q.append(abs(q_base_ref - ref["quality"]))
                print(json.dumps(row), file=sys.stderr)

    lines = [BEGIN, "## Evaluator fidelity (issue 13)", "",
             f"`python3 bench/fidelity_bench.py --samples {args.samples} --reference-samples "
             f"{args.reference_samples}{' --before OLD' if args.before else ''}` on {cpu_model()} (2 threads; "
             "the machine was shared with other jobs, so times are noisy). Same seed (1) in every column: "
             "common samples. Narrow: 0.055·d, 5°; wide: 0.3·d, 30°. Held-out parts (below the line) were "
             "invented for this benchmark; no setting was chosen on them.", "",
             "| scenario | cell | quality | reference (on its samples: default) | agree with reference | "
             "window_scale 4: quality, outcomes changed | μ 0.05 → 0.5 | lost FC as μ rises | not_settled (reference) |"
             + (" cost vs before |" if args.before else ""),
             "|---|---|---|---|---|---|---|---|---|" + ("---|" if args.before else "")]
    for r in rows:
        line = (f"| {r['scenario']} | {r['cell']} | {r['quality']:.3f} | {r['ref_quality']:.3f} "
                f"({r['default_quality_on_ref']:.3f}) | {r['ref_agree']}/{r['n_ref']} | {r['w4_quality']:.3f}, "
                f"{r['w4_changed']}/{args.samples} | {r['q_mu005']:.3f} → {r['q_mu05']:.3f} | {r['lost_mu']} | "
                f"{r['not_settled']} ({r['ref_not_settled']}) |")
        if args.before:
            line += f" {r['cost_ratio']:.2f}× |"
        lines.append(line)
    lines += ["",
              f"Overall: default and reference agree on {totals['agree']}/{totals['nref']} samples' success "
              f"({100 * totals['agree'] / totals['nref']:.1f}%), largest |quality difference| "
              f"{max(worst_ref_q):.3f}; window_scale 4 changes {totals['w4_changed']}/{totals['n']} outcomes "
              f"({100 * totals['w4_changed'] / totals['n']:.2f}%); raising μ from 0.05 to 0.5 changes quality by "
              f"{min(worst_mu):+.3f} at worst; not_settled: {sum(r['not_settled'] for r in rows)}/{totals['n']} "
              f"(reference {sum(r['ref_not_settled'] for r in rows)}/{totals['nref']})."]
    bins = ["≤ 1.001", "1.001–1.01", "1.01–1.1", f"1.1–{1 + PROBE_TOLERANCE:g}", f"> {1 + PROBE_TOLERANCE:g} or none"]
    lines += ["", f"Samples that are not force closure at `friction_tolerance` 0, by the friction they need "
              f"(FrictionNeeded/μ, from one more run at friction_tolerance {PROBE_TOLERANCE}: there each is held "
              "with friction_margin = 1 − FrictionNeeded/μ, or still fails):", "",
              "| scenario | cell | " + " | ".join(bins) + " |", "|---|---|" + "---|" * len(bins)]
    for r in rows:
        lines.append(f"| {r['scenario']} | {r['cell']} | " + " | ".join(map(str, r["excess_bins"])) + " |")
    totals_bins = [sum(r["excess_bins"][k] for r in rows) for k in range(len(bins))]
    between = sorted(e for r in rows for e in r["excess_between"])
    lines += ["", "All cells: " + ", ".join(f"{b}: {n}" for b, n in zip(bins, totals_bins)) +
              ". FrictionNeeded/μ of those between 1.001 and 1.1: " +
              (", ".join(f"{1 + e:.4f}" for e in between) or "none") + "."]
    if cost:
        lines.append(f"Per-sample cost against the older binary (evaluate's own seconds, one paired run per "
                     f"cell): median {statistics.median(cost):.2f}×, range {min(cost):.2f}–{max(cost):.2f}×.")
    lines.append(END)
    replace_section(args.out, BEGIN, END, "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
