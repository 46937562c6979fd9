"""csrbf: point sets to compact .csrbf files, and back to an implicit surface.

Encode positions and normals (NumPy arrays) into the bytes of a .csrbf file,
decode them into an implicit function f(x) = sum lambda_i phi(|x - c_i| / sigma)
that can be evaluated, meshed and rendered directly::

    import csrbf
    cloud = csrbf.read_ply("bunny.ply")
    data = csrbf.encode(cloud.points, cloud.normals, points_kept=5000)
    decoded = csrbf.decode(data)
    values, gradients = decoded.evaluate(queries)      # (n, 3) -> (n,), (n, 3)
    vertices, faces = decoded.mesh(resolution=128)

Errors the library reports raise csrbf.Error subclasses carrying the code,
the message and the byte offset; bad arrays raise ValueError.
"""

from ._errors import (
    BadMagicError,
    ChecksumMismatchError,
    CorruptError,
    Error,
    ErrorCode,
    InternalError,
    InvalidArgumentError,
    IoError,
    LimitExceededError,
    NeedMoreInputError,
    NumericalFailureError,
    OutOfMemoryError,
    TruncatedError,
    UnsupportedFeatureError,
    UnsupportedVersionError,
)
from ._csrbf import (
    FORMAT_VERSION,
    Decoded,
    EncodeReport,
    PointCloud,
    __version__,
    decode,
    encode,
    read_ply,
    write_ply,
)

__all__ = [
    "FORMAT_VERSION",
    "BadMagicError",
    "ChecksumMismatchError",
    "CorruptError",
    "Decoded",
    "EncodeReport",
    "Error",
    "ErrorCode",
    "InternalError",
    "InvalidArgumentError",
    "IoError",
    "LimitExceededError",
    "NeedMoreInputError",
    "NumericalFailureError",
    "OutOfMemoryError",
    "PointCloud",
    "TruncatedError",
    "UnsupportedFeatureError",
    "UnsupportedVersionError",
    "__version__",
    "decode",
    "encode",
    "read_ply",
    "write_ply",
]
