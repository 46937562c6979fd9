"""The package as pip installed it (scripts/test.sh runs this with the venv's
interpreter and CSRBF_TEST_INSTALLED=1; elsewhere it skips)."""

import importlib.metadata
import os
import sys
from pathlib import Path

import numpy as np
import pytest

import csrbf
from conftest import sphere

if os.environ.get("CSRBF_TEST_INSTALLED") != "1":
    pytest.skip("checks an installed package (CSRBF_TEST_INSTALLED=1, scripts/test.sh)",
                allow_module_level=True)


def test_imported_from_the_environment_not_the_checkout():
    package = Path(csrbf.__file__).resolve().parent
    assert Path(sys.prefix).resolve() in package.parents
    assert "site-packages" in package.parts or "dist-packages" in package.parts


def test_metadata_stubs_and_a_round_trip():
    assert importlib.metadata.version("csrbf") == csrbf.__version__
    package = Path(csrbf.__file__).parent
    assert (package / "py.typed").exists() and (package / "_csrbf.pyi").exists()
    p, n = sphere(500)
    # The interpolating fit vanishes at its centers (the default least-squares
    # fit only nearly: test_roundtrip.py).
    d = csrbf.decode(csrbf.encode(p, n, points_kept=100, fit="interpolate"))
    assert np.abs(d.values(d.points)).max() < 1e-3 * d.delta
