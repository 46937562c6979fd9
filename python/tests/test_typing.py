"""The stubs type-check real use with mypy --strict, and reject misuse."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

import csrbf
from conftest import SOURCE_DIR

if importlib.util.find_spec("mypy") is None:
    pytest.skip("mypy is not installed (Debian python3-mypy)", allow_module_level=True)


@pytest.fixture(scope="module")
def mypy(tmp_path_factory):
    cache = tmp_path_factory.mktemp("mypy-cache")  # shared by both runs, never the checkout's

    def run(*args: str) -> subprocess.CompletedProcess:
        env = dict(os.environ, MYPYPATH=str(Path(csrbf.__file__).parents[1]))
        return subprocess.run([sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(cache),
                               "--ignore-missing-imports", *args], env=env, capture_output=True, text=True)
    return run


def test_use_and_example_type_check(mypy):
    result = mypy(str(Path(__file__).with_name("typing_usage.py")),
                  str(SOURCE_DIR / "examples" / "python_quickstart.py"))
    assert result.returncode == 0, result.stdout


def test_misuse_is_caught(mypy):
    result = mypy("-c", "import csrbf\ncsrbf.encode([[0, 0, 0]], kernel='c3')\n"
                        "v, f = csrbf.decode(b'').mesh(normals=True)\n")
    assert result.returncode == 1
    assert 'No overload variant of "encode"' in result.stdout  # kernel='c3'
    assert "Too many values to unpack" in result.stdout
