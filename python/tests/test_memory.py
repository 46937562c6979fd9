"""Reference counts and memory: views keep their owner alive, nothing the
binding is given or returns keeps an extra reference, and 1,000
encode/decode cycles (errors included) leak nothing."""

import gc
import os
import sys
import tracemalloc

import numpy as np
import pytest

import csrbf
from conftest import sphere


def test_inputs_and_outputs_hold_no_extra_references():
    p, n = sphere(200)
    before = sys.getrefcount(p), sys.getrefcount(n)
    data, report = csrbf.encode(p, n, points_kept=100, report=True)
    assert (sys.getrefcount(p), sys.getrefcount(n)) == before
    assert sys.getrefcount(data) == sys.getrefcount(report) == 2  # the name and the call's argument
    held = sys.getrefcount(data)
    d = csrbf.decode(data)
    assert sys.getrefcount(data) == held  # the decoder copied what it needed
    q = np.zeros((10, 3))
    held = sys.getrefcount(q)
    values, gradients = d.evaluate(q)
    assert sys.getrefcount(q) == held
    assert values.base is None and gradients.base is None  # fresh arrays, owned


def test_views_keep_the_decoded_object_alive():
    p, n = sphere(300)
    d = csrbf.decode(csrbf.encode(p, n, points_kept=120))
    base = sys.getrefcount(d)
    points, centers = d.points, d.centers
    assert sys.getrefcount(d) == base + 2
    del centers
    assert sys.getrefcount(d) == base + 1
    vertices, faces = d.mesh(16)
    d.evaluate(points)
    assert sys.getrefcount(d) == base + 1  # meshes and values do not hold it
    expected = points.copy()
    coefficients = d.coefficients
    expected_coefficients = coefficients.copy()
    del d
    gc.collect()
    assert np.array_equal(points, expected)  # still valid: the view owns the object
    assert np.array_equal(coefficients, expected_coefficients)
    with pytest.raises(ValueError):
        points[0, 0] = 1.0  # read-only
    vertices[0, 0] = 1.0  # a mesh is the caller's to change
    assert faces.flags.owndata is False and faces.base is not None


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_no_leak_over_1000_encode_decode_cycles():
    p, n = sphere(64)
    queries = np.random.default_rng(3).uniform(-1, 1, (256, 3))

    def cycle():
        data, report = csrbf.encode(p, n, coefficients="lossless-zstd", report=True)
        report.to_dict()
        d = csrbf.decode(data)
        d.evaluate(queries)
        d.mesh(8)
        _ = d.points, d.normals, d.centers, d.coefficients, d.halvings, d.info
        try:  # the error paths too: a library error and a binding ValueError
            csrbf.decode(data[:-1])
        except csrbf.TruncatedError:
            pass
        try:
            d.evaluate(queries[:, :2])
        except ValueError:
            pass

    for _ in range(100):  # warm up allocators and caches
        cycle()
    gc.collect()
    tracemalloc.start()
    rss_before, objects_before = rss_bytes(), len(gc.get_objects())
    python_before = tracemalloc.get_traced_memory()[0]
    for _ in range(1000):
        cycle()
    gc.collect()
    python_growth = tracemalloc.get_traced_memory()[0] - python_before
    tracemalloc.stop()
    rss_growth = rss_bytes() - rss_before
    # One leaked Decoded of 64 points is ~20 KB (its evaluation grid alone is
    # 16 KB) and one leaked file ~1 KB: 1,000 of either are megabytes.
    assert rss_growth < 512 * 1024, f"RSS grew {rss_growth} bytes"
    assert python_growth < 64 * 1024, f"Python allocations grew {python_growth} bytes"
    assert len(gc.get_objects()) - objects_before < 100
