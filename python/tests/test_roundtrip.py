"""Round trips: encode then decode, on generated shapes with known traits and
on every shared model, through every array layout the binding accepts."""

import numpy as np
import pytest

import csrbf
from conftest import SHARED_MODELS, shared_model, sphere, torus, torus_distance


def nearest_distance(points: np.ndarray, to: np.ndarray) -> np.ndarray:
    """Distance from each of `points` to the nearest of `to` (brute force by
    |a|^2 + |b|^2 - 2 a.b, in chunks)."""
    to_norm2 = (to ** 2).sum(axis=1)
    out = np.empty(len(points))
    for s in range(0, len(points), 64):
        a = points[s:s + 64]
        d2 = (a ** 2).sum(axis=1)[:, None] + to_norm2[None, :] - 2 * a @ to.T
        out[s:s + 64] = np.sqrt(np.maximum(d2.min(axis=1), 0))
    return out


def half_cell_diagonal(info: dict) -> float:
    return float(np.linalg.norm(np.asarray(info["bbox_extent"]) / 2 ** (info["position_bits"] + 1)))


def test_all_points_kept_decode_to_their_quantization_cells():
    p, n = sphere(400)
    data, report = csrbf.encode(p, n, smooth=False, report=True)
    d = csrbf.decode(data)
    assert report.stop_reason == "all-points"
    assert len(d.points) == report.points == 400 - report.merged_points
    assert len(data) == report.file_bytes == d.info["file_bytes"]
    # Every decoded point is an input point moved to its cell centre, and
    # every input point has a decoded point within that distance.
    bound = half_cell_diagonal(d.info) * (1 + 1e-9)
    assert nearest_distance(d.points, p).max() <= bound
    assert nearest_distance(p, d.points).max() <= bound


def test_sphere_surface_is_the_sphere():
    p, n = sphere(3000, radius=2.0)
    # The interpolating fit, whose f is 0 at the decoded points (the default
    # least-squares fit is only near 0 there).
    d = csrbf.decode(csrbf.encode(p, n, points_kept=600, fit="interpolate"))
    assert d.points.shape == (600, 3) and d.centers.shape == (1200, 3)
    assert d.coefficients.shape == (1200,) and d.coefficients.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(d.normals, axis=1), 1, atol=1e-12)
    vertices, faces = d.mesh(48)
    r = np.linalg.norm(vertices, axis=1)
    assert np.abs(r - 2).max() < 0.01 * 2
    # f = 0 on the decoded points, grad f along
    # the outward normal.
    values, gradients = d.evaluate(d.points)
    assert np.abs(values).max() < 1e-3 * d.delta
    unit = gradients / np.linalg.norm(gradients, axis=1, keepdims=True)
    assert (np.sum(unit * d.points / 2, axis=1) > 0.99).all()
    # Inside negative, outside positive.
    assert d.values(np.array([[0, 0, 1.9], [0, 0, 2.1]])).tolist() == pytest.approx(
        [-0.1, 0.1], rel=0.5)


def test_torus_surface_is_the_torus():
    p, n = torus(6000)
    d = csrbf.decode(csrbf.encode(p, n, points_kept=1500))
    vertices, faces = d.mesh(64)
    assert np.abs(torus_distance(vertices)).max() < 0.01
    assert faces.dtype == np.uint32 and faces.max() < len(vertices)


@pytest.mark.parametrize("name", SHARED_MODELS)
def test_shared_models_round_trip(name):
    cloud = csrbf.read_ply(shared_model(name))
    kept = min(2000, len(cloud) // 2)
    data, report = csrbf.encode(cloud.points, cloud.normals, points_kept=kept, report=True)
    d = csrbf.decode(data)
    info = d.info
    assert info["points"] == report.points == len(d.points) <= kept
    assert report.points >= kept * 0.95
    assert info["file_bytes"] == len(data) == report.file_bytes
    assert info["sigma"] == d.sigma == report.sigma
    # Each decoded point lies on its smoothed input surface: within 1% of the
    # diagonal (the encoder's smoothing bound) plus a cell of an input point.
    diagonal = np.linalg.norm(np.ptp(cloud.points, axis=0))
    step = half_cell_diagonal(info)
    assert nearest_distance(d.points, cloud.points).max() <= 0.01 * diagonal + step
    # The default fit is least squares over every input point with the
    # centers' rows weighted 4 (EncodeOptions::least_squares): f vanishes at
    # the centers in that sense, on average within a few percent of the
    # off-surface value delta and everywhere well inside +-delta (measured:
    # mean 0.002 to 0.031, max 0.008 to 0.27 delta); the interpolating fit is
    # checked to vanish exactly on the sphere above. The quality the encoder
    # measured is the one the README table reports for the method.
    at_centers = np.abs(d.values(d.points)) / d.delta
    assert at_centers.mean() < 0.05 and at_centers.max() < 0.5
    assert report.psnr_db > 55


def test_same_input_same_bytes_whatever_the_layout():
    p, n = torus(2000)
    reference = csrbf.encode(p, n, points_kept=400)
    assert csrbf.encode(p, n, points_kept=400) == reference  # deterministic
    assert csrbf.encode(np.asfortranarray(p), np.asfortranarray(n), points_kept=400) == reference
    strided = np.zeros((2000, 6))
    strided[:, ::2] = p
    assert csrbf.encode(strided[:, ::2], n, points_kept=400) == reference
    assert csrbf.encode(p.tolist(), n.tolist(), points_kept=400) == reference
    # float32 input is its float64 value.
    p32, n32 = p.astype(np.float32), n.astype(np.float32)
    assert csrbf.encode(p32, n32, points_kept=400) == csrbf.encode(
        p32.astype(np.float64), n32.astype(np.float64), points_kept=400)


def test_options_reach_the_file():
    p, n = sphere(1500)
    data = csrbf.encode(p, n, ratio=0.5, kernel="c4", beta=2.0, position_bits=10, normal_bits=6,
                        coefficients="lossy-uniform", coefficient_bits=12, scheme="paper",
                        meta="who=test\n")
    info = csrbf.decode(data).info
    assert info["kernel"] == "c4" and info["position_bits"] == 10 and info["normal_bits"] == 6
    assert info["coefficient_mode"] == "lossy-uniform" and info["coefficient_bits"] == 12
    assert info["position_scheme"] == "paper" and info["normal_scheme"] == "paper"
    assert info["points"] == 750
    assert info["beta"] == pytest.approx(2.0, rel=1e-9)
    assert "who=test" in csrbf.decode(data).meta


def test_least_squares_weight_reaches_the_fit():
    p, n = sphere(1500)
    fit = dict(points_kept=200, fit="least-squares")
    default = csrbf.encode(p, n, **fit)
    assert csrbf.encode(p, n, least_squares_weight=4.0, **fit) == default
    assert csrbf.encode(p, n, least_squares_weight=1.0, **fit) != default
    assert csrbf.encode(p, n, points_kept=200, fit="auto", least_squares_weight=4.0) == default
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="least_squares_weight"):
            csrbf.encode(p, n, least_squares_weight=bad, **fit)
    with pytest.raises(ValueError, match="least_squares_weight applies"):
        csrbf.encode(p, n, points_kept=200, fit="interpolate", least_squares_weight=4.0)
    # The default fit is 'auto': least squares here (200 of 1500 kept).
    assert csrbf.encode(p, n, points_kept=200, least_squares_weight=4.0) == default


def test_lossless_coefficients_and_targets():
    p, n = torus(3000)
    d = csrbf.decode(csrbf.encode(p, n, points_kept=300, coefficients="lossless-ppm", ppm_order=2))
    assert d.info["coefficient_mode"] == "lossless-ppm" and d.info["ppm_order"] == 2
    data, report = csrbf.encode(p, n, target_psnr=60, report=True)
    assert report.psnr_db >= 60 and report.choice
    data, report = csrbf.encode(p, n, target_size=3000, report=True)
    assert len(data) <= 3000 and report.choice


def test_normals_estimated_when_absent():
    p, n = sphere(1000)
    d = csrbf.decode(csrbf.encode(p, None, points_kept=300))
    # PCA normals oriented outward on a closed shape.
    assert (np.sum(d.normals * d.points, axis=1) > 0.95).all()


def test_report_matches_the_cli_json_keys():
    p, n = sphere(800)
    _, report = csrbf.encode(p, n, points_kept=200, report=True)
    as_dict = report.to_dict()
    assert as_dict["points"] == report.points and as_dict["psnr_db"] == report.psnr_db
    assert as_dict["seconds"] == report.seconds
    assert report.kept_points == 200 and report.stop_reason == "target"


def test_screening_removes_an_outlier_and_flips_inward_normals():
    p, n = sphere(1500)
    p = np.vstack([p, [[40.0, 0.0, 0.0]]])
    n = -np.vstack([n, [[1.0, 0.0, 0.0]]])  # every normal points inside
    _, screened = csrbf.encode(p, n, points_kept=300, report=True)
    assert screened.outliers == 1 and screened.outliers_removed
    assert screened.outlier_distance > 30
    assert screened.normals_inverted and screened.normals_flipped
    assert screened.normal_orientation <= -0.4
    assert screened.to_dict()["seconds"] == screened.seconds

    data, kept = csrbf.encode(p, n, points_kept=300, keep_outliers=True, keep_normals=True,
                              report=True)
    assert kept.outliers == 1 and not kept.outliers_removed
    assert kept.normals_inverted and not kept.normals_flipped
    # Kept as given: the decoded normals still point inside.
    d = csrbf.decode(data)
    assert (np.sum(d.normals * d.points, axis=1) < 0).mean() > 0.95


def brute_coverage(queries: np.ndarray, centers: np.ndarray, sigma: float) -> np.ndarray:
    """Centers with |q - c| < sigma per query, over every center (in chunks)."""
    out = np.empty(len(queries), dtype=np.uint32)
    for s in range(0, len(queries), 64):
        d = queries[s:s + 64, None, :] - centers[None, :, :]
        d2 = d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2]
        out[s:s + 64] = (d2 < sigma * sigma).sum(axis=1)
    return out


def test_coverage_tells_the_unsupported_from_the_surface(sphere_decoded):
    d = sphere_decoded
    # The middle of the unit sphere is beyond every support.
    assert np.linalg.norm(d.centers, axis=1).min() > d.sigma
    rng = np.random.default_rng(3)
    queries = rng.uniform(-1.6, 1.6, (3000, 3))
    coverage = d.coverage(queries)
    assert coverage.dtype == np.uint32 and coverage.shape == (3000,)
    assert np.array_equal(coverage, brute_coverage(queries, d.centers, d.sigma))
    assert 100 < np.count_nonzero(coverage == 0) < 2900
    values, gradients, again = d.evaluate(queries, coverage=True)
    plain_values, plain_gradients = d.evaluate(queries)
    assert np.array_equal(again, coverage)
    assert np.array_equal(values, plain_values) and np.array_equal(gradients, plain_gradients)
    # Outside the union of the supports f and grad f vanish, as on the surface.
    outside = coverage == 0
    assert np.all(values[outside] == 0) and np.all(gradients[outside] == 0)
    # Every center, and each surface point 0.5 sigma either side along its
    # normal, is covered; the middle and far away are not.
    assert np.all(d.coverage(d.centers) >= 1)
    for side in (-0.5, 0.5):
        assert np.all(d.coverage(d.points + side * d.sigma * d.normals) >= 1)
    assert np.array_equal(d.coverage([[0.0, 0.0, 0.0], [5.0, 0.0, 0.0]]), [0, 0])
    grid = queries.reshape(10, 300, 3)
    assert d.coverage(grid, threads=4).shape == (10, 300)
    assert np.array_equal(d.coverage(grid, threads=4).ravel(), coverage)
    with pytest.raises(csrbf.LimitExceededError):
        d.coverage(queries, max_center_tests=10)


def test_evaluate_shapes_and_threads(sphere_decoded):
    d = sphere_decoded
    grid = np.stack(np.meshgrid(*[np.linspace(-1.2, 1.2, 20)] * 3, indexing="ij"), axis=-1)
    values, gradients = d.evaluate(grid)
    assert values.shape == (20, 20, 20) and gradients.shape == (20, 20, 20, 3)
    flat_values, flat_gradients = d.evaluate(grid.reshape(-1, 3))
    assert np.array_equal(values.ravel(), flat_values)
    assert np.array_equal(gradients.reshape(-1, 3), flat_gradients)
    threaded_values, threaded_gradients = d.evaluate(grid, threads=4)
    assert np.array_equal(threaded_values, values) and np.array_equal(threaded_gradients, gradients)
    assert np.array_equal(d.values(grid), values)
    single_value, single_gradient = d.evaluate([0.0, 0.0, 1.0])
    assert single_value.shape == () and single_gradient.shape == (3,)
    empty_values, empty_gradients = d.evaluate(np.zeros((0, 3)))
    assert empty_values.shape == (0,) and empty_gradients.shape == (0, 3)
    # float32 queries are their float64 values.
    q32 = grid.astype(np.float32)
    assert np.array_equal(d.values(q32), d.values(q32.astype(np.float64)))


def test_render_draws_the_surface(sphere_decoded):
    image = sphere_decoded.render(96, 64, resolution=32)
    assert image.shape == (64, 96, 3) and image.dtype == np.uint8
    # The corners are background, the centre is the (grey-blue) surface.
    assert (image[0, 0] == image[0, -1]).all()
    assert not (image[32, 48] == image[0, 0]).all()


def test_ply_round_trip(tmp_path):
    p, n = torus(500)
    colour = (np.arange(500) % 256).astype(np.uint8)
    weight = np.linspace(0, 1, 500, dtype=np.float32)
    path = tmp_path / "t.ply"
    csrbf.write_ply(path, p, n, properties={"red": colour, "weight": weight}, comments=["made by a test"])
    cloud = csrbf.read_ply(path)
    assert np.array_equal(cloud.points, p) and np.array_equal(cloud.normals, n)
    assert cloud.normal_source == "file" and cloud.comments == ["made by a test"]
    assert np.array_equal(cloud.properties["red"], colour)
    assert np.array_equal(cloud.properties["weight"], weight)
    # float32 positions are written as float and read back exactly.
    csrbf.write_ply(str(path), p.astype(np.float32), ascii=True)
    back = csrbf.read_ply(path, compute_normals=False)
    assert np.array_equal(back.points, p.astype(np.float32)) and back.normals is None
