"""Helpers shared by the FMU tests and the FMU benchmark (not part of the package).

:func:`built_fmus` builds the FMI 2.0 and 3.0 FMUs of the baseline-like table once per process
(per model); :func:`clib` compiles the same C sources with every internal symbol visible, for
``ctypes`` tests of the table reader, the evaluator and the resource-URI parser.
"""

from __future__ import annotations

import atexit
import ctypes
import shutil
import tempfile
from functools import cache
from pathlib import Path

from dynamics.run import RunSettings
from dynamics.synthetic import baseline_like_table
from fmu.build import build_fmu, start_values
from fmu.codegen import generate_sources
from fmu.compile import compile_shared
from fmu.tablefile import table_arrays
from fmu.variables import variables
from tests.support import dyn_params

__all__ = [
    "NO_WARMUP",
    "reference_table",
    "relieved_table",
    "TABLES",
    "built_fmus",
    "TableStruct",
    "clib",
    "tmpdir",
]

_TMP: list[Path] = []

#: the FMUs of these tests start at t = 0 from the static equilibrium (no warm-up inside the
#: initialisation), as the scipy runs they are compared with (``warmup_revs=0``)
NO_WARMUP = RunSettings(warmup_revs=0.0)


def tmpdir() -> Path:
    """A directory removed at process exit."""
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
def relieved_table(load_axis: bool = False):
    """A modified pair: the baseline (dry, 16 points per mesh) with a 10 um linear tip relief on both
    gears, so the table carries a displacement excitation; optionally with a load axis."""
    from itvms.config import Config
    from itvms.stiffness import build_table

    cfg = Config().with_(
        model={"lubrication": False, "roughness": False, "points_per_mesh": 16},
        modification={"kind": "linear", "amount_um": 10.0},
        table={"loads_N": (1000.0, 2500.0, 4000.0) if load_axis else ()},
    )
    return build_table(cfg)


TABLES = {
    "reference": reference_table,
    "relieved": relieved_table,
    "relieved_loads": lambda: relieved_table(True),
}


@cache
def built_fmus(model: str = "6dof", table_name: str = "reference") -> dict[int, Path]:
    """``{2: fmi2.fmu, 3: fmi3.fmu}`` of a table of :data:`TABLES` (default :func:`reference_table`)
    for ``model``, built once per process (without warm-up: :data:`NO_WARMUP`)."""
    table = TABLES[table_name]()
    out = tmpdir() / f"fmus-{model}-{table_name}"
    paths = build_fmu(table, dyn_params(table, model=model), out, "both", run=NO_WARMUP)
    return {2: paths[0], 3: paths[1]}


class TableStruct(ctypes.Structure):
    """``Table`` of ``fmu/c/stiffness_table.h``."""

    _fields_ = [
        ("n", ctypes.c_uint),
        ("nb", ctypes.c_uint),
        ("nl", ctypes.c_uint),
        ("angle", ctypes.POINTER(ctypes.c_double)),
        ("k", ctypes.POINTER(ctypes.c_double)),
        ("bp", ctypes.POINTER(ctypes.c_double)),
        ("load", ctypes.POINTER(ctypes.c_double)),
        ("coef", ctypes.POINTER(ctypes.c_double)),
        ("inv_df", ctypes.POINTER(ctypes.c_double)),
        ("inv_h", ctypes.c_double),
        ("mesh_period", ctypes.c_double),
        ("hash", ctypes.c_char * 73),
        ("owned", ctypes.c_void_p),
        ("e", ctypes.POINTER(ctypes.c_double)),
        ("ecoef", ctypes.POINTER(ctypes.c_double)),
    ]


@cache
def clib() -> ctypes.CDLL:
    """The FMI 2.0 sources of :func:`reference_table` as a shared library with all symbols visible."""
    table = reference_table()
    p = dyn_params(table)
    src = tmpdir() / "clib"
    vars_ = variables(p.model, start_values(table, p, run=NO_WARMUP))
    generate_sources(
        src,
        vars_,
        table_arrays(table),
        model=p.model,
        guid="{test}",
        angle_gear=p.angle_gear,
        z_angle_gear=p.z_a,
    )
    so = compile_shared(src, "fmi2.c", src / "libitvms_test.so", hidden=False, extra=("-DITVMS_INTERNAL=",))
    lib = ctypes.CDLL(str(so))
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
    lib.table_eval.argtypes = [ctypes.POINTER(TableStruct), ctypes.c_double, ctypes.c_double]
    lib.table_eval.restype = ctypes.c_double
    lib.table_eval_segment.argtypes = [ctypes.POINTER(TableStruct)] + [ctypes.c_double] * 4
    lib.table_eval_segment.restype = ctypes.c_double
    return lib
