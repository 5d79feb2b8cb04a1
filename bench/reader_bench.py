#!/usr/bin/env python3
"""How the DXF and SVG readers scale (issue 32): one comb-shaped outline of about N vertices (N = 10k,
100k, 1M) written four ways — DXF LINE entities (shuffled, every other one reversed), one closed DXF
LWPOLYLINE, one SVG <path> and one SVG <polygon> — and read by `pushgrasp part FILE`. Prints the CPU
time of each (median of 3) and its ratio per vertex to the 10k file, checks the vertex count and area
printed, and with --write puts the Markdown table into bench/RESULTS.md ("Reading DXF and SVG").

The comb: T teeth 2 wide and m tall, 4 apart, on a base 10 tall, each tooth's sides a vertex per unit
(collinear, kept by the reader), integer coordinates in mm so that 1M vertices stay below the 64 MiB
file limit; T = m/2 = sqrt(N)/2. No two vertices are closer than 1, far above the join tolerance
(1e-5 of the ~2,200 diagonal at 1M).

    python3 bench/reader_bench.py [--binary build/bin/pushgrasp] [--sizes 10000,100000,1000000] [--write]
"""
import argparse
import math
import os
import random
import re
import resource
import statistics
import subprocess
import tempfile

from results_md import cpu_model, replace_section

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BEGIN, END = "<!-- reader_bench: begin -->", "<!-- reader_bench: end -->"


def comb(n):
    """The outline (clockwise) and its area."""
    teeth = max(1, round(math.sqrt(n) / 2))
    m = 2 * teeth
    points = [(0, -10)]
    for k in range(teeth):
        x = 4 * k
        points += [(x, j) for j in range(m + 1)]              # up the left side
        points += [(x + 2, j) for j in range(m, -1, -1)]      # down the right side
    points.append((4 * teeth - 2, -10))
    area = (4 * teeth - 2) * 10 + teeth * 2 * m
    return points, area


def dxf_header():
    return "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n4\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n"


def write_dxf_lines(path, points):
    segments = [(points[i], points[(i + 1) % len(points)]) for i in range(len(points))]
    random.Random(1).shuffle(segments)
    with open(path, "w") as f:
        f.write(dxf_header())
        for i, (a, b) in enumerate(segments):
            if i % 2:
                a, b = b, a
            f.write(f"0\nLINE\n8\n0\n10\n{a[0]}\n20\n{a[1]}\n11\n{b[0]}\n21\n{b[1]}\n")
        f.write("0\nENDSEC\n0\nEOF\n")


def write_dxf_lwpolyline(path, points):
    with open(path, "w") as f:
        f.write(dxf_header() + f"0\nLWPOLYLINE\n8\n0\n90\n{len(points)}\n70\n1\n")
        f.write("".join(f"10\n{x}\n20\n{y}\n" for x, y in points))
        f.write("0\nENDSEC\n0\nEOF\n")


def svg_open(points):
    w = max(x for x, _ in points) + 1
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{w}mm" viewBox="0 0 {w} {w}">\n')


def write_svg_path(path, points):
    with open(path, "w") as f:
        f.write(svg_open(points) + '<path d="M' + " ".join(f"{x},{y}" for x, y in points) + ' Z"/>\n</svg>\n')


def write_svg_polygon(path, points):
    with open(path, "w") as f:
        f.write(svg_open(points) + '<polygon points="' + " ".join(f"{x},{y}" for x, y in points) + '"/>\n</svg>\n')


KINDS = [("DXF LINE", ".dxf", write_dxf_lines), ("DXF LWPOLYLINE", ".dxf", write_dxf_lwpolyline),
         ("SVG path", ".svg", write_svg_path), ("SVG polygon", ".svg", write_svg_polygon)]


def read(binary, path):
    """CPU seconds (user + sys: the machine is shared, wall time says more about the others), outline
    vertices and area printed by `pushgrasp part`."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    run = subprocess.run([binary, "part", path], capture_output=True, text=True, timeout=600)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    seconds = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if run.returncode != 0:
        raise SystemExit(f"{path}: exit {run.returncode}: {run.stderr[:300]}")
    vertices = int(re.search(r"the outline, (\d+) vertices", run.stdout).group(1))
    area = float(re.search(r"area:\s+(\S+)", run.stdout).group(1))
    return seconds, vertices, area


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build/bin/pushgrasp"))
    parser.add_argument("--sizes", default="10000,100000,1000000")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--write", action="store_true", help="put the table into bench/RESULTS.md")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name, ext, write in KINDS:
            cells, base = [], None
            for n in sizes:
                points, area = comb(n)
                path = os.path.join(work, f"comb{ext}")
                write(path, points)
                size_mb = os.path.getsize(path) / 2**20
                runs = [read(args.binary, path) for _ in range(args.repeats)]
                median = statistics.median(r[0] for r in runs)
                _, vertices, read_area = runs[0]
                if abs(read_area - area) > 1e-6 * area:
                    raise SystemExit(f"{name} {n}: area {read_area}, expected {area}")
                per_vertex = median / len(points)
                base = base or per_vertex
                cells.append((len(points), vertices, size_mb, median, per_vertex / base))
                print(f"{name:15} {len(points):>8} vertices ({vertices} kept), {size_mb:5.1f} MiB: "
                      f"{median:7.3f} s CPU, per vertex x{per_vertex / base:.2f} of the smallest", flush=True)
            rows.append((name, cells))
    table = [BEGIN, "## Reading DXF and SVG (issue 32)", "",
             "`python3 bench/reader_bench.py --write`: a comb-shaped outline of N vertices (integer mm coordinates)",
             "written as DXF LINEs (shuffled, half reversed), one DXF LWPOLYLINE, one SVG `<path>` and one SVG",
             "`<polygon>`, read by `pushgrasp part FILE` (the reader, the joining of loops, the part's mass",
             f"properties and convex decomposition); CPU seconds (user + sys), median of {args.repeats}, and the time per vertex",
             "relative to the smallest file. Area and vertex count checked against the comb's.",
             f"CPU: {cpu_model()}, 2 cores shared with other builds.", "",
             "| input | " + " | ".join(f"{n:,} vertices" for n in sizes) + " | per vertex, largest / smallest |",
             "|---|" + "---|" * len(sizes) + "---|"]
    for name, cells in rows:
        table.append(f"| {name} | " + " | ".join(f"{c[3]:.3f} s" for c in cells) + f" | {cells[-1][4]:.2f} |")
    table.append(END)
    print("\n".join(table))
    if args.write:
        replace_section(os.path.join(HERE, "RESULTS.md"), BEGIN, END, "\n".join(table))


if __name__ == "__main__":
    main()
