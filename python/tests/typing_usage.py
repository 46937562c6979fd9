"""Checked by mypy --strict in test_typing.py (never run): how the stubs let
a caller's code type-check."""

from typing import Any, Dict, Tuple

import numpy as np
import numpy.typing as npt

import csrbf


def use(points: npt.NDArray[np.float64], normals: npt.NDArray[np.float64]) -> Tuple[float, int]:
    data: bytes = csrbf.encode(points, normals, points_kept=100, kernel="c4", coefficients="lossless-zstd")
    data2, report = csrbf.encode(points, None, target_psnr=60.0, report=True)
    seconds: Dict[str, float] = report.seconds
    decoded = csrbf.decode(data + data2[:0])
    values, gradients = decoded.evaluate(points, threads=2)
    only_values: npt.NDArray[np.float64] = decoded.values(points)
    _, _, covered = decoded.evaluate(points, coverage=True)
    coverage: npt.NDArray[np.uint32] = decoded.coverage(points, threads=2)
    vertices, faces = decoded.mesh(64)
    vertices2, faces2, vertex_normals = decoded.mesh(32, normals=True)
    image: npt.NDArray[np.uint8] = decoded.render(200, 100, resolution=64)
    info: Dict[str, Any] = decoded.info
    cloud = csrbf.read_ply("model.ply", faces=True)
    csrbf.write_ply("out.ply", cloud.points, cloud.normals, properties={"f": values}, ascii=True)
    try:
        csrbf.decode(b"")
    except csrbf.TruncatedError as e:
        offset = e.offset
    return float(values.sum() + gradients.sum() + only_values.sum() + seconds["total"]), int(
        len(vertices) + len(faces) + len(vertices2) + len(faces2) + len(vertex_normals) + image.size
        + len(info) + (offset or 0) + report.points + int(covered.sum() + coverage.sum()))
