"""The library's errors as Python exceptions.

Every failure the library reports (a ``csrbf::Status``) is raised as the
:class:`Error` subclass of its code. The codes are those of the bitstream
spec (spec/csrbf.md §11.2) and never change their values.

Bad arguments the binding checks itself (an array of the wrong shape, a NaN,
lengths that differ, an unknown option value) raise :class:`ValueError`;
:class:`InvalidArgumentError` (the library's own argument check) is a
:class:`ValueError` too, so ``except ValueError`` catches both.
"""

from __future__ import annotations

import enum
from typing import Dict, Optional, Type


class ErrorCode(enum.IntEnum):
    """``csrbf::ErrorCode`` (spec §11.2)."""

    OK = 0
    NEED_MORE_INPUT = 1
    TRUNCATED = 2
    BAD_MAGIC = 3
    UNSUPPORTED_VERSION = 4
    UNSUPPORTED_FEATURE = 5
    CORRUPT = 6
    CHECKSUM_MISMATCH = 7
    LIMIT_EXCEEDED = 8
    INVALID_ARGUMENT = 9
    OUT_OF_MEMORY = 10
    IO_ERROR = 11
    NUMERICAL_FAILURE = 12
    INTERNAL = 13


class Error(Exception):
    """A failure reported by the library.

    Attributes:
        code: the error code (an :class:`ErrorCode`, or a plain int for a
            code newer than this module).
        code_name: the library's name of the code, e.g. ``"checksum mismatch"``
            (the names spec §11.2 and the conformance vectors use).
        message: what went wrong, e.g. ``"chunk HEAD CRC-32C does not match
            its contents"``.
        offset: the byte offset in the input where the problem was found, or
            ``None`` when no offset applies.

    ``str(error)`` is the library's one-line form,
    ``"<code name>: <message> (at byte <offset>)"``.
    """

    code: int
    code_name: str
    message: str
    offset: Optional[int]

    def __init__(self, code: int, code_name: str, message: str, offset: Optional[int] = None):
        super().__init__(code, code_name, message, offset)
        try:
            self.code = ErrorCode(code)
        except ValueError:
            self.code = code
        self.code_name = code_name
        self.message = message
        self.offset = offset

    def __str__(self) -> str:
        at = "" if self.offset is None else f" (at byte {self.offset})"
        return f"{self.code_name}: {self.message}{at}"


class NeedMoreInputError(Error):
    """The input ended where more was expected (streaming)."""


class TruncatedError(Error):
    """The input ended inside a structure."""


class BadMagicError(Error):
    """Not a .csrbf file."""


class UnsupportedVersionError(Error):
    """A format major version this library does not read."""


class UnsupportedFeatureError(Error):
    """A required feature bit, mandatory chunk or kernel this library does not know."""


class CorruptError(Error):
    """A value that violates the spec (or a malformed PLY file)."""


class ChecksumMismatchError(Error):
    """A chunk's CRC-32C does not match its contents."""


class LimitExceededError(Error):
    """A count or size above a spec maximum or a caller's limit."""


class InvalidArgumentError(Error, ValueError):
    """The library rejected an argument (also a ValueError)."""


class OutOfMemoryError(Error):
    """An allocation failed."""


class IoError(Error):
    """A file could not be opened, read or written."""


class NumericalFailureError(Error):
    """A numerical method failed (e.g. the fitter's system was not solvable)."""


class InternalError(Error):
    """A bug in the library: an unexpected failure inside it."""


_BY_CODE: Dict[int, Type[Error]] = {
    ErrorCode.NEED_MORE_INPUT: NeedMoreInputError,
    ErrorCode.TRUNCATED: TruncatedError,
    ErrorCode.BAD_MAGIC: BadMagicError,
    ErrorCode.UNSUPPORTED_VERSION: UnsupportedVersionError,
    ErrorCode.UNSUPPORTED_FEATURE: UnsupportedFeatureError,
    ErrorCode.CORRUPT: CorruptError,
    ErrorCode.CHECKSUM_MISMATCH: ChecksumMismatchError,
    ErrorCode.LIMIT_EXCEEDED: LimitExceededError,
    ErrorCode.INVALID_ARGUMENT: InvalidArgumentError,
    ErrorCode.OUT_OF_MEMORY: OutOfMemoryError,
    ErrorCode.IO_ERROR: IoError,
    ErrorCode.NUMERICAL_FAILURE: NumericalFailureError,
    ErrorCode.INTERNAL: InternalError,
}


def _from_status(code: int, code_name: str, message: str, offset: Optional[int]) -> Error:
    """The exception for a failed ``csrbf::Status`` (called by the extension)."""
    return _BY_CODE.get(code, Error)(code, code_name, message, offset)
