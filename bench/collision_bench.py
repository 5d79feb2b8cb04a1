#!/usr/bin/env python3
"""The simplified collision outline (`simulation.collision_tolerance`, issue 16) on finely sampled
parts: per tolerance, the vertices and pieces kept, how many outcomes are identical to the exact
outline's at the part's own (5 mm / 5°) and at wide (0.3·d, 30°) uncertainty, the wide quality, how
many of the first wide samples agree with `--accuracy reference` on the exact outline, and the CPU
time of the wide cell. Prints a JSON line per cell and the Markdown table of bench/RESULTS.md ("A
simplified collision outline"); writes nothing there.

    python3 bench/collision_bench.py [--binary build/bin/pushgrasp] [--samples 1000] [--reference-samples 200]
"""
import argparse
import math
import os
import resource
import tempfile

from fidelity_bench import centroid, evaluate

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TOLERANCES = ["0", "0.0001", "0.0002", "0.0005"]


def arc(cx, cy, r, a0, a1, k):
    return [(cx + r * math.cos(a0 + (a1 - a0) * t / k), cy + r * math.sin(a0 + (a1 - a0) * t / k)) for t in range(k + 1)]


def fillet(poly, radii, k):
    """Every corner of `poly` replaced by a tangent arc of its radius, k segments."""
    out = []
    n = len(poly)
    for i in range(n):
        a, p, b = poly[i - 1], poly[i], poly[(i + 1) % n]
        u = (a[0] - p[0], a[1] - p[1])
        v = (b[0] - p[0], b[1] - p[1])
        lu, lv = math.hypot(*u), math.hypot(*v)
        u, v = (u[0] / lu, u[1] / lu), (v[0] / lv, v[1] / lv)
        angle = math.acos(max(-1.0, min(1.0, u[0] * v[0] + u[1] * v[1])))
        r = radii[i]
        t, h = r / math.tan(angle / 2), r / math.sin(angle / 2)
        bis = (u[0] + v[0], u[1] + v[1])
        lb = math.hypot(*bis)
        c = (p[0] + h * bis[0] / lb, p[1] + h * bis[1] / lb)
        t1, t2 = (p[0] + t * u[0], p[1] + t * u[1]), (p[0] + t * v[0], p[1] + t * v[1])
        a1, a2 = math.atan2(t1[1] - c[1], t1[0] - c[0]), math.atan2(t2[1] - c[1], t2[0] - c[0])
        d = (a2 - a1 + math.pi) % (2 * math.pi) - math.pi
        out += [(c[0] + r * math.cos(a1 + d * s / k), c[1] + r * math.sin(a1 + d * s / k)) for s in range(k + 1)]
    return out


def channel(k):
    """A U channel 90 wide and 70 tall, walls 16 and floor 18 thick, every corner filleted (outer
    bottom 8, inner 5, wall tops 3), k segments per arc."""
    w, h, t, f, p = 90, 70, 16, 18, math.pi
    return (arc(8, 8, 8, p, 1.5 * p, k) + arc(w - 8, 8, 8, 1.5 * p, 2 * p, k) + arc(w - 3, h - 3, 3, 0, 0.5 * p, k) +
            arc(w - t + 3, h - 3, 3, 0.5 * p, p, k) + arc(w - t - 5, f + 5, 5, 0, -0.5 * p, k) +
            arc(t + 5, f + 5, 5, -0.5 * p, -p, k) + arc(t - 3, h - 3, 3, 0, 0.5 * p, k) + arc(3, h - 3, 3, 0.5 * p, p, k))


def star():
    """A 9-pointed star, tips at radius 40 and valleys at 22, filleted by 3 and 5, 16 segments per arc."""
    poly = [((40 if i % 2 == 0 else 22) * math.cos(math.pi * i / 9), (40 if i % 2 == 0 else 22) * math.sin(math.pi * i / 9))
            for i in range(18)]
    return fillet(poly, [3 if i % 2 == 0 else 5 for i in range(18)], 16)


def gear():
    """12 teeth, tips at radius 50 and roots at 38, every corner filleted by 1.5, 20 segments per arc."""
    poly = []
    for i in range(12):
        a, w = 2 * math.pi * i / 12, 2 * math.pi / 12
        poly += [(r * math.cos(a + s * w), r * math.sin(a + s * w)) for s, r in [(0, 38), (0.15, 50), (0.45, 50), (0.6, 38)]]
    return fillet(poly, [1.5] * len(poly), 20)


PARTS = [
    ("channel1000", channel(124)),
    ("star9", star()),
    # Made for this benchmark before any result was seen:
    ("bracket", fillet([(0, 0), (100, 0), (100, 20), (20, 20), (20, 60), (0, 60)], [6, 6, 6, 10, 6, 6], 130)),
    ("gearf", gear()),
    ("ellipse", [(60 * math.cos(2 * math.pi * i / 1000), 25 * math.sin(2 * math.pi * i / 1000)) for i in range(1000)]),
]


def write(tmp, name, vertices, cell):
    """The part grasped at its centroid across x, opening its width + 20 (at most 195)."""
    d = max(math.dist(a, b) for a in vertices[::3] for b in vertices[::3])
    width = max(x for x, _ in vertices) - min(x for x, _ in vertices)
    position, orientation = (5, 5) if cell == "own" else (0.3 * d, 30)
    path = os.path.join(tmp, f"{name}_{cell}.yaml")
    with open(path, "w") as f:
        f.write("units: mm\npart:\n  name: %s\n  vertices: %s\n" % (name, [[round(x, 9), round(y, 9)] for x, y in vertices]))
        f.write("gripper:\n  jaw_length: 60\n  jaw_thickness: 10\n  max_opening: 200\n  friction: 0.5\n")
        f.write("grasp:\n  center: %s\n  angle_deg: 0\n  opening: %.3f\n" % (centroid(vertices), min(width + 20, 195)))
        f.write("uncertainty:\n  position_std: %.4f\n  orientation_std_deg: %g\n  along_axis_std: 0\n" % (position, orientation))
        f.write("evaluation:\n  samples: 1000\n  seed: 1\n")
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "pushgrasp"))
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--reference-samples", type=int, default=200)
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, vertices in PARTS:
            configs = {cell: write(tmp, name, vertices, cell) for cell in ("own", "wide")}
            _, reference = evaluate(args.binary, configs["wide"], args.reference_samples, [], "reference", tmp, "ref")
            exact = {}
            for cell in ("own", "wide"):
                for tolerance in TOLERANCES:
                    before = resource.getrusage(resource.RUSAGE_CHILDREN)
                    out, outcomes = evaluate(args.binary, configs[cell], args.samples,
                                             [f"simulation.collision_tolerance={tolerance}"], "default", tmp, "run")
                    after = resource.getrusage(resource.RUSAGE_CHILDREN)
                    exact.setdefault(cell, outcomes)
                    c = out.get("collision_outline", {})
                    row = {"part": name, "vertices": len(vertices), "cell": cell, "tolerance": tolerance,
                           "kept": c.get("vertices", len(vertices)), "pieces": c.get("pieces"),
                           "max_deviation": c.get("max_deviation", 0.0), "quality": out["quality"],
                           "same": sum(a == b for a, b in zip(outcomes, exact[cell])),
                           "reference": sum(a == b for a, b in zip(outcomes, reference)) if cell == "wide" else None,
                           "cpu": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)}
                    print(row, flush=True)
                    rows.append(row)
    print(f"\n| part (vertices) | tolerance | vertices, pieces | max deviation | own same | wide same | wide quality | "
          f"reference (of {args.reference_samples}) | CPU wide |\n|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["cell"] != "wide":
            continue
        own = next(o for o in rows if o["cell"] == "own" and o["part"] == r["part"] and o["tolerance"] == r["tolerance"])
        print(f"| {r['part']} ({r['vertices']}) | {r['tolerance']} | {r['kept']}, {r['pieces'] or '—'} | "
              f"{r['max_deviation']:.3f} mm | {own['same']} | {r['same']} | {r['quality']:.3f} | {r['reference']} | "
              f"{r['cpu']:.2f} s |")


if __name__ == "__main__":
    main()
