#!/usr/bin/env python3
"""Latency of the workbench's live evaluation (issue 33): `pushgrasp serve` on a free loopback port,
one session on the bundled default scenario, the grasp of configs/default.yaml evaluated again and
again; per run, the time from the POST of /api/evaluate until /api/job shows the first stage (500
samples), polled every millisecond, and the library's own `seconds` for that stage. Reports medians
(target: 150 ms on 2 cores with the default engine) and writes its section of bench/RESULTS.md.

    python3 bench/serve_bench.py --binary build/bin/pushgrasp     # or: cmake --build build --target bench_serve
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import time
import urllib.request

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN = "<!-- serve-bench:begin (written by bench/serve_bench.py) -->"
END = "<!-- serve-bench:end -->"
GRASP = {"center": [75, 30], "angle_deg": 0, "opening": 180}  # configs/default.yaml's


def request(url, session, method="GET", body=None):
    data = None if body is None else json.dumps(body).encode()
    headers = {"Content-Type": "application/json"}
    if session:
        headers["X-Pushgrasp-Session"] = session
    with urllib.request.urlopen(urllib.request.Request(url, data=data, method=method, headers=headers)) as reply:
        return json.loads(reply.read())


def first_stage(base, session):
    """One live evaluation: (wall seconds until the 500-sample answer is shown, the library's seconds)."""
    start = time.perf_counter()
    request(base + "/api/evaluate", session, "POST", {"grasp": GRASP, "replace": True})
    while True:
        job = request(base + "/api/job", session)
        partial = job.get("partial") or job.get("result")
        if partial and partial["samples"] == 500:
            wall = time.perf_counter() - start
            request(base + "/api/cancel", session, "POST", {})  # the larger stages are not timed
            return wall, partial["seconds"]
        if job["state"] not in ("running", "done"):
            raise RuntimeError(f"the evaluation ended as {job['state']}: {job.get('error')}")
        time.sleep(0.001)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build/bin/pushgrasp"))
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--runs", type=int, default=21)
    parser.add_argument("--results", default=os.path.join(HERE, "RESULTS.md"))
    args = parser.parse_args()

    server = subprocess.Popen([args.binary, "serve", "--port", "0", "--threads", str(args.threads)],
                              stdout=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        base = line.split()[2].rstrip("/")
        session = request(base + "/api/session", "", "POST", {})["session"]
        first_stage(base, session)  # warm-up
        runs = [first_stage(base, session) for _ in range(args.runs)]
    finally:
        server.terminate()
        server.wait()
    wall = statistics.median(r[0] for r in runs)
    library = statistics.median(r[1] for r in runs)
    print(f"live evaluation, 500 samples, {args.threads} threads, {args.runs} runs: median {wall * 1000:.0f} ms "
          f"to the page's answer (library {library * 1000:.0f} ms; min {min(r[0] for r in runs) * 1000:.0f}, "
          f"max {max(r[0] for r in runs) * 1000:.0f} ms)")
    text = "\n".join([
        BEGIN,
        "## Live evaluation in `pushgrasp serve`",
        "",
        f"`python3 bench/serve_bench.py` ({datetime.date.today()}, {cpu_model()}, {os.cpu_count()} cores, "
        f"{args.threads} threads, the default engine): the grasp of configs/default.yaml, 500 samples (the "
        "workbench's first stage), from the POST of /api/evaluate until /api/job shows the answer, polled "
        f"every millisecond; {args.runs} runs after one warm-up, load average {os.getloadavg()[0]:.1f} at the end. "
        "Target: 150 ms.",
        "",
        "| median to the answer | library's `seconds` (median) | min | max |",
        "|---|---|---|---|",
        f"| {wall * 1000:.0f} ms | {library * 1000:.0f} ms | {min(r[0] for r in runs) * 1000:.0f} ms | "
        f"{max(r[0] for r in runs) * 1000:.0f} ms |",
        END,
    ])
    replace_section(args.results, BEGIN, END, text)


if __name__ == "__main__":
    main()
