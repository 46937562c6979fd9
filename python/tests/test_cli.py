"""The binding against the command-line tools on the same input: the same
bytes from the same options, the same info, values, mesh and picture."""

import json
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

import csrbf
from conftest import run_tool, shared_model, sphere, torus

# (csrbf-enc options, the same as csrbf.encode keywords)
OPTION_SETS = [
    (["--points", "300"], dict(points_kept=300)),
    (["--ratio", "0.25", "--kernel", "c4", "--coef", "lossless-zstd", "--beta", "2", "--no-smooth"],
     dict(ratio=0.25, kernel="c4", coefficients="lossless-zstd", beta=2.0, smooth=False)),
    (["--points", "200", "--scheme", "paper", "--pos-bits", "10", "--normal-bits", "6", "--coef", "lossy:12"],
     dict(points_kept=200, scheme="paper", position_bits=10, normal_bits=6,
          coefficients="lossy-uniform", coefficient_bits=12)),
    (["--points", "250", "--coef", "lossless", "--ppm-order", "2", "--alpha", "1.2", "--epsilon", "10"],
     dict(points_kept=250, coefficients="lossless-ppm", ppm_order=2, alpha=1.2, epsilon=10.0)),
    (["--points", "250", "--ppm-order", "1", "--kernel", "c6"], dict(points_kept=250, ppm_order=1, kernel="c6")),
    (["--points", "250", "--coef", "lossy-adaptive:12", "--kernel", "c0"],
     dict(points_kept=250, coefficients="lossy-adaptive", coefficient_bits=12, kernel="c0")),
    (["--points", "250", "--coef", "predicted", "--prediction-iterations", "12"],
     dict(points_kept=250, coefficients="predicted", prediction_iterations=12)),
    (["--min-density"], dict(min_density=True)),
    (["--target-psnr", "58"], dict(target_psnr=58.0)),
    (["--target-size", "2500", "--pos-bits", "11"], dict(target_size=2500, position_bits=11)),
    (["--points", "600", "--density-exponent", "0"], dict(points_kept=600, density_exponent=0)),
    (["--points", "600", "--density-exponent", "0.5"], dict(points_kept=600, density_exponent=0.5)),
    (["--points", "300", "--fit", "least-squares", "--coef", "lossy-adaptive:12"],
     dict(points_kept=300, fit="least-squares", coefficients="lossy-adaptive", coefficient_bits=12)),
    # The defaults before issue 17's least squares and 4-bit normals.
    (["--points", "300", "--fit", "interpolate", "--normal-bits", "8", "--coef", "lossy-adaptive:16"],
     dict(points_kept=300, fit="interpolate", normal_bits=8, coefficients="lossy-adaptive",
          coefficient_bits=16)),
    ([], dict()),
]


@pytest.fixture(scope="module")
def torus_ply(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("cli") / "torus.ply"
    p, n = torus(2500)
    csrbf.write_ply(path, p, n)
    return path


def cli_encode(tools, source: Path, out: Path, options) -> bytes:
    run_tool(tools["enc"], [str(source), "-o", str(out), "-f", "-q", *options])
    return out.read_bytes()


@pytest.mark.parametrize("cli_options,keywords", OPTION_SETS, ids=lambda o: " ".join(o) if isinstance(o, list) else "")
def test_same_bytes_as_csrbf_enc(tools, torus_ply, tmp_path, cli_options, keywords):
    cloud = csrbf.read_ply(torus_ply)
    expected = cli_encode(tools, torus_ply, tmp_path / "cli.csrbf", cli_options)
    assert csrbf.encode(cloud.points, cloud.normals, **keywords) == expected


@pytest.mark.parametrize("cli_options,keywords", [
    ([], dict()),
    (["--keep-outliers", "--keep-normals"], dict(keep_outliers=True, keep_normals=True)),
])
def test_same_bytes_after_screening(tools, tmp_path, cli_options, keywords):
    p, n = torus(2000)
    p = np.vstack([p, [[50.0, 50.0, 0.0]]])
    n = -np.vstack([n, [[0.0, 0.0, 1.0]]])
    source = tmp_path / "screened.ply"
    csrbf.write_ply(source, p, n)
    cloud = csrbf.read_ply(source)
    expected = cli_encode(tools, source, tmp_path / "cli.csrbf", ["--points", "400", *cli_options])
    assert csrbf.encode(cloud.points, cloud.normals, points_kept=400, **keywords) == expected


def test_same_bytes_with_estimated_normals(tools, tmp_path):
    p, _ = sphere(1200)
    path = tmp_path / "bare.ply"
    csrbf.write_ply(path, p)  # no normals: both estimate them the same way
    expected = cli_encode(tools, path, tmp_path / "cli.csrbf", ["--points", "300"])
    assert csrbf.encode(csrbf.read_ply(path, compute_normals=False).points, None, points_kept=300) == expected


def test_same_bytes_on_a_shared_model(tools, tmp_path):
    path = shared_model("bunny")
    cloud = csrbf.read_ply(path)  # normals from the faces, as csrbf-enc reads it
    expected = cli_encode(tools, path, tmp_path / "bunny.csrbf", ["--points", "1000"])
    assert csrbf.encode(cloud.points, cloud.normals, points_kept=1000) == expected


@pytest.fixture(scope="module")
def torus_file(tools, torus_ply, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("file") / "torus.csrbf"
    cli_encode(tools, torus_ply, out, ["--points", "500"])
    return out


def test_info_is_csrbf_info_json(tools, torus_file):
    expected = json.loads(run_tool(tools["info"], [str(torus_file), "--json"]).stdout)
    assert csrbf.decode(torus_file.read_bytes()).info == expected


def test_info_of_every_valid_vector(tools):
    from conftest import SOURCE_DIR
    vectors = sorted((SOURCE_DIR / "spec" / "vectors" / "valid").glob("*.csrbf"))
    assert vectors
    for path in vectors:
        expected = json.loads(run_tool(tools["info"], [str(path), "--json"]).stdout)
        assert csrbf.decode(path.read_bytes()).info == expected, path.name


def test_evaluate_equals_the_cpp_evaluator(tools, torus_file, tmp_path):
    d = csrbf.decode(torus_file.read_bytes())
    rng = np.random.default_rng(7)
    queries = np.concatenate([rng.uniform(-1.5, 1.5, (4000, 3)), d.points, d.centers])
    csrbf.write_ply(tmp_path / "q.ply", queries)  # float64: exact
    run_tool(tools["dec"], [str(torus_file), "--eval", str(tmp_path / "q.ply"), "-o", str(tmp_path / "v.ply")])
    cpp = csrbf.read_ply(tmp_path / "v.ply", compute_normals=False)
    assert np.array_equal(cpp.points, queries)
    values, gradients = d.evaluate(queries)
    assert np.array_equal(values, cpp.properties["f"])  # bit for bit
    assert np.array_equal(gradients, np.stack([cpp.properties[k] for k in ("fx", "fy", "fz")], axis=1))
    assert np.array_equal(d.values(queries, threads=3), values)
    # The coverage column is the library's coverage.
    assert np.array_equal(d.coverage(queries), cpp.properties["coverage"])
    assert np.array_equal(d.evaluate(queries, coverage=True)[2], cpp.properties["coverage"])


def test_points_and_centers_equal_csrbf_dec(tools, torus_file, tmp_path):
    d = csrbf.decode(torus_file.read_bytes())
    run_tool(tools["dec"], [str(torus_file), "-o", str(tmp_path / "p.ply"), "--centers", str(tmp_path / "c.ply")])
    points = csrbf.read_ply(tmp_path / "p.ply")
    centers = csrbf.read_ply(tmp_path / "c.ply", compute_normals=False)
    # csrbf-dec writes the points as float (their PLY type), the centers as double.
    assert np.array_equal(points.points, d.points.astype(np.float32))
    assert np.array_equal(centers.points, d.centers)
    assert np.array_equal(centers.properties["lambda"], d.coefficients)


def test_mesh_equals_csrbf_dec_mesh(tools, torus_file, tmp_path):
    d = csrbf.decode(torus_file.read_bytes())
    run_tool(tools["dec"], [str(torus_file), "--mesh", str(tmp_path / "m.ply"), "--resolution", "40"])
    cpp = csrbf.read_ply(tmp_path / "m.ply", faces=True)
    vertices, faces, normals = d.mesh(40, normals=True)
    assert np.array_equal(cpp.points, vertices.astype(np.float32))  # the PLY stores float
    assert np.array_equal(cpp.faces, faces)
    np.testing.assert_allclose(cpp.normals, normals, atol=1e-6)
    # The support-weight floor is the same option in both.
    run_tool(tools["dec"], [str(torus_file), "--mesh", str(tmp_path / "m0.ply"), "--resolution", "40",
                            "--min-support-weight", "0", "-f"])
    cpp0 = csrbf.read_ply(tmp_path / "m0.ply", faces=True)
    vertices0, faces0 = d.mesh(40, min_support_weight=0)
    assert np.array_equal(cpp0.points, vertices0.astype(np.float32))
    assert np.array_equal(cpp0.faces, faces0)


def read_png_rgb(data: bytes) -> np.ndarray:
    """8-bit RGB, non-interlaced PNG -> (h, w, 3) (the form csrbf-dec writes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour == 2
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = 3 * width
    out = bytearray(height * stride)
    prev = bytearray(stride)
    for y in range(height):  # unfilter (PNG spec 9.2), plain ints for speed
        f = raw[y * (stride + 1)]
        line = raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)]
        row = bytearray(stride)
        for x in range(stride):
            a = row[x - 3] if x >= 3 else 0
            b = prev[x]
            if f == 0:
                pred = 0
            elif f == 1:
                pred = a
            elif f == 2:
                pred = b
            elif f == 3:
                pred = (a + b) >> 1
            else:
                c = prev[x - 3] if x >= 3 else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            row[x] = (line[x] + pred) & 0xFF
        out[y * stride:(y + 1) * stride] = row
        prev = row
    return np.frombuffer(bytes(out), np.uint8).reshape(height, width, 3)


def test_render_equals_csrbf_dec_render(tools, torus_file, tmp_path):
    d = csrbf.decode(torus_file.read_bytes())
    run_tool(tools["dec"], [str(torus_file), "--render", str(tmp_path / "r.png"), "--resolution", "40"])
    cpp = read_png_rgb((tmp_path / "r.png").read_bytes())
    assert cpp.shape == (800, 800, 3)
    assert np.array_equal(d.render(resolution=40), cpp)
