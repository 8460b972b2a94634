"""The tables of the parameter studies: the paper's Tables 2-4 (reduction ratios), Tables 5-6
(relative variation between the sweep ends) and the Fig. 10 crack-path comparison, as CSV and Markdown."""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from itvms.atomic import atomic_write
from itvms.docstrings import fill
from itvms.ensemble import QUANTILES
from itvms.study_defs import CRACK_TYPES, Case, StudyDef
from itvms.study_runner import CaseCurves

__all__ = [
    "Table",
    "REDUCTION_COLUMNS",
    "BAND_COLUMNS",
    "BAND_STATS",
    "SENSITIVITY_COLUMNS",
    "PATH_COLUMNS",
    "STAT_KEYS",
    "relative_variation",
    "reduction_table",
    "sensitivity_table",
    "path_table",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "study_cases_curves_model": """\
study : StudyDef
    The study.
cases : sequence of Case
    The study's cases.
curves : mapping
    ``{case id: CaseCurves}`` (N/m).
model : str
    Model label.""",
}


@dataclass(frozen=True)
class Table:
    """A small table: column names, rows of values, a title (written as CSV and Markdown)."""

    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple[Any, ...], ...]

    def column(self, name: str) -> list[Any]:
        """Values of column ``name``."""
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def records(self) -> list[dict[str, Any]]:
        """Rows as dicts."""
        return [dict(zip(self.columns, r, strict=True)) for r in self.rows]

    def select(self, **match: Any) -> list[dict[str, Any]]:
        """Rows (as dicts) whose columns equal every ``match`` value."""
        return [r for r in self.records() if all(r[k] == v for k, v in match.items())]

    def to_csv(self, path: str | Path) -> Path:
        path = Path(path)

        def write(fh):
            w = csv.writer(fh)
            w.writerow(self.columns)
            for r in self.rows:
                w.writerow([_fmt_csv(v) for v in r])

        atomic_write(path, write, binary=False)
        return path

    def to_markdown(self) -> str:
        lines = [f"### {self.title}", "", "| " + " | ".join(self.columns) + " |"]
        lines.append(
            "|" + "|".join("---" if isinstance(v, str) else "---:" for v in self.rows[0]) + "|"
            if self.rows
            else "|" + "---|" * len(self.columns)
        )
        for r in self.rows:
            lines.append("| " + " | ".join(_fmt_md(v) for v in r) + " |")
        return "\n".join(lines) + "\n"


def _fmt_csv(v: Any) -> str:
    return repr(float(v)) if isinstance(v, float | np.floating) else str(v)


def _fmt_md(v: Any) -> str:
    if isinstance(v, float | np.floating):
        v = float(v)
        if v != 0.0 and (abs(v) >= 1e5 or abs(v) < 1e-3):
            return f"{v:.4e}"
        return f"{v:.3f}"
    return str(v)


REDUCTION_COLUMNS = (
    "study",
    "crack_type",
    "case",
    "value",
    "max_reduction_single_pct",
    "max_reduction_double_pct",
    "single_mean_N_per_m",
    "single_peak_N_per_m",
    "double_mean_N_per_m",
    "double_peak_N_per_m",
    "healthy_single_mean_N_per_m",
    "healthy_double_mean_N_per_m",
    "wall_s",
    "notes",
)

#: region statistics that get a 5-95 % band in an ensemble study: (stat key, column)
BAND_STATS: tuple[tuple[str, str], ...] = (
    ("max_reduction_single_pct", "max_reduction_single_pct"),
    ("max_reduction_double_pct", "max_reduction_double_pct"),
    ("single_mean", "single_mean_N_per_m"),
    ("double_mean", "double_mean_N_per_m"),
)

#: extra columns of an ensemble study's reduction table (after ``notes``)
BAND_COLUMNS: tuple[str, ...] = ("n_realisations",) + tuple(
    f"{col}_{q}" for _, col in BAND_STATS for q in ("p05", "p95")
)

STAT_KEYS = (
    "max_reduction_single_pct",
    "max_reduction_double_pct",
    "single_mean",
    "single_peak",
    "double_mean",
    "double_peak",
    "healthy_single_mean",
    "healthy_double_mean",
)


def _notes(result_notes: Sequence[str]) -> str:
    return "; ".join(result_notes)


@fill(_DOC)
def reduction_table(
    study: StudyDef,
    cases: Sequence[Case],
    curves: Mapping[str, CaseCurves],
    model: str,
    *,
    refused: Mapping[str, str] | None = None,
    realisations: Mapping[str, Sequence[CaseCurves]] | None = None,
) -> Table:
    """Tables 2-4: maximal reduction ratio per case in the single/double regions (+ region means/peaks).

    ``notes`` holds the model-range warnings of the case, or ``refused: <reason>`` for a case the
    tooth model refuses (its numbers are NaN). With ``realisations`` (an ensemble over roughness
    seeds) the statistics are the means over the realisations and :data:`BAND_COLUMNS` add their
    5 % / 95 % quantiles.

    Parameters
    ----------
    %(study_cases_curves_model)s
    refused : mapping, optional
        ``{case id: reason}`` of refused cases.
    realisations : mapping, optional
        ``{case id: [CaseCurves, ...]}`` of an ensemble.

    Returns
    -------
    reduction_table : Table
        Reduction ratios (%), region means and peaks (N/m).
    """
    refused = refused or {}
    rows = []
    for c in cases:
        head = (study.name, c.crack_type, c.label, c.value if isinstance(c.value, str) else float(c.value))
        if c.key in refused:
            row = (*head, *([math.nan] * len(STAT_KEYS)), math.nan, f"refused: {refused[c.key]}")
            if realisations is not None:
                row += (0, *([math.nan] * (len(BAND_COLUMNS) - 1)))
            rows.append(row)
            continue
        cv = curves[c.key]
        if realisations is None:
            st = cv.region_stats()
        else:
            per = [r.region_stats() for r in realisations[c.key]]
            st = {k: float(np.mean([p[k] for p in per])) for k in STAT_KEYS}
        row = (*head, *(st[k] for k in STAT_KEYS), cv.wall_s, _notes(cv.warnings))
        if realisations is not None:
            bands = []
            for k, _ in BAND_STATS:
                lo, hi = np.percentile([p[k] for p in per], QUANTILES)
                bands += [float(lo), float(hi)]
            row += (len(per), *bands)
        rows.append(row)
    cols = REDUCTION_COLUMNS + (BAND_COLUMNS if realisations is not None else ())
    ens = (
        "" if realisations is None else f", mean [5-95 %] over {_n_real(realisations)} roughness realisations"
    )
    return Table(f"{study.title} ({study.figure}) — reduction ratios, model: {model}{ens}", cols, tuple(rows))


def _n_real(realisations: Mapping[str, Sequence[CaseCurves]]) -> int:
    return max((len(v) for v in realisations.values()), default=0)


SENSITIVITY_COLUMNS = (
    "parameter",
    "crack_type",
    "low",
    "high",
    "single_mean_pct",
    "single_peak_pct",
    "double_mean_pct",
    "double_peak_pct",
)


def relative_variation(k_high: float, k_low: float) -> float:
    """(k_high - k_low) / k_low * 100 (the paper's Tables 5-6 measure).

    Parameters
    ----------
    k_high, k_low : float
        The two stiffness values, N/m.

    Returns
    -------
    relative_variation : float
        The variation, %.
    """
    return (k_high - k_low) / k_low * 100.0


@fill(_DOC)
def sensitivity_table(
    study: StudyDef,
    cases: Sequence[Case],
    curves: Mapping[str, CaseCurves],
    model: str,
    *,
    realisations: Mapping[str, Sequence[CaseCurves]] | None = None,
) -> Table:
    """Tables 5-6: relative variation of the cracked region mean/peak between the two sweep ends.

    The ends are the first and last computed cases (refused cases are left out); in an ensemble the
    region statistics are the means over the realisations.

    Parameters
    ----------
    %(study_cases_curves_model)s
    realisations : mapping, optional
        ``{case id: [CaseCurves, ...]}`` of an ensemble.

    Returns
    -------
    sensitivity_table : Table
        Relative variations, %.
    """

    def stats(key: str) -> dict[str, float]:
        if realisations is None:
            return curves[key].region_stats()
        per = [r.region_stats() for r in realisations[key]]
        return {k: float(np.mean([p[k] for p in per])) for k in STAT_KEYS}

    rows = []
    for ct in CRACK_TYPES:
        cs = [c for c in cases if c.crack_type == ct and c.key in curves]
        if len(cs) < 2:
            continue
        lo, hi = stats(cs[0].key), stats(cs[-1].key)
        rows.append(
            (
                study.parameter,
                ct,
                float(cs[0].value),
                float(cs[-1].value),
                *(
                    relative_variation(hi[q], lo[q])
                    for q in ("single_mean", "single_peak", "double_mean", "double_peak")
                ),
            )
        )
    return Table(
        f"{study.title} — relative variation (k_high - k_low)/k_low x 100 %, model: {model}",
        SENSITIVITY_COLUMNS,
        tuple(rows),
    )


PATH_COLUMNS = (
    "crack_type",
    "max_abs_diff_N_per_m",
    "max_rel_diff_pct",
    "angle_of_max_deg",
    "wall_linear_s",
    "wall_parabolic_s",
    "time_saving_pct",
)


def path_table(cases: Sequence[Case], curves: Mapping[str, CaseCurves], model: str) -> Table:
    """Fig. 10 comparison: ``max |k_parabolic - k_linear|`` (N/m and % of k_linear) and wall times.

    ``time_saving_pct = (t_parabolic - t_linear) / t_parabolic * 100`` ("efficiency increased by").
    The wall times are those of the cracked curve (cracked-tooth compliance + load-shared mesh
    stiffness, the part the path changes), measured once in the worker: noisy when other cases run
    on the same cores (``benchmarks/bench_studies.py`` times them in isolation).

    Parameters
    ----------
    cases : sequence of Case
        The study's cases.
    curves : mapping
        ``{case id: CaseCurves}`` (N/m).
    model : str
        Model label.

    Returns
    -------
    path_table : Table
        Differences (N/m, %) and wall times (s).
    """
    rows = []
    for ct in CRACK_TYPES:
        lin = curves[f"{ct}:path=linear"]
        par = curves[f"{ct}:path=parabolic"]
        d = np.abs(par.k_cracked - lin.k_cracked)
        rel = d / lin.k_cracked * 100.0
        i = int(np.argmax(d))
        rows.append(
            (
                ct,
                float(d[i]),
                float(np.max(rel)),
                float(np.degrees(lin.angle[i])),
                lin.wall_s,
                par.wall_s,
                (par.wall_s - lin.wall_s) / par.wall_s * 100.0,
            )
        )
    return Table(f"crack path linear vs parabolic (Fig. 10), model: {model}", PATH_COLUMNS, tuple(rows))
