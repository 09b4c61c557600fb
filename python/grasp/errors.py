"""Exceptions raised by grasp: one class per status code of the C ABI (include/grasp/grasp.h).

Every error of the library is a :class:`GraspError`; its ``status`` is the C ABI's
``GRASP_E_*`` code (negative int) and ``status_name`` its symbol. Where a built-in exception
means the same thing the class derives from it too, so ``except ValueError`` or
``except OSError`` also work::

    try:
        ctx.orient(frame, p_g)
    except grasp.NoObjectError as e:
        print("nothing near p_g:", e)

Errors a Python callback raises inside a long call (a progress callback, Ctrl-C) are re-raised
unchanged, not wrapped.
"""

from __future__ import annotations

__all__ = [
    "GraspError", "InvalidArgumentError", "NotTrainedError", "NoObjectError", "UnreachableError",
    "GraspIOError", "CorruptFileError", "VersionError", "PluginError", "CancelledError",
    "OutOfMemoryError", "InternalError", "UnknownObjectError", "error_for_status",
]


class GraspError(Exception):
    """Base class of every error the library reports."""

    #: the GRASP_E_* status code (negative int)
    status: int = -11
    #: its symbolic name, e.g. "GRASP_E_IO"
    status_name: str = "GRASP_E_INTERNAL"


class InvalidArgumentError(GraspError, ValueError):
    """An argument is out of range or inconsistent (GRASP_E_INVALID_ARGUMENT)."""
    status, status_name = -1, "GRASP_E_INVALID_ARGUMENT"


class NotTrainedError(GraspError):
    """The context has no trained model: train() or load() first (GRASP_E_NOT_TRAINED)."""
    status, status_name = -2, "GRASP_E_NOT_TRAINED"


class NoObjectError(GraspError):
    """Preprocessing found no table, nothing near p_g, or too few points (GRASP_E_NO_OBJECT)."""
    status, status_name = -3, "GRASP_E_NO_OBJECT"


class UnreachableError(GraspError):
    """The arm cannot reach the pose within its joint limits (GRASP_E_UNREACHABLE)."""
    status, status_name = -4, "GRASP_E_UNREACHABLE"


class GraspIOError(GraspError, OSError):
    """A file could not be opened, read, written or renamed (GRASP_E_IO)."""
    status, status_name = -5, "GRASP_E_IO"


class CorruptFileError(GraspError):
    """A file is truncated, fails its checksum or holds an impossible value (GRASP_E_CORRUPT)."""
    status, status_name = -6, "GRASP_E_CORRUPT"


class VersionError(GraspError):
    """A newer file format, struct or plugin than this library (GRASP_E_VERSION)."""
    status, status_name = -7, "GRASP_E_VERSION"


class PluginError(GraspError):
    """A driver plugin could not be loaded or reported a failure (GRASP_E_PLUGIN)."""
    status, status_name = -8, "GRASP_E_PLUGIN"


class CancelledError(GraspError):
    """A long call was cancelled by its progress callback (GRASP_E_CANCELLED). Raise it from a
    Python progress callback to stop a call; it is re-raised unchanged."""
    status, status_name = -9, "GRASP_E_CANCELLED"


class OutOfMemoryError(GraspError, MemoryError):
    """Memory could not be allocated (GRASP_E_NO_MEMORY)."""
    status, status_name = -10, "GRASP_E_NO_MEMORY"


class InternalError(GraspError):
    """A defect inside the library (GRASP_E_INTERNAL). Please report it."""
    status, status_name = -11, "GRASP_E_INTERNAL"


class UnknownObjectError(GraspError):
    """orient with min_class_probability: the object is unlike every trained class, its class
    probability below the threshold (GRASP_E_UNKNOWN_OBJECT). Do not grasp it as any class;
    the message names the class and its probability."""
    status, status_name = -12, "GRASP_E_UNKNOWN_OBJECT"


_BY_STATUS = {cls.status: cls for cls in (
    InvalidArgumentError, NotTrainedError, NoObjectError, UnreachableError, GraspIOError,
    CorruptFileError, VersionError, PluginError, CancelledError, OutOfMemoryError, InternalError,
    UnknownObjectError)}


def error_for_status(status: int, message: str) -> GraspError:
    """The exception instance for a C ABI status code (InternalError for unknown codes)."""
    return _BY_STATUS.get(int(status), InternalError)(message)
