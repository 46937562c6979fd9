"""Type stubs of the extension module csrbf._csrbf (python/src/*.cc).

The docstrings of the module are the reference; these repeat the signatures
with their types. Array arguments accept any array-like of real numbers
(float64, float32, integers; any memory order): aligned C-contiguous float64
is used in place, anything else is converted once.
"""

import os
from typing import Any, Dict, List, Literal, Optional, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
FORMAT_VERSION: Tuple[int, int]

_Points = npt.ArrayLike
_Float64Array = npt.NDArray[np.float64]
_Buffer = Union[bytes, bytearray, memoryview]
_Path = Union[str, "os.PathLike[str]"]

class EncodeReport:
    """What one encode did (the figures of csrbf-enc --json)."""

    @property
    def input_points(self) -> int: ...
    @property
    def outliers(self) -> int: ...
    @property
    def outliers_removed(self) -> bool: ...
    @property
    def outlier_distance(self) -> float: ...
    @property
    def normal_orientation(self) -> float: ...
    @property
    def normals_inverted(self) -> bool: ...
    @property
    def normals_flipped(self) -> bool: ...
    @property
    def selection_points(self) -> int: ...
    @property
    def density_exponent(self) -> float: ...
    @property
    def kept_points(self) -> int: ...
    @property
    def merged_points(self) -> int: ...
    @property
    def smoothed_points(self) -> int: ...
    @property
    def points(self) -> int: ...
    @property
    def stop_reason(self) -> str: ...
    @property
    def sigma_subsample(self) -> float: ...
    @property
    def sigma(self) -> float: ...
    @property
    def delta(self) -> float: ...
    @property
    def halved_offsurface_points(self) -> int: ...
    @property
    def file_bytes(self) -> int: ...
    @property
    def position_bytes(self) -> int: ...
    @property
    def normal_bytes(self) -> int: ...
    @property
    def halving_bytes(self) -> int: ...
    @property
    def coefficient_bytes(self) -> int: ...
    @property
    def psnr_db(self) -> float: ...
    @property
    def psnr_between_centers_db(self) -> float: ...
    @property
    def holes(self) -> int: ...
    @property
    def fit_relative_residual(self) -> float: ...
    @property
    def solver(self) -> str: ...
    @property
    def fit(self) -> str: ...
    @property
    def least_squares_iterations(self) -> int: ...
    @property
    def seconds(self) -> Dict[str, float]: ...
    @property
    def choice(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Decoded:
    """A decoded .csrbf file and its implicit surface f (f < 0 inside where coverage >= 1)."""

    @property
    def points(self) -> _Float64Array: ...
    @property
    def normals(self) -> _Float64Array: ...
    @property
    def centers(self) -> _Float64Array: ...
    @property
    def coefficients(self) -> npt.NDArray[np.float32]: ...
    @property
    def halvings(self) -> npt.NDArray[np.uint8]: ...
    @property
    def sigma(self) -> float: ...
    @property
    def delta(self) -> float: ...
    @property
    def kernel(self) -> str: ...
    @property
    def meta(self) -> str: ...
    @property
    def info(self) -> Dict[str, Any]: ...
    @overload
    def evaluate(
        self,
        queries: _Points,
        *,
        threads: int = 1,
        max_center_tests: Optional[int] = None,
        coverage: Literal[False] = False,
    ) -> Tuple[_Float64Array, _Float64Array]:
        """f and grad f at queries shaped (..., 3); releases the GIL."""
    @overload
    def evaluate(
        self,
        queries: _Points,
        *,
        threads: int = 1,
        max_center_tests: Optional[int] = None,
        coverage: Literal[True],
    ) -> Tuple[_Float64Array, _Float64Array, npt.NDArray[np.uint32]]:
        """f, grad f and the coverage (see coverage()) from one pass."""
    def values(
        self, queries: _Points, *, threads: int = 1, max_center_tests: Optional[int] = None
    ) -> _Float64Array:
        """f alone at queries shaped (..., 3); releases the GIL."""
    def coverage(
        self, queries: _Points, *, threads: int = 1, max_center_tests: Optional[int] = None
    ) -> npt.NDArray[np.uint32]:
        """Centers within sigma of each query, (...) uint32; 0 = outside the union of
        the supports, where f = 0 and grad f = 0 say nothing. Releases the GIL."""
    @overload
    def mesh(
        self,
        resolution: int = 128,
        *,
        refine: bool = True,
        max_cells: Optional[int] = None,
        max_triangles: Optional[int] = None,
        max_center_tests: Optional[int] = None,
        normals: Literal[False] = False,
        min_support_weight: float = 1.0,
    ) -> Tuple[_Float64Array, npt.NDArray[np.uint32]]: ...
    @overload
    def mesh(
        self,
        resolution: int = 128,
        *,
        refine: bool = True,
        max_cells: Optional[int] = None,
        max_triangles: Optional[int] = None,
        max_center_tests: Optional[int] = None,
        normals: Literal[True],
        min_support_weight: float = 1.0,
    ) -> Tuple[_Float64Array, npt.NDArray[np.uint32], _Float64Array]: ...
    def render(self, width: int = 800, height: int = 800, *, resolution: int = 128) -> npt.NDArray[np.uint8]:
        """The shaded picture of csrbf-dec --render, (height, width, 3) uint8."""

class PointCloud:
    """A point set read from a PLY file."""

    @property
    def points(self) -> _Float64Array: ...
    @property
    def normals(self) -> Optional[_Float64Array]: ...
    @property
    def normal_source(self) -> str: ...
    @property
    def properties(self) -> Dict[str, _Float64Array]: ...
    @property
    def comments(self) -> List[str]: ...
    @property
    def faces(self) -> Optional[npt.NDArray[np.uint32]]: ...
    def __len__(self) -> int: ...

@overload
def encode(
    points: _Points,
    normals: Optional[_Points] = None,
    *,
    points_kept: Optional[int] = None,
    ratio: Optional[float] = None,
    min_density: bool = False,
    target_psnr: Optional[float] = None,
    target_size: Optional[int] = None,
    alpha: Optional[float] = None,
    epsilon: Optional[float] = None,
    density_exponent: Optional[float] = None,
    beta: Optional[float] = None,
    smooth: bool = True,
    kernel: Optional[Literal["c0", "c2", "c4", "c6"]] = None,
    fit: Optional[Literal["auto", "interpolate", "least-squares"]] = None,
    least_squares_weight: Optional[float] = None,
    position_bits: Optional[int] = None,
    normal_bits: Optional[int] = None,
    scheme: Optional[Literal["default", "paper"]] = None,
    coefficients: Optional[Literal["predicted", "lossy-adaptive", "lossy-uniform", "lossless-ppm", "lossless-zstd"]] = None,
    coefficient_bits: Optional[int] = None,
    ppm_order: Optional[int] = None,
    prediction_iterations: Optional[int] = None,
    meta: Optional[str] = None,
    keep_outliers: bool = False,
    keep_normals: bool = False,
    measure_quality: bool = True,
    report: Literal[False] = False,
) -> bytes:
    """Encode points with normals into the bytes of a .csrbf file (csrbf-enc's options)."""
@overload
def encode(
    points: _Points,
    normals: Optional[_Points] = None,
    *,
    points_kept: Optional[int] = None,
    ratio: Optional[float] = None,
    min_density: bool = False,
    target_psnr: Optional[float] = None,
    target_size: Optional[int] = None,
    alpha: Optional[float] = None,
    epsilon: Optional[float] = None,
    density_exponent: Optional[float] = None,
    beta: Optional[float] = None,
    smooth: bool = True,
    kernel: Optional[Literal["c0", "c2", "c4", "c6"]] = None,
    fit: Optional[Literal["auto", "interpolate", "least-squares"]] = None,
    least_squares_weight: Optional[float] = None,
    position_bits: Optional[int] = None,
    normal_bits: Optional[int] = None,
    scheme: Optional[Literal["default", "paper"]] = None,
    coefficients: Optional[Literal["predicted", "lossy-adaptive", "lossy-uniform", "lossless-ppm", "lossless-zstd"]] = None,
    coefficient_bits: Optional[int] = None,
    ppm_order: Optional[int] = None,
    prediction_iterations: Optional[int] = None,
    meta: Optional[str] = None,
    keep_outliers: bool = False,
    keep_normals: bool = False,
    measure_quality: bool = True,
    report: Literal[True],
) -> Tuple[bytes, EncodeReport]:
    """The same, with the EncodeReport."""
def decode(data: _Buffer, *, max_points: Optional[int] = None, max_chunk_payload: Optional[int] = None) -> Decoded:
    """Decode the bytes of a .csrbf file; releases the GIL."""
def read_ply(path: _Path, *, compute_normals: bool = True, faces: bool = False) -> PointCloud:
    """Read a PLY point set."""
def write_ply(
    path: _Path,
    points: _Points,
    normals: Optional[_Points] = None,
    *,
    properties: Optional[Dict[str, npt.ArrayLike]] = None,
    comments: Optional[List[str]] = None,
    ascii: bool = False,
) -> None:
    """Write a PLY point set (float32 as float, the rest as double)."""
