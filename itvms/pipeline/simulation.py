"""The simulate pipeline: config -> stiffness table -> vibration simulation -> measured report -> logs.

The library behind ``itvms simulate``, the main job (``itvms run``), the sweep and the FMU build
(:mod:`itvms.app` parses, calls these functions and prints; nothing here prints to stdout):

* :func:`params_for`, :func:`chain_for`: the dynamics parameters and the measurement chain of a
  config (through :func:`itvms.assembly.assemble`, SI);
* :func:`simulate_run`: :func:`dynamics.integrate.simulate` with every setting of the config, after
  the bounds and plausibility guards of :mod:`itvms.pipeline.guards`;
* :func:`summary`: the measured report of a result as the JSON-clean diagnostics dict
  (docs/INTERFACES.md, "Vibration summary");
* :func:`simulate_case`: one ``itvms simulate`` run (cracked, optionally healthy beside it) with its
  logs and figures;
* :func:`write_logs`, :func:`log_metadata`, :func:`crack_window_deg`: the MCAP / rerun logs.

Errors (:class:`itvms.errors.ItvmsError` subclasses) propagate to the caller.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path
from typing import Any

from tqdm import tqdm

from dynamics.acquisition import SensorChain
from dynamics.integrate import simulate
from dynamics.logs import RunCase, write_run_logs
from dynamics.monitoring import summary_record
from dynamics.overview_plots import save_overview
from dynamics.params import DynamicsParameters, parameters_from_table
from dynamics.result import SimulationResult
from dynamics.run import RunSettings
from dynamics.runup_plots import save_spectrogram
from itvms.assembly import assemble
from itvms.config import Config, config_to_dict
from itvms.pipeline import guards

__all__ = [
    "SUMMARY_KEYS",
    "finite_or_none",
    "indicator_values",
    "summary",
    "SimulationProgress",
    "params_for",
    "chain_for",
    "simulate_run",
    "simulate_case",
    "log_metadata",
    "write_logs",
    "crack_window_deg",
]

#: run keys of the JSON summary (always present; ``None`` when undefined)
SUMMARY_KEYS = (
    "signal",
    "signal_unit",
    "indicators",
    "ideal_indicators",
    "measurement",
    "mesh_frequency_hz",
    "revolutions",
    "wall_s",
    "nfev",
)


def finite_or_none(obj: Any) -> Any:
    """``obj`` with every non-finite float replaced by None: what the JSON summaries and the sweep rows
    write (``allow_nan=False``).

    Parameters
    ----------
    obj : Any
        A value, dict, list or tuple (nested; floats in any unit).

    Returns
    -------
    Any
        The same structure (tuples become lists) with NaN and +-inf replaced by None.
    """
    if isinstance(obj, dict):
        return {k: finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [finite_or_none(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def indicator_values(indicators: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """``{name: value}`` of a summary's ``indicators`` (or ``ideal_indicators``) entry.

    Parameters
    ----------
    indicators : dict
        ``{name: {"value", "unit", "signal"}}`` of :func:`summary`.

    Returns
    -------
    dict
        ``{name: value}`` (each in its indicator's unit; None when undefined).
    """
    return {k: v["value"] for k, v in indicators.items()}


def summary(result, cfg: Config | None = None, *, noise_key: str = "simulate") -> dict[str, Any]:
    """The diagnostics dict printed by ``itvms simulate`` (JSON-serialisable, no NaN).

    ``indicators``: the registry's indicators (:data:`dynamics.indicators.INDICATORS`) of the signal
    measured with the ``[sensor]`` chain of ``cfg`` (:func:`dynamics.monitoring.analyse`; background
    seeded by ``noise_key``), ``{name: {"value", "unit", "signal"}}``, ``value`` None when undefined
    (e.g. FM4 of less than one revolution). ``ideal_indicators``: the same of the noiseless,
    point-sampled simulated signal, FM4/NA4/NB4 undefined there (``"undefined"``: why).
    ``measurement``: the chain the record was measured with (docs/INTERFACES.md, "Vibration summary").

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        A simulation (SI time histories).
    cfg : itvms.config.Config, optional
        Its configuration (the ``[sensor]`` chain; None: the chain the result carries, else the defaults).
    noise_key : str
        Seed key of the measurement background.

    Returns
    -------
    dict
        The summary (docs/INTERFACES.md, "Vibration summary"): frequencies in Hz, times in s, indicators
        in the units they name.
    """
    report = result.report(result.sensor or chain_for(cfg), noise_key)
    info = result.info
    guards.check_record(result, report.revolutions.count)
    rec = summary_record(report)
    out: dict[str, Any] = {
        "signal": rec["signal"],
        "signal_unit": rec["signal_unit"],
        "indicators": rec["indicators"],
        "ideal_indicators": rec["ideal_indicators"],
        "measurement": rec["measurement"],
        "mesh_frequency_hz": result.params.mesh_frequency,
        "revolutions": rec["revolutions"],
        "points_per_revolution": rec["points_per_revolution"],
        "wall_s": info["wall_s"],
        "nfev": info["nfev"],
    }
    out.update(
        model=result.params.model,
        engine=info.get("engine"),
        method=info["method"],
        rtol=info["rtol"],
        duration_s=info["duration_s"],
        rate_hz=info["rate_hz"],
        breakpoints=info["breakpoints"],
        contact_events=info["contact_events"],
        table_hash=info.get("table_hash"),
    )
    if "shooting" in info:
        out["shooting_residual"] = info["shooting"]["residual"]
        out["shooting_converged"] = info["shooting"]["converged"]
    return finite_or_none(out)


class SimulationProgress:
    """Progress bar on stderr over the simulated time (tqdm, shown on a terminal only), fed by
    ``simulate(progress=...)``."""

    def __init__(self, desc: str):
        self.bar = tqdm(
            total=100, file=sys.stderr, desc=desc, unit="%", leave=False, bar_format=_BAR, disable=None
        )

    def __call__(self, fraction: float) -> None:
        n = int(100 * fraction)
        if n > self.bar.n:
            self.bar.update(n - self.bar.n)

    def close(self) -> None:
        self.bar.close()


_BAR = "{desc}: {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}]"


def params_for(table, cfg: Config) -> DynamicsParameters:
    """Dynamics parameters of ``table`` with the settings and the operating point of ``cfg``.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness, N/m over the angle of the angle gear, rad.
    cfg : itvms.config.Config
        Run configuration (``[dynamics]``, ``[operating]``: torque N m, speed rpm -> rad/s).

    Returns
    -------
    dynamics.params.DynamicsParameters
        The SI parameters of the vibration model.
    """
    a = assemble(cfg)
    return parameters_from_table(
        table, a.dynamics, torque_Nm=a.operating.torque, speed_rad_s=a.operating.omega1
    )


def chain_for(cfg: Config | None) -> SensorChain:
    """The measurement chain of the ``[sensor]`` section of ``cfg``.

    Parameters
    ----------
    cfg : itvms.config.Config or None
        Run configuration (None: the chain's defaults).

    Returns
    -------
    dynamics.acquisition.SensorChain
        Anti-alias filter, sampling and background of the measured signal (SI).
    """
    return SensorChain() if cfg is None else SensorChain(**assemble(cfg).sensor)


def simulate_run(table, cfg: Config, *, progress: str | None = None, **options: Any) -> SimulationResult:
    """:func:`dynamics.integrate.simulate` with every setting of ``cfg``, after the bounds and
    plausibility guards of :mod:`itvms.pipeline.guards`.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Mesh stiffness, N/m over the angle of the angle gear, rad.
    cfg : itvms.config.Config
        Run configuration (parameters, sensor chain, run settings).
    progress : str, optional
        Label of a progress bar on stderr (None: no bar).
    **options
        Single solver / record settings overriding the config (e.g. ``duration_s`` in s,
        ``rate_hz`` in Hz, ``warmup_revs``).

    Returns
    -------
    dynamics.result.SimulationResult
        The recorded time histories (SI).
    """
    a = assemble(cfg)
    params = params_for(table, cfg)
    kw = {"sensor": chain_for(cfg), **RunSettings.of(a.dynamics).kwargs(), **options}
    guards.check_simulation(table, params, kw)  # memory / work bounds and plausibility, before the work
    if progress is None:
        return simulate(table, params, **kw)
    bar = SimulationProgress(progress)
    try:
        return simulate(table, params, progress=bar, **kw)
    finally:
        bar.close()


def simulate_case(
    cfg: Config,
    table,
    table_healthy=None,
    *,
    options: dict[str, Any] | None = None,
    mcap: str | Path | None = None,
    rrd: str | Path | None = None,
    plot: str | Path | None = None,
    spectrogram: str | Path | None = None,
) -> dict[str, Any]:
    """One ``itvms simulate`` run: the cracked table (and the healthy one beside it), its diagnostics,
    logs and figures.

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration (its dynamics settings, sensor chain and operating point are used).
    table : itvms.table.StiffnessTable
        Mesh stiffness of the (cracked) pair, N/m over the pinion angle, rad.
    table_healthy : itvms.table.StiffnessTable, optional
        Healthy pair; when given it is simulated with the same settings (key ``"healthy"``).
    options : dict, optional
        Single solver / record settings overriding the config (``duration_s`` in s, ``rate_hz`` in Hz).
    mcap, rrd : path, optional
        MCAP / rerun log files to write (:func:`write_logs`).
    plot, spectrogram : path, optional
        Overview figure and spectrogram of the vibration signal to save (PNG).

    Returns
    -------
    dict
        The diagnostics of :func:`summary`, plus ``"ramp"`` for a run-up and ``"healthy"`` (the
        healthy pair's diagnostics) when ``table_healthy`` is given.
    """
    kw = dict(options or {})
    label = "cracked" if table_healthy is not None else "simulate"
    t_start = time.time_ns()  # the run's start: log time = start + simulated time
    result = simulate_run(table, cfg, progress=f"simulate {label}", **kw)
    out = summary(result, cfg, noise_key=label)
    if "ramp" in result.info:
        out["ramp"] = dict(result.info["ramp"])
    healthy = None
    if table_healthy is not None:
        healthy = simulate_run(table_healthy, cfg, progress="simulate healthy", **kw)
        out["healthy"] = summary(healthy, cfg, noise_key="healthy")
    if mcap or rrd:
        write_logs(cfg, [("healthy", healthy, table_healthy), (label, result, table)], mcap, rrd, t_start)
    if plot:
        save_overview(result, plot, healthy=healthy)
    if spectrogram:
        save_spectrogram(result, spectrogram)
    return out


def crack_window_deg(cfg: Config) -> tuple[float, float] | None:
    """Angles of the cracked gear at which the cracked tooth enters and leaves contact: its meshing
    interval, ``tooth x 360/z`` plus the contact ratio times ``360/z``.

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration (geometry and ``[crack]``).

    Returns
    -------
    tuple of float or None
        ``(start, end)`` in deg; None without a crack.
    """
    a = assemble(cfg)
    if a.crack.type == "none":
        return None
    pair = a.pair()
    z = pair.pinion.z if a.crack.gear == "pinion" else pair.wheel.z
    start = 360.0 * a.crack.tooth / z
    return start, start + 360.0 * pair.contact_ratio / z


def write_logs(cfg: Config, runs, mcap=None, rrd=None, start_epoch_ns: int | None = None) -> None:
    """The MCAP and rerun logs of a run: every ``(name, result, table)`` of ``runs`` with a result (the
    healthy pair first) in one file each (:func:`dynamics.logs.write_run_logs`).

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration (stored in the logs, with the baseline for comparison).
    runs : sequence of tuple
        ``(name, SimulationResult or None, StiffnessTable)``; runs without a result are left out.
    mcap, rrd : path, optional
        The MCAP and rerun files to write (None: not written).
    start_epoch_ns : int, optional
        Log time of the record's start, ns since the Unix epoch.
    """
    runs = [r for r in runs if r[1] is not None]
    if len(runs) == 1:  # one case: named after the file, as before
        stem = Path(mcap or rrd).stem
        runs = [(stem if stem.replace("-", "_").isidentifier() else "sim", runs[0][1], runs[0][2])]
    window = crack_window_deg(cfg)
    cases = [
        RunCase(name, r, tab, log_metadata(r, cfg), window if name != "healthy" else None)
        for name, r, tab in runs
    ]
    config = config_to_dict(cfg)
    write_run_logs(
        cases,
        mcap=mcap,
        rrd=rrd,
        config=config,
        baseline=config_to_dict(Config()),
        start_epoch_ns=start_epoch_ns,
    )


def log_metadata(result: SimulationResult, cfg: Config) -> dict[str, Any]:
    """Metadata of an MCAP / rerun log: the result's metadata plus the run configuration.

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The simulation.
    cfg : itvms.config.Config
        Its configuration.

    Returns
    -------
    dict
        JSON-clean metadata (SI values, the config in config units, the sensor chain at the output
        rate in Hz).
    """
    md = result.metadata()
    md["config"] = config_to_dict(cfg)
    md["sensor"] = chain_for(cfg).describe(float(result.rate_hz))  # the chain the indicators use
    return json.loads(json.dumps(md, allow_nan=False, default=_json_default))


def _json_default(o: Any) -> Any:
    if hasattr(o, "tolist"):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")
