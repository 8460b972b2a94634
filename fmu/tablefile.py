"""The FMU's resource table file ``resources/stiffness_table.bin`` (format ``ITVMSKT1``).

Little-endian: magic ``ITVMSKT1`` (8 bytes), uint32 version (1; 2 = with an excitation), uint32 N
(angles), uint32 B (breakpoints), uint32 L (load-axis points, 0 = no load axis), float64 mesh period
(rad), 72-byte NUL-padded content hash, then float64 arrays: N angles, ``max(L, 1) x N`` stiffnesses
(load rows, N/m), B breakpoints (rad), L loads (N), in version 2 ``max(L, 1) x N`` excitations (m,
the displacement excitation of a modified pair); last a uint64 FNV-1a checksum of all preceding bytes. The C
reader (``fmu/c/stiffness_table.c``) applies the same checks as :class:`itvms.table.StiffnessTable`.
"""

from __future__ import annotations

import math
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fmu.errors import FMUBuildError
from itvms.atomic import atomic_write_bytes
from itvms.docstrings import fill
from itvms.errors import TableError
from itvms.table import StiffnessTable

__all__ = ["TableArrays", "table_arrays", "encode_table", "write_table_file", "fnv1a64", "MAGIC", "HASH_LEN"]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "table": """\
table : itvms.table.StiffnessTable
    Mesh stiffness, N/m over rad.""",
}

MAGIC = b"ITVMSKT1"
HASH_LEN = 72
HEADER_SIZE = 32 + HASH_LEN


@dataclass(frozen=True)
class TableArrays:
    """What the FMU embeds: angles (N,), k (L', N) with L' = max(L, 1), breakpoints (B,), loads (L,),
    the excitation e (L', N) of a modified pair or an empty array."""

    angle_rad: np.ndarray
    k: np.ndarray
    breakpoints_rad: np.ndarray
    load_N: np.ndarray
    mesh_period_rad: float
    content_hash: str
    excitation_m: np.ndarray = field(default_factory=lambda: np.zeros(0))


@fill(_DOC)
def table_arrays(table: StiffnessTable) -> TableArrays:
    """The arrays of ``table`` that the FMU embeds (regularised ``k``; the load axis if L > 1).

    Parameters
    ----------
    %(table)s

    Returns
    -------
    table_arrays : TableArrays
        Angle (rad), k (N/m), breakpoints (rad), load axis (N).

    Raises
    ------
    TableError
        ``table`` is not a :class:`~itvms.table.StiffnessTable`.
    """
    if not isinstance(table, StiffnessTable):
        raise TableError(f"the FMU needs an itvms.table.StiffnessTable; got {type(table).__name__}")
    k = np.atleast_2d(np.asarray(table.k, dtype=float))
    loads = np.asarray(table.load_N if table.n_loads > 1 else [], dtype=float).reshape(-1)
    e = np.zeros(0)
    if table.excitation_m is not None:
        e = np.atleast_2d(np.asarray(table.excitation_m, dtype=float))
    if loads.size == 0:
        k = k[:1]
        e = e[:1] if e.size else e
    meta = table.metadata
    mp = meta.mesh_period_rad
    if mp is None:
        z = meta.z_a
        mp = 2.0 * math.pi / z if z else 2.0 * math.pi
    return TableArrays(
        np.asarray(table.angle_rad, dtype=float),
        k,
        np.asarray(table.breakpoints_rad, dtype=float).reshape(-1),
        loads,
        float(mp),
        str(table.content_hash),
        e,
    )


def fnv1a64(data: bytes) -> int:
    """64-bit FNV-1a hash of ``data`` (the table file checksum).

    Parameters
    ----------
    data : bytes
        The bytes.

    Returns
    -------
    fnv1a64 : int
        The hash.
    """
    h = 14695981039346656037
    for b in data:  # a plain loop is fast enough for table sizes (a few 10 kB)
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


@fill(_DOC)
def encode_table(table: StiffnessTable) -> bytes:
    """The bytes of the table file of ``table``.

    Parameters
    ----------
    %(table)s

    Returns
    -------
    encode_table : bytes
        The table file.
    """
    a = table_arrays(table)
    n, nb, nl = a.angle_rad.size, a.breakpoints_rad.size, a.load_N.size
    hash_bytes = a.content_hash.encode("ascii")[:HASH_LEN].ljust(HASH_LEN, b"\0")
    body = (
        MAGIC
        + struct.pack("<IIII", 2 if a.excitation_m.size else 1, n, nb, nl)
        + struct.pack("<d", a.mesh_period_rad)
        + hash_bytes
        + b"".join(
            np.ascontiguousarray(x, "<f8").tobytes()
            for x in (a.angle_rad, a.k, a.breakpoints_rad, a.load_N, a.excitation_m)
        )
    )
    return body + struct.pack("<Q", fnv1a64(body))


@fill(_DOC)
def write_table_file(table: StiffnessTable, path: str | os.PathLike) -> Path:
    """Write the table file of ``table`` to ``path`` atomically; return ``path``.

    Parameters
    ----------
    %(table)s
    path : path
        The table file.

    Returns
    -------
    write_table_file : pathlib.Path
        ``path``.
    """
    path = Path(path)
    atomic_write_bytes(path, encode_table(table), error=FMUBuildError)
    return path
