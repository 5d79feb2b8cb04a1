#!/usr/bin/env python3
"""Evaluator speed (issue 16): one paired run of two pushgrasp binaries (an older one, `--before`, and
this build). Per scenario: the per-sample cost ratio (CPU seconds of the whole process, user + system:
the machine is shared, so wall time says little; the two binaries run in turn, medians), how many outcomes are identical on common samples at the scenario's own uncertainty,
and at wide uncertainty (0.3·d, 30°) how often each binary's default run agrees with the older binary's
reference run (the fixed yardstick). Prints a JSON line per scenario and a Markdown summary; writes
nothing into bench/RESULTS.md (the tables there are assembled from its output).

    python3 bench/speed_bench.py --before /tmp/pg_base [--binary build/bin/pushgrasp] [--samples 2000]
"""
import argparse
import csv
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile

from fidelity_bench import diameter, scenarios, write_config

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# More held-out parts, invented for this benchmark (nothing was chosen on them): name, vertices,
# grasp centre (None: the centroid), closing-axis angle [deg], opening [mm].
MORE_HELD_OUT = [
    ("kite", [[0, 0], [40, -25], [110, 0], [40, 25]], None, 80, 150),
    ("star5", [[50, 0], [15.5, 11.3], [15.5, 47.6], [-5.9, 18.2], [-40.5, 29.4], [-19.1, 0], [-40.5, -29.4],
               [-5.9, -18.2], [15.5, -47.6], [15.5, -11.3]], None, 10, 150),
    ("wedge", [[0, 0], [120, 0], [120, 8], [0, 40]], None, 90, 110),
]


def all_scenarios(tmp):
    out = [(n, p, d, None) for n, p, d in scenarios(tmp)]
    for name, vertices, center, angle, opening in MORE_HELD_OUT:
        path = write_config(tmp, name, vertices, center, angle, opening,
                            "uncertainty: {position_std: 6, orientation_std_deg: 6, along_axis_std: 0}\n")
        out.append((name, path, diameter(vertices), None))
    for name in sorted(os.listdir(os.path.join(HERE, "heldout"))):
        out.append((name[:-5], os.path.join(HERE, "heldout", name), None, None))
    return out


def run(binary, config, samples, sets, accuracy, csv_path, threads):
    args = [binary, "evaluate", config, "--samples", str(samples), "--threads", str(threads), "--json",
            "--accuracy", accuracy, "--samples-out", csv_path]
    for s in sets:
        args += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    out["cpu"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(csv_path) as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["index"]))
    return out, [r["outcome"] for r in rows]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True)
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--reference-samples", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=3, help="paired timing rounds per scenario")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--only", help="comma-separated scenario names")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, config, d, _ in all_scenarios(tmp):
            if args.only and name not in args.only.split(","):
                continue
            cells = {"own": []}
            if d is not None:
                cells["wide"] = [f"uncertainty.position_std={0.3 * d:.6g}", "uncertainty.orientation_std_deg=30"]
            for cell, sets in cells.items():
                times = {"before": [], "after": []}
                outcomes = {}
                for r in range(args.rounds):
                    for who, binary in (("before", args.before), ("after", args.binary)):
                        res, o = run(binary, config, args.samples, sets, "default",
                                     os.path.join(tmp, f"{name}_{cell}_{who}.csv"), args.threads)
                        times[who].append(res["cpu"])
                        outcomes[who] = o
                same = sum(a == b for a, b in zip(outcomes["before"], outcomes["after"]))
                row = {"scenario": name, "cell": cell, "samples": args.samples, "identical": same,
                       "before_s": statistics.median(times["before"]), "after_s": statistics.median(times["after"]),
                       "quality_before": outcomes["before"].count("force_closure") / args.samples,
                       "quality_after": outcomes["after"].count("force_closure") / args.samples}
                row["ratio"] = row["before_s"] / row["after_s"]
                if cell == "wide":
                    n = args.reference_samples
                    _, ref = run(args.before, config, n, sets, "reference", os.path.join(tmp, "ref.csv"), args.threads)
                    ok = [o == "force_closure" for o in ref]
                    for who in ("before", "after"):
                        row["ref_agree_" + who] = sum(
                            (o == "force_closure") == r for o, r in zip(outcomes[who][:n], ok))
                    row["n_ref"] = n
                rows.append(row)
                print(json.dumps(row), file=sys.stderr, flush=True)
    print("| scenario | cell | before CPU s | after CPU s | ratio | identical outcomes | quality before → after | agree with reference before / after |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        ref = f"{r['ref_agree_before']}/{r['n_ref']} / {r['ref_agree_after']}/{r['n_ref']}" if "n_ref" in r else "—"
        print(f"| {r['scenario']} | {r['cell']} | {r['before_s']:.3f} | {r['after_s']:.3f} | {r['ratio']:.2f}× | "
              f"{r['identical']}/{r['samples']} | {r['quality_before']:.4f} → {r['quality_after']:.4f} | {ref} |")
    own = [r for r in rows if r["cell"] == "own"]
    wide = [r for r in rows if r["cell"] == "wide"]
    print()
    print(f"Own uncertainty: {sum(r['identical'] for r in own)}/{sum(r['samples'] for r in own)} identical; "
          f"median ratio {statistics.median(r['ratio'] for r in own):.2f}×.")
    if wide:
        print(f"Wide: agree with reference before {sum(r['ref_agree_before'] for r in wide)}, after "
              f"{sum(r['ref_agree_after'] for r in wide)} of {sum(r['n_ref'] for r in wide)}; "
              f"{sum(r['identical'] for r in wide)}/{sum(r['samples'] for r in wide)} identical; median ratio "
              f"{statistics.median(r['ratio'] for r in wide):.2f}×.")


if __name__ == "__main__":
    main()
