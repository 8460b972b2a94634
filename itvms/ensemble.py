"""Roughness ensembles: the I-TVMS over several Weierstrass–Mandelbrot realisations.

The rough surface of :mod:`itvms.contact.surface` is one realisation of a random process (Ausloos & Berman
1985; Yan & Komvopoulos 1998), drawn from ``surface.seed``. An ensemble of ``n`` realisations uses
the seeds ``surface.seed, surface.seed + 1, ..., surface.seed + n - 1`` and reports, for every
numerical figure of the :meth:`itvms.stiffness.StiffnessResult.summary`, the mean over the
realisations and the 5 % / 95 % empirical quantiles (:func:`numpy.percentile`, linear
interpolation between order statistics). The curves of the ensemble are the pointwise mean and
quantiles of the healthy and cracked curves.

Each realisation is an independent :func:`~itvms.stiffness.compute_stiffness`; they run in parallel
on a process pool. The result depends only on the seed list (each realisation is computed by the same
code from its own config; the quantiles are order statistics), so serial and parallel runs agree
exactly.

>>> from itvms import load_config
>>> from itvms.ensemble import run_ensemble
>>> ens = run_ensemble(load_config(), 16)                 # doctest: +SKIP
>>> ens.summary()["max_reduction_single_pct"]             # doctest: +SKIP
{'mean': ..., 'p05': ..., 'p95': ...}
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np

from itvms.config import Config
from itvms.errors import ConfigError
from itvms.pool import run_pool, worker_count
from itvms.stiffness import compute_stiffness, raw_table_curves, table_from_curves

__all__ = [
    "QUANTILES",
    "EnsembleResult",
    "band",
    "band_of_summaries",
    "ensemble_seeds",
    "ensemble_table",
    "realisation_config",
    "run_ensemble",
]

#: the band of an ensemble: 5 % and 95 % quantiles (percent)
QUANTILES: tuple[float, float] = (5.0, 95.0)


def ensemble_seeds(cfg: Config, n: int) -> tuple[int, ...]:
    """Seeds ``surface.seed ... surface.seed + n - 1`` of an ``n``-realisation ensemble.

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration.
    n : int
        Ensemble size, >= 1.

    Returns
    -------
    tuple of int
        The seeds.

    Raises
    ------
    ConfigError
        ``n`` < 1, or the last seed beyond the ``surface.seed`` range.
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ConfigError(f"--ensemble (number of roughness realisations) must be an integer >= 1; got {n!r}")
    s0 = int(cfg.surface.seed)
    if s0 + int(n) - 1 > 2**63 - 1:
        raise ConfigError(
            f"surface.seed + ensemble size - 1 must be <= 2**63 - 1; got surface.seed = {s0}, ensemble {n}"
        )
    return tuple(range(s0, s0 + int(n)))


def realisation_config(cfg: Config, seed: int) -> Config:
    """``cfg`` with ``surface.seed = seed`` (one realisation of the rough surface).

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration.
    seed : int
        Seed of the W–M surface phases.

    Returns
    -------
    itvms.config.Config
        The realisation's configuration.
    """
    return cfg.with_(surface={"seed": int(seed)})


def band(values, axis: int = 0) -> dict[str, Any]:
    """``{"mean", "p05", "p95"}`` of ``values`` along ``axis`` (floats for 1-D input, arrays otherwise).

    Parameters
    ----------
    values : array_like
        Realisations (any unit).
    axis : int
        Axis of the realisations.

    Returns
    -------
    dict
        ``{"mean", "p05", "p95"}`` in the unit of ``values``.
    """
    v = np.asarray(values, dtype=float)
    lo, hi = np.percentile(v, QUANTILES, axis=axis)
    mean = np.mean(v, axis=axis)
    if np.ndim(mean) == 0:
        return {"mean": float(mean), "p05": float(lo), "p95": float(hi)}
    return {"mean": mean, "p05": lo, "p95": hi}


def band_of_summaries(summaries: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The band of every numerical leaf of the summaries, in the same nesting.

    Strings (model label, angle gear) are left out; a list of numbers gives a list of bands; a key
    missing from some realisation (a figure that exists only for some surfaces) is left out.

    Parameters
    ----------
    summaries : sequence of mapping
        The stiffness summaries of the realisations.

    Returns
    -------
    dict
        The same nesting with a :func:`band` at every numerical leaf (units of the summaries).
    """
    first = summaries[0]
    out: dict[str, Any] = {}
    for k, v in first.items():
        got = [s.get(k) for s in summaries]
        if any(x is None for x in got):
            continue
        vals: list[Any] = got
        if isinstance(v, Mapping):
            sub = band_of_summaries(vals)
            if sub:
                out[k] = sub
        elif isinstance(v, bool) or isinstance(v, str):
            continue
        elif isinstance(v, int | float | np.floating | np.integer):
            out[k] = band(vals)
        elif isinstance(v, list | tuple) and v and all(isinstance(x, int | float) for x in v):
            if all(len(x) == len(v) for x in vals):
                out[k] = [band([x[i] for x in vals]) for i in range(len(v))]
    return out


def _realise(job: tuple[Config, bool, tuple[float, ...] | None]) -> dict[str, Any]:
    """One realisation (the process-pool work item): summary and curves as plain data."""
    cfg, table, loads = job
    res = compute_stiffness(cfg)
    out = {
        "seed": int(cfg.surface.seed),
        "summary": res.summary(),
        "angle": np.asarray(res.cracked.angle, dtype=float),
        "k_healthy": np.asarray(res.healthy.k, dtype=float),
        "k_cracked": np.asarray(res.cracked.k, dtype=float),
    }
    if table and loads:
        # the load axis of the table: one curve per load and per stiffness (cracked, healthy)
        out["k_table_cracked"] = raw_table_curves(cfg, loads_N=loads)[1]
        out["k_table_healthy"] = raw_table_curves(cfg, healthy=True, loads_N=loads)[1]
    return out


@dataclass(frozen=True)
class EnsembleResult:
    """Ensemble of roughness realisations of one configuration.

    Attributes
    ----------
    cfg : Config
        The configuration (its ``surface.seed`` is the first seed).
    seeds : tuple of int
    summaries : tuple of dict
        The :meth:`~itvms.stiffness.StiffnessResult.summary` of each realisation, in seed order.
    angle : ndarray, shape (M,)
        Angle of the cracked gear, rad (the same for every realisation).
    k_healthy, k_cracked : ndarray, shape (n, M)
        Curves of each realisation, N/m.
    k_table : mapping, optional
        ``{"cracked", "healthy"}`` raw table curves per realisation, shape (n, n_loads, M), and
        ``"loads_N"`` (the load axis, N), when a load axis was requested.
    wall_s : float
        Wall time of the realisations, s.
    workers : int
        Processes used (1 = serial, in this process).
    """

    cfg: Config
    seeds: tuple[int, ...]
    summaries: tuple[dict, ...]
    angle: np.ndarray
    k_healthy: np.ndarray
    k_cracked: np.ndarray
    k_table: Mapping[str, np.ndarray] | None = None
    wall_s: float = 0.0
    workers: int = 1

    @property
    def n(self) -> int:
        return len(self.seeds)

    def curve_band(self, which: str = "cracked") -> dict[str, np.ndarray]:
        """Pointwise ``{"mean", "p05", "p95"}`` of the ``"cracked"`` or ``"healthy"`` curves (N/m)."""
        if which not in ("cracked", "healthy"):
            raise ValueError(f"which must be 'cracked' or 'healthy'; got {which!r}")
        return band(self.k_cracked if which == "cracked" else self.k_healthy)

    def summary(self) -> dict[str, Any]:
        """``{"n", "seeds", <summary figure>: {"mean", "p05", "p95"}, ...}`` (the `--json` ``ensemble``)."""
        return {"n": self.n, "seeds": list(self.seeds), **band_of_summaries(self.summaries)}


def run_ensemble(
    cfg: Config,
    n: int,
    *,
    workers: int | None = None,
    executor: Executor | None = None,
    table: bool = False,
    loads_N: Sequence[float] | None = None,
) -> EnsembleResult:
    """Compute the I-TVMS of ``n`` roughness realisations of ``cfg`` (seeds from ``surface.seed``).

    Parameters
    ----------
    cfg : Config
        The configuration; only ``surface.seed`` changes between realisations.
    n : int
        Ensemble size (>= 1).
    workers : int, optional
        Processes of the default pool (default ``min(n, os.cpu_count())``); 1 = serial in this process.
    executor : concurrent.futures.Executor, optional
        Run the realisations there instead (not shut down here).
    table, loads_N
        Also compute the raw table curves over the load axis ``loads_N`` (N) of each realisation
        (for :func:`ensemble_table`); without a load axis the table curve is the cracked/healthy curve.

    Returns
    -------
    EnsembleResult
        The seeds, summaries and curves (k in N/m over the angle in rad) of the realisations.
    """
    if not isinstance(cfg, Config):
        raise TypeError(f"run_ensemble needs a Config (it sets surface.seed); got {type(cfg).__name__}")
    seeds = ensemble_seeds(cfg, n)
    loads = tuple(float(F) for F in loads_N) if loads_N else None
    jobs = [(realisation_config(cfg, s), bool(table), loads) for s in seeds]
    nw = worker_count(workers, len(seeds))
    t0 = time.perf_counter()
    outs = run_pool(_realise, jobs, workers=nw, executor=executor)
    wall = time.perf_counter() - t0
    angle = outs[0]["angle"]
    for o in outs[1:]:
        if o["angle"].shape != angle.shape or not np.array_equal(o["angle"], angle):
            raise RuntimeError("ensemble realisations have different angle grids")  # pragma: no cover
    k_table = None
    if table and loads:
        k_table = {w: np.stack([o[f"k_table_{w}"] for o in outs]) for w in ("cracked", "healthy")}
        k_table["loads_N"] = np.asarray(loads, dtype=float)
    return EnsembleResult(
        cfg,
        seeds,
        tuple(o["summary"] for o in outs),
        angle,
        np.stack([o["k_healthy"] for o in outs]),
        np.stack([o["k_cracked"] for o in outs]),
        k_table,
        wall,
        1 if executor is None and nw == 1 else nw,
    )


def ensemble_table(
    ens: EnsembleResult,
    *,
    healthy: bool = False,
    regularise_deg: float | None = None,
):
    """Stiffness table whose k is the ensemble mean curve (per load), the band in ``metadata["ensemble"]``.

    ``metadata["ensemble"]`` holds ``n``, ``seeds``, ``k`` (what the table's k is), the band of the
    revolution-mean stiffness ``mean_k_N_per_m`` and the largest pointwise half-width of the 5–95 %
    band relative to the mean ``max_band_halfwidth_pct`` (both over the curves stored in the table),
    and the band of every summary figure (``summary``), see :meth:`EnsembleResult.summary`.

    Parameters
    ----------
    ens : EnsembleResult
        The ensemble (computed with ``table=True``).
    healthy : bool
        The healthy curves instead of the cracked ones.
    regularise_deg : float, optional
        Regularisation width, deg (default: the configuration's).

    Returns
    -------
    itvms.table.StiffnessTable
        The mean-curve table (k in N/m).
    """
    which = "healthy" if healthy else "cracked"
    if ens.k_table is not None:
        per = ens.k_table[which]  # (n, n_loads, M)
        loads = tuple(float(F) for F in ens.k_table["loads_N"])
    else:
        per = ens.k_healthy if healthy else ens.k_cracked  # (n, M)
        loads = None
    k_mean = np.mean(per, axis=0)
    lo, hi = np.percentile(per, QUANTILES, axis=0)
    half = 0.5 * (hi - lo) / k_mean * 100.0
    means = np.mean(per, axis=-1)  # revolution mean of each realisation (per load)
    mb = band(means.reshape(ens.n, -1))
    meta_ens = {
        "n": ens.n,
        "seeds": list(ens.seeds),
        "k": "pointwise mean over the realisations (seeds surface.seed ... surface.seed + n - 1)",
        "quantiles_pct": list(QUANTILES),
        "mean_k_N_per_m": {k: np.atleast_1d(v).tolist() for k, v in mb.items()},
        "max_band_halfwidth_pct": float(np.max(half)),
        "summary": {k: v for k, v in ens.summary().items() if k not in ("n", "seeds")},
    }
    return table_from_curves(
        realisation_config(ens.cfg, ens.seeds[0]),
        k_mean,
        healthy=healthy,
        loads_N=loads,
        regularise_deg=regularise_deg,
        extra_metadata={"ensemble": meta_ens},
    )
