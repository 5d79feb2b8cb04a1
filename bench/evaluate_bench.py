#!/usr/bin/env python3
"""Speed of `pushgrasp evaluate` (issue 3): samples per second of the default scenario at 1 and 2
threads and in reference mode, from the CLI's own timing (medians of several runs), and how often the
default mode agrees with the reference one on common samples. Writes its section of bench/RESULTS.md.

    python3 bench/evaluate_bench.py --binary build/bin/pushgrasp      # or: cmake --build build --target bench_evaluate
"""
import argparse
import csv
import datetime
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- evaluate-bench:begin (written by bench/evaluate_bench.py) -->"
END = "<!-- evaluate-bench:end -->"


def evaluate(binary, config, samples, threads, accuracy="default", samples_out=None):
    """One `evaluate --json` run: its JSON, the wall time of the whole process and its CPU time."""
    args = [binary, "evaluate", config, "--samples", str(samples), "--threads", str(threads),
            "--accuracy", accuracy, "--json"]
    if samples_out:
        args += ["--samples-out", samples_out]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return json.loads(out), wall, cpu


def summary(results, samples, threads, accuracy):
    return {
        "threads": threads, "accuracy": accuracy, "samples": samples,
        "seconds": [r["seconds"] for r, _, _ in results],
        "quality": results[0][0]["quality"],
        "median_seconds": statistics.median(r["seconds"] for r, _, _ in results),
        "median_wall": statistics.median(w for _, w, _ in results),
        "median_rate": statistics.median(r["samples_per_second"] for r, _, _ in results),
        # CPU time / wall time: about `threads` on an idle machine, less when others share the cores.
        "median_cores": statistics.median(c / w for _, w, c in results),
    }


def concurrent_pair(binary, config, samples):
    """Two single-thread evaluations as separate processes at once: what two cores of this machine
    deliver together with no sharing at all, the ceiling for a 2-thread run. Combined rate."""
    args = [binary, "evaluate", config, "--samples", str(samples), "--threads", "1", "--json"]
    procs = [subprocess.Popen(args, stdout=subprocess.PIPE, text=True) for _ in range(2)]
    return sum(json.loads(p.communicate()[0])["samples_per_second"] for p in procs)


def outcomes(path):
    with open(path, newline="") as f:
        return [row["outcome"] for row in csv.DictReader(f)]


def machine():
    return {"nproc": os.cpu_count(), "cpu": cpu_model(), "load": os.getloadavg()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--config", default=os.path.join(ROOT, "configs", "default.yaml"))
    parser.add_argument("--samples", type=int, default=10000)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--agreement-samples", type=int, default=2000)
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    args = parser.parse_args()
    if args.runs < 3:
        sys.exit("--runs must be at least 3 (medians)")

    box = machine()
    # Rounds of one run of each kind, so that a load that comes and goes hits every kind alike.
    runs = {"one": [], "two": [], "ref": []}
    pairs = []
    for _ in range(args.runs):
        runs["one"].append(evaluate(args.binary, args.config, args.samples, 1, "default"))
        runs["two"].append(evaluate(args.binary, args.config, args.samples, 2, "default"))
        runs["ref"].append(evaluate(args.binary, args.config, args.samples, 2, "reference"))
        pairs.append(concurrent_pair(args.binary, args.config, args.samples))
    one = summary(runs["one"], args.samples, 1, "default")
    two = summary(runs["two"], args.samples, 2, "default")
    ref = summary(runs["ref"], args.samples, 2, "reference")
    ceiling = statistics.median(pairs)
    shared = [s for s in (one, two, ref) if s["median_cores"] < 0.9 * s["threads"]]
    with tempfile.TemporaryDirectory() as tmp:
        fast_csv, slow_csv = os.path.join(tmp, "default.csv"), os.path.join(tmp, "reference.csv")
        evaluate(args.binary, args.config, args.agreement_samples, 2, "default", fast_csv)
        evaluate(args.binary, args.config, args.agreement_samples, 2, "reference", slow_csv)
        fast, slow = outcomes(fast_csv), outcomes(slow_csv)
    agree = sum(a == b for a, b in zip(fast, slow))
    disagreements = {}
    for a, b in zip(fast, slow):
        if a != b:
            disagreements[f"{a} vs {b}"] = disagreements.get(f"{a} vs {b}", 0) + 1

    threads_speedup = one["median_seconds"] / two["median_seconds"]
    reference_ratio = ref["median_seconds"] / two["median_seconds"]
    agreement = agree / len(fast)

    def ok(flag):
        return "met" if flag else "**missed**"

    def row(s):
        runs = ", ".join(f"{x:.3f}" for x in s["seconds"])
        return (f"| {s['accuracy']} | {s['threads']} | {s['median_seconds']:.3f} | {s['median_wall']:.3f} "
                f"| {s['median_rate']:.0f} | {s['median_cores']:.2f} | {runs} | {s['quality']:.4f} |")

    config = os.path.relpath(args.config, ROOT)
    text = "\n".join([
        BEGIN,
        "## `pushgrasp evaluate` (issue 3)",
        "",
        f"Measured {datetime.date.today().isoformat()} by `python3 bench/evaluate_bench.py` on {box['nproc']} "
        f"cores, CPU `{box['cpu']}` (load average {box['load'][0]:.2f} when it started). Release build.",
        "",
        f"`evaluate {config} --samples {args.samples}`, {args.runs} runs each; *seconds* is the CLI's own "
        "timing of the Monte Carlo loop, *process* the wall time of the whole command (start-up and config "
        "included), *cores busy* its CPU time over its wall time (below the thread count when other "
        "processes share the cores).",
        "",
        "| accuracy | threads | median seconds | median process s | samples/s | cores busy | runs [s] | quality |",
        "|---|---|---|---|---|---|---|---|",
        row(one), row(two), row(ref),
        "",
        "| target (issue 3) | measured | |",
        "|---|---|---|",
        f"| {args.samples} samples in ≤ 0.5 s wall at 2 threads | {two['median_seconds']:.3f} s "
        f"(process {two['median_wall']:.3f} s) | {ok(two['median_wall'] <= 0.5)} |",
        f"| ≥ 1.8× from 1 to 2 threads | {threads_speedup:.2f}× | {ok(threads_speedup >= 1.8)} |",
        f"| default ≥ 20× faster than reference (2 threads) | {reference_ratio:.1f}× | {ok(reference_ratio >= 20)} |",
        f"| default agrees with reference on ≥ 99% of {len(fast)} common samples | {100 * agreement:.2f}% "
        f"({len(fast) - agree} differ{': ' + ', '.join(f'{k} {v}' for k, v in sorted(disagreements.items())) if disagreements else ''}) "
        f"| {ok(agreement >= 0.99)} |",
        "",
        f"Two single-thread runs as separate processes at the same time reach {ceiling:.0f} samples/s together "
        f"({ceiling / one['median_rate']:.2f}× one alone): the most two cores of this machine give. The "
        f"2-thread run reaches {two['median_rate']:.0f} samples/s, {100 * two['median_rate'] / ceiling:.0f}% of that.",
        "",
        "Ratios are of the medians above, all from this one invocation. The paper took 317 s for 10,000 samples.",
        *(["", "**Other processes shared the cores during this run** ("
               + ", ".join(f"{s['accuracy']} at {s['threads']} threads kept {s['median_cores']:.2f} cores busy"
                           for s in shared)
               + "): those times are upper bounds and the ratios unreliable; rerun on an idle machine."]
          if shared else []),
        END,
    ])

    replace_section(args.out, BEGIN, END, text)
    print(text)


if __name__ == "__main__":
    main()
