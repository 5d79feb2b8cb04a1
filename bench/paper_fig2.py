#!/usr/bin/env python3
"""The paper's Fig. 2 (Kehoe et al. 2014) as a benchmark of both engines (issue 29).
(a) Every candidate grasp of the default part (`pushgrasp candidates configs/default.yaml`) at the three
cells the paper reports — 0.452 at 0.055·d / 5°, 0.550 at 0.172·d / 60°, 0.033 at 0.874·d / 41.7° —
with the error only across the closing axis (the paper's model) and with the same error along it too
(`uncertainty.isotropic: true`); one `evaluate` per candidate and cell, every candidate on the same
pose errors. Per mode and estimator (the paper's pdf-weighted one and the success rate): the
candidate nearest to the three numbers (RMS over the cells) and the lowest quality any candidate
reaches at 0.874·d. (b) The paper's grid (configs/experiments/paper_sweep.yaml, 10 × 10 cells, 100
samples each) for the best pdf-weighted fit under its mode, `sweep` on `simulation.engine=box2d` and on
`events` in one run: their agreement per cell and the wall time of each, median over alternating runs.
Writes its section of bench/RESULTS.md. It lowers its own priority (nice 10): the machine is shared.

    python3 bench/paper_fig2.py --binary build/bin/pushgrasp     # or: cmake --build build --target bench_paper_fig2
"""
import argparse
import concurrent.futures
import csv
import datetime
import json
import math
import os
import resource
import statistics
import subprocess
import tempfile
import time

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- paper-fig2:begin (written by bench/paper_fig2.py) -->"
END = "<!-- paper-fig2:end -->"
DEFAULT = os.path.join(ROOT, "configs", "default.yaml")
PAPER_SWEEP = os.path.join(ROOT, "configs", "experiments", "paper_sweep.yaml")
# The paper's reported cells as printed: (position std in d, orientation std in degrees, quality). On its
# grid (10 values from 0.055·d to 1.11·d) the third is the 8th position std, 0.8756·d.
PAPER = [(0.055, 5.0, 0.452), (0.172, 60.0, 0.550), (0.874, 41.7, 0.033)]
ESTIMATORS = ("pdf_weighted", "mean")  # the paper's estimator and the success rate
SHORT = {"pdf_weighted": "pdf-weighted", "mean": "success rate"}
MODES = {"axis-only": ["uncertainty.isotropic=false", "uncertainty.along_axis_std=0"],
         "isotropic": ["uncertainty.isotropic=true"]}
AUDIT = "c211"  # the audit's isotropic fit (issue 29), shown beside this run's fits
# Bins of |δy| (across the closing axis) in diameters, for the success rate of the samples not missed.
BINS = [0, 0.2, 0.4, 0.6, math.inf]


def run_json(args):
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def with_sets(args, sets):
    for s in sets:
        args += ["--set", s]
    return args


def grasp_sets(c):
    return [f"grasp.center=[{c['center_x']},{c['center_y']}]", f"grasp.angle_deg={c['angle_deg']}",
            f"grasp.opening={c['opening']}"]


def grid(binary):
    """The paper's grid as `sweep` makes it: position stds, orientation stds, d (one sample a cell)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = run_json([binary, "sweep", PAPER_SWEEP, "--out", tmp, "--samples", "1", "--json"])
    return out["positions"], out["orientations_deg"], out["diameter"]


def evaluate(binary, c, samples, seed, sets, samples_out):
    """One `evaluate` at one thread (the pool runs one per core): mean, pdf_weighted, outcomes."""
    out = run_json(with_sets([binary, "evaluate", DEFAULT, "--samples", str(samples), "--seed", str(seed),
                              "--threads", "1", "--samples-out", samples_out, "--json"], grasp_sets(c) + sets))
    return {k: out[k] for k in ("mean", "pdf_weighted", "outcomes")}


def sweep(binary, c, seed, threads, sets):
    """One `sweep` of the paper's grid: (its JSON, wall seconds of the process)."""
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        out = run_json(with_sets([binary, "sweep", PAPER_SWEEP, "--out", tmp, "--seed", str(seed),
                                  "--threads", str(threads), "--json"], grasp_sets(c) + sets))
        return out, time.perf_counter() - start


def rms(values):
    return math.sqrt(sum((v - p) ** 2 for v, (_, _, p) in zip(values, PAPER)) / len(PAPER))


def cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--samples", type=int, default=1000, help="samples per candidate and cell in the fit")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=2, help="evaluate processes at a time; sweep's threads")
    parser.add_argument("--runs", type=int, default=3, help="sweeps per engine, alternating, for the timing")
    parser.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    args = parser.parse_args()
    os.nice(10)
    started = time.perf_counter()

    positions, orientations, d = grid(args.binary)
    labels = [f"{p}·d / {o:g}°" for p, o, _ in PAPER]
    tmp_dir = tempfile.TemporaryDirectory()
    tmp = tmp_dir.name
    candidates_csv = os.path.join(tmp, "candidates.csv")
    subprocess.run([args.binary, "candidates", DEFAULT, "--out", candidates_csv], check=True, capture_output=True)
    with open(candidates_csv) as f:
        candidates = {row["id"]: row for row in csv.DictReader(f)}

    # (a) fit[mode][id] = one result per paper cell; the samples of the third cell stay in tmp.
    samples_csv = lambda mode, cid, k: os.path.join(tmp, f"{mode}_{cid}_{k}.csv")
    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(args.threads) as pool:
        for mode, mode_sets in MODES.items():
            for cid, c in candidates.items():
                for k, (p, o, _) in enumerate(PAPER):
                    sets = mode_sets + [f"uncertainty.position_std={p * d!r}", f"uncertainty.orientation_std_deg={o}"]
                    jobs[mode, cid, k] = pool.submit(evaluate, args.binary, c, args.samples, args.seed, sets,
                                                     samples_csv(mode, cid, k))
    fit = {mode: {cid: [jobs[mode, cid, k].result() for k in range(len(PAPER))] for cid in candidates}
           for mode in MODES}
    fit_wall, fit_cpu = time.perf_counter() - started, cpu_seconds()
    q = lambda mode, cid, est: [r[est] for r in fit[mode][cid]]
    best = {(m, e): min(candidates, key=lambda cid: (rms(q(m, cid, e)), cid)) for m in MODES for e in ESTIMATORS}
    lowest = {(m, e): min(candidates, key=lambda cid: (q(m, cid, e)[2], cid)) for m in MODES for e in ESTIMATORS}
    for (m, e), cid in best.items():
        print(f"{m}, {e}: best fit {cid} {' / '.join(f'{x:.3f}' for x in q(m, cid, e))} RMS "
              f"{rms(q(m, cid, e)):.3f}; lowest at {labels[2]}: {q(m, lowest[m, e], e)[2]:.3f} ({lowest[m, e]})",
              flush=True)

    # (b) the paper's grid for the best pdf-weighted fit, on both engines.
    mode = min(MODES, key=lambda m: rms(q(m, best[m, "pdf_weighted"], "pdf_weighted")))
    chosen = candidates[best[mode, "pdf_weighted"]]
    engines = {"box2d": [], "events": []}
    for _ in range(args.runs):
        for engine in engines:
            engines[engine].append(sweep(args.binary, chosen, args.seed, args.threads,
                                         MODES[mode] + [f"simulation.engine={engine}"]))
    for engine, runs in engines.items():
        assert all(r[0]["cells"] == runs[0][0]["cells"] for r in runs), f"{engine}: runs differ"
    box, events = engines["box2d"][0][0], engines["events"][0][0]
    pairs = list(zip(box["cells"], events["cells"]))
    same = sum(b["outcomes"] == e["outcomes"] for b, e in pairs)
    diffs = [abs(b["mean"] - e["mean"]) for b, e in pairs]
    # Samples ending differently, at least: half the outcome counts' L1 distance per cell.
    moved = sum(sum(abs(b["outcomes"][k] - e["outcomes"][k]) for k in b["outcomes"]) // 2 for b, e in pairs)
    total = sum(b["samples"] for b, _ in pairs)
    wall = {e: statistics.median(r[1] for r in runs) for e, runs in engines.items()}
    library = {e: statistics.median(r[0]["seconds"] for r in runs) for e, runs in engines.items()}
    ratio = wall["box2d"] / wall["events"]
    # The grid's cells nearest to the paper's printed ones.
    nearest = lambda values, v: min(range(len(values)), key=lambda i: abs(values[i] - v))
    grid_cells = [nearest(positions, p * d) * len(orientations) + nearest(orientations, o) for p, o, _ in PAPER]
    print(f"grid for {chosen['id']} ({mode}): {same}/{len(pairs)} cells with the same outcome counts, max |Δ| "
          f"{max(diffs):.3f}, at least {moved}/{total} samples differ; events fallbacks {events['fallbacks']}/{total}; "
          f"wall median box2d {wall['box2d']:.2f} s, events {wall['events']:.2f} s ({ratio:.2f}×)")

    def pose(cid):
        c = candidates[cid]
        return (f"{cid} ({float(c['center_x']):.2f}, {float(c['center_y']):.2f}), {float(c['angle_deg']):.1f}°, "
                f"opening {float(c['opening']):.1f}")

    rows = {}  # (mode, id) -> {what it is: [by which estimators]}, in the order shown
    for m in MODES:
        for kind, chosen_by in (("best fit", best), (f"lowest at {labels[2]}", lowest)):
            for est in ESTIMATORS:
                rows.setdefault((m, chosen_by[m, est]), {}).setdefault(kind, []).append(SHORT[est])
        rows.setdefault((m, AUDIT), {})["the audit's fit"] = []
    what = lambda kinds: "; ".join(k + (f" ({', '.join(e)})" if e else "") for k, e in kinds.items())
    pair = lambda m, cid, f: f"{f(q(m, cid, 'pdf_weighted')):.3f} ({f(q(m, cid, 'mean')):.3f})"
    fit_rows = [f"| {m} | {what(kinds)} | {pose(cid)} | "
                + " | ".join(pair(m, cid, lambda v, k=k: v[k]) for k in range(len(PAPER))) + f" | {pair(m, cid, rms)} |"
                for (m, cid), kinds in rows.items()]

    def caught(m, cid):
        """At the third cell: the share missed (the part not between the jaws), then per bin of |δy| the
        success rate of the samples not missed, and how many they are."""
        with open(samples_csv(m, cid, 2)) as f:
            rows = list(csv.DictReader(f))
        cells = [f"{sum(r['outcome'] == 'missed' for r in rows) / len(rows):.2f}"]
        for lo, hi in zip(BINS, BINS[1:]):
            kept = [r for r in rows if lo <= abs(float(r["dy"])) / d < hi and r["outcome"] != "missed"]
            wins = sum(r["outcome"] == "force_closure" for r in kept)
            cells.append(f"{wins / len(kept):.2f} ({len(kept)})" if kept else "–")
        return f"| {m} | {cid} | " + " | ".join(cells) + " |"

    lines = [
        BEGIN,
        "## The paper's Fig. 2: fitting its three numbers, and the grid on both engines",
        "",
        f"`python3 bench/paper_fig2.py --samples {args.samples}` ({datetime.date.today()}, {cpu_model()}, "
        f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the end; docs/sweep.md, \"Fitting "
        f"the paper's three numbers\"). All {len(candidates)} candidates of configs/default.yaml (d = {d:.1f} mm) "
        f"at the paper's three cells as it prints them, {args.samples} samples each, seed {args.seed} (every "
        f"candidate on the same pose errors), default engine; the fit took {fit_wall:.0f} s ({fit_cpu:.0f} CPU s, "
        f"{args.threads} `evaluate` processes at a time). Each entry: the pdf-weighted quality (the paper's "
        "estimator), and in brackets the success rate (`mean`); RMS against the paper's 0.452 / 0.550 / 0.033.",
        "",
        f"| error | which | candidate | {labels[0]} | {labels[1]} | {labels[2]} | RMS |",
        "|---|---|---|---|---|---|---|",
        "| paper | | grasp A1 (drawn only) | 0.452 | 0.550 | 0.033 | |",
    ] + fit_rows + [""]
    bins = [f"{lo}–{hi}·d" if hi < math.inf else f"≥ {lo}·d" for lo, hi in zip(BINS, BINS[1:])]
    shown = dict.fromkeys([(m, cid) for m in MODES for cid in (best[m, "pdf_weighted"], lowest[m, "pdf_weighted"], AUDIT)])
    lines += [
        f"At {labels[2]}, the pdf-weighted fits: the share of samples missed (the part not between the jaws) "
        "and the success rate of the rest by |δy| (across the closing axis), with how many samples that is:",
        "",
        "| error | candidate | missed | " + " | ".join(f"\\|δy\\| {b}" for b in bins) + " |",
        "|---|---|---|" + "---|" * len(bins),
    ] + [caught(m, cid) for m, cid in shown] + [
        "",
        f"The paper's grid (configs/experiments/paper_sweep.yaml, 100 cells × 100 samples, seed {args.seed}) for "
        f"{chosen['id']} under the {mode} error, `sweep --threads {args.threads}` with `--set "
        f"simulation.engine=box2d` and `events`, runs alternating, {args.runs} per engine (each engine's runs "
        "bit-identical):",
        "",
        "| | box2d | events |",
        "|---|---|---|",
        f"| wall time, median | {wall['box2d']:.2f} s | {wall['events']:.2f} s |",
        f"| library's `seconds`, median | {library['box2d']:.2f} s | {library['events']:.2f} s |",
        f"| ratio box2d / events (wall) | | {ratio:.2f}× |",
        f"| fallbacks | | {events['fallbacks']} of {total} |",
        "| pdf-weighted at the grid's " + ", ".join(
            f"{positions[i // len(orientations)] / d:.4f}·d / {orientations[i % len(orientations)]:.2f}°"
            for i in grid_cells) + " | " + " / ".join(f"{box['cells'][i]['pdf_weighted']:.3f}" for i in grid_cells)
        + " | " + " / ".join(f"{events['cells'][i]['pdf_weighted']:.3f}" for i in grid_cells) + " |",
        f"| lowest, highest cell (`mean`) | {box['min']['quality']:.2f}, {box['max']['quality']:.2f} | "
        f"{events['min']['quality']:.2f}, {events['max']['quality']:.2f} |",
        "",
        f"Agreement: {same} of {len(pairs)} cells have the same outcome counts on both engines; the largest "
        f"difference in a cell's success rate is {max(diffs):.3f} (mean {statistics.mean(diffs):.4f}); at least "
        f"{moved} of {total} samples end differently (half the outcome counts' distance, per cell). Whole run: "
        f"{time.perf_counter() - started:.0f} s.",
        END,
    ]
    tmp_dir.cleanup()
    replace_section(args.results, BEGIN, END, "\n".join(lines))


if __name__ == "__main__":
    main()
