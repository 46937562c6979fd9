"""Every class of bad input raises a Python exception, never a crash: the
library's errors as csrbf.Error subclasses with code, message and offset;
bad arrays and option values as ValueError."""

import re

import numpy as np
import pytest

import csrbf
from conftest import SOURCE_DIR, sphere

VECTORS = SOURCE_DIR / "spec" / "vectors"
BY_NAME = {
    "truncated": csrbf.TruncatedError,
    "bad magic": csrbf.BadMagicError,
    "unsupported version": csrbf.UnsupportedVersionError,
    "unsupported feature": csrbf.UnsupportedFeatureError,
    "corrupt": csrbf.CorruptError,
    "checksum mismatch": csrbf.ChecksumMismatchError,
    "limit exceeded": csrbf.LimitExceededError,
}


def invalid_vectors():
    paths = sorted((VECTORS / "invalid").glob("*.csrbf"))
    assert paths, "spec/vectors/invalid is empty"
    return paths


@pytest.mark.parametrize("path", invalid_vectors(), ids=lambda p: p.stem)
def test_every_must_fail_vector_raises_its_error(path):
    text = path.with_suffix(".txt").read_text()
    expected = re.search(r"^expect (.+)$", text, re.MULTILINE).group(1)
    said = re.search(r"^# this decoder says: (.+)$", text, re.MULTILINE).group(1)
    with pytest.raises(BY_NAME[expected]) as caught:
        csrbf.decode(path.read_bytes())
    e = caught.value
    assert isinstance(e, csrbf.Error)
    assert e.code_name == expected and e.code == csrbf.ErrorCode[expected.upper().replace(" ", "_")]
    assert e.offset is not None and str(e) == said


def test_every_truncation_and_byte_flip_of_a_file_fails_cleanly():
    data = (VECTORS / "valid" / "002-pair-default.csrbf").read_bytes()
    csrbf.decode(data)
    for k in range(len(data)):
        with pytest.raises(csrbf.Error):
            csrbf.decode(data[:k])
    for k in range(len(data)):
        damaged = bytearray(data)
        damaged[k] ^= 0x41
        if k in (10, 11):
            # format_minor: a 1.0 decoder reads any 1.x file (spec §2.2).
            assert csrbf.decode(bytes(damaged)).info["format_version"] != "1.0"
            continue
        with pytest.raises(csrbf.Error) as caught:
            csrbf.decode(bytes(damaged))
        assert caught.value.offset is not None


def test_decode_argument_errors():
    data = (VECTORS / "valid" / "003-sphere-300.csrbf").read_bytes()
    assert len(csrbf.decode(bytearray(data)).points) == 300
    assert len(csrbf.decode(memoryview(data)).points) == 300
    with pytest.raises(TypeError):
        csrbf.decode("not bytes")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="contiguous bytes"):
        csrbf.decode(np.zeros((4, 4), np.uint8))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="contiguous bytes"):
        csrbf.decode(memoryview(data)[::2])
    with pytest.raises(csrbf.LimitExceededError, match="point_count"):
        csrbf.decode(data, max_points=100)
    with pytest.raises(csrbf.TruncatedError):
        csrbf.decode(b"")


GOOD_POINTS, GOOD_NORMALS = sphere(100)
BAD_ARRAYS = [
    ("points", np.zeros((10, 2)), "shape"),
    ("points", np.zeros(30), "shape"),
    ("points", np.zeros((10, 3, 1)), "shape"),
    ("points", np.zeros((10, 3), complex), "real numbers"),
    ("points", np.zeros((10, 3), bool), "real numbers"),
    ("points", np.array([["a", "b", "c"]]), "real numbers"),
    ("points", [[0, 0, 0], [1, 1]], ""),  # ragged
    ("points", np.where(np.arange(300).reshape(100, 3) == 151, np.nan, GOOD_POINTS), "point 50"),
    ("points", np.where(np.arange(300).reshape(100, 3) == 7, np.inf, GOOD_POINTS), "point 2"),
    ("normals", np.where(np.arange(300).reshape(100, 3) == 30, np.nan, GOOD_NORMALS), "point 10"),
    ("normals", np.zeros((100, 3)), "zero"),
    ("normals", GOOD_NORMALS[:99], "100 rows but normals has 99"),
]


@pytest.mark.parametrize("which,bad,message", BAD_ARRAYS)
def test_encode_rejects_bad_arrays(which, bad, message):
    args = {"points": GOOD_POINTS, "normals": GOOD_NORMALS, which: bad}
    with pytest.raises(ValueError, match=message):
        csrbf.encode(args["points"], args["normals"])


BAD_OPTIONS = [
    (dict(kernel="c3"), ValueError, "kernel"),
    (dict(scheme="fast"), ValueError, "scheme"),
    (dict(coefficients="zip"), ValueError, "coefficients"),
    (dict(ratio=0.0), ValueError, "ratio"),
    (dict(ratio=1.5), ValueError, "ratio"),
    (dict(points_kept=0), ValueError, "points_kept"),
    (dict(points_kept=-3), ValueError, "points_kept"),
    (dict(target_psnr=60, target_size=1000), ValueError, "exclude"),
    (dict(target_psnr=60, points_kept=10), ValueError, "drop points_kept"),
    (dict(target_psnr=float("nan")), ValueError, "target_psnr"),
    (dict(epsilon=-1.0), ValueError, "epsilon"),
    (dict(coefficients="lossless-zstd", ppm_order=2), ValueError, "ppm_order"),
    (dict(coefficients="lossless-zstd", prediction_iterations=8), ValueError, "prediction_iterations"),
    (dict(coefficients="predicted", prediction_iterations=40), ValueError, "prediction_iterations"),
    (dict(position_bits=30), csrbf.InvalidArgumentError, "position bits"),
    (dict(normal_bits=1), csrbf.InvalidArgumentError, "normal bits"),
    (dict(beta=-1.0), csrbf.InvalidArgumentError, "beta"),
    (dict(alpha=float("inf")), csrbf.InvalidArgumentError, "alpha"),
    (dict(coefficients="lossy-uniform"), csrbf.InvalidArgumentError, ""),  # needs coefficient_bits
    (dict(coefficient_bits=40), csrbf.InvalidArgumentError, ""),
    (dict(coefficients="lossless-ppm", ppm_order=9), csrbf.InvalidArgumentError, ""),
    (dict(target_psnr=250.0), csrbf.InvalidArgumentError, "best"),
    (dict(target_size=64), csrbf.InvalidArgumentError, "smallest"),
]


@pytest.mark.parametrize("options,error,message", BAD_OPTIONS, ids=lambda o: str(o) if isinstance(o, dict) else "")
def test_encode_rejects_bad_options(options, error, message):
    with pytest.raises(error, match=message) as caught:
        csrbf.encode(GOOD_POINTS, GOOD_NORMALS, **options)
    if isinstance(caught.value, csrbf.Error):
        assert caught.value.code == csrbf.ErrorCode.INVALID_ARGUMENT


def test_encode_rejects_an_empty_point_set():
    with pytest.raises(csrbf.InvalidArgumentError, match="no points"):
        csrbf.encode(np.zeros((0, 3)), np.zeros((0, 3)))


def test_option_types_are_checked():
    with pytest.raises(TypeError):
        csrbf.encode(GOOD_POINTS, GOOD_NORMALS, points_kept="many")  # type: ignore[call-overload]
    with pytest.raises(TypeError):
        csrbf.encode(GOOD_POINTS, GOOD_NORMALS, 10)  # type: ignore[call-overload]


def test_evaluate_mesh_render_reject_bad_input(sphere_decoded):
    d = sphere_decoded
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        d.evaluate(np.zeros((5, 2)))
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        d.values(np.zeros(()))
    queries = np.zeros((10, 3))
    queries[6, 1] = np.nan
    with pytest.raises(ValueError, match=r"queries\[6\] is not finite"):
        d.evaluate(queries)
    with pytest.raises(ValueError, match="threads"):
        d.evaluate(np.zeros((1, 3)), threads=0)
    with pytest.raises(csrbf.InvalidArgumentError, match="resolution"):
        d.mesh(4)
    with pytest.raises(csrbf.InvalidArgumentError, match="min_support_weight"):
        d.mesh(16, min_support_weight=-1)
    with pytest.raises(csrbf.LimitExceededError):
        d.mesh(64, max_cells=10)
    with pytest.raises(csrbf.LimitExceededError):
        d.mesh(64, max_triangles=10)
    with pytest.raises(csrbf.LimitExceededError, match="center tests"):
        d.mesh(64, max_center_tests=10)
    with pytest.raises(ValueError, match="width and height"):
        d.render(8, 8)
    with pytest.raises(ValueError, match="width and height"):
        d.render(100, 9000)


def test_evaluation_work_is_bounded(sphere_decoded):
    # A file chooses sigma, so evaluation work is bounded by the queries: by
    # default 16,384 center tests per query point, as csrbf-dec --eval.
    d = sphere_decoded
    q = np.asarray(d.points[:50])
    values = d.values(q)  # within the default
    with pytest.raises(csrbf.LimitExceededError, match="center tests"):
        d.values(q, max_center_tests=10)
    with pytest.raises(csrbf.LimitExceededError, match="center tests"):
        d.evaluate(q, max_center_tests=10)
    assert np.array_equal(d.values(q, max_center_tests=10**12), values)


def test_every_library_code_has_a_class():
    assert csrbf.ErrorCode.INTERNAL == 13
    e = csrbf._errors._from_status(13, "internal error", "a bug", None)
    assert isinstance(e, csrbf.InternalError) and e.code is csrbf.ErrorCode.INTERNAL


def test_ply_errors(tmp_path):
    with pytest.raises(csrbf.IoError) as caught:
        csrbf.read_ply(tmp_path / "absent.ply")
    assert caught.value.code == csrbf.ErrorCode.IO_ERROR and caught.value.offset is None
    (tmp_path / "junk.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n")
    with pytest.raises(csrbf.Error) as caught:
        csrbf.read_ply(tmp_path / "junk.ply")
    assert isinstance(caught.value, (csrbf.CorruptError, csrbf.TruncatedError))
    good = tmp_path / "good.ply"
    csrbf.write_ply(good, GOOD_POINTS, GOOD_NORMALS)
    data = good.read_bytes()
    (tmp_path / "cut.ply").write_bytes(data[:-7])
    with pytest.raises(csrbf.TruncatedError) as caught:
        csrbf.read_ply(tmp_path / "cut.ply")
    assert caught.value.offset is not None
    with pytest.raises(csrbf.IoError):
        csrbf.write_ply(tmp_path / "no" / "such" / "dir.ply", GOOD_POINTS)
    with pytest.raises(csrbf.InvalidArgumentError, match="name"):
        csrbf.write_ply(tmp_path / "p.ply", GOOD_POINTS, properties={"two words": np.zeros(100)})
    with pytest.raises(csrbf.InvalidArgumentError):
        csrbf.write_ply(tmp_path / "p.ply", GOOD_POINTS, comments=["a\nb"])
    with pytest.raises(ValueError, match="one value per point"):
        csrbf.write_ply(tmp_path / "p.ply", GOOD_POINTS, properties={"w": np.zeros(99)})
    with pytest.raises(ValueError, match="int64"):
        csrbf.write_ply(tmp_path / "p.ply", GOOD_POINTS, properties={"w": np.zeros(100, np.int64)})
    with pytest.raises(ValueError, match="shape"):
        csrbf.write_ply(tmp_path / "p.ply", GOOD_POINTS[:, :2])


def test_errors_carry_their_parts():
    e = csrbf.ChecksumMismatchError(7, "checksum mismatch", "chunk HEAD CRC-32C does not match", 116)
    assert e.code is csrbf.ErrorCode.CHECKSUM_MISMATCH and e.offset == 116
    assert str(e) == "checksum mismatch: chunk HEAD CRC-32C does not match (at byte 116)"
    assert issubclass(csrbf.InvalidArgumentError, ValueError)
    assert all(issubclass(c, csrbf.Error) for c in BY_NAME.values())
