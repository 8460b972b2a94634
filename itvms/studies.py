"""Parameter studies of the paper's section 3 (Figs 10-19, Tables 2-6), for root and surface cracks.

Each study sweeps one parameter about the loaded configuration (the baseline: Table 1 gear pair,
crack depth 40 %, crack angle 45 deg, linear path, root-crack location 25 %, surface-crack location
20 %) for a root crack (panel a) and a surface crack (panel b), and writes

* ``<name>_curves.csv``: angle of the cracked gear (deg, one revolution) and, per case, the healthy
  and the cracked mesh stiffness (N/m), columns ``<crack type>:<case>:<healthy|cracked>``;
* ``<name>.png``: the two-panel figure (healthy in black, one line per case) over ~3 mesh periods
  around the cracked tooth's meshing interval;
* ``<name>_reduction.csv/.md``: the paper's Tables 2-4 quantities per case (maximal reduction ratio
  ``max((k_h - k_c)/k_h) * 100`` over the single- and double-tooth regions, region means and peaks);
* ``<name>_sensitivity.csv/.md``: Tables 5-6, the relative variation ``(k_high - k_low)/k_low * 100``
  of the region mean and peak between the two ends of the sweep (not for the crack-path study);
* ``path_comparison.csv/.md`` (crack-path study only): maximal difference linear vs parabolic and
  the wall time of each.

Independent cases run in parallel on any :class:`concurrent.futures.Executor` (default: a process
pool); the workers receive picklable ``(Config, label)`` pairs and return plain arrays. Identical
cases shared by several studies (the baseline) are computed once by :func:`run_all`.

>>> from itvms.config import Config, CrackConfig
>>> from itvms.studies import run_study
>>> res = run_study("depth", Config(), "out/studies")      # doctest: +SKIP
>>> res.tables["reduction"].column("max_reduction_single_pct")  # doctest: +SKIP
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from itvms.config import Config
from itvms.ensemble import ensemble_seeds, realisation_config
from itvms.errors import CrackError
from itvms.study_defs import (
    CRACK_TYPES,
    STUDIES,
    STUDY_NAMES,
    Case,
    StudyDef,
    build_cases,
    case_config,
    get_study,
)
from itvms.study_runner import CaseCurves, compute_case, compute_cases, contact_key, plan_groups, run_jobs
from itvms.study_tables import (
    BAND_COLUMNS,
    BAND_STATS,
    PATH_COLUMNS,
    REDUCTION_COLUMNS,
    SENSITIVITY_COLUMNS,
    Table,
    path_table,
    reduction_table,
    relative_variation,
    sensitivity_table,
)

__all__ = [
    "CRACK_TYPES",
    "STUDIES",
    "STUDY_NAMES",
    "Case",
    "CaseCurves",
    "StudyDef",
    "StudyResult",
    "Table",
    "build_cases",
    "case_config",
    "get_study",
    "mesh_window_deg",
    "relative_variation",
    "write_curves_csv",
    "REDUCTION_COLUMNS",
    "BAND_COLUMNS",
    "BAND_STATS",
    "SENSITIVITY_COLUMNS",
    "PATH_COLUMNS",
    "compute_case",
    "compute_cases",
    "contact_key",
    "plan_groups",
    "reduction_table",
    "sensitivity_table",
    "path_table",
    "run_study",
    "run_all",
    "with_files",
]


@dataclass(frozen=True)
class StudyResult:
    """Data of one study.

    Attributes
    ----------
    name : str
    cases : tuple of Case
    curves : mapping of ``Case.key`` to CaseCurves
    tables : mapping of table name (``"reduction"``, ``"sensitivity"``, ``"path"``) to Table
        (an ensemble study's ``curves`` are the mean curves over the realisations)
    model : str
        ``dry`` / ``lubricated`` / ``lubricated+rough``.
    files : tuple of Path
        Files written (empty when no output directory was given).
    """

    name: str
    cases: tuple[Case, ...]
    curves: Mapping[str, CaseCurves]
    tables: Mapping[str, Table]
    model: str = ""
    files: tuple[Path, ...] = field(default=())
    #: ``Case.key`` -> reason, for cases the tooth model refuses (no curves)
    refused: Mapping[str, str] = field(default_factory=dict)
    #: roughness seeds of an ensemble study (empty: the single surface of ``surface.seed``)
    seeds: tuple[int, ...] = ()
    #: ``Case.key`` -> the curves of each realisation (ensemble studies; ``curves`` holds their mean)
    realisations: Mapping[str, tuple[CaseCurves, ...]] = field(default_factory=dict)

    def case(self, crack_type: str, value: Any) -> CaseCurves:
        """Curves of the case with ``crack_type`` and swept ``value``."""
        for c in self.cases:
            if c.crack_type == crack_type and c.value == value:
                return self.curves[c.key]
        raise KeyError(f"no case {crack_type}/{value!r} in study {self.name}")


def _mean_curves(per: Sequence[CaseCurves]) -> CaseCurves:
    """Pointwise mean of the realisations of one case (masks and grid of the first; wall times summed)."""
    f = per[0]
    return CaseCurves(
        f.angle,
        np.mean([p.k_healthy for p in per], axis=0),
        np.mean([p.k_cracked for p in per], axis=0),
        f.single,
        f.double,
        f.mesh_period,
        f.model,
        float(sum(p.wall_s for p in per)),
        float(sum(p.shared_s for p in per)),
        tuple(dict.fromkeys(w for p in per for w in p.warnings)),
    )


def _assemble(
    study: StudyDef, cases: Sequence[Case], outs: Sequence[Mapping[str, Any]], seeds: Sequence[int] = ()
) -> StudyResult:
    """Build the result from the worker outputs (``len(seeds)`` per case, case-major, in an ensemble)."""
    n = max(len(seeds), 1)
    refused: dict[str, str] = {}
    curves: dict[str, CaseCurves] = {}
    real: dict[str, tuple[CaseCurves, ...]] = {}
    for i, c in enumerate(cases):
        mine = outs[i * n : (i + 1) * n]
        bad = [o["refused"] for o in mine if "refused" in o]
        if bad:
            refused[c.key] = bad[0]
            continue
        per = tuple(CaseCurves.from_dict(o) for o in mine)
        if seeds:
            real[c.key] = per
            curves[c.key] = _mean_curves(per)
        else:
            curves[c.key] = per[0]
    if not curves:
        raise CrackError(f"study {study.name}: every case is refused; first: {next(iter(refused.values()))}")
    models = sorted({cv.model for cv in curves.values()})
    model = "/".join(models)
    r = real if seeds else None
    tables = {"reduction": reduction_table(study, cases, curves, model, refused=refused, realisations=r)}
    if study.sensitivity:
        tables["sensitivity"] = sensitivity_table(study, cases, curves, model, realisations=r)
    if study.name == "path":
        tables["path"] = path_table(cases, curves, model)
    return StudyResult(study.name, tuple(cases), curves, tables, model, (), refused, tuple(seeds), real)


def _jobs(cases: Sequence[Case], seeds: Sequence[int], prefix: str = "") -> tuple[list[Config], list[str]]:
    """Configs and labels of the work: one per case, or one per case and seed (case-major)."""
    if not seeds:
        return [c.cfg for c in cases], [f"{prefix}{c.key}" for c in cases]
    cfgs = [realisation_config(c.cfg, s) for c in cases for s in seeds]
    labels = [f"{prefix}{c.key}:seed={s}" for c in cases for s in seeds]
    return cfgs, labels


def write_curves_csv(path: str | Path, result: StudyResult) -> Path:
    """``angle_deg`` + ``<type>:<case>:healthy`` and ``<type>:<case>:cracked`` columns (N/m).

    Parameters
    ----------
    path : path
        CSV file.
    result : StudyResult
        The study.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    ref = next(iter(result.curves.values()))
    cols, data = ["angle_deg"], [np.degrees(ref.angle)]
    for c in result.cases:
        if c.key not in result.curves:  # refused case
            continue
        cv = result.curves[c.key]
        if cv.angle.shape != ref.angle.shape or not np.allclose(cv.angle, ref.angle, rtol=0, atol=1e-12):
            raise ValueError(f"case {c.key} has a different angle grid (module/points_per_mesh changed z?)")
        cols += [f"{c.key}:healthy", f"{c.key}:cracked"]
        data += [cv.k_healthy, cv.k_cracked]
    path = Path(path)
    np.savetxt(path, np.column_stack(data), delimiter=",", header=",".join(cols), comments="", fmt="%.10g")
    return path


def with_files(result: StudyResult, files: Iterable[Path]) -> StudyResult:
    """The study result with the written ``files`` recorded.

    Parameters
    ----------
    result : StudyResult
        The study.
    files : iterable of pathlib.Path
        Its written files.

    Returns
    -------
    StudyResult
        A copy with ``files`` set.
    """
    return replace(result, files=tuple(files))


def run_study(
    name: str,
    cfg: Config,
    executor: Executor | None = None,
    *,
    workers: int | None = None,
    chunk: int | None = None,
    ensemble: int | None = None,
) -> StudyResult:
    """Run study ``name`` about the baseline ``cfg`` (computation only; :mod:`itvms.app.cmd_studies` writes the files).

    Parameters
    ----------
    name : str
        One of :data:`STUDIES` (the paper's :data:`STUDY_NAMES` and their variants).
    cfg : Config
        Baseline configuration (model flags, gear pair, crack defaults ...).
    executor : concurrent.futures.Executor, optional
        Where the cases run; default a process pool of :func:`itvms.pool.run_pool` (``workers`` processes)
        created and shut down here.
    workers : int, optional
        Worker count of the default executor.
    chunk : int, optional
        Most cases per work item (default: whole groups sharing a contact model, see :func:`plan_groups`).
    ensemble : int, optional
        Number of roughness realisations per case (seeds ``surface.seed ... + ensemble - 1``, see
        :mod:`itvms.ensemble`): the curves are their mean, the reduction table gets 5-95 % bands.

    Returns
    -------
    StudyResult
        Cases, curves (N/m over rad) and tables of the study.
    """
    study = get_study(name)
    cases = build_cases(name, cfg)
    seeds = ensemble_seeds(cfg, ensemble) if ensemble else ()
    cfgs, labels = _jobs(cases, seeds)
    outs = run_jobs(cfgs, labels, executor, workers, f"study {name}", chunk)
    return _assemble(study, cases, outs, seeds)


def run_all(
    cfg: Config,
    executor: Executor | None = None,
    *,
    workers: int | None = None,
    names: Sequence[str] = STUDY_NAMES,
    chunk: int | None = None,
    ensemble: int | None = None,
) -> dict[str, StudyResult]:
    """Run the studies ``names`` (default all) on one executor, computing shared cases once.

    Computation only; :func:`itvms.app.cmd_studies.run_all` also writes the files. ``ensemble`` as in
    :func:`run_study`.

    Parameters
    ----------
    cfg : itvms.config.Config
        Baseline configuration.
    executor : concurrent.futures.Executor, optional
        Where the cases run (default: a process pool made here).
    workers : int, optional
        Worker count of the default pool.
    names : sequence of str
        Studies to run.
    chunk : int, optional
        Most cases per work item.
    ensemble : int, optional
        Roughness realisations per case.

    Returns
    -------
    dict
        ``{name: StudyResult}``.
    """
    studies = [get_study(n) for n in names]
    per = [build_cases(s.name, cfg) for s in studies]
    seeds = ensemble_seeds(cfg, ensemble) if ensemble else ()
    cfgs: list[Config] = []
    labels: list[str] = []
    for s, cs in zip(studies, per, strict=True):
        c_, l_ = _jobs(cs, seeds, f"{s.name}:")
        cfgs += c_
        labels += l_
    outs = run_jobs(cfgs, labels, executor, workers, "studies", chunk)
    results: dict[str, StudyResult] = {}
    i = 0
    n = max(len(seeds), 1)
    for s, cs in zip(studies, per, strict=True):
        results[s.name] = _assemble(s, cs, outs[i : i + n * len(cs)], seeds)
        i += n * len(cs)
    return results


def mesh_window_deg(curves: CaseCurves, periods: float = 3.0) -> tuple[float, float]:
    """Plot window (deg) of ``periods`` mesh periods centred on the cracked tooth's meshing interval.

    Parameters
    ----------
    curves : CaseCurves
        Curves of a case (mesh period, meshing interval).
    periods : float
        Mesh periods shown.

    Returns
    -------
    tuple of float
        ``(start, end)``, deg.
    """
    T = math.degrees(curves.mesh_period)
    mid = 0.5 * math.degrees(curves.meshing_interval)
    return (mid - 0.5 * periods * T, mid + 0.5 * periods * T)
