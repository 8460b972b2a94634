"""The logs of a run in one call: every case (healthy, cracked) with its diagnostic views in ONE MCAP
file (+ layout) and ONE rerun recording, as the commands write them."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dynamics.logs._common import LogError
from dynamics.logs.mcap_file import package_version
from dynamics.logs.mcap_writer import write_recording_mcap
from dynamics.logs.partials import warn_partials
from dynamics.logs.recording import Recording, describe_run, make_case, make_recording
from dynamics.logs.rerun_writer import write_recording_rrd
from dynamics.logs.views import views_of_result

__all__ = ["RunCase", "run_recording", "write_run_logs", "describe_run", "measurement_chain"]


@dataclass(frozen=True, eq=False)
class RunCase:
    """One simulated case of a run: its name, :class:`~dynamics.result.SimulationResult`, stiffness table,
    log metadata and the cracked tooth's meshing interval (deg of the angle gear; ``None`` if healthy)."""

    name: str
    result: Any
    table: Any = None
    metadata: Mapping[str, Any] | None = None
    crack_window_deg: tuple[float, float] | None = None


def run_recording(
    cases: Sequence[RunCase],
    *,
    description: Sequence[tuple[str, str]] = (),
    start_epoch_ns: int | None = None,
    title: str = "itvms run",
) -> Recording:
    """The :class:`~dynamics.logs.recording.Recording` of the cases, with their diagnostic views.

    The first case is the reference of ΔDTE: give the healthy pair first.

    Parameters
    ----------
    cases : sequence of RunCase
        The runs (the reference first).
    description : sequence of (str, str)
        Lines describing the run.
    start_epoch_ns : int, optional
        Start of the record, ns since 1970.
    title : str
        Title of the recording.

    Returns
    -------
    Recording
        The recording (signals in display units, views).
    """
    logs = []
    for c in cases:
        r = c.result
        views = views_of_result(r, c.table, crack_window_deg=c.crack_window_deg, key=c.name)
        md = dict(c.metadata) if c.metadata is not None else r.metadata()
        logs.append(
            make_case(c.name, r.t, r.signals(), md, table=c.table, groups=r.signal_groups(), views=views)
        )
    lines = list(description) + _indicator_lines(logs)
    return make_recording(logs, description=lines, start_epoch_ns=start_epoch_ns, title=title)


def _indicator_lines(logs) -> list[tuple[str, str]]:
    """The record's indicators of each case (the numbers of the run summary) and its constant signals."""
    lines = []
    for c in logs:
        v = c.views
        if v is not None and v.record:
            r = v.record
            vals = ", ".join(
                f"{k.upper()} {r[k]:.4g}"
                for k in ("fm4", "na4", "kurtosis")
                if isinstance(r.get(k), int | float)
            )
            lines.append(
                (
                    f"{c.name} indicators",
                    f"{vals} ({v.signal}, whole record, {r.get('revolutions', 0)} revolutions)",
                )
            )
        if c.zero:
            const = ", ".join(f"{n} = {z['value']} {z['unit']}" for n, z in c.zero.items())
            lines.append((f"{c.name} constant signals (not plotted)", const))
    return lines


def measurement_chain(result: Any) -> str:
    """How the vibration signal of ``result`` was obtained (signal, sensor, rate, noise, filter).

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The simulation.

    Returns
    -------
    str
        The description.
    """
    from dynamics.result import SIGNAL_CATALOGUE

    sensor = getattr(result, "sensor", None)
    name = sensor.signal_for(result.params.model) if sensor is not None else result.vibration_signal
    label = SIGNAL_CATALOGUE.get(name, ("", "", "", name))[3]
    if sensor is None:
        return (
            f"{label} [{result.unit(name)}], simulated, sampled at {result.rate_hz:g} Hz; no sensor noise, "
            "no anti-alias filter (the indicators of a noiseless healthy pair measure integration error)"
        )
    d = sensor.describe(result.rate_hz)
    aa, bg = d["antialias"], d["background"]
    noise = (
        f"SNR {bg['snr_dB']:g} dB"
        if "snr_dB" in bg
        else f"background {bg['total_density_m_s2_rtHz']:.3g} (m/s^2)/rtHz ({bg['rms_m_s2']:.3g} m/s^2 rms)"
    )
    return (
        f"{label} [{result.unit(name)}], measured: internal {aa['internal_rate_hz']:g} Hz, anti-alias FIR "
        f"{aa['taps']} taps ({aa['achieved_attenuation_db']:.0f} dB from {aa['stopband_hz']:g} Hz), "
        f"DAQ {result.rate_hz:g} Hz, {noise}, {d['adc_bits']}-bit ADC, order-tracked TSA"
    )


def write_run_logs(
    cases: Sequence[RunCase],
    *,
    mcap: str | os.PathLike | None = None,
    rrd: str | os.PathLike | None = None,
    config: Mapping[str, Any] | None = None,
    baseline: Mapping[str, Any] | None = None,
    description: Sequence[tuple[str, str]] = (),
    start_epoch_ns: int | None = None,
    title: str = "itvms run",
    encoding: str = "cdr",
) -> dict[str, Path]:
    """Write the cases of a run to one MCAP file (with its layout) and/or one ``.rrd`` recording.

    Before writing, left-over partial files in the output directories are named in a
    :class:`~dynamics.logs.partials.PartialFileWarning`; the writes remove the stale ones of their
    own targets.

    Parameters
    ----------
    cases : sequence of RunCase
        Healthy first (the reference of ΔDTE), then the cracked pair.
    mcap, rrd : str or Path, optional
        Output files (``None``: not written).
    config, baseline : dict, optional
        Configuration records ``{section: {key: value}}`` of the run and of the built-in baseline: the
        description names the case keys and the keys that differ.
    description : sequence of (str, str)
        Further description lines.
    start_epoch_ns : int or None
        Wall-clock start of the run, ns since 1970 (``None``: now): log time = start + simulated time.
    title : str
        Recording name.
    encoding : {"cdr", "json"}
        MCAP message encoding.

    Returns
    -------
    dict[str, Path]
        ``{"mcap": path, "rrd": path}`` of the files written.
    """
    if mcap is None and rrd is None:
        raise LogError("write_run_logs needs mcap=... or rrd=...; got neither")
    if not cases:
        raise LogError("write_run_logs needs at least one case; got none")
    dirs = sorted({Path(p).parent for p in (mcap, rrd) if p is not None})
    warn_partials(*dirs)
    lines = describe_run(
        config, baseline, version=package_version(), measurement=measurement_chain(cases[-1].result)
    )
    rec = run_recording(cases, description=[*lines, *description], start_epoch_ns=start_epoch_ns, title=title)
    out: dict[str, Path] = {}
    if mcap is not None:
        out["mcap"] = write_recording_mcap(mcap, rec, encoding=encoding)
    if rrd is not None:
        out["rrd"] = write_recording_rrd(rrd, rec)
    return out
