"""Helpers shared by the FMU tests and the benchmark (not used at run time).

:func:`built_fmus` builds the FMI 2.0 and 3.0 FMUs of the baseline-like table once per process (the
test session); :func:`clib` compiles the same C sources with every symbol visible, for
``ctypes`` tests of the table reader, the evaluator and the resource-URI parser.
"""

from __future__ import annotations

import atexit
import ctypes
import shutil
import tempfile
from functools import cache
from pathlib import Path

from dynamics.synthetic import baseline_like_table
from fmu.build import build_fmu, compile_shared, default_start_values, generate_sources

__all__ = ["reference_table", "built_fmus", "TableStruct"]

_TMP: list[Path] = []


def _tmpdir() -> Path:
    if not _TMP:
        d = Path(tempfile.mkdtemp(prefix="itvms-fmu-test-"))
        _TMP.append(d)
        atexit.register(shutil.rmtree, d, True)
    return _TMP[0]


@cache
def reference_table():
    """The baseline-like cracked-pair table of :mod:`dynamics.synthetic` (15 % dip, 32 breakpoints)."""
    return baseline_like_table()


@cache
def built_fmus() -> dict[int, Path]:
    """``{2: fmi2.fmu, 3: fmi3.fmu}`` of :func:`reference_table`, built once per process."""

    out = _tmpdir() / "fmus"
    paths = build_fmu(reference_table(), None, out, "both")
    return {2: paths[0], 3: paths[1]}


class TableStruct(ctypes.Structure):
    """``Table`` of ``fmu/c/stiffness_table.h``."""

    _fields_ = [
        ("n", ctypes.c_uint),
        ("nb", ctypes.c_uint),
        ("angle", ctypes.POINTER(ctypes.c_double)),
        ("k", ctypes.POINTER(ctypes.c_double)),
        ("bp", ctypes.POINTER(ctypes.c_double)),
        ("coef", ctypes.POINTER(ctypes.c_double)),
        ("inv_h", ctypes.c_double),
        ("mesh_period", ctypes.c_double),
        ("hash", ctypes.c_char * 73),
        ("owned", ctypes.c_void_p),
    ]


@cache
def clib() -> ctypes.CDLL:
    """The FMI 2.0 sources of :func:`reference_table` as a shared library with all symbols visible."""

    src = _tmpdir() / "clib"
    table = reference_table()
    sources = generate_sources(src, table, default_start_values(table), 2)
    lib = ctypes.CDLL(str(compile_shared(src, sources, src / "libitvms_test.so", hidden=False)))
    lib.uri_to_path.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t]
    lib.uri_to_path.restype = ctypes.c_int
    lib.table_load_file.argtypes = [
        ctypes.POINTER(TableStruct),
        ctypes.c_char_p,
        ctypes.c_char_p,
        ctypes.c_size_t,
    ]
    lib.table_load_file.restype = ctypes.c_int
    lib.table_free.argtypes = [ctypes.POINTER(TableStruct)]
    lib.table_eval.argtypes = [ctypes.POINTER(TableStruct), ctypes.c_double]
    lib.table_eval.restype = ctypes.c_double
    lib.table_eval_segment.argtypes = [ctypes.POINTER(TableStruct)] + [ctypes.c_double] * 3
    lib.table_eval_segment.restype = ctypes.c_double
    return lib
