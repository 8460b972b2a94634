"""Exceptions raised by itvms. Each message names the parameter, the expected range and the value."""

from __future__ import annotations

import errno
import os
import shutil
from pathlib import Path

__all__ = [
    "ItvmsError",
    "ConfigError",
    "GeometryError",
    "CrackError",
    "ConvergenceError",
    "TableError",
    "PlausibilityError",
    "WorkLimitError",
    "StorageError",
    "STORAGE_ERRNOS",
    "storage_error",
]


class ItvmsError(Exception):
    """Base class of every error this package raises on purpose."""


class ConfigError(ItvmsError, ValueError):
    """A configuration key is unknown, of the wrong type or out of range."""


class GeometryError(ItvmsError, ValueError):
    """The gear geometry cannot be built (pointed teeth, interference, no contact ...)."""


class CrackError(ItvmsError, ValueError):
    """The crack definition is outside what the section model supports."""


class ConvergenceError(ItvmsError, RuntimeError):
    """An iterative solver did not reach its tolerance."""


class TableError(ItvmsError, ValueError):
    """A stiffness table file is corrupt, incompatible or misused."""


class PlausibilityError(ItvmsError, ValueError):
    """Accepted inputs give a physically implausible result (the model is extrapolated too far)."""


class WorkLimitError(ItvmsError, ValueError):
    """The requested problem exceeds the memory or work bound checked before it starts."""


class StorageError(ItvmsError, OSError):
    """A file could not be written: the device is full, over quota, read-only or not writable."""


#: the ``errno`` values of the storage faults that :func:`storage_error` names in one line
STORAGE_ERRNOS = {
    errno.ENOSPC: "no space left on the device",
    errno.EDQUOT: "disk quota exceeded",
    errno.EROFS: "read-only file system",
    errno.EACCES: "permission denied",
    errno.EPERM: "operation not permitted",
}


def storage_error(exc: OSError, path: os.PathLike | str | None = None) -> StorageError | None:
    """The one-line :class:`StorageError` for a storage fault ``exc`` (None for other OS errors).

    The message names the file (``path``, else the exception's file name), the fault, and for a full
    device the free space left there, e.g. ``cannot write out/t.npz: no space left on the device
    (0.0 MiB free in out; free some space or write elsewhere)``.

    Parameters
    ----------
    exc : OSError
        The fault.
    path : path, optional
        The file being written.

    Returns
    -------
    StorageError or None
        The error, None for an OS error that is not a storage fault.
    """
    what = STORAGE_ERRNOS.get(exc.errno) if exc.errno is not None else None
    if what is None:
        return None
    target = Path(path if path is not None else (exc.filename or "?"))
    hint = "check the permissions or write elsewhere"
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        directory = target.parent if str(target.parent) else Path(".")
        try:
            free = f"{shutil.disk_usage(directory).free / 2**20:.1f} MiB free in {directory}; "
        except OSError:
            free = ""
        hint = f"{free}free some space or write elsewhere"
    elif exc.errno == errno.EROFS:
        hint = "write to another directory"
    return StorageError(f"cannot write {target}: {what} ({hint})")
