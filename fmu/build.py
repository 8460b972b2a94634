"""Build the vibration model as an FMU (FMI 2.0 and/or 3.0, Model Exchange + Co-Simulation).

:func:`build_fmu` generates the model-specific C files (``vars.h`` from :mod:`fmu.variables`, the
embedded table ``table_data.c``), compiles them with the generic sources in ``fmu/c`` against the FMI
headers shipped with fmpy (``fmpy/c-code``), zips the FMU (``binaries/``, ``sources/`` with
``buildDescription.xml``, ``resources/stiffness_table.bin``, ``modelDescription.xml``) and validates
it with :func:`fmpy.validation.validate_fmu`. The file formats are documented in ``docs/model/fmu.md``.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import struct
import subprocess
import tempfile
import uuid
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape

import numpy as np

from dynamics.params import DynamicsParameters, parameters_from_table
from dynamics.synthetic import baseline_settings
from fmu.variables import BOOLEANS, KINDS, PARAMETER_NAMES, STATE_NAMES, UNITS, Var, variables
from itvms._version import __version__
from itvms.atomic import atomic_write_bytes
from itvms.errors import ConfigError, ItvmsError, TableError
from itvms.table import TWO_PI

__all__ = [
    "MODEL_IDENTIFIER",
    "FMUBuildError",
    "build_fmu",
    "default_start_values",
    "write_table_file",
    "table_arrays",
    "generate_sources",
    "compile_shared",
    "fmi_include_dir",
]

MODEL_IDENTIFIER = "itvms_gear"
MODEL_NAME = "itvms gear-pair vibration model (6-DOF)"
MODEL_DESCRIPTION = "6-DOF spur gear pair with a time-varying mesh stiffness table (docs/model/dynamics.md)"
TABLE_MAGIC = b"ITVMSKT1"
TABLE_HASH_LEN = 72
C_DIR = Path(__file__).parent / "c"
TEMPLATES = Path(__file__).parent / "templates"
COMMON_SOURCES = ("fmi_common.c", "model.c", "stiffness_table.c", "table_data.c")
HEADERS = ("fmi_common.h", "model.h", "stiffness_table.h", "table_data.h", "vars.h")


class FMUBuildError(ItvmsError, RuntimeError):
    """The FMU could not be compiled, packed or validated (message names the step and the cause)."""


# ---------------------------------------------------------------------------------------------
# table


def table_arrays(table: Any) -> dict[str, Any]:
    """The arrays the FMU embeds, from a :class:`itvms.table.StiffnessTable` or a mapping.

    Parameters
    ----------
    table : StiffnessTable or mapping
        A table, or a mapping with ``angle_rad`` (rad), ``k`` (N/m), ``breakpoints_rad`` (rad) and
        ``metadata`` (dict).

    Returns
    -------
    dict
        ``angle_rad``, ``k``, ``breakpoints_rad`` (float64 arrays), ``metadata`` (dict),
        ``content_hash`` (str).

    Raises
    ------
    TableError
        Missing keys, a load axis of more than one point (not supported by the FMU yet), bad shapes.
    """
    if isinstance(table, Mapping):
        get = table.__getitem__
        loads = table.get("load_N")
    else:
        get = lambda key: getattr(table, key)  # noqa: E731
        loads = getattr(table, "load_N", None)
    try:
        angle = np.asarray(get("angle_rad"), dtype=float)
        k = np.asarray(get("k"), dtype=float)
        bps = np.asarray(get("breakpoints_rad"), dtype=float).reshape(-1)
        meta = dict(get("metadata") or {})
    except (KeyError, AttributeError) as exc:
        raise TableError(f"stiffness table for the FMU: missing {exc}") from None
    if loads is not None and np.size(loads) > 1:
        raise TableError(
            f"the FMU supports tables without a load axis (or a single load); this table has "
            f"{np.size(loads)} loads: build it with table.loads_N = [] or one load"
        )
    if k.ndim == 2 and k.shape[0] == 1:
        k = k[0]
    if angle.ndim != 1 or k.shape != angle.shape or angle.size < 4:
        raise TableError(
            f"table arrays: angle_rad {angle.shape} and k {k.shape} must be equal 1-D shapes (N >= 4)"
        )
    if not (np.all(np.isfinite(k)) and np.all(k > 0)):
        raise TableError("table k must be finite and > 0 N/m")
    h = (
        meta.get("content_hash")
        or "sha256:" + hashlib.sha256(angle.tobytes() + k.tobytes() + bps.tobytes()).hexdigest()
    )
    return {"angle_rad": angle, "k": k, "breakpoints_rad": bps, "metadata": meta, "content_hash": str(h)}


def write_table_file(table: Any, path: str | os.PathLike) -> Path:
    """Write the FMU's resource table file (format ``ITVMSKT1``, see ``docs/model/fmu.md``).

    Little-endian: magic ``ITVMSKT1`` (8 bytes), uint32 version = 1, uint32 N, uint32 B, uint32 0,
    float64 mesh period (rad), 72-byte NUL-padded content hash, N angles, N stiffnesses, B breakpoints
    (float64), uint64 FNV-1a checksum of all preceding bytes. Written atomically.

    Parameters
    ----------
    table : StiffnessTable or mapping
        See :func:`table_arrays`.
    path : path-like
        Destination file.

    Returns
    -------
    Path
        ``path``.
    """
    arr = table_arrays(table)
    n, nb = arr["angle_rad"].size, arr["breakpoints_rad"].size
    mesh_period = _mesh_period(arr["metadata"])
    hash_bytes = arr["content_hash"].encode("ascii")[:TABLE_HASH_LEN].ljust(TABLE_HASH_LEN, b"\0")
    body = (
        TABLE_MAGIC
        + struct.pack("<IIII", 1, n, nb, 0)
        + struct.pack("<d", mesh_period)
        + hash_bytes
        + np.ascontiguousarray(arr["angle_rad"], "<f8").tobytes()
        + np.ascontiguousarray(arr["k"], "<f8").tobytes()
        + np.ascontiguousarray(arr["breakpoints_rad"], "<f8").tobytes()
    )
    data = body + struct.pack("<Q", fnv1a64(body))
    path = Path(path)
    _atomic_write_bytes(path, data)
    return path


def fnv1a64(data: bytes) -> int:
    """64-bit FNV-1a hash of ``data`` (the table file checksum)."""
    a = np.frombuffer(data, dtype=np.uint8)
    h = 14695981039346656037
    # plain loop is fast enough for table sizes (a few 10 kB)
    for b in a.tolist():
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def _mesh_period(meta: Mapping[str, Any]) -> float:
    mp = meta.get("mesh_period_rad")
    if mp is None:
        g = meta.get("geometry", {})
        z = g.get("z1" if meta.get("angle_gear", "pinion") == "pinion" else "z2")
        mp = TWO_PI / z if z else TWO_PI
    return float(mp)


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    atomic_write_bytes(path, data, error=FMUBuildError)


# ---------------------------------------------------------------------------------------------
# start values


def default_start_values(
    table: Any, params: DynamicsParameters | Mapping[str, float] | None = None, dynamics: Any = None
) -> dict[str, float]:
    """Start values (SI) of every parameter, input and state: the baseline of ``docs/model/dynamics.md``.

    ``params`` is either the :class:`~dynamics.params.DynamicsParameters` to embed (what the face
    passes: the same model as ``itvms simulate``), or a mapping overriding values by FMU variable
    name on top of :func:`dynamics.params.parameters_from_table` of the table with the SI settings
    ``dynamics`` (default :func:`dynamics.synthetic.baseline_settings`). The state start values are
    the static equilibrium at ``theta_a = 0`` (section 5).

    Raises
    ------
    ConfigError
        Unknown parameter name, or a value outside its range.
    TableError
        Geometry or operating point missing from the metadata.
    """
    arr = table_arrays(table)
    if isinstance(params, DynamicsParameters):
        p, params = params, None
    else:
        p = parameters_from_table(_TableView(arr), baseline_settings() if dynamics is None else dynamics)
    start: dict[str, float] = {
        "mass_pinion": p.m1,
        "mass_wheel": p.m2,
        "inertia_pinion": p.I1,
        "inertia_wheel": p.I2,
        "base_radius_pinion": p.rb1,
        "base_radius_wheel": p.rb2,
        "speed_pinion": p.omega1,
        "bearing_stiffness": p.bearing_stiffness,
        "bearing_damping": p.bearing_damping,
        "mesh_damping_ratio": p.mesh_damping_ratio,
        "backlash": p.backlash,
        "ste_amplitude": p.ste_amplitude,
        "stiffness_scale": 1.0,
        # 2 us: ~60 RK4 steps per period of the highest mode (8.4 kHz); DTE error ~1e-3 of p-p
        "internal_step": 2e-6,
        "torque_drive": p.torque,
        "torque_load": p.load_torque,
    }
    if params:
        known = {*PARAMETER_NAMES, "torque_drive", "torque_load"}
        for key, value in params.items():
            if key not in known:
                raise ConfigError(f"unknown FMU parameter {key!r}; known: {', '.join(sorted(known))}")
            try:
                start[key] = float(value)
            except (TypeError, ValueError):
                raise ConfigError(f"FMU parameter {key} must be a number; got {value!r}") from None
    for v in variables({**start, **dict.fromkeys(STATE_NAMES, 0.0)}):
        if v.kind in ("parameter", "input") and not (v.lo <= v.start <= v.hi):
            raise ConfigError(
                f"FMU parameter {v.name} must be in [{v.lo:g}, {v.hi:g}] {v.unit}; got {v.start!r}"
            )
    start.update(_equilibrium(arr, start))
    return start


class _TableView:
    """The parts of a StiffnessTable that :func:`dynamics.params.parameters_from_table` reads."""

    def __init__(self, arr: Mapping[str, Any]):
        self._t = _stiffness_table(arr)
        self.metadata = arr["metadata"]
        self.load_N = None
        self.n_loads = 1

    def mean(self) -> float:
        return self._t.mean()


def _equilibrium(arr: Mapping[str, Any], p: Mapping[str, float]) -> dict[str, float]:
    """Static equilibrium at theta_a = 0 (docs/model/dynamics.md section 5)."""
    k0 = p["stiffness_scale"] * float(_eval_table(arr, 0.0))
    f0 = p["torque_drive"] / p["base_radius_pinion"]
    y1, y2 = -f0 / p["bearing_stiffness"], f0 / p["bearing_stiffness"]
    q0 = f0 / k0 + y2 - y1
    wheel = arr["metadata"].get("angle_gear", "pinion") == "wheel"
    out = dict.fromkeys(STATE_NAMES, 0.0)
    out.update({"y1": y1, "y2": y2, "dte": q0, "phi1": q0 / p["base_radius_pinion"] if wheel else 0.0})
    return out


def _eval_table(arr: Mapping[str, Any], theta: float) -> float:
    return float(_stiffness_table(arr)(theta))


def _stiffness_table(arr: Mapping[str, Any]):
    """The embedded arrays as a StiffnessTable (``k`` as both ``k_raw`` and ``k``: what the FMU evaluates)."""
    from itvms.table import StiffnessTable

    return StiffnessTable(arr["angle_rad"], arr["k"], arr["k"], arr["breakpoints_rad"])


# ---------------------------------------------------------------------------------------------
# sources


def _fill(template: str, **values: Any) -> str:
    text = (TEMPLATES / template).read_text(encoding="utf-8")
    for key, value in values.items():
        text = text.replace(f"@{key}@", str(value))
    if "@" in text.replace("@@", ""):
        import re

        left = re.findall(r"@[A-Z_0-9]+@", text)
        if left:
            raise FMUBuildError(f"template {template}: unfilled placeholders {left}")
    return text


def _c_double(x: float) -> str:
    if math.isinf(x):
        return "INFINITY" if x > 0 else "-INFINITY"
    return repr(float(x))


def _c_array(values: np.ndarray) -> str:
    vals = [repr(float(v)) for v in np.asarray(values, dtype=float)] or ["0.0"]
    return "\n".join("    " + ", ".join(vals[i : i + 4]) + "," for i in range(0, len(vals), 4))


def _guid(arr: Mapping[str, Any], vars_: list[Var]) -> str:
    key = json.dumps([arr["content_hash"], [(v.name, v.start) for v in vars_]], sort_keys=True)
    return "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "itvms-fmu:" + key)) + "}"


def generate_sources(
    dest: str | os.PathLike, table: Any, start: Mapping[str, float], fmi_version: int
) -> list[str]:
    """Write the complete C sources of one FMU into ``dest``; return the compiled file names.

    Copies the generic sources from ``fmu/c`` and generates ``vars.h`` and ``table_data.c``.
    """
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    arr = table_arrays(table)
    vars_ = variables(dict(start))
    meta = arr["metadata"]
    wheel = meta.get("angle_gear", "pinion") == "wheel"
    z_a = int(meta.get("geometry", {}).get("z2" if wheel else "z1", round(TWO_PI / _mesh_period(meta))))
    guid = _guid(arr, vars_)
    layer = f"fmi{fmi_version}.c"
    for name in (layer, *COMMON_SOURCES, *HEADERS):
        if name not in ("vars.h", "table_data.c"):
            shutil.copyfile(C_DIR / name, dest / name)
    kinds = {k: f"KIND_{k.upper()}" for k in KINDS}
    rows = [
        f'    {{"{v.name}", {kinds[v.kind]}, "{v.unit}", {_c_double(v.start)}, {_c_double(v.lo)}, '
        f"{_c_double(v.hi)}, {_c_double(v.nominal)}}},"
        for v in vars_
    ]
    defines = [
        f"#define VR_{_c_name(v.name)} {i}" for i, v in enumerate(vars_) if not v.name.startswith("der(")
    ]
    defines += [f"#define VR_{name} (NVARS + {i})" for i, (name, _, _) in enumerate(BOOLEANS)]
    states = [i for i, v in enumerate(vars_) if v.kind == "state"]
    ders = [i for i, v in enumerate(vars_) if v.kind == "derivative"]
    (dest / "vars.h").write_text(
        _fill(
            "vars.h.in",
            GUID=guid,
            ANGLE_GEAR=2 if wheel else 1,
            Z_ANGLE_GEAR=z_a,
            NVARS=len(vars_),
            NX=len(states),
            VR_X0=states[0],
            VR_DX0=ders[0],
            NBOOLS=len(BOOLEANS),
            DEFINES="\n".join(defines),
            TABLE="\n".join(rows),
            BOOL_START=", ".join("1" if b[1] else "0" for b in BOOLEANS),
        ),
        encoding="utf-8",
    )
    (dest / "table_data.c").write_text(
        _fill(
            "table_data.c.in",
            HASH=arr["content_hash"],
            N=arr["angle_rad"].size,
            NB=arr["breakpoints_rad"].size,
            MESH_PERIOD=repr(_mesh_period(meta)),
            ANGLE=_c_array(arr["angle_rad"]),
            K=_c_array(arr["k"]),
            BP=_c_array(arr["breakpoints_rad"]),
        ),
        encoding="utf-8",
    )
    return [layer, *COMMON_SOURCES]


def _c_name(name: str) -> str:
    return name.replace("(", "_").replace(")", "")


def fmi_include_dir() -> Path:
    """Directory of the FMI 2.0/3.0 headers shipped with fmpy (``fmpy/c-code``)."""
    import fmpy

    d = Path(fmpy.__file__).parent / "c-code"
    if not (d / "fmi2Functions.h").is_file() or not (d / "fmi3Functions.h").is_file():
        raise FMUBuildError(f"FMI headers not found in {d} (fmpy installation incomplete?)")
    return d


def compile_shared(
    src_dir: str | os.PathLike,
    sources: list[str],
    out: str | os.PathLike,
    *,
    hidden: bool = True,
    extra: tuple[str, ...] = (),
) -> Path:
    """Compile ``sources`` (in ``src_dir``) into the shared library ``out`` with gcc.

    ``-O2 -fPIC -shared -std=c99``, the fmpy FMI headers on the include path, ``-lm``; with
    ``hidden`` only the FMI functions are exported.

    Raises
    ------
    FMUBuildError
        gcc missing or failing (its output in the message).
    """
    src_dir, out = Path(src_dir), Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    gcc = shutil.which("gcc") or "/usr/bin/gcc"
    cmd = [
        gcc,
        "-O2",
        "-fPIC",
        "-shared",
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-D_POSIX_C_SOURCE=200809L",
        f"-I{src_dir}",
        f"-I{fmi_include_dir()}",
    ]
    if hidden:
        cmd.append("-fvisibility=hidden")
    cmd += [*extra, *(str(src_dir / s) for s in sources), "-o", str(out), "-lm"]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    except OSError as exc:
        raise FMUBuildError(f"cannot run gcc ({gcc}): {exc}") from None
    if res.returncode != 0:
        raise FMUBuildError(f"gcc failed ({' '.join(cmd)}):\n{res.stderr.strip()}")
    return out


# ---------------------------------------------------------------------------------------------
# model description


def _units_xml(indent: str = "    ") -> str:
    lines = []
    for name, exps in UNITS.items():
        attrs = " ".join(f'{k}="{v}"' for k, v in exps.items())
        lines.append(f'{indent}<Unit name="{escape(name)}"><BaseUnit {attrs}/></Unit>')
    return "\n".join(lines)


def _attrs_common(v: Var) -> tuple[str, str, str | None]:
    causality = {"independent": "independent", "parameter": "parameter", "input": "input"}.get(
        v.kind, "output" if (v.kind == "output" or v.output) else "local"
    )
    variability = {"parameter": "fixed"}.get(v.kind, "continuous")
    initial = {
        "state": "exact",
        "derivative": "calculated",
        "output": "calculated",
        "local": "calculated",
    }.get(v.kind)
    return causality, variability, initial


def _variable_attrs(v: Var, vr: int) -> str:
    """``name``, ``valueReference``, ``causality``, ``variability`` and ``initial`` of a variable."""
    causality, variability, initial = _attrs_common(v)
    a = f'name="{escape(v.name)}" valueReference="{vr}" causality="{causality}" variability="{variability}"'
    if initial and causality != "independent":
        a += f' initial="{initial}"'
    return a


def _real_attrs(v: Var, ref: Mapping[str, int]) -> str:
    """``unit``, ``min``, ``max``, ``nominal``, ``start`` and ``derivative`` (``ref[v.of]``) of a real."""
    a = f'unit="{escape(v.unit)}"'
    if v.kind in ("parameter", "input", "state"):
        if math.isfinite(v.lo) and v.lo > -1e300:
            a += f' min="{v.lo!r}"'
        if math.isfinite(v.hi):
            a += f' max="{v.hi!r}"'
    if v.kind in ("state", "derivative"):
        a += f' nominal="{v.nominal!r}"'
    if v.kind in ("parameter", "input", "state"):
        a += f' start="{v.start!r}"'
    if v.kind == "derivative":
        a += f' derivative="{ref[v.of]}"'
    return a


def _md2(vars_: list[Var], guid: str, sources: list[str], stop: float, step: float) -> str:
    idx = {v.name: i + 1 for i, v in enumerate(vars_)}
    sv = []
    for i, v in enumerate(vars_):
        a = _variable_attrs(v, i)
        real = _real_attrs(v, idx)
        sv.append(
            f'    <ScalarVariable {a} description="{escape(v.description)}">\n      <Real {real}/>\n'
            f"    </ScalarVariable>"
        )
    for j, (name, start, desc) in enumerate(BOOLEANS):
        sv.append(
            f'    <ScalarVariable name="{name}" valueReference="{len(vars_) + j}" causality="parameter" '
            f'variability="fixed" description="{escape(desc)}">\n'
            f'      <Boolean start="{"true" if start else "false"}"/>\n    </ScalarVariable>'
        )
    outputs = [i + 1 for i, v in enumerate(vars_) if _attrs_common(v)[0] == "output"]
    ders = [i + 1 for i, v in enumerate(vars_) if v.kind == "derivative"]
    init = sorted({i + 1 for i, v in enumerate(vars_) if v.kind in ("output", "derivative")})
    src = "\n".join(f'      <File name="{s}"/>' for s in sources)
    return _fill(
        "modelDescription2.xml.in",
        MODEL_NAME=escape(MODEL_NAME),
        GUID=guid,
        DESCRIPTION=escape(MODEL_DESCRIPTION),
        VERSION=__version__,
        NZ=4,
        ID=MODEL_IDENTIFIER,
        SOURCE_FILES=src,
        UNITS=_units_xml(),
        STOP_TIME=repr(stop),
        STEP_SIZE=repr(step),
        VARIABLES="\n".join(sv),
        OUTPUTS="\n".join(f'      <Unknown index="{i}"/>' for i in outputs),
        DERIVATIVES="\n".join(f'      <Unknown index="{i}"/>' for i in ders),
        INITIAL_UNKNOWNS="\n".join(f'      <Unknown index="{i}"/>' for i in init),
    )


def _md3(vars_: list[Var], guid: str, stop: float, step: float) -> str:
    vr = {v.name: i for i, v in enumerate(vars_)}
    mv = []
    for i, v in enumerate(vars_):
        a = f'{_variable_attrs(v, i)} description="{escape(v.description)}" {_real_attrs(v, vr)}'
        mv.append(f"    <Float64 {a}/>")
    for j, (name, start, desc) in enumerate(BOOLEANS):
        mv.append(
            f'    <Boolean name="{name}" valueReference="{len(vars_) + j}" causality="parameter" '
            f'variability="fixed" description="{escape(desc)}" start="{"true" if start else "false"}"/>'
        )
    st = [
        f'    <Output valueReference="{i}"/>' for i, v in enumerate(vars_) if _attrs_common(v)[0] == "output"
    ]
    st += [
        f'    <ContinuousStateDerivative valueReference="{i}"/>'
        for i, v in enumerate(vars_)
        if v.kind == "derivative"
    ]
    st += [
        f'    <InitialUnknown valueReference="{i}"/>'
        for i, v in enumerate(vars_)
        if v.kind in ("output", "derivative")
    ]
    st += [
        f'    <EventIndicator valueReference="{i}"/>' for i, v in enumerate(vars_) if v.name.startswith("z_")
    ]
    return _fill(
        "modelDescription3.xml.in",
        MODEL_NAME=escape(MODEL_NAME),
        GUID=guid,
        DESCRIPTION=escape(MODEL_DESCRIPTION),
        VERSION=__version__,
        ID=MODEL_IDENTIFIER,
        UNITS=_units_xml(),
        STOP_TIME=repr(stop),
        STEP_SIZE=repr(step),
        VARIABLES="\n".join(mv),
        STRUCTURE="\n".join(st),
    )


# ---------------------------------------------------------------------------------------------
# build


def build_fmu(
    table: Any,
    params: DynamicsParameters | dict | None,
    out_dir: str | os.PathLike,
    fmi_version: int | str = 2,
) -> list[Path]:
    """Compile, pack and validate the vibration-model FMU(s).

    Parameters
    ----------
    table : StiffnessTable or mapping
        The stiffness table to embed (and to ship as ``resources/stiffness_table.bin``); see
        :func:`table_arrays`.
    params : DynamicsParameters, dict or None
        The parameters to embed (:class:`~dynamics.params.DynamicsParameters`), or overrides of the parameter / input start values by FMU variable name (SI units), e.g.
        ``{"mesh_damping_ratio": 0.05, "internal_step": 5e-7}``; ``None`` = the baseline.
    out_dir : path-like
        Directory for the ``.fmu`` files (created if missing).
    fmi_version : 2, 3 or "both"
        FMI version(s) to build.

    Returns
    -------
    list of Path
        ``<out_dir>/itvms_gear-fmi2.fmu`` and/or ``<out_dir>/itvms_gear-fmi3.fmu``.

    Raises
    ------
    ConfigError
        Bad ``fmi_version`` or parameter.
    TableError
        Unusable table.
    FMUBuildError
        Compilation, packing or validation failed (no partial ``.fmu`` is left behind).
    """
    versions = {2: [2], 3: [3], "2": [2], "3": [3], "both": [2, 3]}.get(fmi_version)  # type: ignore[call-overload]
    if versions is None:
        raise ConfigError(f"fmi_version must be 2, 3 or 'both'; got {fmi_version!r}")
    start = default_start_values(table, params)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = table_arrays(table)["metadata"]
    dyn = meta.get("config", {}).get("dynamics", {})
    stop = float(dyn.get("duration_s", 0.25)) + float(dyn.get("warmup_revs", 3.0)) * TWO_PI / (
        start["speed_pinion"]
        * (
            start["base_radius_pinion"] / start["base_radius_wheel"]
            if meta.get("angle_gear") == "wheel"
            else 1.0
        )
    )
    step = 1.0 / float(dyn.get("rate_hz", 51200.0))
    return [_build_one(table, start, out_dir, v, stop, step) for v in versions]


def _build_one(
    table: Any, start: Mapping[str, float], out_dir: Path, version: int, stop: float, step: float
) -> Path:
    import fmpy
    from fmpy.validation import validate_fmu

    target = out_dir / f"{MODEL_IDENTIFIER}-fmi{version}.fmu"
    with tempfile.TemporaryDirectory(prefix="itvms-fmu-") as tmp:
        root = Path(tmp) / "fmu"
        sources = generate_sources(root / "sources", table, start, version)
        platform = fmpy.platform if version == 2 else fmpy.platform_tuple
        compile_shared(root / "sources", sources, root / "binaries" / platform / f"{MODEL_IDENTIFIER}.so")
        (root / "resources").mkdir()
        write_table_file(table, root / "resources" / "stiffness_table.bin")
        vars_ = variables(dict(start))
        guid = _guid(table_arrays(table), vars_)
        md = _md2(vars_, guid, sources, stop, step) if version == 2 else _md3(vars_, guid, stop, step)
        (root / "modelDescription.xml").write_text(md, encoding="utf-8")
        (root / "sources" / "buildDescription.xml").write_text(
            _fill(
                "buildDescription.xml.in",
                ID=MODEL_IDENTIFIER,
                SOURCE_FILES="\n".join(f'      <SourceFile name="{s}"/>' for s in sources),
            ),
            encoding="utf-8",
        )
        tmp_fmu = Path(tmp) / target.name
        with zipfile.ZipFile(tmp_fmu, "w", zipfile.ZIP_DEFLATED) as zf:
            for p in sorted(root.rglob("*")):
                if p.is_file():
                    zf.write(p, p.relative_to(root).as_posix())
        problems = validate_fmu(str(tmp_fmu))
        if problems:
            raise FMUBuildError(
                f"fmpy.validation.validate_fmu found problems in {target.name}: " + "; ".join(problems)
            )
        _atomic_write_bytes(target, tmp_fmu.read_bytes())
    return target
