"""Work of one sweep task, run in a worker process (pool or Dask): build a table, simulate one case,
or simulate a batch of cases together (:func:`run_case_batch`, :mod:`dynamics.batch`).

The functions take and return plain data (dicts, the table object, numpy arrays), so they pickle to
any engine, and are deterministic: the same input gives bitwise the same output on any worker.
"""

from __future__ import annotations

import hashlib
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.acquisition import SensorChain
from dynamics.batch import simulate_batch
from dynamics.diagnostics import spectrum
from dynamics.engines import resolve_engine
from dynamics.indicators import names, order_amplitudes, order_columns
from dynamics.integrate import simulate
from dynamics.logs import write_mcap, write_rrd
from dynamics.models import make_model
from dynamics.monitoring import ideal_tsa
from dynamics.run import RunSettings
from itvms.assembly import assemble
from itvms.config import Config, apply_dict, config_to_dict
from itvms.errors import ItvmsError, StorageError
from itvms.pipeline.guards import check_record
from itvms.pipeline.simulation import chain_for, finite_or_none, log_metadata, params_for
from itvms.stiffness import build_table

__all__ = [
    "build_case_table",
    "run_case",
    "run_case_batch",
    "batch_group",
    "INDICATORS",
    "indicator_columns",
    "sweep_chain",
]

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

    Returns ``(table, None, warnings, seconds)`` or ``(None, "ErrorType: message", warnings, seconds)``
    when the physics refuses the configuration (an :class:`~itvms.errors.ItvmsError`); ``seconds``:
    the wall time of the build.
    """

    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            table = build_table(_config(stiffness_config))
            err = None
        except ItvmsError as exc:
            table, err = None, f"{type(exc).__name__}: {exc}"
    return table, err, sorted({warning_text(w.message) for w in caught}), time.perf_counter() - t0


def warning_text(message: Any) -> str:
    """A warning as one entry of the ``warnings`` column (entries joined by ``"; "``): its own ``"; "``
    become ``", "`` so the column splits back into whole warnings."""
    return str(message).replace("; ", ", ")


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


def _setup(payload: dict[str, Any], table):
    """``(cfg, params, chain, options)`` of a case: its configuration, dynamics parameters, measurement
    chain and the keyword arguments of :func:`dynamics.integrate.simulate`."""
    s = payload["settings"]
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
    return cfg, params, chain, options


def _evaluate(payload, table, cfg, params, chain, result, row: dict[str, Any]):
    """Fill ``row`` with the indicators of a simulated case; returns ``(spectrum, chain record)``."""
    s = payload["settings"]
    rep = result.report(chain, payload["key"])
    name, fs, z = rep.measurement.signal, float(result.info["rate_hz"]), params.z_a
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
        natural_frequencies_hz=[float(f) for f in make_model(params, table).natural_frequencies() if f > 1.0],
    )
    for c in indicator_columns(H, J):
        row[c] = finite_or_none(measured[c])
        row[f"{c}_ideal"] = finite_or_none(ideal[c])
    chain_record = finite_or_none(rep.measurement.chain)
    f, A = spectrum(rep.measurement.x, fs)
    _, A0 = spectrum(result[name], fs)
    spec_out = {"f_hz": f.astype(np.float32), "amp": A.astype(np.float32), "amp_ideal": A0.astype(np.float32)}
    if s["logs"] and payload.get("logs_dir"):
        _write_logs(Path(payload["logs_dir"]), payload["case_id"], result, table, cfg)
    return spec_out, chain_record


def run_case(
    payload: dict[str, Any], table, *, _result=None, _shared: tuple = (), _wall: float = 0.0
) -> dict[str, Any]:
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
        chain's record, :attr:`dynamics.acquisition.Measurement.chain`, or None on error), ``timing``
        (``dynamics_s``, ``indicators_s``: wall times of the simulation, its share of a batch, and of
        the diagnostics; None on error). An :class:`~itvms.errors.ItvmsError` of the case is its
        ``error`` (``status = "error"``).

    Raises
    ------
    StorageError
        Its logs could not be written (full device, read-only ...): not a result of the case.
    """
    wall0 = time.perf_counter()
    row: dict[str, Any] = {"status": "ok", "error": None}
    spec_out = None
    chain_record = None
    timing = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            cfg, params, chain, options = _setup(payload, table)
            result = simulate(table, params, **options) if _result is None else _result
            t_dyn = time.perf_counter() - wall0 + _wall
            t1 = time.perf_counter()
            spec_out, chain_record = _evaluate(payload, table, cfg, params, chain, result, row)
            timing = {"dynamics_s": t_dyn, "indicators_s": time.perf_counter() - t1}
        except StorageError:
            raise  # the disk (its logs), not the case: no result (itvms.app.sweep_faults)
        except ItvmsError as exc:
            row.update(status="error", error=f"{type(exc).__name__}: {exc}")
    texts = {warning_text(w.message) for w in (*caught, *_shared)}
    row["warnings"] = "; ".join(sorted(texts)) or None
    row["wall_s"] = time.perf_counter() - wall0 + _wall
    return {"row": row, "spectrum": spec_out, "measurement": chain_record, "timing": timing}


def batch_group(cfg: Config) -> str | None:
    """What cases must share to run as one batch (:mod:`dynamics.batch`): the configuration without
    the crack, the roughness seed and the tip relief (what changes only the stiffness table and its
    displacement excitation: a crack-depth series, ensemble members, healthy + cracked, a series of
    relief amounts). None: the case runs alone (backlash, a run-up, shooting,
    another engine than the compiled DOP853). The batch itself checks the models
    (:func:`dynamics.batch.batch_reason`) and runs its cases one at a time when they do not fit."""
    d = cfg.dynamics
    if d.backlash_um > 0.0 or d.ramp_end_rpm > 0.0 or d.shooting:
        return None
    if resolve_engine(d.engine, d.method) != "dop853":
        return None
    c = config_to_dict(cfg)
    c.pop("crack", None)
    c.pop("modification", None)
    c.get("surface", {}).pop("seed", None)
    return hashlib.sha256(repr(sorted((k, repr(v)) for k, v in c.items())).encode()).hexdigest()


def run_case_batch(payloads: list[dict[str, Any]], tables: list) -> list[dict[str, Any]]:
    """:func:`run_case` of cases with one :func:`batch_group`, their dynamics integrated together
    (:func:`dynamics.batch.simulate_batch`; results equal to one-at-a-time within the solver tolerance).
    A failure of the batch reruns the cases one at a time (each then reports its own error)."""
    wall0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            setups = [_setup(p, t) for p, t in zip(payloads, tables, strict=True)]
            options = setups[0][3]
            results = simulate_batch(tables, [x[1] for x in setups], **options)
        except ItvmsError:
            return [run_case(p, t) for p, t in zip(payloads, tables, strict=True)]
    wall = (time.perf_counter() - wall0) / len(payloads)
    return [
        run_case(p, t, _result=r, _shared=tuple(caught), _wall=wall)
        for p, t, r in zip(payloads, tables, results, strict=True)
    ]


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
