"""``itvms simulate``: run the vibration model on a stiffness table and print the diagnostics.

:mod:`itvms.app.cli` owns ``--config FILE``, ``--table FILE`` and ``--set k=v`` and builds the
table; this module adds the simulate-specific options and runs::

    itvms simulate [--config FILE] [--table FILE] [--set dynamics.model=1dof ...]
                   [--duration S] [--rate HZ] [--json] [--mcap FILE] [--rrd FILE] [--plot FILE]

Errors (:class:`itvms.errors.ItvmsError` subclasses) propagate to the caller, which prints them.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from dynamics.diagnostics import compare
from dynamics.integrate import simulate
from dynamics.logs import write_mcap, write_rrd
from dynamics.params import DynamicsParameters, parameters_from_table
from dynamics.plots import save_overview
from dynamics.result import SimulationResult
from itvms.app import guards, messages
from itvms.assembly import Assembly, as_assembly
from itvms.config import Config

__all__ = ["add_arguments", "run", "summary", "params_for", "simulate_run", "log_metadata"]

#: keys of the JSON summary (always present; ``None`` when undefined, e.g. FM4 of < 1 revolution)
SUMMARY_KEYS = (
    "rms",
    "peak_to_peak",
    "kurtosis",
    "crest_factor",
    "fm0",
    "fm4",
    "na4",
    "dte_pp",
    "dte_mean",
    "mesh_frequency_hz",
    "wall_s",
    "nfev",
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``simulate`` options to an (sub)parser."""
    parser.add_argument(
        "--duration",
        type=float,
        metavar="S",
        default=None,
        help="recorded duration after the warm-up, s (overrides dynamics.duration_s)",
    )
    parser.add_argument(
        "--rate",
        type=float,
        metavar="HZ",
        default=None,
        help="output sampling rate, Hz (overrides dynamics.rate_hz)",
    )
    parser.add_argument("--json", action="store_true", help="print the diagnostics as one JSON object")
    parser.add_argument(
        "--mcap", metavar="FILE", default=None, help="write the time histories to an MCAP file"
    )
    parser.add_argument(
        "--rrd", metavar="FILE", default=None, help="write the time histories to a rerun .rrd file"
    )
    parser.add_argument(
        "--plot",
        metavar="FILE",
        default=None,
        help="save a figure (time signals, spectrum, per-revolution plot) to FILE",
    )


def _finite(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def summary(result) -> dict[str, Any]:
    """The diagnostics dict printed by ``itvms simulate`` (JSON-serialisable, no NaN)."""
    d = result.diagnostics()
    info = result.info
    out: dict[str, Any] = {k: _finite(d.get(k)) for k in SUMMARY_KEYS if k in d}
    out.update(
        model=result.params.model,
        engine=info.get("engine"),
        method=info["method"],
        rtol=info["rtol"],
        signal=d["signal"],
        revolutions=d["revolutions"],
        duration_s=info["duration_s"],
        rate_hz=info["rate_hz"],
        wall_s=info["wall_s"],
        nfev=info["nfev"],
        breakpoints=info["breakpoints"],
        contact_events=info["contact_events"],
        table_hash=info.get("table_hash"),
        difference_rms_ratio=_finite(d.get("difference_rms_ratio")),
    )
    if "shooting" in info:
        out["shooting_residual"] = info["shooting"]["residual"]
        out["shooting_converged"] = info["shooting"]["converged"]
    return {k: out.get(k) for k in (*SUMMARY_KEYS, *[k for k in out if k not in SUMMARY_KEYS])}


def params_for(table, cfg: Config | Assembly) -> DynamicsParameters:
    """Dynamics parameters of ``table`` with the settings and the operating point of ``cfg``."""
    a = as_assembly(cfg)
    return parameters_from_table(table, a.dynamics, torque=a.operating.torque, omega1=a.operating.omega1)


def simulate_run(table, cfg: Config | Assembly, **options: Any) -> SimulationResult:
    """:func:`dynamics.integrate.simulate` with every setting of ``cfg``; ``options`` override
    single solver / record settings (e.g. ``duration_s``)."""
    a = as_assembly(cfg)
    params = params_for(table, a)
    opts = {**a.dynamics.simulate_options(), **options}
    guards.check_simulation(table, params, opts)  # memory / work bounds and plausibility, before the work
    return simulate(table, params, **opts)


def run(args: argparse.Namespace, cfg, table, table_healthy=None) -> int:
    """Run ``itvms simulate``; returns the exit code (0).

    Parameters
    ----------
    args : argparse.Namespace
        With the options of :func:`add_arguments`.
    cfg : itvms.config.Config or itvms.assembly.Assembly
        Run configuration (its dynamics settings and operating point are used).
    table : itvms.table.StiffnessTable
        Mesh stiffness of the (cracked) pair.
    table_healthy : StiffnessTable, optional
        Healthy pair; when given it is simulated with the same settings and the indicators are
        printed side by side (JSON: key ``"healthy"``).
    """
    kw: dict[str, Any] = {}
    if getattr(args, "duration", None) is not None:
        kw["duration_s"] = args.duration
    if getattr(args, "rate", None) is not None:
        kw["rate_hz"] = args.rate
    result = simulate_run(table, cfg, **kw)
    out = summary(result)
    healthy = None
    if table_healthy is not None:
        healthy = simulate_run(table_healthy, cfg, **kw)
        out["healthy"] = summary(healthy)
    if getattr(args, "mcap", None):
        write_mcap(
            args.mcap,
            result.t,
            result.signals(),
            log_metadata(result, cfg),
            table=table,
            case=Path(args.mcap).stem,
            groups=result.signal_groups(),
        )
    if getattr(args, "rrd", None):
        write_rrd(
            args.rrd,
            result.t,
            result.signals(),
            log_metadata(result, cfg),
            table=table,
            case=Path(args.rrd).stem,
            groups=result.signal_groups(),
        )
    if getattr(args, "plot", None):
        save_overview(result, args.plot, healthy=healthy)
    out["warnings"] = messages.collected()
    if getattr(args, "json", False):
        sys.stdout.write(json.dumps(out, allow_nan=False, sort_keys=False) + "\n")
    else:
        sys.stdout.write(_text(out, healthy is not None))
    return 0


def log_metadata(result: SimulationResult, cfg: Config | Assembly) -> dict[str, Any]:
    """Metadata of an MCAP / rerun log: the result's metadata plus the run configuration (JSON-clean)."""
    md = result.metadata()
    md["config"] = as_assembly(cfg).record
    return json.loads(json.dumps(md, allow_nan=False, default=_json_default))


def _json_default(o: Any) -> Any:
    if hasattr(o, "tolist"):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _text(out: dict[str, Any], with_healthy: bool) -> str:
    lines = [
        f"model {out['model']} ({out['method']}, rtol {out['rtol']:g}), signal {out['signal']}, "
        f"{out['duration_s']:g} s at {out['rate_hz']:g} Hz, {out['revolutions']} revolution(s)",
        f"mesh frequency {out['mesh_frequency_hz']:.6g} Hz; "
        f"DTE mean {out['dte_mean']:.6g} m, p-p {out['dte_pp']:.6g} m",
    ]
    if with_healthy:
        lines.append(compare(out["healthy"], out))
    else:
        for k in ("rms", "peak_to_peak", "kurtosis", "crest_factor", "fm0", "fm4", "na4"):
            v = out.get(k)
            lines.append(f"  {k:<14}{'-' if v is None else format(v, '.6g')}")
    if "shooting_residual" in out:
        lines.append(
            f"shooting residual {out['shooting_residual']:.3e} (converged: {out['shooting_converged']})"
        )
    lines.append(
        f"wall {out['wall_s']:.3f} s, nfev {out['nfev']}, breakpoints {out['breakpoints']}, "
        f"contact events {out['contact_events']}"
    )
    return "\n".join(lines) + "\n"
