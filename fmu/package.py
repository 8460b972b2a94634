"""Zip an FMU directory tree into a ``.fmu`` file (written atomically)."""

from __future__ import annotations

import io
import os
import zipfile
from pathlib import Path

from fmu.errors import FMUBuildError
from itvms.atomic import atomic_write_bytes

__all__ = ["zip_tree", "write_fmu"]


def zip_tree(root: str | os.PathLike) -> bytes:
    """The deflated zip of every file under ``root`` (POSIX member names, sorted).

    Parameters
    ----------
    root : path
        The directory.

    Returns
    -------
    bytes
        The zip archive.
    """
    root = Path(root)
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for p in sorted(root.rglob("*")):
            if p.is_file():
                zf.write(p, p.relative_to(root).as_posix())
    return buf.getvalue()


def write_fmu(data: bytes, path: str | os.PathLike) -> Path:
    """Write the ``.fmu`` bytes to ``path`` atomically; return ``path``.

    Parameters
    ----------
    data : bytes
        The FMU archive.
    path : path
        The ``.fmu`` file.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    atomic_write_bytes(path, data, error=FMUBuildError)
    return path
