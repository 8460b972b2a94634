"""Atomic file writing: a temporary file in the target directory, fsync, then ``os.replace``.

A reader never sees a half-written file, and a failed write leaves the previous file (if any) intact.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from itvms.errors import ItvmsError

__all__ = ["atomic_write", "atomic_write_bytes", "atomic_write_text", "atomic_savetxt"]


def _file_mode(path: Path) -> int:
    """Permission bits for a new file: those of the file replaced, else 0o666 minus the umask."""
    try:
        return path.stat().st_mode & 0o777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def atomic_write(path, write: Callable, *, binary: bool, error: type[Exception] = ItvmsError) -> None:
    """Call ``write(fh)`` on a temporary file beside ``path`` and move it into place.

    ``error`` is raised (naming the directory) when the target directory does not exist.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise error(f"cannot write {path}: directory {directory} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        kwargs = {} if binary else {"encoding": "utf-8", "newline": "\n"}
        with os.fdopen(fd, "wb" if binary else "w", **kwargs) as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, _file_mode(path))  # mkstemp creates 0600; use what open() would give
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_bytes(path, data: bytes, *, error: type[Exception] = ItvmsError) -> None:
    """Write ``data`` to ``path`` atomically."""
    atomic_write(path, lambda fh: fh.write(data), binary=True, error=error)


def atomic_write_text(path, text: str, *, error: type[Exception] = ItvmsError) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    atomic_write(path, lambda fh: fh.write(text), binary=False, error=error)


def atomic_savetxt(path, columns, header: str, *, error: type[Exception] = ItvmsError) -> None:
    """Write equal-length 1-D arrays as comma-separated columns (full precision) with a ``#`` header."""
    data = np.column_stack(columns)
    atomic_write(
        path,
        lambda fh: np.savetxt(fh, data, delimiter=",", header=header, fmt="%.17g"),
        binary=False,
        error=error,
    )
