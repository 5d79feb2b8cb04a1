#!/usr/bin/env python3
"""The event engine against Box2D (issue 29, stages 1 to 3): on the bundled scenarios and on held-out parts
(bench/fidelity_bench.py's, invented there; nothing was tuned on them), at narrow (0.055·d, 5°) and
wide (0.3·d, 30°) uncertainty, on common samples: outcome agreement of `simulation.engine=events`
with `box2d` and of both with `--accuracy reference`, the final turn's difference events − box2d where
both succeed, the fallback rate and the fallbacks' reasons, the grasps held at first touch or squeezed
until their contacts jam (PUSHGRASP_FALLBACK_REASONS=1); instructions per sample (callgrind, 1 thread) of both engines in one
run; and that engine=events gives the same results at 1 and 2 threads. Writes its section of
bench/RESULTS.md.

    nice python3 bench/engine_bench.py --binary build/bin/pushgrasp --samples 300 --reference-samples 100
    nice python3 bench/engine_bench.py --samples 200 --reasons-only default,rectangle   # just the reasons
"""
import argparse
import collections
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

from fidelity_bench import evaluate_rows, scenarios
from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- engine-bench:begin (written by bench/engine_bench.py) -->"
END = "<!-- engine-bench:end -->"
CELLS = {"narrow": (0.055, 5), "wide": (0.3, 30)}
# The hand-over line of a squeeze Box2D closes on from its last step (evaluator/src/event_engine.cc).
HANDED_BACK = "squeezed to what the squeeze does not follow"


def evaluate(binary, config, samples, sets, tmp, tag, accuracy="default", threads=2):
    """One `evaluate` run: its JSON and its --samples-out rows in index order."""
    return evaluate_rows(binary, config, samples, sets, accuracy, tmp, tag, threads)


def evaluate_events(binary, config, samples, sets, tmp, tag):
    """engine=events: its JSON, its --samples-out rows in index order, its fallbacks' reasons and the
    events where its push handed Box2D the rest (PUSHGRASP_FALLBACK_REASONS=1 prints one stderr line
    per fallback and per such hand-over)."""
    csv_path = os.path.join(tmp, tag + ".csv")
    args = [binary, "evaluate", config, "--samples", str(samples), "--threads", "2", "--json",
            "--samples-out", csv_path]
    for s in sets + ["simulation.engine=events"]:
        args += ["--set", s]
    run = subprocess.run(args, check=True, capture_output=True, text=True,
                         env=dict(os.environ, PUSHGRASP_FALLBACK_REASONS="1"))
    with open(csv_path) as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["index"]))
    def tally(kind):
        return collections.Counter(line.split(": ", 1)[1] for line in run.stderr.splitlines()
                                   if line.startswith(f"pushgrasp {kind}: "))
    return json.loads(run.stdout), rows, tally("fallback"), tally("hand-over"), tally("held")


def simulate_outcome(binary, config, row, sets, turn_deg=0.0):
    """One sample (its pose error, its angle turned by `turn_deg`) again: its outcome."""
    args = [binary, "simulate", config, "--pose-error", f"{row['dx']},{row['dy']},{float(row['dtheta_deg']) + turn_deg}",
            "--json"]
    for s in sets:
        args += ["--set", s]
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)["outcome"]


def replay_fine(binary, config, row, sets, engine):
    """One sample again with every window 16× the default's: its outcome."""
    return simulate_outcome(binary, config, row, sets + ["simulation.window_scale=16", f"simulation.engine={engine}"])


# The issue's watershed band: a sample whose outcome changes within this turn of its start angle.
WATERSHED_DEG = 0.05


def on_watershed(binary, config, row, sets):
    """Whether the events engine's or the reference's outcome changes with the start angle turned by
    up to ±WATERSHED_DEG (at quarter and half steps)."""
    turns = [f * WATERSHED_DEG for f in (-1, -0.5, 0.5, 1)]
    for extra in (["simulation.engine=events"], ["simulation.accuracy=reference"]):
        outcomes = {simulate_outcome(binary, config, row, sets + extra, t) for t in [0.0] + turns}
        if len(outcomes) > 1:
            return True
    return False


def reasons_text(reasons):
    return "; ".join(f"{n} {why}" for why, n in reasons.most_common()) or "none"


def quantile(values, q):
    if not values:
        return float("nan")
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def instructions(binary, config, samples, sets):
    """Instructions per sample under callgrind at 1 thread: (I(samples) − I(1)) / (samples − 1)."""
    def run(n):
        args = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", binary, "evaluate", config,
                "--samples", str(n), "--threads", "1", "--json"]
        for s in sets:
            args += ["--set", s]
        err = subprocess.run(args, check=True, capture_output=True, text=True).stderr
        return int(re.search(r"Collected : (\d+)", err).group(1))
    return (run(samples) - run(1)) / (samples - 1)


def stripped(result):
    """The result without timing, thread count and the record (whose argv holds --threads)."""
    return {k: v for k, v in result.items() if k not in ("seconds", "samples_per_second", "threads", "record")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--samples", type=int, default=300)
    parser.add_argument("--reference-samples", type=int, default=100)
    parser.add_argument("--callgrind-samples", type=int, default=300)
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    parser.add_argument("--reasons-only", metavar="SCENARIOS",
                        help="comma-separated scenario names: print their fallbacks' reasons per cell and stop")
    args = parser.parse_args()

    if args.reasons_only:
        with tempfile.TemporaryDirectory() as tmp:
            chosen = args.reasons_only.split(",")
            for name, config, d in scenarios(tmp):
                if name not in chosen:
                    continue
                for cell, (pos, ori) in CELLS.items():
                    unc = [f"uncertainty.position_std={pos * d:.6g}", f"uncertainty.orientation_std_deg={ori}"]
                    ev, _, reasons, _, _ = evaluate_events(args.binary, config, args.samples, unc, tmp, name + cell)
                    print(f"{name} {cell}: {ev['fallbacks']}/{args.samples}: {reasons_text(reasons)}", flush=True)
        return

    rows = []
    disagreements = []  # (scenario, cell, index, box2d, events, reference or "", box2d ×16, events ×16, watershed)
    pooled_ref_turn = {"box2d": [], "events": []}  # every cell's |turn − reference's|
    all_reasons = collections.Counter()
    all_handovers = collections.Counter()  # events the analytic push does not go past, and squeezes handed back
    with tempfile.TemporaryDirectory() as tmp:
        for name, config, d in scenarios(tmp):
            for cell, (pos, ori) in CELLS.items():
                unc = [f"uncertainty.position_std={pos * d:.6g}", f"uncertainty.orientation_std_deg={ori}"]
                tag = f"{name}_{cell}"
                box, box_rows = evaluate(args.binary, config, args.samples, unc + ["simulation.engine=box2d"], tmp, tag + "_b")
                ev, ev_rows, reasons, handovers, held = evaluate_events(args.binary, config, args.samples, unc, tmp,
                                                                        tag + "_e")
                all_reasons.update(reasons)
                all_handovers.update(handovers)
                n_ref = args.reference_samples
                _, ref_rows = evaluate(args.binary, config, n_ref, unc, tmp, tag + "_r", accuracy="reference")
                same = sum(a["outcome"] == b["outcome"] for a, b in zip(box_rows, ev_rows))
                success = lambda r: r["outcome"] == "force_closure"
                ref_box = sum(success(a) == success(r) for a, r in zip(box_rows[:n_ref], ref_rows))
                ref_ev = sum(success(a) == success(r) for a, r in zip(ev_rows[:n_ref], ref_rows))
                # Final turn where both succeed; a fallback sample is Box2D's run, bit for bit (difference 0).
                diffs = [abs(float(a["final_turn_deg"]) - float(b["final_turn_deg"]))
                         for a, b in zip(box_rows, ev_rows) if a["final_turn_deg"] and b["final_turn_deg"]]
                solved = [x for x in diffs if x > 0]
                # Against the reference: each engine's final turn where it and the reference succeed.
                def to_ref(rows_):
                    return [abs(float(a["final_turn_deg"]) - float(r["final_turn_deg"]))
                            for a, r in zip(rows_[:n_ref], ref_rows) if a["final_turn_deg"] and r["final_turn_deg"]]
                ref_turn = {e: to_ref(rs) for e, rs in (("box2d", box_rows), ("events", ev_rows))}
                for e, v in ref_turn.items():
                    pooled_ref_turn[e] += v
                row = {"scenario": name, "cell": cell, "samples": args.samples, "same": same,
                       "fallbacks": ev["fallbacks"], "n_ref": n_ref, "ref_box2d": ref_box, "ref_events": ref_ev,
                       "quality_box2d": box["quality"], "quality_events": ev["quality"],
                       "turn_median": statistics.median(solved) if solved else 0.0,
                       "turn_p99": quantile(solved, 0.99), "turn_over_0_1": sum(x > 0.1 for x in solved),
                       "turn_solved": len(solved), "reasons": reasons_text(reasons),
                       "handovers": sum(handovers.values()), "held": held["at jaw 2's first touch"],
                       "squeezed": held["squeezed until its contacts jam"],
                       "ref_turn": {e: (statistics.median(v) if v else float("nan"), quantile(v, 0.99))
                                    for e, v in ref_turn.items()}}
                rows.append(row)
                print(json.dumps(row), file=sys.stderr)
                for k, (a, b) in enumerate(zip(box_rows, ev_rows)):
                    if a["outcome"] != b["outcome"]:
                        disagreements.append((name, cell, k, a["outcome"], b["outcome"],
                                              ref_rows[k]["outcome"] if k < n_ref else "",
                                              replay_fine(args.binary, config, a, unc, "box2d"),
                                              replay_fine(args.binary, config, a, unc, "events"),
                                              "yes" if on_watershed(args.binary, config, a, unc) else "no"))
        default = os.path.join(ROOT, "configs", "default.yaml")
        d_default = next(d for name, _, d in scenarios(tmp) if name == "default")
        wide = [f"uncertainty.position_std={CELLS['wide'][0] * d_default:.6g}",
                f"uncertainty.orientation_std_deg={CELLS['wide'][1]}"]
        cost = {}
        for cell, unc in (("config", []), ("wide", wide)):
            cost[cell] = {e: instructions(args.binary, default, args.callgrind_samples, unc + [f"simulation.engine={e}"])
                          for e in ("box2d", "events")}
            print(json.dumps({cell: cost[cell]}), file=sys.stderr)
        threads_same = True
        for unc in ([], wide):
            sets = unc + ["simulation.engine=events"]
            one = evaluate(args.binary, default, 2000, sets, tmp, "t1", threads=1)[0]
            two = evaluate(args.binary, default, 2000, sets, tmp, "t2", threads=2)[0]
            threads_same = threads_same and stripped(one) == stripped(two)

    total = sum(r["samples"] for r in rows)
    same = sum(r["same"] for r in rows)
    fallbacks = sum(r["fallbacks"] for r in rows)
    n_ref = sum(r["n_ref"] for r in rows)
    held = sum(r["held"] for r in rows)
    squeezed = sum(r["squeezed"] for r in rows)
    lines = [BEGIN, "## Event engine, stages 1 to 3: the analytic push, the grasp held at first touch or squeezed until "
             "its contacts jam, the close's static test (issue 29)", "",
             f"`nice python3 bench/engine_bench.py --samples {args.samples} --reference-samples "
             f"{args.reference_samples} --callgrind-samples {args.callgrind_samples}` on {cpu_model()}. "
             "`simulation.engine=events` (the default) solves the push while jaw 1 alone touches the part (in closed form on its "
             "flat face, integrated on the limit surface on its rounded tips: docs/physics.md, \"Engines\") and hands "
             "Box2D the rest of the push (its last half step to jaw 2; a push ending stably flush is carried through "
             "the settle window in closed form) and the close, which ends once the contacts bearing the squeeze are "
             "in force closure at μ (stage 2), unless the push, carried (or followed) on to jaw 2's first touch, is held there "
             "(stage 3: force closure at μ, no motion of the squeeze consistent with the contacts; "
             "docs/physics.md, \"Held at first touch\") or where the squeeze, followed in Runge–Kutta steps, jams its "
             "contacts (docs/physics.md, \"Squeezed until the contacts jam\"); at an event the solver does not go past (two contacts on jaw 1 of "
             "which one slides, the part beside jaw 1's end) Box2D pushes on from its state; a sample it "
             "cannot solve exactly from its start runs on Box2D from the start (a fallback). Same seed (1), common samples; "
             "narrow 0.055·d / 5°, wide 0.3·d / 30°; held-out parts below the line (bench/fidelity_bench.py's; "
             "what was chosen on which parts: bench/RESULTS.md below the table). Final turn: |events − box2d| in degrees over the samples both "
             "engines succeed on and the events engine solved (a fallback is Box2D's run bit for bit).", "",
             "| scenario | cell | same outcome | fallbacks | reference agrees: box2d | events | quality box2d | events "
             "| turn median [°] | turn p99 [°] | turn > 0.1° | turn − reference's, median / p99 [°]: box2d | events |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    bundled = {"default", "gear", "l_shape", "rectangle", "square", "triangle"}
    for i, r in enumerate(rows):
        if i > 0 and rows[i - 1]["scenario"] in bundled and r["scenario"] not in bundled:
            lines.append("| | | | | | | | | | | | | |")
        lines.append(f"| {r['scenario']} | {r['cell']} | {r['same']}/{r['samples']} | {r['fallbacks']} | "
                     f"{r['ref_box2d']}/{r['n_ref']} | {r['ref_events']}/{r['n_ref']} | {r['quality_box2d']:.3f} | "
                     f"{r['quality_events']:.3f} | {r['turn_median']:.4f} | {r['turn_p99']:.3f} | "
                     f"{r['turn_over_0_1']}/{r['turn_solved']} | "
                     + " | ".join(f"{r['ref_turn'][e][0]:.3f} / {r['ref_turn'][e][1]:.2f}" for e in ("box2d", "events"))
                     + " |")
    lines += ["",
              f"Overall: the same outcome on {same} of {total} samples ({100 * same / total:.2f}%); "
              f"fallbacks {fallbacks} of {total} ({100 * fallbacks / total:.1f}%); agreement with the reference "
              f"{sum(r['ref_box2d'] for r in rows)}/{n_ref} (box2d) and {sum(r['ref_events'] for r in rows)}/{n_ref} "
              "(events); final turn against the reference's over all cells, median / p99: "
              + "; ".join(f"{e} {statistics.median(v):.3f}° / {quantile(v, 0.99):.2f}°" for e, v in pooled_ref_turn.items())
              + ".", "",
              "Fallbacks by reason (PushEnd::reason; per cell, most frequent first):", "",
              "| scenario | cell | fallbacks | reasons | push events handed over, squeezes handed back | held at first touch | squeezed |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['scenario']} | {r['cell']} | {r['fallbacks']} | {r['reasons']} | {r['handovers']} | {r['held']} | "
              f"{r['squeezed']} |" for r in rows]
    lines += ["", f"All cells: {reasons_text(all_reasons)}. Held at first touch: {held} of {total} samples; squeezed "
              f"until the contacts jam: {squeezed}.", "",
              "Where the analytic push met an event it does not go past (not a fallback: the push up to there is "
              "the solver's; the squeeze's solver follows it on where it can, else Box2D pushes on), all cells: "
              f"{reasons_text(collections.Counter({k: v for k, v in all_handovers.items() if k != HANDED_BACK}))}. "
              f"Squeezed part of the way, then closed by Box2D from the squeeze's last step: "
              f"{all_handovers[HANDED_BACK]}.", "",
              "Every sample where the engines disagree, replayed with `simulation.window_scale=16` on both (the "
              "reference's outcome where the sample is among its first ones), and whether it lies within "
              f"{WATERSHED_DEG}° of a watershed (the events engine's or the reference's outcome changes with the "
              "start angle turned by up to that much):", "",
              "| scenario | cell | sample | box2d | events | reference | box2d ×16 | events ×16 | watershed |",
              "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {' | '.join(str(x) for x in d)} |" for d in disagreements] or ["| none | | | | | | | | |"]
    sided = sum(d[4] == d[5] for d in disagreements)
    banded = sum(d[4] != d[5] and d[8] == "yes" for d in disagreements)
    lines += ["", f"Of {len(disagreements)} disagreements the reference sides with the events engine on {sided}; "
              f"of the others, {banded} lie within {WATERSHED_DEG}° of a watershed."]
    lines += ["",
              f"Instructions per sample (callgrind, 1 thread, {args.callgrind_samples} samples of configs/default.yaml, "
              "both engines in one run):", "",
              "| uncertainty | box2d | events | ratio |", "|---|---|---|---|"]
    for cell, c in cost.items():
        label = "the config's (10 mm, 10°)" if cell == "config" else "0.3·d / 30°"
        lines.append(f"| {label} | {c['box2d'] / 1e3:.0f} k | {c['events'] / 1e3:.0f} k | {c['box2d'] / c['events']:.2f}× |")
    lines += ["", "engine=events at 1 and 2 threads (2,000 samples of configs/default.yaml, at its uncertainty and "
              f"at 0.3·d / 30°): {'bit-identical' if threads_same else 'DIFFERENT'} JSON (timing and thread count aside).",
              END]
    replace_section(args.out, BEGIN, END, "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
