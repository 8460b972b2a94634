"""Work of one sweep task, run in a worker process (pool or Dask): build a table, simulate one case.

Both functions take and return plain data (dicts, the table object, numpy arrays), so they pickle to
any engine, and both are deterministic: the same input gives bitwise the same output on any worker.
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.acquisition import SensorChain
from dynamics.diagnostics import spectrum
from dynamics.indicators import names, order_amplitudes, order_columns
from dynamics.integrate import simulate
from dynamics.logs import write_mcap, write_rrd
from dynamics.models import make_model
from dynamics.monitoring import ideal_tsa
from dynamics.run import RunSettings
from itvms.assembly import assemble
from itvms.config import Config, apply_dict
from itvms.errors import ItvmsError
from itvms.pipeline.guards import check_record
from itvms.pipeline.simulation import chain_for, finite_or_none, log_metadata, params_for
from itvms.stiffness import build_table

__all__ = ["build_case_table", "run_case", "INDICATORS", "indicator_columns", "sweep_chain"]

#: indicators of the vibration signal written per case, measured and ideal (the registry's)
INDICATORS = names(("record", "tsa"))


def indicator_columns(harmonics: int, sidebands: int) -> list[str]:
    """Names of the measured columns (each with an ``_ideal`` twin): the registry's indicators and the
    mesh-harmonic and sideband amplitudes of the TSA."""
    return list(INDICATORS) + order_columns(harmonics, sidebands)


def _config(nested: dict[str, Any]) -> Config:
    return apply_dict(Config(), nested)


def _params(table, cfg: Config):
    """Dynamics parameters of a case (through the assembly, as ``itvms simulate``)."""
    return params_for(table, cfg)


def build_case_table(stiffness_config: dict[str, Any]):
    """The stiffness table of a canonical stiffness configuration (:func:`itvms.config.table_config`).

    Returns ``(table, None, warnings)`` or ``(None, "ErrorType: message", warnings)`` when the
    physics refuses the configuration (an :class:`~itvms.errors.ItvmsError`).
    """

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            table = build_table(_config(stiffness_config))
            err = None
        except ItvmsError as exc:
            table, err = None, f"{type(exc).__name__}: {exc}"
    return table, err, sorted({str(w.message) for w in caught})


def sweep_chain(chain: SensorChain, settings: dict[str, Any]) -> SensorChain:
    """The case's ``[sensor]`` chain with the ``[sweep] noise`` override of the settings applied:
    ``background`` False = no background; a noise model's SNR or floor replaces the densities."""
    n = settings.get("noise")
    if not settings.get("background", True):
        return chain.with_(noise_floor_m_s2_rtHz=0.0, machine_velocity_m_s=0.0, snr_dB=None)
    if n is None:
        return chain
    chain = chain.with_(seed=int(n.get("seed", 0)))
    if n.get("snr_db") is not None:
        return chain.with_(snr_dB=float(n["snr_db"]))
    return chain.with_(
        noise_floor_m_s2_rtHz=float(n["floor_m_s2_rtHz"]), machine_velocity_m_s=0.0, snr_dB=None
    )


def run_case(payload: dict[str, Any], table) -> dict[str, Any]:
    """Simulate one case and compute its diagnostics.

    Parameters
    ----------
    payload : dict
        ``case_id``, ``key`` (noise seed key), ``config`` (nested config dict), ``settings``
        (:meth:`SweepSettings.to_dict`), ``logs_dir`` (str or None).
    table : itvms.table.StiffnessTable

    Returns
    -------
    dict
        ``row`` (the Parquet columns of the case, without the grid keys) and ``spectrum``
        (``f_hz``, ``amp``, ``amp_ideal`` as float32 arrays, or None on error), ``measurement`` (the
        chain's record, :attr:`dynamics.acquisition.Measurement.chain`, or None on error).
    """
    wall0 = time.perf_counter()
    s = payload["settings"]
    row: dict[str, Any] = {"status": "ok", "error": None}
    spec_out = None
    chain_record = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            cfg = _config(payload["config"])
            a = assemble(cfg)
            params = _params(table, cfg)
            chain = sweep_chain(chain_for(cfg), s)
            options: dict[str, Any] = RunSettings.of(a.dynamics).kwargs() | {
                "duration_s": s["duration_s"],
                "sensor": chain,
            }
            if s["warmup_revs"] is not None:
                options["warmup_revs"] = s["warmup_revs"]
            result = simulate(table, params, **options)
            rep = result.report(chain, payload["key"])
            name, fs, z = rep.measurement.signal, float(a.dynamics["rate_hz"]), params.z_a
            H, J = s["harmonics"], s["sidebands"]
            measured = rep.indicators | order_amplitudes(rep.tsa if rep.revolutions.count else None, z, H, J)
            ideal = rep.ideal | order_amplitudes(ideal_tsa(result, name), z, H, J)
            check_record(result, rep.revolutions.count)
            dte = result["dte"]
            row.update(
                signal=name,
                revolutions=rep.revolutions.count,
                mesh_frequency_hz=params.mesh_frequency,
                shaft_frequency_hz=params.shaft_frequency,
                dte_pp=float(np.ptp(dte)),
                dte_mean=float(np.mean(dte)),
                nfev=int(result.info["nfev"]),
                # elastic modes only: the rigid-body rotation (0 Hz up to round-off) is no natural frequency
                natural_frequencies_hz=[
                    float(f) for f in make_model(params, table).natural_frequencies() if f > 1.0
                ],
            )
            for c in indicator_columns(H, J):
                row[c] = finite_or_none(measured[c])
                row[f"{c}_ideal"] = finite_or_none(ideal[c])
            chain_record = finite_or_none(rep.measurement.chain)
            f, A = spectrum(rep.measurement.x, fs)
            _, A0 = spectrum(result[name], fs)
            spec_out = {
                "f_hz": f.astype(np.float32),
                "amp": A.astype(np.float32),
                "amp_ideal": A0.astype(np.float32),
            }
            if s["logs"] and payload.get("logs_dir"):
                _write_logs(Path(payload["logs_dir"]), payload["case_id"], result, table, cfg)
        except ItvmsError as exc:
            row.update(status="error", error=f"{type(exc).__name__}: {exc}")
    row["warnings"] = "; ".join(sorted({str(w.message) for w in caught})) or None
    row["wall_s"] = time.perf_counter() - wall0
    return {"row": row, "spectrum": spec_out, "measurement": chain_record}


def _write_logs(directory: Path, case_id: str, result, table, cfg: Config) -> None:
    md = log_metadata(result, cfg)
    directory.mkdir(parents=True, exist_ok=True)
    groups = result.signal_groups()
    write_mcap(
        directory / f"{case_id}.mcap",
        result.t,
        result.signals(),
        md,
        table=table,
        case=case_id,
        groups=groups,
    )
    write_rrd(
        directory / f"{case_id}.rrd", result.t, result.signals(), md, table=table, case=case_id, groups=groups
    )
