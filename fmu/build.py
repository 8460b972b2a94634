"""Build the vibration model as an FMU (FMI 2.0 and/or 3.0, Model Exchange + Co-Simulation).

:func:`build_fmu` only orchestrates: start values from the dynamics parameters
(:mod:`dynamics.params`, :mod:`dynamics.models`) and the variable list (:mod:`fmu.variables`), C
sources (:mod:`fmu.codegen`), compilation (:mod:`fmu.compile`), the resource table file
(:mod:`fmu.tablefile`), model descriptions (:mod:`fmu.modeldescription`), zip
(:mod:`fmu.package`) and validation (:mod:`fmu.validate`). See ``docs/model/fmu.md``.
"""

from __future__ import annotations

import importlib.metadata
import json
import logging
import math
import os
import re
import tempfile
import uuid
from collections.abc import Mapping
from pathlib import Path

from dynamics.models import make_model
from dynamics.params import DynamicsParameters
from dynamics.run import RunSettings
from fmu.codegen import ENTRY, generate_sources
from fmu.compile import Target, compile_shared, host_target, windows_target
from fmu.errors import FMUBuildError
from fmu.modeldescription import Experiment, Info, build_description, model_description
from fmu.package import write_fmu, zip_tree
from fmu.tablefile import table_arrays, write_table_file
from fmu.validate import validate
from fmu.variables import KEYED_VARIABLES, MODELS, Var, input_names, parameter_names, state_names, variables
from itvms.config import KEYS
from itvms.errors import ConfigError
from itvms.table import StiffnessTable

__all__ = [
    "DEFAULT_NAME",
    "FMPY_MAX_POINTS",
    "FMUBuildError",
    "build_fmu",
    "default_experiment",
    "start_values",
]

DEFAULT_NAME = "itvms_gear"
#: 2 us: ~60 RK4 steps per period of the highest 6dof mode (8.4 kHz); DTE error ~1e-3 of p-p
DEFAULT_INTERNAL_STEP = 2e-6
_LOG = logging.getLogger(__name__)
_ID = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")


def start_values(
    table: StiffnessTable,
    params: DynamicsParameters,
    overrides: Mapping[str, float] | None = None,
    run: RunSettings | None = None,
) -> dict[str, float]:
    """Start values (SI) of every parameter, input and state of the FMU of ``params.model``.

    The numbers are those of the dynamics layer: the fields and derived properties of ``params``
    (``mesh_damping``, ``load_torque``, ``nominal_force``, ``shaft_damping1/2``), the run settings
    ``run`` for a variable carrying a ``[dynamics]`` run key (``dynamics.warmup_revs``; default
    :class:`~dynamics.run.RunSettings`, the keys' defaults) and the initial state of
    :func:`dynamics.models.make_model` (static equilibrium at t = 0). ``overrides`` replaces values by
    FMU variable name.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness, N/m.
    params : dynamics.params.DynamicsParameters
        Model parameters (SI).
    overrides : mapping, optional
        ``{FMU variable: value}`` (SI).
    run : dynamics.run.RunSettings, optional
        The scipy path's run settings (``dynamics.warmup_revs``, revolutions); default: the keys'.

    Returns
    -------
    start_values : dict
        ``{FMU variable: value}`` (SI).

    Raises
    ------
    ConfigError
        Unknown variable name, a non-number, or a value outside its range.
    """
    p = params
    run = RunSettings() if run is None else run
    # a variable that carries a config key holds the DynamicsParameters field (or, for a run key, the
    # RunSettings field) of the key's SI name
    values: dict[str, float] = {
        name: getattr(p, KEYS[key].si_name)
        if hasattr(p, KEYS[key].si_name)
        else getattr(run, KEYS[key].si_name)
        for name, key in KEYED_VARIABLES.items()
    }
    values.update(
        mass_pinion=p.m1,
        mass_wheel=p.m2,
        inertia_pinion=p.I1,
        inertia_wheel=p.I2,
        base_radius_pinion=p.rb1,
        base_radius_wheel=p.rb2,
        mesh_damping=p.mesh_damping,
        stiffness_scale=1.0,
        nominal_force=p.nominal_force,
        shaft_damping_motor=p.shaft_damping1,
        shaft_damping_load=p.shaft_damping2,
        internal_step=DEFAULT_INTERNAL_STEP,
        torque_load=p.load_torque,
    )
    names = (*parameter_names(p.model), *input_names(p.model))
    out = {k: float(values[k]) for k in names}
    states = state_names(p.model)
    out.update(zip(states, (float(v) for v in make_model(p, table).initial_state()), strict=True))
    for key, value in (overrides or {}).items():
        if key not in out:
            raise ConfigError(f"unknown FMU variable {key!r}; known: {', '.join(sorted(out))}")
        try:
            out[key] = float(value)
        except (TypeError, ValueError):
            raise ConfigError(f"FMU start value {key} must be a number; got {value!r}") from None
    for v in variables(p.model, out):
        if v.has_start and not (v.lo <= v.start <= v.hi):
            raise ConfigError(
                f"FMU parameter {v.name} must be in [{v.lo:g}, {v.hi:g}] {v.unit}; got {v.start!r}"
            )
    return out


#: fmpy's ``simulate_fmu`` doubles the Co-Simulation output interval (``DefaultExperiment.stepSize``
#: when unset) while the experiment has more than this many of them
FMPY_MAX_POINTS = 1000


def default_experiment(run: RunSettings | None = None) -> Experiment:
    """The ``DefaultExperiment`` that makes a plain ``fmpy.simulate_fmu(path)`` record the scipy path's
    samples (``docs/FMU.md``).

    ``stepSize`` is the record's sample interval ``1 / run.rate_hz``; ``stopTime`` the time of the last of
    ``n = min(FMPY_MAX_POINTS, floor(run.duration_s run.rate_hz))`` samples, ``(n - 1) stepSize`` (at
    least one step), so fmpy keeps that interval and records the first ``n`` samples of the scipy
    record of the same run (``dynamics.integrate.simulate``; with ``dynamics.warmup_revs`` run inside
    the FMU's initialisation); ``tolerance`` is ``run.rtol`` (used by Model Exchange solvers).

    Parameters
    ----------
    run : RunSettings, optional
        Default: the keys' defaults.

    Returns
    -------
    Experiment
        Start 0 s, stop and step in s.
    """
    run = RunSettings() if run is None else run
    step = 1.0 / float(run.rate_hz)
    n = max(2, min(FMPY_MAX_POINTS, int(math.floor(run.duration_s * run.rate_hz + 1e-9))))
    stop = (n - 1) * step
    return Experiment(0.0, stop, step, float(run.rtol))


def _experiment(run: RunSettings, stop: float | None, step: float | None, tol: float | None) -> Experiment:
    """The ``DefaultExperiment``: :func:`default_experiment` of ``run`` with the given values replaced."""
    d = default_experiment(run)
    values = {
        "stop_time": d.stop if stop is None else stop,
        "step_size": d.step if step is None else step,
        "tolerance": d.tolerance if tol is None else tol,
    }
    for label, x in values.items():
        if not (isinstance(x, int | float) and math.isfinite(x) and x > 0.0):
            raise ConfigError(f"{label} must be finite and > 0; got {x!r}")
    return Experiment(0.0, *(float(v) for v in values.values()))


def _version() -> str:
    """Installed itvms version (the FMU's generationTool), without importing the core package."""
    try:
        return importlib.metadata.version("itvms")
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def _guid(content_hash: str, name: str, model: str, vars_: list[Var]) -> str:
    key = json.dumps([content_hash, name, model, [(v.name, v.start) for v in vars_]], sort_keys=True)
    return "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "itvms-fmu:" + key)) + "}"


def _versions(fmi: int | str, name: str, params: DynamicsParameters) -> list[int]:
    """The FMI versions to build; ``name`` and ``params`` checked (ConfigError before any work)."""
    versions = {2: [2], 3: [3], "2": [2], "3": [3], "both": [2, 3]}.get(fmi)  # type: ignore[call-overload]
    if versions is None:
        raise ConfigError(f"fmi must be 2, 3 or 'both'; got {fmi!r}")
    if not isinstance(name, str) or not _ID.fullmatch(name):
        raise ConfigError(
            f"FMU name must be a C identifier of <= 64 characters ([A-Za-z_][A-Za-z0-9_]*); got {name!r}"
        )
    if not isinstance(params, DynamicsParameters):
        raise ConfigError(f"params must be a dynamics.params.DynamicsParameters; got {type(params).__name__}")
    return versions


def build_fmu(
    table: StiffnessTable,
    params: DynamicsParameters,
    out_dir: str | os.PathLike,
    fmi: int | str = "both",
    *,
    name: str = DEFAULT_NAME,
    model: str | None = None,
    start: Mapping[str, float] | None = None,
    stop_time: float | None = None,
    step_size: float | None = None,
    tolerance: float | None = None,
    windows: bool = True,
    run: RunSettings | None = None,
) -> list[Path]:
    """Compile, pack and validate the vibration-model FMU(s).

    Parameters
    ----------
    table : StiffnessTable
        The stiffness table to embed and ship as ``resources/stiffness_table.bin`` (with a load
        axis: k(theta, F) interpolated at the current mesh force).
    params : DynamicsParameters
        The model's parameters and operating point (the FMU's start values, see :func:`start_values`).
    out_dir : path-like
        Directory for the ``.fmu`` files (created if missing).
    fmi : 2, 3 or "both"
        FMI version(s) to build.
    name : str
        ``modelIdentifier`` (a C identifier) and file stem: ``<out_dir>/<name>-fmi<2|3>.fmu``.
    model : str, optional
        Model to build, a key of :data:`dynamics.models.MODELS` (default ``params.model``).
    start : mapping, optional
        Start values by FMU variable name (SI), e.g. ``{"internal_step": 5e-7}``.
    stop_time, step_size, tolerance : float, optional
        ``DefaultExperiment``, s, s, 1; defaults from ``run`` (:func:`default_experiment`): the
        step is the scipy record's sample interval ``1 / run.rate_hz``, the stop time the last of at
        most :data:`FMPY_MAX_POINTS` samples of it (fmpy's ``simulate_fmu`` keeps that interval then),
        the tolerance ``run.rtol``.
    windows : bool
        Also build the 64-bit Windows binaries when ``x86_64-w64-mingw32-gcc`` is installed (else
        skipped with a log message).
    run : RunSettings, optional
        The scipy path's run settings the FMU reproduces (default: the keys' defaults): the
        ``DefaultExperiment`` above and the start value of ``dynamics.warmup_revs``.

    Returns
    -------
    build_fmu : list of Path

    Raises
    ------
    ConfigError
        Bad ``fmi``, ``name``, ``model`` or start value.
    TableError
        Unusable table.
    FMUBuildError
        Compilation, packing or validation failed (no partial ``.fmu`` is left behind).
    """
    versions = _versions(fmi, name, params)
    model = model or params.model
    if model not in MODELS:
        raise ConfigError(f"model must be one of {', '.join(map(repr, MODELS))}; got {model!r}")
    if model != params.model:
        params = params.with_(model=model)
    run = RunSettings() if run is None else run
    arrays = table_arrays(table)
    values = start_values(table, params, start, run)
    vars_ = variables(model, values)
    exp = _experiment(run, stop_time, step_size, tolerance)
    targets = [host_target()]
    win = windows_target() if windows else None
    if windows and win is None:
        _LOG.info("Windows binaries skipped: x86_64-w64-mingw32-gcc not found")
    if win is not None:
        targets.append(win)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    guid = _guid(arrays.content_hash, name, model, vars_)
    return [_build_one(table, arrays, params, vars_, name, guid, v, exp, targets, out_dir) for v in versions]


def _build_one(
    table, arrays, params, vars_, name, guid, version, exp, targets: list[Target], out_dir: Path
) -> Path:
    target = out_dir / f"{name}-fmi{version}.fmu"
    with tempfile.TemporaryDirectory(prefix="itvms-fmu-") as tmp:
        root = Path(tmp) / "fmu"
        src = root / "sources"
        generate_sources(
            src,
            vars_,
            arrays,
            model=params.model,
            guid=guid,
            angle_gear=params.angle_gear,
            z_angle_gear=params.z_a,
        )
        entry = ENTRY[version]
        for t in targets:
            compile_shared(
                src, entry, root / "binaries" / t.platform(version) / f"{name}{t.suffix}", target=t
            )
        (root / "resources").mkdir()
        write_table_file(table, root / "resources" / "stiffness_table.bin")
        info = Info(
            identifier=name,
            name=f"itvms gear-pair vibration model ({params.model})",
            description=f"{params.model} spur gear pair with a time-varying mesh stiffness table "
            "(docs/model/dynamics.md, docs/model/fmu.md)",
            guid=guid,
            version=_version(),
            n_event_indicators=4,
            source_files=(entry,),
        )
        (root / "modelDescription.xml").write_text(
            model_description(version, vars_, info, exp), encoding="utf-8"
        )
        (src / "buildDescription.xml").write_text(build_description(name, entry), encoding="utf-8")
        tmp_fmu = Path(tmp) / target.name
        tmp_fmu.write_bytes(zip_tree(root))
        validate(tmp_fmu, name, [t.platform(version) for t in targets], [t.suffix for t in targets])
        write_fmu(tmp_fmu.read_bytes(), target)
    return target
