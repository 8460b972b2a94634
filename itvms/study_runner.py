"""The worker of the parameter studies: grouped computation of the healthy and cracked curves of cases.

Cases that share a :func:`contact_key` (the configuration without its crack) share one contact model and
one healthy curve; a work item is a list of such cases and returns plain arrays, so it runs on any
:class:`concurrent.futures.Executor` (default: a process pool).
"""

from __future__ import annotations

import threading
import time
import warnings
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from itvms.assembly import assemble
from itvms.config import Config, CrackConfig
from itvms.docstrings import fill
from itvms.errors import CrackError
from itvms.mesh import build_mesh_model, mesh_stiffness
from itvms.pool import run_pool
from itvms.stiffness import contact_model_for

__all__ = [
    "CaseCurves",
    "compute_case",
    "compute_cases",
    "contact_key",
    "plan_groups",
    "run_jobs",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "cfgs_labels": """\
cfgs : sequence of Config
    The cases' configurations.
labels : sequence of str
    Their labels.""",
}


def contact_key(cfg: Config) -> Config:
    """``cfg`` without its crack (type ``none``, same cracked gear): what the healthy curve and the
    contact model depend on. Cases with equal keys share one contact model and one healthy curve.

    Parameters
    ----------
    cfg : itvms.config.Config
        A case's configuration.

    Returns
    -------
    contact_key : itvms.config.Config
        The key.
    """
    return replace(cfg, crack=CrackConfig(type="none", gear=cfg.crack.gear))


def compute_cases(jobs: Sequence[tuple[Config, str]]) -> list[dict[str, Any]]:
    """Healthy and cracked curves of cases that share a :func:`contact_key` (the executor's work item).

    This is :func:`itvms.stiffness.compute_stiffness` with the contact model (the costly part of the
    lubricated models: EHL solutions on a position x load grid) and the healthy curve computed once
    for the whole group; the contact model does not depend on the crack (the crack acts through the
    tooth compliance and the load sharing of :func:`itvms.mesh.mesh_stiffness`).

    Parameters
    ----------
    jobs : sequence of (Config, str)
        ``(case config, case label)`` pairs, all with the same :func:`contact_key`.

    Returns
    -------
    compute_cases : list of dict
        Per job: ``label``, ``angle`` (rad), ``k_healthy``, ``k_cracked`` (N/m), ``single``/``double``
        (bool masks over the cracked tooth's meshing interval), ``mesh_period`` (rad), ``model``,
        ``wall_s`` (wall time of the cracked curve: cracked-tooth compliance + load-shared mesh
        stiffness, s) and ``shared_s`` (contact model + healthy curve, shared by the group, s).
        A case whose crack the tooth model refuses (:class:`~itvms.errors.CrackError`, e.g. a crack
        leaving the tooth) gives ``{"label", "refused": message}`` instead.
    """
    if not jobs:
        return []
    key = contact_key(jobs[0][0])
    if any(contact_key(c) != key for c, _ in jobs):
        raise ValueError("compute_cases: the jobs of one group must share their contact key")
    # model-range warnings (e.g. the foundation fit extrapolated) go into the study output; the
    # warnings filters are process-global, so threads of one process record one group at a time
    with _RECORD_LOCK, warnings.catch_warnings(record=True) as shared_rec:
        warnings.simplefilter("always")
        return _compute_group(key, jobs, shared_rec)


_RECORD_LOCK = threading.Lock()


def _warning_texts(records) -> list[str]:
    """``"<Category>: <message>"`` of recorded warnings, first occurrence order, without repeats."""
    return list(dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in records))


def _compute_group(key: Config, jobs, shared_rec) -> list[dict[str, Any]]:
    ka = assemble(key)
    ppm = ka.model.points_per_mesh
    gear = ka.crack.gear
    t0 = time.perf_counter()
    pair = ka.pair()
    contact = contact_model_for(key)
    healthy = mesh_stiffness(
        build_mesh_model(pair, ka.material, ka.crack, ka.operating.torque, contact, relief=ka.modification),
        ppm,
        angle_gear=gear,
    )
    shared = time.perf_counter() - t0
    n_shared = len(shared_rec)
    out = []
    for cfg, label in jobs:
        t1 = time.perf_counter()
        a = assemble(cfg)
        start = len(shared_rec)
        try:
            model = build_mesh_model(
                a.pair(), a.material, a.crack, a.operating.torque, contact, relief=a.modification
            )
        except CrackError as exc:
            # a crack the tooth model does not cover (e.g. leaving the tooth): a refused row, not a crash
            out.append({"label": label, "refused": str(exc)})
            continue
        cracked = mesh_stiffness(model, ppm, angle_gear=gear)
        wall = time.perf_counter() - t1
        notes = _warning_texts([*shared_rec[:n_shared], *shared_rec[start:]])
        single, double = cracked.region_masks()
        out.append(
            {
                "label": label,
                "angle": np.asarray(cracked.angle, dtype=float),
                "k_healthy": np.asarray(healthy.k, dtype=float),
                "k_cracked": np.asarray(cracked.k, dtype=float),
                "single": np.asarray(single, dtype=bool),
                "double": np.asarray(double, dtype=bool),
                "mesh_period": float(cracked.mesh_period),
                "model": a.model.description,
                "wall_s": wall,
                "shared_s": shared,
                "warnings": notes,
            }
        )
    return out


def compute_case(cfg: Config, label: str = "") -> dict[str, Any]:
    """Curves of one case as plain arrays (:func:`compute_cases` of a one-job group).

    Parameters
    ----------
    cfg : itvms.config.Config
        The case's configuration.
    label : str
        Case label.

    Returns
    -------
    compute_case : dict
        Angle (rad), healthy and cracked k (N/m), region masks, wall times (s).
    """
    return compute_cases([(cfg, label)])[0]


@dataclass(frozen=True)
class CaseCurves:
    """Curves of one case (built in the parent from the worker's plain arrays)."""

    angle: np.ndarray  # (N,) rad, one revolution of the cracked gear
    k_healthy: np.ndarray  # (N,) N/m
    k_cracked: np.ndarray  # (N,) N/m
    single: np.ndarray  # (N,) bool
    double: np.ndarray  # (N,) bool
    mesh_period: float  # rad
    model: str
    wall_s: float  # cracked curve, s
    shared_s: float = 0.0  # contact model + healthy curve of the case's group, s
    warnings: tuple[str, ...] = ()  # model-range warnings of the case ("<Category>: <message>")

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> CaseCurves:
        return cls(
            d["angle"],
            d["k_healthy"],
            d["k_cracked"],
            d["single"],
            d["double"],
            float(d["mesh_period"]),
            str(d["model"]),
            float(d["wall_s"]),
            float(d.get("shared_s", 0.0)),
            tuple(d.get("warnings", ())),
        )

    @property
    def meshing_interval(self) -> float:
        """Angle during which the cracked tooth is in contact (end of its region masks), rad."""
        inside = self.single | self.double
        dth = float(self.angle[1] - self.angle[0])
        return float(self.angle[inside].max()) + dth

    @property
    def reduction_pct(self) -> np.ndarray:
        """(k_healthy - k_cracked) / k_healthy * 100 over the revolution."""
        return (self.k_healthy - self.k_cracked) / self.k_healthy * 100.0

    def region_stats(self) -> dict[str, float]:
        """Max reduction ratio (%), cracked mean and peak (N/m) in the single and double regions."""
        red = self.reduction_pct
        out = {}
        for reg, m in (("single", self.single), ("double", self.double)):
            out[f"max_reduction_{reg}_pct"] = float(np.max(red[m]))
            out[f"{reg}_mean"] = float(np.mean(self.k_cracked[m]))
            out[f"{reg}_peak"] = float(np.max(self.k_cracked[m]))
            out[f"healthy_{reg}_mean"] = float(np.mean(self.k_healthy[m]))
        return out


@fill(_DOC)
def plan_groups(
    cfgs: Sequence[Config], labels: Sequence[str], chunk: int | None = None
) -> list[list[tuple[Config, str]]]:
    """Work items: unique configs grouped by :func:`contact_key`, each group cut into chunks of ``chunk``.

    ``chunk=None`` (default) keeps whole groups: each contact model is built once, which is what counts
    with the integrated model (a contact map costs ~1-2 s, a cracked curve on it ~0.04 s). Smaller
    chunks spread a large group (the baseline's) over more workers at the price of rebuilding its
    contact model and healthy curve once per chunk. Items are returned biggest first.

    Parameters
    ----------
    %(cfgs_labels)s
    chunk : int, optional
        Most cases per item.

    Returns
    -------
    plan_groups : list of list of tuple
        The work items ``[(cfg, label), ...]``.
    """
    unique: dict[Config, str] = {}
    for c, lab in zip(cfgs, labels, strict=True):
        unique.setdefault(c, lab)
    groups: dict[Config, list[tuple[Config, str]]] = {}
    for c, lab in unique.items():
        groups.setdefault(contact_key(c), []).append((c, lab))
    items = []
    for g in groups.values():
        n = len(g) if chunk is None else max(1, int(chunk))
        items += [g[i : i + n] for i in range(0, len(g), n)]
    # biggest first: better packing on few workers
    return sorted(items, key=len, reverse=True)


@fill(_DOC)
def run_jobs(
    cfgs: Sequence[Config],
    labels: Sequence[str],
    executor: Executor | None,
    workers: int | None,
    desc: str,
    chunk: int | None = None,
) -> list[dict[str, Any]]:
    """Run :func:`compute_cases` over ``cfgs`` (deduplicated, grouped) on ``executor``; input order.

    Parameters
    ----------
    %(cfgs_labels)s
    executor : concurrent.futures.Executor or None
        Where to run (None: a process pool of :func:`itvms.pool.run_pool`).
    workers : int or None
        Worker count of that pool.
    desc : str
        Label of the progress bar.
    chunk : int, optional
        Most cases per work item.

    Returns
    -------
    run_jobs : list of dict
        The curves of every case (:func:`compute_case`), in input order.
    """
    items = plan_groups(cfgs, labels, chunk)
    outs = run_pool(compute_cases, items, workers=workers, executor=executor, desc=desc, weights=len)
    done: dict[Config, dict[str, Any]] = {}
    for it, out in zip(items, outs, strict=True):
        for (c, _), r in zip(it, out, strict=True):
            done[c] = r
    return [done[c] for c in cfgs]
