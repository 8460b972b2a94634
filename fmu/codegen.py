"""The C sources of one FMU: the generic files of ``fmu/c``, the model's own equations
``fmu/c/models/<name>.c`` (one file per model of :data:`dynamics.models.MODELS`), and the generated
``vars.h`` (from the variable list) and ``table_data.c`` (the embedded table), filled from
``fmu/templates``.

The FMU compiles as one translation unit per FMI version (``fmi2.c`` / ``fmi3.c`` include the other
``.c`` files; every symbol but the FMI API is static), listed by :data:`ENTRY`.
"""

from __future__ import annotations

import math
import os
import re
import shutil
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fmu.errors import FMUBuildError
from fmu.tablefile import TableArrays
from fmu.variables import BOOLEANS, KINDS, Var

__all__ = ["C_DIR", "TEMPLATES", "ENTRY", "generate_sources", "c_name", "model_source"]

C_DIR = Path(__file__).parent / "c"
TEMPLATES = Path(__file__).parent / "templates"
#: the one source file to compile per FMI version
ENTRY = {2: "fmi2.c", 3: "fmi3.c"}
_GENERIC = (
    "fmi_common.c",
    "fmi_common.h",
    "model.c",
    "model.h",
    "stiffness_table.c",
    "stiffness_table.h",
    "table_data.h",
    "internal.h",
)


def model_source(model: str) -> Path:
    """The C file of the equations of ``model``: ``fmu/c/models/<model>.c``.

    Parameters
    ----------
    model : str
        A key of :data:`dynamics.models.MODELS`.

    Returns
    -------
    model_source : pathlib.Path
        The C file.

    Raises
    ------
    FMUBuildError
        The model has no C file (a model of :data:`dynamics.models.MODELS` must have one).
    """
    path = C_DIR / "models" / f"{model}.c"
    if not path.is_file():
        raise FMUBuildError(
            f"model {model!r} has no C source {path} (docs/model/fmu.md, one C file per model)"
        )
    return path


def _fill(template: str, **values: object) -> str:
    text = (TEMPLATES / template).read_text(encoding="utf-8")
    for key, value in values.items():
        text = text.replace(f"@{key}@", str(value))
    left = re.findall(r"@[A-Z_0-9]+@", text)
    if left:
        raise FMUBuildError(f"template {template}: unfilled placeholders {left}")
    return text


def _c_double(x: float) -> str:
    if math.isinf(x):
        return "INFINITY" if x > 0 else "-INFINITY"
    return repr(float(x))


def _c_array(values: np.ndarray) -> str:
    vals = [repr(float(v)) for v in np.asarray(values, dtype=float).ravel()] or ["0.0"]
    return "\n".join("    " + ", ".join(vals[i : i + 4]) + "," for i in range(0, len(vals), 4))


def c_name(name: str) -> str:
    """C identifier of a variable name (``der(x)`` -> ``der_x``, ``dynamics.backlash_m`` ->
    ``dynamics_backlash_m``).

    Parameters
    ----------
    name : str
        FMU variable name.

    Returns
    -------
    c_name : str
        The C identifier.
    """
    return name.replace("(", "_").replace(")", "").replace(".", "_")


def _vars_header(
    vars_: Sequence[Var], model: str, equations: str, guid: str, angle_gear: str, z_angle_gear: int
) -> str:
    """The text of ``vars.h``: value references, the variable table, the model's C file."""
    kinds = {k: f"KIND_{k.upper()}" for k in KINDS}
    rows = [
        f'    {{"{v.name}", {kinds[v.kind]}, "{v.unit}", {_c_double(v.start)}, {_c_double(v.lo)}, '
        f"{_c_double(v.hi)}, {_c_double(v.nominal)}}},"
        for v in vars_
    ]
    defines = [f"#define VR_{c_name(v.name)} {i}" for i, v in enumerate(vars_) if v.kind != "derivative"]
    defines += [f"#define VR_{name} (NVARS + {i})" for i, (name, _, _) in enumerate(BOOLEANS)]
    states = [i for i, v in enumerate(vars_) if v.kind == "state"]
    ders = [i for i, v in enumerate(vars_) if v.kind == "derivative"]
    return _fill(
        "vars.h.in",
        GUID=guid,
        MODEL_NAME=model,
        MODEL_EQUATIONS=equations,
        ANGLE_GEAR=2 if angle_gear == "wheel" else 1,
        Z_ANGLE_GEAR=int(z_angle_gear),
        NVARS=len(vars_),
        NX=len(states),
        VR_X0=states[0],
        VR_DX0=ders[0],
        NBOOLS=len(BOOLEANS),
        DEFINES="\n".join(defines),
        TABLE="\n".join(rows),
        BOOL_START=", ".join("1" if b[1] else "0" for b in BOOLEANS),
    )


def generate_sources(
    dest: str | os.PathLike,
    vars_: Sequence[Var],
    arrays: TableArrays,
    *,
    model: str,
    guid: str,
    angle_gear: str,
    z_angle_gear: int,
) -> list[str]:
    """Write the complete C sources of one FMU into ``dest``; return the file names written.

    Parameters
    ----------
    dest : path-like
        Directory (created if missing).
    vars_ : sequence of Var
        The variable list (:func:`fmu.variables.variables`), in value-reference order.
    arrays : TableArrays
        The embedded table.
    model : str
        A key of :data:`dynamics.models.MODELS` (selects ``fmu/c/models/<model>.c``).
    guid : str
        GUID / instantiation token.
    angle_gear : {"pinion", "wheel"}
        Gear whose angle is the table's angle axis.
    z_angle_gear : int
        Its number of teeth.

    Returns
    -------
    generate_sources : list of str
        The names in ``dest`` (``models`` for the model's folder).
    """
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    for name in (*ENTRY.values(), *_GENERIC):
        shutil.copyfile(C_DIR / name, dest / name)
    equations = f"models/{model}.c"
    (dest / "models").mkdir(exist_ok=True)
    shutil.copyfile(model_source(model), dest / equations)
    for header in sorted((C_DIR / "models").glob("*.h")):  # code shared by model files (bearings.h)
        shutil.copyfile(header, dest / "models" / header.name)
    (dest / "vars.h").write_text(
        _vars_header(vars_, model, equations, guid, angle_gear, z_angle_gear), "utf-8"
    )
    (dest / "table_data.c").write_text(
        _fill(
            "table_data.c.in",
            HASH=arrays.content_hash,
            N=arrays.angle_rad.size,
            NB=arrays.breakpoints_rad.size,
            NL=arrays.load_N.size,
            MESH_PERIOD=repr(arrays.mesh_period_rad),
            ANGLE=_c_array(arrays.angle_rad),
            K=_c_array(arrays.k),
            BP=_c_array(arrays.breakpoints_rad),
            LOAD=_c_array(arrays.load_N),
            HAS_E=int(arrays.excitation_m.size > 0),
            E=_c_array(arrays.excitation_m),
        ),
        encoding="utf-8",
    )
    return sorted(p.name for p in dest.iterdir())
