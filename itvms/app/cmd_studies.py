"""Study runner of the face: ``itvms study NAME|all``, files and figures of the parameter studies.

The computation is :mod:`itvms.studies` (core); this module writes its CSV / Markdown tables and
calls the plotting (:mod:`itvms.plots.studies`).
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor
from pathlib import Path

from itvms import studies
from itvms.config import Config
from itvms.ensemble import ensemble_seeds
from itvms.errors import ConfigError
from itvms.plots.studies import plot_study

__all__ = ["write_study", "run_study", "run_all", "run_cli"]


def write_study(result: studies.StudyResult, out_dir: str | Path) -> tuple[Path, ...]:
    """Write the CSV of the curves, the PNG figure and the CSV + Markdown tables of ``result``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    study = studies.STUDIES[result.name]
    files = [studies.write_curves_csv(out / f"{result.name}_curves.csv", result)]
    files.append(
        plot_study(out / f"{result.name}.png", result, title=f"{study.figure}: I-TVMS vs {study.title}")
    )
    md = [f"## Study `{result.name}`: {study.title} ({study.figure}), model {result.model}", ""]
    if result.seeds:
        md += [
            f"Ensemble of {len(result.seeds)} roughness realisations (surface.seed {result.seeds[0]}"
            f"..{result.seeds[-1]}): values are means over the realisations, `_p05`/`_p95` their 5 % / 95 % "
            "quantiles; the curves and the figure are the mean curves.",
            "",
        ]
    for key, why in result.refused.items():
        md += [f"- case `{key}` refused: {why}"]
    notes = dict.fromkeys(w for cv in result.curves.values() for w in cv.warnings)
    md += [f"- warning: {w}" for w in notes]
    if result.refused or notes:
        md.append("")
    for tname, tab in result.tables.items():
        stem = "path_comparison" if tname == "path" else f"{result.name}_{tname}"
        files.append(tab.to_csv(out / f"{stem}.csv"))
        md.append(tab.to_markdown())
    p = out / f"{result.name}_tables.md"
    p.write_text("\n".join(md), encoding="utf-8")
    files.append(p)
    return tuple(files)


def _write_combined(
    results: Mapping[str, studies.StudyResult], out: Path, wall: float, n_cases: int, n_unique: int
) -> None:
    sens = [r.tables["sensitivity"] for r in results.values() if "sensitivity" in r.tables]
    model = "/".join(sorted({r.model for r in results.values()}))
    md = [f"# Parameter studies (paper section 3), model {model}", ""]
    if sens:
        combined = studies.Table(
            f"Tables 5-6: relative variation (k_high - k_low)/k_low x 100 %, model: {model}",
            studies.SENSITIVITY_COLUMNS,
            tuple(r for t in sens for r in t.rows),
        )
        combined.to_csv(out / "sensitivity.csv")
        md.append(combined.to_markdown())
    for r in results.values():
        for tname, t in r.tables.items():
            if tname != "sensitivity":
                md.append(t.to_markdown())
    (out / "tables.md").write_text("\n".join(md), encoding="utf-8")
    timing = {
        "model": model,
        "wall_s": wall,
        "cases": n_cases,
        "unique_cases": n_unique,
        "case_wall_s": {f"{n}:{k}": cv.wall_s for n, r in results.items() for k, cv in r.curves.items()},
    }
    (out / "timing.json").write_text(json.dumps(timing, indent=2), encoding="utf-8")


def run_study(
    name: str,
    cfg: Config,
    out_dir: str | Path | None = None,
    executor: Executor | None = None,
    *,
    workers: int | None = None,
    chunk: int | None = None,
    ensemble: int | None = None,
) -> studies.StudyResult:
    """:func:`itvms.studies.run_study`, then :func:`write_study` into ``out_dir`` if given."""
    res = studies.run_study(name, cfg, executor, workers=workers, chunk=chunk, ensemble=ensemble)
    if out_dir is not None:
        res = studies.with_files(res, write_study(res, out_dir))
    return res


def run_all(
    cfg: Config,
    out_dir: str | Path | None = None,
    executor: Executor | None = None,
    *,
    workers: int | None = None,
    names: Sequence[str] = studies.STUDY_NAMES,
    chunk: int | None = None,
    ensemble: int | None = None,
) -> dict[str, studies.StudyResult]:
    """:func:`itvms.studies.run_all`; with ``out_dir`` also every study's files plus
    ``sensitivity.csv`` / ``tables.md`` (all studies together) and ``timing.json``."""
    t0 = time.perf_counter()
    results = studies.run_all(cfg, executor, workers=workers, names=names, chunk=chunk, ensemble=ensemble)
    wall = time.perf_counter() - t0
    if out_dir is not None:
        out = Path(out_dir)
        for n, r in results.items():
            results[n] = studies.with_files(r, write_study(r, out))
        flat = [c for n in names for c in studies.build_cases(n, cfg)]
        _write_combined(results, out, wall, len(flat), len({c.cfg for c in flat}))
    return results


def run_cli(args, cfg: Config) -> int:
    """``itvms study NAME|all [--out DIR] [--workers N] [--ensemble N] [--fixed-bores]``; returns 0.

    Raises
    ------
    ConfigError
        Unknown study name (the message lists the valid names).
    """
    name = args.name
    out = Path(getattr(args, "out", None) or "out/studies")
    workers = getattr(args, "workers", None)
    ensemble = getattr(args, "ensemble", None)
    if getattr(args, "fixed_bores", False):
        if name not in ("module", "module_fixed_bores"):
            raise ConfigError(f"--fixed-bores applies to the module study only; got study {name!r}")
        name = "module_fixed_bores"
    if name != "all":
        studies.get_study(name)
    if ensemble is not None:
        ensemble_seeds(cfg, ensemble)  # fail fast on a bad count
    names = studies.STUDY_NAMES if name == "all" else (name,)
    n_cases = sum(len(studies.build_cases(n, cfg)) for n in names)
    # the per-case progress bar (itvms.studies) only shows on a terminal: say what is starting
    print(f"itvms study {name}: {n_cases} cases -> {out}/", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    if name == "all":
        results = run_all(cfg, out, workers=workers, ensemble=ensemble)
    else:
        results = {name: run_study(name, cfg, out, workers=workers, ensemble=ensemble)}
    wall = time.perf_counter() - t0
    for n, r in results.items():
        ens = f", {len(r.seeds)} realisations each" if r.seeds else ""
        ref = f", {len(r.refused)} refused" if r.refused else ""
        print(
            f"study {n}: {len(r.cases)} cases ({r.model}{ens}{ref}) -> {', '.join(p.name for p in r.files)}"
        )
    print(f"wrote {out} in {wall:.1f} s")
    return 0
