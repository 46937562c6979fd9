#!/usr/bin/env python3
"""How much of the data lies outside the union of the kernel supports.

    PYTHONPATH=BUILD/python python3 python/bench/coverage_outside.py \\
        [--data ../shared/data] [--points 5000] [MODEL.ply ...]

Encodes each model (every .ply of --data by default) to POINTS points with
the library's defaults (as csrbf-enc --points), decodes it, and counts with
Decoded.coverage the input points, and the near-surface probes (each input
point moved 0.5 sigma along its input normal, both ways; also 1 and 2 sigma,
where the band of the supports ends), that no center reaches (coverage 0:
f = 0 and grad f = 0 there say nothing), with the smallest coverage seen.
Prints a Markdown table. A measurement: it never fails on the figures.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

import csrbf


def measure(path: Path, points: int) -> dict:
    cloud = csrbf.read_ply(path)
    data = csrbf.encode(cloud.points, cloud.normals, points_kept=points)
    d = csrbf.decode(data)
    normals = cloud.normals / np.linalg.norm(cloud.normals, axis=1, keepdims=True)

    def probes(offset: float) -> np.ndarray:
        return np.concatenate([d.coverage(cloud.points + s * offset * d.sigma * normals, threads=2)
                               for s in (1, -1)])

    inputs = d.coverage(cloud.points, threads=2)
    half, one, two = probes(0.5), probes(1.0), probes(2.0)
    return {"model": path.stem, "input": len(cloud.points), "kept": len(d.points), "sigma": d.sigma,
            "inputs_outside": float(np.mean(inputs == 0)), "inputs_min": int(inputs.min()),
            "half_outside": float(np.mean(half == 0)), "half_min": int(half.min()),
            "one_outside": float(np.mean(one == 0)), "two_outside": float(np.mean(two == 0))}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("models", nargs="*", type=Path)
    parser.add_argument("--data", type=Path, default=Path(__file__).resolve().parents[2] / ".." / "shared" / "data")
    parser.add_argument("--points", type=int, default=5000)
    args = parser.parse_args()
    models = args.models or sorted(args.data.glob("*.ply"))
    if not models:
        print(f"no models in {args.data}", file=sys.stderr)
        return 1
    print("| model | input points | kept | sigma | input points with coverage 0 (min coverage) | "
          "probes at +-0.5 sigma with coverage 0 (min) | at +-1 sigma | at +-2 sigma |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for path in models:
        r = measure(path, args.points)
        print(f"| {r['model']} | {r['input']:,} | {r['kept']:,} | {r['sigma']:.4g} | "
              f"{100 * r['inputs_outside']:.3f}% ({r['inputs_min']}) | "
              f"{100 * r['half_outside']:.3f}% ({r['half_min']}) | {100 * r['one_outside']:.3f}% | "
              f"{100 * r['two_outside']:.3f}% |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
