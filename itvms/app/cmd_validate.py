"""``itvms validate [--out DIR] [--json] [--quick]``: run every check, validation and consistency.

Checks of kind *validation* compare the model with a source outside the code (ISO 6336-1, an independent
half-space solution, the published film fits, closed forms, the paper's findings in both contact modes);
checks of kind *consistency* check it against itself (convergence, conservation, limits). Each check
states the value that would fail it; documented deviations from the paper are reported, not failures.

Writes ``validation.md`` (a table per group, the ISO 6336-1 coefficient table, a pass/fail summary line
at the top), ``validation.json`` and ``figures/*.png`` into ``--out``; the exit status is 1 when a check
fails. ``--json`` prints ``{"summary", "meta", "checks": [{"quantity", "source", "ours", "reference",
"deviation", "tolerance", "pass", "why", "unit", ...}]}`` on stdout. ``--quick`` runs a reduced set
(coarser grids, fewer cases, FMI 2 only) in ~15 s; the full run takes ~1 min on two cores.

>>> from itvms.app.cmd_validate import run_validation
>>> checks = run_validation("out/validation", quick=True)   # doctest: +SKIP
>>> all(c.passed for c in checks)                           # doctest: +SKIP
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path

from itvms import __version__
from itvms.app.validation.check import Check, Group
from itvms.app.validation.contact_checks import film_group, hertz_group
from itvms.app.validation.dynamics_checks import dynamics_group, fmu_group
from itvms.app.validation.report import summary_line, to_json, write_figures, write_json, write_markdown
from itvms.app.validation.stiffness_checks import iso_group, quadrature_group
from itvms.app.validation.trend_checks import modes_group, trends_group
from itvms.config import Config, load_config

__all__ = ["GROUPS", "run_validation", "run_groups", "add_arguments", "run"]

#: the check groups, in report order: (key, function(cfg, quick=...) -> Group)
GROUPS: tuple[tuple[str, Callable[..., Group]], ...] = (
    ("iso", iso_group),
    ("quadrature", quadrature_group),
    ("hertz", hertz_group),
    ("film", film_group),
    ("dynamics", dynamics_group),
    ("fmu", fmu_group),
    ("trends", trends_group),
    ("modes", modes_group),
)


def run_groups(
    cfg: Config | None = None, *, quick: bool = False, only: tuple[str, ...] | None = None
) -> list[Group]:
    """Run the check groups (all, or the keys in ``only``) on ``cfg`` (default: the baseline)."""
    cfg = load_config() if cfg is None else cfg
    return [fn(cfg, quick=quick) for key, fn in GROUPS if only is None or key in only]


def run_validation(
    out_dir: str | Path | None = None,
    *,
    quick: bool = False,
    cfg: Config | None = None,
    only: tuple[str, ...] | None = None,
) -> list[Check]:
    """Run every check; with ``out_dir`` write ``validation.md``, ``validation.json`` and ``figures/``.

    Parameters
    ----------
    out_dir : path, optional
        Output directory (created); None = compute only.
    quick : bool
        Reduced set: coarser grids, fewer cases, FMI 2 only.
    cfg : Config, optional
        Configuration the checks start from (default: the built-in baseline).
    only : tuple of str, optional
        Group keys to run (see :data:`GROUPS`); None = all.

    Returns
    -------
    list of Check
        Every row of the report, in order.
    """
    t0 = time.perf_counter()
    groups = run_groups(cfg, quick=quick, only=only)
    checks = [c for g in groups for c in g.checks]
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        meta = _meta(quick, time.perf_counter() - t0)
        figures = write_figures(out / "figures", groups)
        write_json(out / "validation.json", checks, meta)
        write_markdown(out / "validation.md", groups, meta, figures)
    return checks


def _meta(quick: bool, runtime_s: float) -> dict:
    return {"quick": bool(quick), "runtime_s": round(float(runtime_s), 2), "version": __version__}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``itvms validate`` (``--config``/``--set`` come from the main CLI)."""
    parser.add_argument(
        "--out", default="out/validation", metavar="DIR", help="report directory (default out/validation)"
    )
    parser.add_argument("--json", action="store_true", help="print the checks as one JSON object on stdout")
    parser.add_argument("--quick", action="store_true", help="reduced set (coarser grids, FMI 2 only), ~15 s")


def run(args: argparse.Namespace, cfg: Config | None = None) -> int:
    """Run ``itvms validate``; exit status 0 if no check fails (documented deviations are reported, they do
    not fail the run), 1 otherwise."""
    if cfg is None:
        cfg = load_config(getattr(args, "config", None), getattr(args, "overrides", None) or [])
    t0 = time.perf_counter()
    checks = run_validation(args.out, quick=args.quick, cfg=cfg)
    if args.json:
        json.dump(to_json(checks, _meta(args.quick, time.perf_counter() - t0)), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
    else:
        print(summary_line(checks))
        if args.out:
            print(f"report: {Path(args.out) / 'validation.md'}")
    return 0 if all(c.status != "fail" for c in checks) else 1
