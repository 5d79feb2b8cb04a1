#!/usr/bin/env python3
"""Speed of `pushgrasp evaluate` under MPI (issue 8): samples per second of the default scenario at
`mpirun -np 1` and `-np 2` (one thread each) next to one process at 1 and 2 threads, from the CLI's own
timing (medians of several runs), and whether all four give the same result. Writes its section of
bench/RESULTS.md.

    python3 bench/mpi_bench.py --binary build/bin/pushgrasp      # or: cmake --build build --target bench_mpi
"""
import argparse
import datetime
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- mpi-bench:begin (written by bench/mpi_bench.py) -->"
END = "<!-- mpi-bench:end -->"
TIMING = ("threads", "processes", "seconds", "samples_per_second")


def run(args, env):
    """One `evaluate --json` run: its JSON and the wall time of the whole command (launcher included)."""
    start = time.perf_counter()
    out = subprocess.run(args, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out), time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    parser.add_argument("--config", default=os.path.join(ROOT, "configs", "default.yaml"))
    parser.add_argument("--samples", type=int, default=10000)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    args = parser.parse_args()
    if args.runs < 3:
        sys.exit("--runs must be at least 3 (medians)")

    env = dict(os.environ)
    if os.geteuid() == 0:  # Open MPI refuses root without these
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    evaluate = [args.binary, "evaluate", args.config, "--samples", str(args.samples), "--json"]
    # Not pinned to cores, like the threads of one process.
    mpirun = [args.mpirun, "--bind-to", "none", "-np"]
    kinds = [
        ("1 process, 1 thread", evaluate + ["--threads", "1"]),
        ("1 process, 2 threads", evaluate + ["--threads", "2"]),
        ("`mpirun -np 1`, 1 thread", mpirun + ["1"] + evaluate + ["--threads", "1"]),
        ("`mpirun -np 2`, 1 thread each", mpirun + ["2"] + evaluate + ["--threads", "1"]),
    ]
    load_before = os.getloadavg()
    # Rounds of one run of each kind, so that a load that comes and goes hits every kind alike.
    results = {name: [] for name, _ in kinds}
    for _ in range(args.runs):
        for name, command in kinds:
            results[name].append(run(command, env))
    load_after = os.getloadavg()

    def stripped(json_out):
        return {k: v for k, v in json_out.items() if k not in TIMING}

    reference = stripped(results[kinds[0][0]][0][0])
    identical = all(stripped(j) == reference for runs in results.values() for j, _ in runs)
    rate = {name: statistics.median(j["samples_per_second"] for j, _ in runs) for name, runs in results.items()}
    names = [name for name, _ in kinds]

    def row(name):
        runs = results[name]
        return (f"| {name} | {statistics.median(j['seconds'] for j, _ in runs):.3f} "
                f"| {statistics.median(w for _, w in runs):.3f} | {rate[name]:.0f} "
                f"| {', '.join('%.3f' % j['seconds'] for j, _ in runs)} |")

    model = cpu_model()
    config = os.path.relpath(args.config, ROOT)
    busy = max(load_before[0], load_after[0]) > 0.5
    text = "\n".join([
        BEGIN,
        "## `pushgrasp evaluate` under MPI (issue 8)",
        "",
        f"Measured {datetime.date.today().isoformat()} by `python3 bench/mpi_bench.py` on {os.cpu_count()} "
        f"cores, CPU `{model}`, Open MPI `mpirun --bind-to none`; load average {load_before[0]:.2f} before "
        f"and {load_after[0]:.2f} after. Release build.",
        "",
        f"`evaluate {config} --samples {args.samples}`, {args.runs} runs each, in rounds; *seconds* is the "
        "CLI's own timing of the Monte Carlo loop (for MPI: on the root, the exchange of results included), "
        "*process* the wall time of the whole command (for MPI: `mpirun` and MPI's start-up included, about "
        "a second here).",
        "",
        "| run | median seconds | median process s | samples/s | runs [s] |",
        "|---|---|---|---|---|",
        *[row(name) for name in names],
        "",
        f"- 2 processes over 1: {rate[names[3]] / rate[names[2]]:.2f}× the samples/s; 2 threads over 1: "
        f"{rate[names[1]] / rate[names[0]]:.2f}×; 2 processes against 2 threads: "
        f"{rate[names[3]] / rate[names[1]]:.2f}×; `mpirun -np 1` against no launcher: "
        f"{rate[names[2]] / rate[names[0]]:.2f}×.",
        f"- The results (JSON without {', '.join(f'`{k}`' for k in TIMING)}) are "
        f"{'identical' if identical else '**not identical**'} across all {args.runs * len(kinds)} runs.",
        "",
        "Ratios are of the medians above, all from this one invocation.",
        *(["", "**Other processes shared the cores during this run** (load average above 0.5): the times are "
               "upper bounds and the ratios unreliable; rerun on an idle machine."] if busy else []),
        END,
    ])

    replace_section(args.out, BEGIN, END, text)
    print(text)


if __name__ == "__main__":
    main()
