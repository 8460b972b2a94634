"""Atomic file writing: a temporary file in the target directory, fsync, then ``os.replace``.

A reader never sees a half-written file, and a failed write leaves the previous file (if any) intact.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np

from itvms.docstrings import fill
from itvms.errors import ItvmsError, storage_error

__all__ = [
    "atomic_write",
    "atomic_write_bytes",
    "atomic_write_text",
    "atomic_savetxt",
    "unique_temp_path",
    "commit_temp",
    "atomic_path",
    "atomic_savefig",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "path_error": """\
path : path
    The target file.
error : type of Exception
    Raised (naming the directory) when the target directory does not exist.""",
    "error": """\
error : type of Exception
    Raised (naming the directory) when the target directory does not exist.""",
    "path": """\
path : path
    Target file.""",
}


def _file_mode(path: Path) -> int:
    """Permission bits for a new file: those of the file replaced, else 0o666 minus the umask."""
    try:
        return path.stat().st_mode & 0o777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def _target(path, error: type[Exception]) -> tuple[Path, Path]:
    """``path`` and its directory, which must exist (else ``error`` naming it)."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise error(f"cannot write {path}: directory {directory} does not exist")
    return path, directory


def _mkstemp(path: Path, **kwargs) -> tuple[int, str]:
    """``tempfile.mkstemp`` beside ``path``; a storage fault is one line naming ``path``."""
    try:
        return tempfile.mkstemp(**kwargs)
    except OSError as exc:
        if (err := storage_error(exc, path)) is not None:
            raise err from None
        raise


@fill(_DOC)
def atomic_write(path, write: Callable, *, binary: bool, error: type[Exception] = ItvmsError) -> None:
    """Call ``write(fh)`` on a temporary file beside ``path`` and move it into place.

    ``error`` is raised (naming the directory) when the target directory does not exist.

    Parameters
    ----------
    %(path)s
    write : callable
        ``write(fh)`` writes the content to the open file.
    binary : bool
        Open the temporary file in binary mode.
    %(error)s
    """
    path, directory = _target(path, error)
    fd, tmp = _mkstemp(path, prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        fh: IO[Any] = os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8", newline="\n")
        with fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, _file_mode(path))  # mkstemp creates 0600; use what open() would give
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError) and (err := storage_error(exc, path)) is not None:
            raise err from None
        raise


@fill(_DOC)
def atomic_write_bytes(path, data: bytes, *, error: type[Exception] = ItvmsError) -> None:
    """Write ``data`` to ``path`` atomically.

    Parameters
    ----------
    %(path)s
    data : bytes
        Content.
    %(error)s
    """
    atomic_write(path, lambda fh: fh.write(data), binary=True, error=error)


@fill(_DOC)
def atomic_write_text(path, text: str, *, error: type[Exception] = ItvmsError) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically.

    Parameters
    ----------
    %(path)s
    text : str
        Content (UTF-8).
    %(error)s
    """
    atomic_write(path, lambda fh: fh.write(text), binary=False, error=error)


@fill(_DOC)
def atomic_savetxt(path, columns, header: str, *, error: type[Exception] = ItvmsError) -> None:
    """Write equal-length 1-D arrays as comma-separated columns (full precision) with a ``#`` header.

    Parameters
    ----------
    path : path
        Target CSV file.
    columns : sequence of array_like
        Equal-length 1-D columns (units as named in the header).
    header : str
        Comma-separated column names.
    %(error)s
    """
    data = np.column_stack(columns)
    atomic_write(
        path,
        lambda fh: np.savetxt(fh, data, delimiter=",", header=header, fmt="%.17g"),
        binary=False,
        error=error,
    )


@fill(_DOC)
def unique_temp_path(path, *, error: type[Exception] = ItvmsError) -> Path:
    """Create an empty file with a unique name beside ``path`` and return its path.

    The name is ``.<name>.<pid>.<random>.partial``: hidden, same directory (so that ``os.replace`` is
    atomic), never shared by two writers, and recognisably unfinished if its writer dies.
    ``error`` is raised (naming the directory) when the target directory does not exist.

    Parameters
    ----------
    %(path_error)s

    Returns
    -------
    unique_temp_path : pathlib.Path
        The created temporary file.
    """
    path, directory = _target(path, error)
    fd, tmp = _mkstemp(path, prefix=f".{path.name}.{os.getpid()}.", suffix=".partial", dir=directory)
    os.close(fd)
    return Path(tmp)


def commit_temp(tmp, path) -> None:
    """Make the finished file ``tmp`` durable (fsync) and move it to ``path`` atomically (last one wins).

    Parameters
    ----------
    tmp : path
        The finished temporary file.
    path : path
        The target file.
    """
    tmp, path = Path(tmp), Path(path)
    with open(tmp, "rb+") as fh:
        os.fsync(fh.fileno())
    os.chmod(tmp, _file_mode(path))  # mkstemp creates 0600; use what open() would give
    os.replace(tmp, path)


@fill(_DOC)
@contextlib.contextmanager
def atomic_path(path, *, error: type[Exception] = ItvmsError) -> Iterator[Path]:
    """Yield a unique temporary path beside ``path`` to write to; on success move it into place.

    When the body raises (or is interrupted) the temporary file is removed and ``path`` is untouched.

    Parameters
    ----------
    %(path_error)s

    Yields
    ------
    pathlib.Path
        The temporary path to write to.
    """
    tmp = unique_temp_path(path, error=error)
    try:
        yield tmp
        commit_temp(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and (err := storage_error(exc, path)) is not None:
            raise err from None
        raise


@fill(_DOC)
def atomic_savefig(fig, path, *, error: type[Exception] = ItvmsError, **savefig_kwargs) -> Path:
    """``fig.savefig`` to a unique temporary file beside ``path``, then move it into place.

    The image format follows the suffix of ``path`` (``.png`` when it has none), since the temporary
    name ends in ``.partial``. Returns ``path``; the figure is left open.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : path
        Target image file.
    %(error)s
    **savefig_kwargs
        Passed to ``fig.savefig`` (e.g. ``dpi``).

    Returns
    -------
    atomic_savefig : pathlib.Path
        ``path``.
    """
    path = Path(path)
    fmt = savefig_kwargs.pop("format", None) or (path.suffix[1:].lower() or "png")
    with atomic_path(path, error=error) as tmp:
        fig.savefig(tmp, format=fmt, **savefig_kwargs)
    return path
