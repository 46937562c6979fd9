#!/usr/bin/env python3
"""The Python binding's overhead against the C++ calls on the same work.

    python3 python/bench/overhead.py --ref BUILD/python/csrbf_python_overhead_ref \\
        [--model ../shared/data/bunny.ply] [--points 5000] [--queries 1000000] [--rounds 3] [--repeats 3]

Work: encode MODEL to POINTS points (library defaults otherwise), decode the
file (DecodeFile + MakeImplicit on the C++ side; the binding also lists the
chunks for .info), and evaluate f and grad f at QUERIES points on one thread
(half near the surface, half uniform in the bounding box).

Each round runs the C++ reference (overhead_ref.cc, a process that times
REPEATS runs of each call) and then REPEATS runs of each through the binding
in this process, on the same input, so both see the same machine load; the
fastest run of all rounds is reported for each, in process CPU time (all
threads; a loaded machine disturbs it far less) and wall-clock time, with
overhead = binding / C++ - 1. The binding's bytes
and values are checked bit for bit against the reference's. Prints a
Markdown table; exits 1 if a check fails (not on the overhead: it is a
measurement).
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import csrbf

ROOT = Path(__file__).resolve().parents[2]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ref", required=True, help="csrbf_python_overhead_ref (built with -DCSRBF_PYTHON=ON)")
    parser.add_argument("--model", default=str(ROOT.parent / "shared" / "data" / "bunny.ply"))
    parser.add_argument("--points", type=int, default=5000)
    parser.add_argument("--queries", type=int, default=1_000_000)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--repeats", type=int, default=3, help="runs of each call per round (default 3)")
    args = parser.parse_args()

    cloud = csrbf.read_ply(args.model)
    points, normals = cloud.points, cloud.normals
    rng = np.random.default_rng(2024)
    lo, hi = points.min(axis=0), points.max(axis=0)
    diagonal = float(np.linalg.norm(hi - lo))
    near = points[rng.integers(0, len(points), args.queries // 2)]
    near = near + rng.normal(0, 0.01 * diagonal, near.shape)
    queries = np.concatenate([near, rng.uniform(lo, hi, (args.queries - len(near), 3))])

    calls = ("encode", "decode", "evaluate")
    cpp = {clock: {c: [] for c in calls} for clock in ("wall", "cpu")}
    py = {clock: {c: [] for c in calls} for clock in ("wall", "cpu")}

    def timed(call, work):
        wall0, cpu0 = time.perf_counter(), time.process_time()
        result = work()
        py["cpu"][call].append(time.process_time() - cpu0)
        py["wall"][call].append(time.perf_counter() - wall0)
        return result

    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        query_file = Path(tmp) / "queries.f64"
        queries.astype("<f8").tofile(query_file)
        prefix = Path(tmp) / "ref"
        for round_ in range(args.rounds):
            out = subprocess.run([args.ref, args.model, str(query_file), str(args.points),
                                  str(args.repeats), str(prefix)],
                                 check=True, capture_output=True, text=True).stdout
            for clock, per_call in json.loads(out).items():
                for call, seconds in per_call.items():
                    cpp[clock][call] += seconds
            for _ in range(args.repeats):
                data = timed("encode", lambda: csrbf.encode(points, normals, points_kept=args.points))
            for _ in range(args.repeats):
                decoded = timed("decode", lambda: csrbf.decode(data))
            for _ in range(args.repeats):
                values, gradients = timed("evaluate", lambda: decoded.evaluate(queries))

            ref_values = np.fromfile(f"{prefix}.values", "<f8")
            same = (data == Path(f"{prefix}.csrbf").read_bytes()
                    and np.array_equal(values, ref_values[:len(queries)])
                    and np.array_equal(gradients.ravel(), ref_values[len(queries):]))
            if not same:
                print(f"round {round_}: the binding's result differs from the C++ reference", file=sys.stderr)
                ok = False
            print(f"round {round_ + 1}/{args.rounds} (CPU): " + ", ".join(
                f"{c} C++ {min(cpp['cpu'][c][-args.repeats:]) * 1e3:.1f} ms / Python "
                f"{min(py['cpu'][c][-args.repeats:]) * 1e3:.1f} ms" for c in calls), file=sys.stderr)

    print(f"Model {Path(args.model).name} ({len(points)} points), encoded to {args.points} points "
          f"({len(data)} bytes); {args.queries:,} evaluations of f and grad f on one thread; "
          f"fastest of {args.rounds} alternating rounds of {args.repeats} runs; "
          f"results identical bit for bit: {'yes' if ok else 'NO'}.\n")
    print("| call | C++ CPU (ms) | binding CPU (ms) | overhead, CPU | C++ wall (ms) | binding wall (ms) | overhead, wall |")
    print("|---|---|---|---|---|---|---|")
    for c in calls:
        row = [c]
        for clock in ("cpu", "wall"):
            ref, ours = min(cpp[clock][c]), min(py[clock][c])
            row += [f"{ref * 1e3:.2f}", f"{ours * 1e3:.2f}", f"{100 * (ours / ref - 1):+.2f}%"]
        print("| " + " | ".join(row) + " |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
