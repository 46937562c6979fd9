"""examples/python_quickstart.py runs as a user runs it."""

import subprocess
import sys

import csrbf
from conftest import SOURCE_DIR, torus

SCRIPT = SOURCE_DIR / "examples" / "python_quickstart.py"


def run(args, cwd):
    return subprocess.run([sys.executable, str(SCRIPT), *args], cwd=cwd, check=True,
                          capture_output=True, text=True).stdout


def test_quickstart_on_a_ply(tmp_path):
    p, n = torus(3000)
    csrbf.write_ply(tmp_path / "t.ply", p, n)
    out = run([str(tmp_path / "t.ply"), "--points", "500", "--out", str(tmp_path / "o")], tmp_path)
    assert "encoded 500 of 3000 points" in out and "mesh:" in out
    decoded = csrbf.decode((tmp_path / "o" / "quickstart.csrbf").read_bytes())
    assert len(decoded.points) == 500
    assert (tmp_path / "o" / "quickstart.ppm").read_bytes().startswith(b"P6 400 400 255\n")
    for package in ("trimesh", "Open3D"):  # used when installed, skipped cleanly when not
        assert f"{package}:" in out or f"{package} is not installed" in out


def test_quickstart_without_arguments(tmp_path):
    out = run(["--points", "800"], tmp_path)
    assert "encoded" in out and (tmp_path / "out" / "quickstart.csrbf").exists()
