#!/usr/bin/env python3
"""Python's overhead over the CLI (issue 18): a 10,000-sample `evaluate` of the default scenario, run by
`pushgrasp evaluate --json` and by `pushgrasp.evaluate` in a fresh interpreter, in pairs (the order
alternating), reporting medians and the median of the paired ratios. Writes its section of
bench/RESULTS.md.

    PYTHONPATH=build/python python3 bench/python_bench.py --binary build/bin/pushgrasp

Two ratios: whole process (the interpreter's start and `import pushgrasp` included, against the
CLI's start and its YAML reading), and the call (pushgrasp.evaluate's wall time, arrays per sample
included, against the library time the CLI reports as `seconds`).
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys
import time

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- python-bench:begin (written by bench/python_bench.py) -->"
END = "<!-- python-bench:end -->"

PYTHON_RUN = """
import json, sys, time
import pushgrasp
config, samples, threads, keep = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4] == "1"
scenario = pushgrasp.load_scenario(config)
start = time.perf_counter()
result = pushgrasp.evaluate(scenario, samples=samples, threads=threads, keep_samples=keep)
call = time.perf_counter() - start
print(json.dumps({"call": call, "result": result.to_dict()}))
"""


def run_cli(binary, config, samples, threads):
    start = time.perf_counter()
    out = subprocess.run([binary, "evaluate", config, "--samples", str(samples), "--threads", str(threads), "--json"],
                         check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - start
    data = json.loads(out)
    return {"process": wall, "call": data["seconds"], "result": data}


def run_python(config, samples, threads, keep):
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", PYTHON_RUN, config, str(samples), str(threads), "1" if keep else "0"],
                         check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - start
    data = json.loads(out)
    return {"process": wall, "call": data["call"], "result": data["result"]}


def run_import():
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import pushgrasp"], check=True)
    return time.perf_counter() - start


def same(a, b):
    timing = {"seconds", "samples_per_second"}
    return {k: v for k, v in a.items() if k not in timing} == {k: v for k, v in b.items() if k not in timing}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    parser.add_argument("--config", default=os.path.join(ROOT, "configs", "default.yaml"))
    parser.add_argument("--samples", type=int, default=10000)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--pairs", type=int, default=5)
    parser.add_argument("--out", default=os.path.join(HERE, "RESULTS.md"))
    args = parser.parse_args()

    pairs = []
    for i in range(args.pairs):
        if i % 2 == 0:
            cli = run_cli(args.binary, args.config, args.samples, args.threads)
            py = run_python(args.config, args.samples, args.threads, True)
        else:
            py = run_python(args.config, args.samples, args.threads, True)
            cli = run_cli(args.binary, args.config, args.samples, args.threads)
        assert same(cli["result"], py["result"]), "Python and the CLI disagree"
        py["import"] = run_import()
        pairs.append((cli, py))
        print(f"pair {i}: CLI {cli['process']:.3f} s (library {cli['call']:.3f} s), "
              f"Python {py['process']:.3f} s (call {py['call']:.3f} s)", file=sys.stderr)

    med = statistics.median
    rows = {
        "process": (med(c["process"] for c, _ in pairs), med(p["process"] for _, p in pairs),
                    med(p["process"] / c["process"] for c, p in pairs)),
        "call": (med(c["call"] for c, _ in pairs), med(p["call"] for _, p in pairs),
                 med(p["call"] / c["call"] for c, p in pairs)),
    }
    load = os.getloadavg()
    text = f"""{BEGIN}
## Python module vs CLI (issue 18)

`pushgrasp.evaluate` against `pushgrasp evaluate --json`: {args.samples} samples of `configs/default.yaml`,
{args.threads} threads, {args.pairs} pairs run one after the other (order alternating), every pair's
results equal (timing aside). Medians; the ratio is the median of the paired ratios Python / CLI.

| measured | CLI [s] | Python [s] | ratio |
|---|---|---|---|
| whole process (start, loading, evaluate, exit) | {rows['process'][0]:.3f} | {rows['process'][1]:.3f} | {rows['process'][2]:.3f} |
| the evaluation (CLI: JSON `seconds`; Python: the `evaluate()` call, per-sample arrays included) | {rows['call'][0]:.3f} | {rows['call'][1]:.3f} | {rows['call'][2]:.3f} |
| `python3 -c "import pushgrasp"` alone (the interpreter and NumPy: a fixed cost per process) | | {med(p["import"] for _, p in pairs):.3f} | |

The call's overhead is the Python layer's (worker thread, 50 ms waits, the per-sample arrays); the rest of
the whole-process difference is the interpreter's start and NumPy's import, the same for any sample count.

Machine: {os.cpu_count()} cores ({cpu_model()}), load average {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} when it
finished (the machine was shared with other jobs: noisy), {datetime.date.today().isoformat()}.
Run: `PYTHONPATH=build/python python3 bench/python_bench.py`.
{END}"""
    replace_section(args.out, BEGIN, END, text)
    print(text)


if __name__ == "__main__":
    main()
