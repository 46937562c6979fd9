#!/usr/bin/env python3
"""A first try of the Python module: encode a PLY, decode it, evaluate the
surface, mesh it, render it, and hand the mesh to trimesh or Open3D when they
are installed (skipped when not).

    python3 examples/python_quickstart.py [MODEL.ply] [--points N] [--out DIR]

Without MODEL: ../shared/data/bunny.ply when present, else a generated torus.
Writes DIR/quickstart.csrbf, DIR/quickstart-points.ply and DIR/quickstart.ppm
(DIR defaults to out/).
"""

import argparse
import importlib.util
from pathlib import Path
from typing import Tuple

import numpy as np
import numpy.typing as npt

import csrbf


def torus(n: int = 20000) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Points and outward normals of a torus (ring 1, tube 0.35)."""
    rng = np.random.default_rng(0)
    u, v = rng.uniform(0, 2 * np.pi, (2, n))
    normals = np.stack([np.cos(u) * np.cos(v), np.sin(u) * np.cos(v), np.sin(v)], axis=1)
    ring = np.stack([np.cos(u), np.sin(u), np.zeros(n)], axis=1)
    return ring + 0.35 * normals, normals


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("model", nargs="?", help="a .ply point set or mesh")
    parser.add_argument("--points", type=int, default=5000, help="points to keep (default 5000)")
    parser.add_argument("--out", default="out", help="output folder (default out/)")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    model = args.model
    bunny = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "bunny.ply"
    if model is None and bunny.exists():
        model = str(bunny)
    if model:
        cloud = csrbf.read_ply(model)  # normals from the file, its faces, or estimated
        points, normals = cloud.points, cloud.normals
        print(f"read {model}: {len(cloud)} points, normals from {cloud.normal_source}")
    else:
        points, normals = torus()
        print(f"generated a torus of {len(points)} points")

    # Encode: the same options and defaults as csrbf-enc.
    data, report = csrbf.encode(points, normals, points_kept=min(args.points, len(points)), report=True)
    (out / "quickstart.csrbf").write_bytes(data)
    print(f"encoded {report.points} of {report.input_points} points into {len(data)} bytes "
          f"({8 * len(data) / report.points:.1f} bits/point), PSNR {report.psnr_db:.2f} dB")

    # Decode: the implicit function f, with f < 0 inside and f > 0 outside.
    decoded = csrbf.decode(data)
    print(f"decoded: {decoded.info['points']} points, {decoded.info['centers']} centers, "
          f"kernel {decoded.kernel}, sigma {decoded.sigma:.4g}")
    csrbf.write_ply(out / "quickstart-points.ply", decoded.points, decoded.normals)

    # Evaluate f and its gradient at any points (vectorized, without the GIL).
    lo, hi = decoded.points.min(axis=0), decoded.points.max(axis=0)
    queries = np.random.default_rng(1).uniform(lo, hi, (100_000, 3))
    values, gradients = decoded.evaluate(queries)
    inside = np.count_nonzero(values < 0)
    print(f"evaluated 100,000 points: {inside} inside, {np.count_nonzero(values > 0)} outside, "
          f"{np.count_nonzero(values == 0)} beyond the support")
    surface_values = decoded.values(decoded.points)
    print(f"|f| at the decoded points: at most {np.abs(surface_values).max():.2e}")

    # Mesh the zero set and render it.
    vertices, faces = decoded.mesh(resolution=128)
    print(f"mesh: {len(vertices)} vertices, {len(faces)} triangles")
    image = decoded.render(400, 400)
    with open(out / "quickstart.ppm", "wb") as f:  # PPM needs no imaging library
        f.write(b"P6 %d %d 255\n" % (image.shape[1], image.shape[0]) + image.tobytes())
    print(f"wrote {out}/quickstart.csrbf, quickstart-points.ply, quickstart.ppm")

    if importlib.util.find_spec("trimesh"):
        import trimesh
        mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
        print(f"trimesh: watertight {mesh.is_watertight}, volume {mesh.volume:.4g}")
        mesh.export(out / "quickstart-mesh.ply")
    else:
        print("trimesh is not installed: skipping the trimesh step")
    if importlib.util.find_spec("open3d"):
        import open3d as o3d
        mesh3d = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(vertices),
                                           o3d.utility.Vector3iVector(faces.astype(np.int32)))
        mesh3d.compute_vertex_normals()
        # is_edge_manifold, not is_watertight: the latter tests self-intersection
        # pairwise, minutes on a mesh this size.
        print(f"Open3D: {len(mesh3d.triangles)} triangles, area {mesh3d.get_surface_area():.4g}, "
              f"closed 2-manifold {mesh3d.is_edge_manifold(allow_boundary_edges=False)}")
    else:
        print("Open3D is not installed: skipping the Open3D step")


if __name__ == "__main__":
    main()
