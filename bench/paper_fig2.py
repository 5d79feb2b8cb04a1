#!/usr/bin/env python3
"""The paper's Fig. 2 (Kehoe et al. 2014) as a benchmark of both engines (issue 29). (a) Every candidate
grasp of the default part (`pushgrasp candidates configs/default.yaml`) at the paper's three reported
cells of its grid — 0.452 at 0.055·d / 5°, 0.550 at 0.172·d / 60°, 0.033 at 0.874·d / 41.7° — with the
error only across the closing axis (the paper's model) and with the same error along it too
(`uncertainty.isotropic: true`): per mode the candidate nearest to the three numbers (RMS over the
cells) and the lowest quality any candidate reaches at 0.874·d. Each cell is one `pushgrasp rank
--policy uniform` run (every candidate gets the same samples, sample j the same pose error for all:
the stream `evaluate` uses); the best fits are checked with `evaluate`. (b) The paper's grid
(configs/experiments/paper_sweep.yaml, 10 × 10 cells, 100 samples each) for the best-fitting candidate
under its mode, `sweep` on `simulation.engine=box2d` and `events` in one run: their agreement per cell
and the wall time of each, median over alternating runs. Writes its section of bench/RESULTS.md.

    nice python3 bench/paper_fig2.py --binary build/bin/pushgrasp     # or: cmake --build build --target bench_paper_fig2
"""
import argparse
import csv
import datetime
import json
import math
import os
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
# The paper's reported cells as (index into the grid's position stds, index into its orientation stds,
# the paper's quality). The grid is the paper's (10 linearly spaced values each); its 8th position std
# is 0.8756·d, which the paper prints as 0.874·d, and its 7th orientation std is 41.67°.
PAPER = [(0, 0, 0.452), (1, 9, 0.550), (7, 6, 0.033)]
MODES = {"axis-only": ["uncertainty.isotropic=false", "uncertainty.along_axis_std=0"],
         "isotropic": ["uncertainty.isotropic=true"]}


def run_json(args):
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def grid(binary):
    """The default grid's position stds, orientation stds and d (one sample per cell, only to read them)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = run_json([binary, "sweep", PAPER_SWEEP, "--out", tmp, "--samples", "1", "--json"])
    return out["positions"], out["orientations_deg"], out["diameter"]


def cell_sets(position, orientation):
    return [f"uncertainty.position_std={position!r}", f"uncertainty.orientation_std_deg={orientation!r}"]


def with_sets(args, sets):
    for s in sets:
        args += ["--set", s]
    return args


def rank_all(binary, candidates_csv, n_candidates, samples, seed, threads, sets):
    """Successes per candidate id, every candidate on the same `samples` pose errors."""
    out = run_json(with_sets([binary, "rank", DEFAULT, "--candidates", candidates_csv, "--policy", "uniform",
                              "--budget", str(n_candidates * samples), "--seed", str(seed),
                              "--threads", str(threads), "--json"], sets + ["plan.tie_break=none"]))
    assert all(r["pulls"] == samples for r in out["ranking"]), "uniform did not give every candidate the same samples"
    return {r["id"]: r["successes"] for r in out["ranking"]}


def grasp_sets(c):
    return [f"grasp.center=[{c['center_x']},{c['center_y']}]", f"grasp.angle_deg={c['angle_deg']}",
            f"grasp.opening={c['opening']}"]


def evaluate(binary, c, samples, seed, threads, sets):
    return run_json(with_sets([binary, "evaluate", DEFAULT, "--samples", str(samples), "--seed", str(seed),
                               "--threads", str(threads), "--json"], grasp_sets(c) + sets))


def sweep(binary, c, seed, threads, sets):
    """One `sweep` of the paper's grid: (its JSON, wall seconds of the process)."""
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        out = run_json(with_sets([binary, "sweep", PAPER_SWEEP, "--out", tmp, "--seed", str(seed),
                                  "--threads", str(threads), "--json"], grasp_sets(c) + sets))
        return out, time.perf_counter() - start


def rms(values):
    return math.sqrt(sum((v - p) ** 2 for v, (_, _, p) in zip(values, PAPER)) / len(PAPER))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--samples", type=int, default=200, help="samples per candidate and cell in the fit")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--runs", type=int, default=3, help="sweeps per engine, alternating, for the timing")
    parser.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    args = parser.parse_args()
    started = time.perf_counter()

    positions, orientations, d = grid(args.binary)
    cells = [(positions[i], orientations[j]) for i, j, _ in PAPER]
    labels = [f"{positions[i] / d:.3f}·d / {orientations[j]:.1f}°" for i, j, _ in PAPER]
    with tempfile.TemporaryDirectory() as tmp:
        candidates_csv = os.path.join(tmp, "candidates.csv")
        subprocess.run([args.binary, "candidates", DEFAULT, "--out", candidates_csv], check=True,
                       capture_output=True)
        with open(candidates_csv) as f:
            candidates = {row["id"]: row for row in csv.DictReader(f)}
        fit = {}
        for mode, mode_sets in MODES.items():
            per_cell = [rank_all(args.binary, candidates_csv, len(candidates), args.samples, args.seed,
                                 args.threads, mode_sets + cell_sets(*cell)) for cell in cells]
            rates = {cid: [s[cid] / args.samples for s in per_cell] for cid in candidates}
            best = min(rates, key=lambda cid: (rms(rates[cid]), cid))
            lowest = min(rates, key=lambda cid: (rates[cid][2], cid))
            # The best fit and the lowest at 0.874·d again through `evaluate`: the same numbers (the same
            # stream) plus the outcomes and the paper's pdf-weighted estimator.
            check = {cid: [evaluate(args.binary, candidates[cid], args.samples, args.seed, args.threads,
                                    mode_sets + cell_sets(*cell)) for cell in cells] for cid in {best, lowest}}
            for cid, runs in check.items():
                assert [r["outcomes"]["force_closure"] for r in runs] == [round(q * args.samples) for q in rates[cid]], \
                    f"{cid}: evaluate and rank disagree"
            fit[mode] = {"rates": rates, "best": best, "lowest": lowest, "check": check}
            print(f"{mode}: best fit {best} RMS {rms(rates[best]):.3f} "
                  f"({' / '.join(f'{q:.3f}' for q in rates[best])}); lowest at {labels[2]}: "
                  f"{rates[lowest][2]:.3f} ({lowest})", flush=True)

    mode = min(fit, key=lambda m: rms(fit[m]["rates"][fit[m]["best"]]))
    chosen = candidates[fit[mode]["best"]]
    engines = {"box2d": [], "events": []}
    for _ in range(args.runs):
        for engine in engines:
            engines[engine].append(sweep(args.binary, chosen, args.seed, args.threads,
                                         MODES[mode] + [f"simulation.engine={engine}"]))
    box, events = engines["box2d"][0][0], engines["events"][0][0]
    for engine, runs in engines.items():  # every run of an engine gives the same cells
        assert all(r[0]["cells"] == runs[0][0]["cells"] for r in runs), f"{engine}: runs differ"
    pairs = list(zip(box["cells"], events["cells"]))
    diffs = [abs(b["quality"] - e["quality"]) for b, e in pairs]
    # Samples whose outcome differs, at least: half the outcome counts' L1 distance per cell.
    moved = [sum(abs(b["outcomes"][k] - e["outcomes"][k]) for k in b["outcomes"]) // 2 for b, e in pairs]
    total = sum(b["samples"] for b, _ in pairs)
    wall = {e: statistics.median(r[1] for r in runs) for e, runs in engines.items()}
    library = {e: statistics.median(r[0]["seconds"] for r in runs) for e, runs in engines.items()}
    at = lambda out, i, j: out["cells"][i * len(orientations) + j]
    print(f"grid for {chosen['id']} ({mode}): {sum(x == 0 for x in diffs)}/{len(pairs)} cells the same quality, "
          f"max |Δ| {max(diffs):.3f}, at least {sum(moved)}/{total} samples differ; events fallbacks "
          f"{events['fallbacks']}/{total}; wall median box2d {wall['box2d']:.2f} s, events {wall['events']:.2f} s "
          f"({wall['box2d'] / wall['events']:.2f}×)")

    def row(mode_name, cid, kind):
        r, runs = fit[mode_name]["rates"][cid], fit[mode_name]["check"][cid]
        c = candidates[cid]
        pdf = " / ".join(f"{x['pdf_weighted']:.3f}" for x in runs)
        return (f"| {mode_name} | {kind} | {cid} ({float(c['center_x']):.2f}, {float(c['center_y']):.2f}), "
                f"{float(c['angle_deg']):.1f}°, opening {float(c['opening']):.1f} | "
                + " | ".join(f"{q:.3f}" for q in r) + f" | {rms(r):.3f} | {pdf} |")

    def caught(mode_name, cid):
        """At 0.874·d: the share missed (the part not between the jaws) and the success rate of the rest."""
        o = fit[mode_name]["check"][cid][2]["outcomes"]
        rest = args.samples - o["missed"]
        return f"{o['missed'] / args.samples:.2f} missed, {o['force_closure'] / rest:.2f} of the rest succeed"

    lines = [
        BEGIN,
        "## The paper's Fig. 2: fitting its three numbers, and the grid on both engines",
        "",
        f"`nice python3 bench/paper_fig2.py --samples {args.samples}` ({datetime.date.today()}, {cpu_model()}, "
        f"{os.cpu_count()} cores, {args.threads} threads, seed {args.seed}, {time.perf_counter() - started:.0f} s "
        f"in all, load average {os.getloadavg()[0]:.1f} at the end; docs/sweep.md, \"Fitting the paper's three "
        f"numbers\"). All {len(candidates)} candidates of configs/default.yaml at the paper's three cells, "
        f"{args.samples} common samples each (`rank --policy uniform`), success rate (`mean`); d = {d:.1f} mm. "
        "RMS against the paper's 0.452 / 0.550 / 0.033; the last column is the paper's pdf-weighted "
        "estimator on the same samples (`evaluate`).",
        "",
        f"| error | | candidate | {labels[0]} | {labels[1]} | {labels[2]} | RMS | pdf-weighted |",
        "|---|---|---|---|---|---|---|---|",
        "| paper | | grasp A1 (drawn only) | 0.452 | 0.550 | 0.033 | | |",
    ]
    for m in fit:
        lines.append(row(m, fit[m]["best"], "best fit"))
        lines.append(row(m, fit[m]["lowest"], f"lowest at {labels[2]}"))
    lines += [
        "",
        f"At {labels[2]}, axis-only: {caught('axis-only', fit['axis-only']['lowest'])} for the lowest candidate "
        f"({fit['axis-only']['lowest']}); isotropic best fit ({fit['isotropic']['best']}): "
        f"{caught('isotropic', fit['isotropic']['best'])}.",
        "",
        f"The paper's grid (configs/experiments/paper_sweep.yaml, 100 cells × 100 samples) for "
        f"{chosen['id']} under the {mode} error, `sweep` with `--set simulation.engine=box2d` and `events`, "
        f"{args.runs} runs each alternating (each engine's runs bit-identical):",
        "",
        "| | box2d | events |",
        "|---|---|---|",
        f"| wall time, median | {wall['box2d']:.2f} s | {wall['events']:.2f} s |",
        f"| library's `seconds`, median | {library['box2d']:.2f} s | {library['events']:.2f} s |",
        f"| ratio box2d / events (wall) | | {wall['box2d'] / wall['events']:.2f}× |",
        f"| fallbacks | | {events['fallbacks']} of {total} |",
        "| quality at the three cells | " + " / ".join(f"{at(box, i, j)['quality']:.2f}" for i, j, _ in PAPER) + " | "
        + " / ".join(f"{at(events, i, j)['quality']:.2f}" for i, j, _ in PAPER) + " |",
        f"| minimum, maximum cell | {box['min']['quality']:.2f}, {box['max']['quality']:.2f} | "
        f"{events['min']['quality']:.2f}, {events['max']['quality']:.2f} |",
        "",
        f"Agreement: {sum(x == 0 for x in diffs)} of {len(pairs)} cells the same quality, largest difference "
        f"{max(diffs):.3f} (mean {statistics.mean(diffs):.4f}); at least {sum(moved)} of {total} samples end "
        "differently (half the outcome counts' distance, per cell).",
        END,
    ]
    replace_section(args.results, BEGIN, END, "\n".join(lines))


if __name__ == "__main__":
    main()
