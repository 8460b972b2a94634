"""``itvms simulate``: run the vibration model on a stiffness table and print the diagnostics.

:mod:`itvms.app.cli` owns ``--config FILE``, ``--table FILE`` and ``--set k=v`` and builds the
table; this module adds the simulate-specific options and runs::

    itvms simulate [--config FILE] [--table FILE] [--set dynamics.model=1dof ...]
                   [--duration S] [--rate HZ] [--json] [--mcap FILE] [--rrd FILE] [--plot FILE]
                   [--ramp RPM0:RPM1] [--spectrogram FILE]

The work is :func:`itvms.pipeline.simulation.simulate_case`; this module parses and prints. Errors
(:class:`itvms.errors.ItvmsError` subclasses) propagate to the caller, which prints them.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from dynamics.diagnostics import compare
from dynamics.indicators import names
from itvms.app import messages
from itvms.config import parse_speed_ramp
from itvms.errors import ConfigError
from itvms.pipeline.simulation import indicator_values, simulate_case

__all__ = ["add_arguments", "run"]


#: indicators printed by the text output (registry order, without the DTE ones)
TEXT_INDICATORS = names(("record", "tsa"))


class _RampAction(argparse.Action):
    """``--ramp RPM0:RPM1`` sets ``operating.speed_rpm = RPM0`` and ``dynamics.ramp_end_rpm = RPM1``
    (appended to the ``--set`` overrides, so the table and the run see the start speed)."""

    def __call__(self, parser, namespace, values, option_string=None):
        try:
            rpm0, rpm1 = parse_speed_ramp(values, "--ramp")
        except ConfigError as exc:
            raise argparse.ArgumentError(self, str(exc)) from None
        setattr(namespace, self.dest, (rpm0, rpm1))
        overrides = list(getattr(namespace, "overrides", None) or [])
        overrides += [f"operating.speed_rpm={rpm0!r}", f"dynamics.ramp_end_rpm={rpm1!r}"]
        namespace.overrides = overrides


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
    parser.add_argument(
        "--ramp",
        action=_RampAction,
        metavar="RPM0:RPM1",
        default=None,
        help="run-up: the pinion speed rises linearly from RPM0 to RPM1 over the recorded duration "
        "(sets operating.speed_rpm and dynamics.ramp_end_rpm)",
    )
    parser.add_argument(
        "--spectrogram",
        metavar="FILE",
        default=None,
        help="save the spectrogram of the vibration signal (mesh orders, natural frequencies) to FILE",
    )


def run(args: argparse.Namespace, cfg, table, table_healthy=None) -> int:
    """Run ``itvms simulate`` (:func:`itvms.pipeline.simulation.simulate_case`) and print its
    diagnostics; returns the exit code (0).

    Parameters
    ----------
    args : argparse.Namespace
        With the options of :func:`add_arguments`.
    cfg : itvms.config.Config
        Run configuration (its dynamics settings and operating point are used).
    table : itvms.table.StiffnessTable
        Mesh stiffness of the (cracked) pair.
    table_healthy : StiffnessTable, optional
        Healthy pair; when given it is simulated with the same settings and the indicators are
        printed side by side (JSON: key ``"healthy"``).

    Returns
    -------
    int
        The exit code, 0.
    """
    kw: dict[str, Any] = {}
    if getattr(args, "duration", None) is not None:
        kw["duration_s"] = args.duration
    if getattr(args, "rate", None) is not None:
        kw["rate_hz"] = args.rate
    out = simulate_case(
        cfg,
        table,
        table_healthy,
        options=kw,
        mcap=getattr(args, "mcap", None),
        rrd=getattr(args, "rrd", None),
        plot=getattr(args, "plot", None),
        spectrogram=getattr(args, "spectrogram", None),
    )
    out["warnings"] = messages.collected()
    if getattr(args, "json", False):
        sys.stdout.write(json.dumps(out, allow_nan=False, sort_keys=False) + "\n")
    else:
        text = _text(out, "healthy" in out)
        if "ramp" in out:
            r = out["ramp"]
            text += f"run-up {r['start_rpm']:.6g} -> {r['end_rpm']:.6g} rpm over {r['duration_s']:g} s\n"
        sys.stdout.write(text)
    return 0


def _text(out: dict[str, Any], with_healthy: bool) -> str:
    ind = out["indicators"]
    dte_mean, dte_pp = ind["dte_mean"]["value"], ind["dte_pp"]["value"]
    m = out["measurement"]
    aa = m["antialias"]
    bg = m["background"]
    noise = (
        f"SNR {bg['snr_dB']:g} dB"
        if "snr_dB" in bg
        else f"{bg['total_density_m_s2_rtHz']:.3g} (m/s^2)/sqrt(Hz)"
    )
    lines = [
        f"model {out['model']} ({out['method']}, rtol {out['rtol']:g}), {out['duration_s']:g} s at "
        f"{out['rate_hz']:g} Hz, {out['revolutions']} revolution(s) x {out['points_per_revolution']} points",
        f"mesh frequency {out['mesh_frequency_hz']:.6g} Hz; DTE mean {_g(dte_mean)} m, p-p {_g(dte_pp)} m",
        f"measured {out['signal']}: {aa['internal_rate_hz']:g} Hz internal -> anti-alias FIR ({aa['taps']} taps, "
        f"{aa['achieved_attenuation_db']:.1f} dB from {aa['stopband_hz']:g} Hz) -> {out['rate_hz']:g} Hz; "
        f"background {noise} ({m['noise_rms_m_s2']:.3g} m/s^2 rms); range +-{m['range_m_s2']:.4g} m/s^2",
        f"indicators of the measured {out['signal']} ({out['signal_unit']}): rms and peak_to_peak in "
        f"{out['signal_unit']}, the others dimensionless",
    ]
    keys = TEXT_INDICATORS
    if with_healthy:
        lines.append(compare(indicator_values(out["healthy"]["indicators"]), indicator_values(ind), keys))
    else:
        for k in keys:
            lines.append(f"  {k:<22}{_g(ind[k]['value'])}")
    ideal = out["ideal_indicators"]
    shown = [k for k in keys if "undefined" not in ideal[k]]
    undefined = [k for k in keys if "undefined" in ideal[k]]
    lines.append(
        f"ideal (noiseless, point-sampled) {out['signal']}: "
        + ", ".join(f"{k} {_g(ideal[k]['value'])}" for k in shown)
        + (f"; {'/'.join(undefined)} undefined without a background" if undefined else "")
    )
    if "shooting_residual" in out:
        lines.append(
            f"shooting residual {out['shooting_residual']:.3e} (converged: {out['shooting_converged']})"
        )
    lines.append(
        f"wall {out['wall_s']:.3f} s, nfev {out['nfev']}, breakpoints {out['breakpoints']}, "
        f"contact events {out['contact_events']}"
    )
    return "\n".join(lines) + "\n"


def _g(v: Any) -> str:
    return "-" if v is None else format(v, ".6g")
