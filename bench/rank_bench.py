#!/usr/bin/env python3
"""Sample efficiency of `pushgrasp rank`'s policies (issue 5): runs bench/rank_benchmark.cc on the tape
dispenser's default candidate set (configs/default.yaml) and on a wider uncertainty, then writes the
median and quartiles of the samples each policy needs into its own section of bench/RESULTS.md and a
plot into bench/rank_bench.svg, and the simple regret against samples (quartiles over the seeds, at
log-spaced sample counts) into bench/rank_convergence.csv. The true qualities are cached in
bench/rank_true_<scenario>.csv, the outcome table (the expensive part) in the build directory."""
import argparse
import csv
import datetime
import math
import os
import platform
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
POLICIES = ["uniform", "pruning", "ucb1", "bayes_ucb", "thompson", "lucb", "top_two", "neighbour_thompson"]
WIDE = ["uncertainty.position_std=25", "uncertainty.orientation_std_deg=20"]
SCENARIOS = [
    ("default", "configs/default.yaml", [], "configs/default.yaml as bundled (position_std 10 mm, orientation_std 10°)"),
    ("wide", "configs/default.yaml", WIDE,
     "configs/default.yaml with --set uncertainty.position_std=25 --set uncertainty.orientation_std_deg=20"),
]
# Parts no setting was tuned on, to see whether the gains carry over (the wide ones at 25 mm / 20°).
HELD_OUT_POLICIES = ["uniform", "pruning", "thompson", "neighbour_thompson"]
HELD_OUT = [
    ("l_shape", "configs/l_shape.yaml", [], "configs/l_shape.yaml as bundled"),
    ("triangle", "configs/triangle.yaml", [], "configs/triangle.yaml as bundled"),
    ("l_shape_wide", "configs/l_shape.yaml", WIDE, "configs/l_shape.yaml at 25 mm / 20°"),
    ("triangle_wide", "configs/triangle.yaml", WIDE, "configs/triangle.yaml at 25 mm / 20°"),
]
BEGIN, END = "<!-- rank-bench:begin (written by bench/rank_bench.py) -->", "<!-- rank-bench:end -->"


def quantile(values, q):
    """Linear-interpolation quantile; values may hold math.inf (censored runs)."""
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo, hi = math.floor(pos), math.ceil(pos)
    if math.isinf(v[hi]):
        return math.inf
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def fmt(x, budget):
    return f"> {budget}" if math.isinf(x) else f"{x:.0f}"


def run(args, name, config, sets, policies=POLICIES, budget=None, true_dir=HERE):
    out = os.path.join(args.work, f"rank_runs_{name}.csv")
    regret = os.path.join(args.work, f"rank_regret_{name}.csv")
    if not args.skip_run or not os.path.exists(out) or not os.path.exists(regret):
        command = [os.path.abspath(args.program), "--config", config, "--name", name,
                   "--true-out", os.path.join(true_dir, f"rank_true_{name}.csv"),
                   "--cache", os.path.join(args.work, f"rank_outcomes_{name}.bin"), "--out", out,
                   "--regret-out", regret, "--policies", ",".join(policies),
                   "--seeds", str(args.seeds), "--budget", str(budget or args.budget), "--delta", str(args.delta)]
        for s in sets:
            command += ["--set", s]
        subprocess.run(command, check=True, cwd=ROOT)
    with open(out) as f, open(regret) as g:
        return list(csv.DictReader(f)), list(csv.DictReader(g))


def convergence_rows(name, regret_rows):
    """bench/rank_convergence.csv rows: per policy and sample count, the regret's median and quartiles."""
    by = {}
    for r in regret_rows:
        by.setdefault((r["policy"], int(r["samples"])), []).append(float(r["regret"]))
    rows = []
    for policy in POLICIES:
        for samples in sorted(s for p, s in by if p == policy):
            v = by[(policy, samples)]
            rows.append([name, policy, samples] + [f"{quantile(v, q):.6g}" for q in (0.5, 0.25, 0.75)])
    return rows


def true_summary(name, true_dir=HERE):
    with open(os.path.join(true_dir, f"rank_true_{name}.csv")) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    q = sorted((float(r["quality"]) for r in rows), reverse=True)
    return len(q), q[0], sum(1 for x in q if x >= q[0] - 0.02), int(rows[0]["samples"])


def svg_plot(stats, budget, path):
    """Box plots (quartiles, median line, whiskers to min/max) on a log axis, one panel per scenario."""
    width, row_h, left, right, top = 760, 22, 90, 30, 30
    lo, hi = 10.0, float(budget)
    panels = list(stats.items())
    height = top + sum(len(POLICIES) * row_h + 50 for _ in panels) + 20
    x = lambda v: left + (math.log10(max(min(v, hi), lo)) - math.log10(lo)) / (math.log10(hi) - math.log10(lo)) * (width - left - right)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{left}" y="18" font-size="14">Samples until the recommendation stays within 0.02 of the best (log scale)</text>']
    y0 = top
    for name, per_policy in panels:
        out.append(f'<text x="{left}" y="{y0 + 14}" font-weight="bold">{name}</text>')
        y0 += 20
        decade = lo
        while decade <= hi * 1.0001:
            xd = x(decade)
            out.append(f'<line x1="{xd:.1f}" y1="{y0}" x2="{xd:.1f}" y2="{y0 + len(POLICIES) * row_h}" stroke="#ddd"/>')
            out.append(f'<text x="{xd:.1f}" y="{y0 + len(POLICIES) * row_h + 14}" text-anchor="middle">{decade:g}</text>')
            decade *= 10
        for i, policy in enumerate(POLICIES):
            values = per_policy[policy]
            yc = y0 + i * row_h + row_h / 2
            out.append(f'<text x="{left - 6}" y="{yc + 4}" text-anchor="end">{policy}</text>')
            q0, q1, q2, q3, q4 = (quantile(values, p) for p in (0, 0.25, 0.5, 0.75, 1))
            out.append(f'<line x1="{x(q0):.1f}" y1="{yc}" x2="{x(q4):.1f}" y2="{yc}" stroke="#333"/>')
            out.append(f'<rect x="{x(q1):.1f}" y="{yc - 7}" width="{max(x(q3) - x(q1), 1):.1f}" height="14" fill="#9ecae1" stroke="#333"/>')
            out.append(f'<line x1="{x(q2):.1f}" y1="{yc - 7}" x2="{x(q2):.1f}" y2="{yc + 7}" stroke="#d62728" stroke-width="2"/>')
            censored = sum(1 for v in values if math.isinf(v))
            if censored:
                out.append(f'<text x="{x(hi) + 4:.1f}" y="{yc + 4}">{censored}×&gt;</text>')
        y0 += len(POLICIES) * row_h + 30
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--program", default=os.path.join(ROOT, "build-plan/bin/rank_benchmark"))
    parser.add_argument("--work", default=None, help="where the outcome tables and run CSVs go (default: the program's build dir)")
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--budget", type=int, default=100000)
    parser.add_argument("--delta", type=float, default=0.1)
    parser.add_argument("--held-out-budget", type=int, default=30000, help="budget on the held-out parts")
    parser.add_argument("--skip-run", action="store_true", help="reuse existing run CSVs")
    args = parser.parse_args()
    if args.work is None:
        args.work = os.path.dirname(os.path.dirname(os.path.abspath(args.program)))

    stats, lines = {}, []
    lines.append("## `pushgrasp rank`: sample efficiency of the policies (issue 5)\n")
    lines.append(f"Measured {datetime.date.today()} by `python3 bench/rank_bench.py` ({args.seeds} seeds per policy, "
                 f"budget {args.budget} samples per run, {platform.machine()}). Release build.\n")
    lines.append("**Method.** The true quality of every candidate comes from one uniform run with 2,000 samples per "
                 "candidate (pose-error seed 1000), cached in `bench/rank_true_<scenario>.csv`. That run is also an "
                 "outcome table. Each benchmark seed runs the planner's own `Rank()` with default settings (batch 16, `recommend lower_bound`) "
                 "on arms that replay the table with the 2,000 pose errors in a random order specific to the seed. "
                 "Pull j of every candidate is the same table column, so the common random numbers are kept, and "
                 "a run costs milliseconds instead of a new simulation. A candidate pulled more than 2,000 times "
                 "starts the same order again. *Samples needed* is the sample count at the first batch after which "
                 "the recommendation's true quality stays within 0.02 of the best candidate's until the run ends. "
                 "A run that ends while still outside this band counts as more than its budget (\"> budget\"). For "
                 "`lucb` (ε = 0.02, δ = " + f"{args.delta:g}" + ") the run ends at its certified stop; *wrong* "
                 "counts certified answers more than ε below the best.\n")
    convergence = []
    for name, config, sets, description in SCENARIOS:
        rows, regret_rows = run(args, name, config, sets)
        convergence += convergence_rows(name, regret_rows)
        arms, best, near, per_arm = true_summary(name)
        lines.append(f"### {name}: {description}\n")
        lines.append(f"{arms} candidates; best true quality {best:.4f}; {near} candidates lie within 0.02 of it.\n")
        lines.append("| policy | median samples | quartiles | min–max | converged | stop reasons | certified wrong |")
        lines.append("|---|---|---|---|---|---|---|")
        per_policy = {}
        for policy in POLICIES:
            rs = [r for r in rows if r["policy"] == policy]
            values = [int(r["samples_needed"]) if r["converged"] == "1" else math.inf for r in rs]
            per_policy[policy] = values
            reasons = {}
            for r in rs:
                reasons[r["stop_reason"]] = reasons.get(r["stop_reason"], 0) + 1
            certified = sum(1 for r in rs if r["stop_reason"] == "certified")
            wrong = sum(int(r["wrong"]) for r in rs)
            stop_samples = sorted(int(r["samples"]) for r in rs)
            reason_text = ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))
            if policy == "lucb":
                reason_text += f" (median stop at {quantile(stop_samples, 0.5):.0f} samples)"
            lines.append(f"| {policy} | {fmt(quantile(values, 0.5), args.budget)} | "
                         f"{fmt(quantile(values, 0.25), args.budget)}–{fmt(quantile(values, 0.75), args.budget)} | "
                         f"{fmt(min(values), args.budget)}–{fmt(max(values), args.budget)} | "
                         f"{sum(1 for v in values if not math.isinf(v))}/{len(values)} | {reason_text} | "
                         f"{f'{wrong}/{certified} (δ = {args.delta:g})' if certified else '—'} |")
        stats[name] = per_policy
        med = {p: quantile(per_policy[p], 0.5) for p in POLICIES}
        adaptive = [p for p in POLICIES if p not in ("uniform", "pruning")]
        best_policy = min(adaptive, key=lambda p: med[p])
        ratio = lambda a, b: "n/a" if math.isinf(med[b]) or med[b] == 0 else (
            f"> {args.budget / med[b]:.1f}×" if math.isinf(med[a]) else f"{med[a] / med[b]:.1f}×")
        lines.append("")
        lines.append(f"Best adaptive policy by median: **{best_policy}**. uniform / {best_policy} = "
                     f"{ratio('uniform', best_policy)} (target ≥ 10×), pruning / {best_policy} = "
                     f"{ratio('pruning', best_policy)} (target ≥ 5×).\n")
    lines.append("**Reading.** The bundled scenario is nearly degenerate. Its best qualities cluster at 0.99–0.998, "
                 "15 candidates lie within the 0.02 band, and three of them (c001–c003, angle 0°) are among the first "
                 "candidates in index order, so a recommendation made after the first batch is often already in the "
                 "band (the minimum of 16 samples). The wider uncertainty spreads the qualities (best 0.863, 7 "
                 "candidates in the band) and is the more telling case. The tables give the ratios against the issue's "
                 "targets (≥ 10× fewer samples than uniform, ≥ 5× fewer than pruning) as measured, met or not. "
                 "The certificate's union bound is conservative: no certified `lucb` or `top_two` answer was wrong, "
                 "against the δ it allows. On the wide scenario they do not certify within the budget, because too "
                 "many candidates sit within a few ε of each other. "
                 "An earlier run of this benchmark (same tables and seeds) used the posterior-mean recommendation "
                 "(`--recommend mean`). On wide, its medians were uniform 18336, pruning 5988, ucb1 6768, "
                 "bayes_ucb 4568, thompson 6136 and lucb 9744. On default they were uniform 1472, pruning 1328, "
                 "ucb1 1104, bayes_ucb 328, thompson 840 and lucb 256. Those numbers are why `lower_bound` "
                 "became the default.\n")
    lines.append("**Why `neighbour_thompson` can beat the need to sample every candidate.** On the default "
                 "scenario 10× uniform means under 147 samples for 224 candidates, fewer than one each, while 14 "
                 "candidates at 0.95–0.975 sit just below the band. Only structure helps there. A quality is a "
                 "success rate averaged over the pose error, so candidates within a pose-error std (angle and "
                 "lateral offset) have similar qualities, and so, often, does a candidate's twin (the same line "
                 "with the jaws swapped; the best candidate c102 at 180° and c002 at 0° through the same center). "
                 "Borrowing that evidence finds the ridge of good candidates and recommends its middle, which "
                 "stays right as the samples grow. The price is bias: a good candidate among poor neighbours can "
                 "look poor for good, so a fifth of the draws use the candidates' own posteriors. Without that rule "
                 "the triangle at 25 mm / 20° (held-out table) left 6 of 20 seeds without a band candidate at "
                 "60,000 samples. `top_two` also skips the pull per candidate but, with Beta(1, 1) priors and 224 "
                 "candidates, spreads its samples like `thompson`. The held-out table is the check on overfitting: "
                 "`neighbour_weight` 200, the twin weight 1 and the own-draw share 0.2 were chosen on the two "
                 "bundled scenarios (with the triangle at 25 mm / 20° for the own-draw share).\n")
    lines.append("### Held-out parts\n")
    lines.append(f"The same measure on other parts ({args.seeds} seeds, budget {args.held_out_budget}; their true "
                 "qualities stay in the build directory). No setting was tuned on them, except that the triangle "
                 "at 25 mm / 20° is where the own draws of neighbour_thompson proved necessary. Median samples "
                 "needed (quartiles); the last columns divide uniform's and pruning's medians by neighbour_thompson's.\n")
    lines.append("| scenario | candidates (in band) | " + " | ".join(HELD_OUT_POLICIES) + " | uniform / nt | pruning / nt |")
    lines.append("|---|---|" + "---|" * (len(HELD_OUT_POLICIES) + 2))
    for name, config, sets, description in HELD_OUT:
        rows, _ = run(args, name, config, sets, HELD_OUT_POLICIES, args.held_out_budget, args.work)
        arms, best, near, per_arm = true_summary(name, args.work)
        med, cells = {}, []
        for policy in HELD_OUT_POLICIES:
            values = [int(r["samples_needed"]) if r["converged"] == "1" else math.inf for r in rows if r["policy"] == policy]
            med[policy] = quantile(values, 0.5)
            cells.append(f"{fmt(med[policy], args.held_out_budget)} ({fmt(quantile(values, 0.25), args.held_out_budget)}–"
                         f"{fmt(quantile(values, 0.75), args.held_out_budget)})")
        nt = med["neighbour_thompson"]
        ratio = lambda p: "n/a" if math.isinf(nt) else (f"> {args.held_out_budget / nt:.1f}×" if math.isinf(med[p]) else f"{med[p] / nt:.1f}×")
        lines.append(f"| {description} | {arms} ({near}) | " + " | ".join(cells) + f" | {ratio('uniform')} | {ratio('pruning')} |")
    lines.append("")
    with open(os.path.join(HERE, "rank_convergence.csv"), "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(["scenario", "policy", "samples", "regret_median", "regret_q1", "regret_q3"])
        writer.writerows(convergence)
    svg_plot(stats, args.budget, os.path.join(HERE, "rank_bench.svg"))
    lines.append("![samples needed per policy](rank_bench.svg)\n")
    section = BEGIN + "\n" + "\n".join(lines) + END + "\n"

    results = os.path.join(HERE, "RESULTS.md")
    text = open(results).read() if os.path.exists(results) else "# Benchmark results\n"
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END) + 1:]
    else:
        text = text.rstrip("\n") + "\n\n" + section
    with open(results, "w") as f:
        f.write(text)
    print(section)


if __name__ == "__main__":
    sys.exit(main())
