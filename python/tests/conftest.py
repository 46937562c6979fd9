"""Shared fixtures: generated shapes with known traits, the shared models, the CLIs.

Environment (ctest sets all of them, python/CMakeLists.txt):
  CSRBF_ENC, CSRBF_DEC, CSRBF_INFO  the command-line tools the binding is compared with
  CSRBF_SHARED_DATA_DIR             ../shared/data (tests needing it skip without it)
  CSRBF_SOURCE_DIR                  the checkout (spec/vectors)
"""

import os
import subprocess
from pathlib import Path
from typing import List, Tuple

import numpy as np
import pytest

import csrbf

SOURCE_DIR = Path(os.environ.get("CSRBF_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SHARED_DATA_DIR = Path(os.environ.get("CSRBF_SHARED_DATA_DIR", SOURCE_DIR.parent / "shared" / "data"))
SHARED_MODELS = ["alligator", "beetle-alt", "bunny", "cow", "igea", "spot", "teapot"]


def sphere(n: int, radius: float = 1.0) -> Tuple[np.ndarray, np.ndarray]:
    """n Fibonacci-sphere points and their outward normals (deterministic)."""
    i = np.arange(n)
    z = 1 - (2 * i + 1) / n
    rho = np.sqrt(1 - z * z)
    phi = 2 * np.pi * ((i * 0.6180339887498949) % 1)
    normals = np.stack([rho * np.cos(phi), rho * np.sin(phi), z], axis=1)
    return radius * normals, normals.copy()


def torus(n: int, ring: float = 1.0, tube: float = 0.35) -> Tuple[np.ndarray, np.ndarray]:
    """About n points of a torus around z with unit outward normals (deterministic)."""
    i = np.arange(n)
    u = 2 * np.pi * ((0.5 + i * 0.6180339887498949) % 1)
    v = 2 * np.pi * ((0.5 + i * 0.7548776662466927) % 1)
    normals = np.stack([np.cos(u) * np.cos(v), np.sin(u) * np.cos(v), np.sin(v)], axis=1)
    centre = np.stack([ring * np.cos(u), ring * np.sin(u), np.zeros(n)], axis=1)
    return centre + tube * normals, normals


def torus_distance(x: np.ndarray, ring: float = 1.0, tube: float = 0.35) -> np.ndarray:
    """Signed distance to the torus of torus()."""
    q = np.hypot(x[:, 0], x[:, 1]) - ring
    return np.hypot(q, x[:, 2]) - tube


def run_tool(tool: str, args: List[str]) -> subprocess.CompletedProcess:
    return subprocess.run([tool, *args], check=True, capture_output=True, text=True)


@pytest.fixture(scope="session")
def tools() -> dict:
    paths = {name: os.environ.get("CSRBF_" + name.upper()) for name in ("enc", "dec", "info")}
    if not all(p and Path(p).exists() for p in paths.values()):
        pytest.skip("CSRBF_ENC / CSRBF_DEC / CSRBF_INFO not set (ctest sets them)")
    return paths


def shared_model(name: str) -> Path:
    path = SHARED_DATA_DIR / f"{name}.ply"
    if not path.exists():
        pytest.skip(f"{path} is absent")
    return path


@pytest.fixture(scope="session")
def sphere_file() -> bytes:
    """A 600-point sphere file with every default."""
    p, n = sphere(3000)
    return csrbf.encode(p, n, points_kept=600)


@pytest.fixture
def sphere_decoded(sphere_file: bytes) -> csrbf.Decoded:
    return csrbf.decode(sphere_file)
