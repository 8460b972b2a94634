"""``itvms sweep SPEC.toml --out DIR``: vibration response over a grid of configurations.

Each case of the grid (``itvms.app.sweep_spec``) is simulated with the dynamics model on its
stiffness table, and its condition indicators (the registry ``dynamics.indicators``, mesh-order
and shaft-order sideband amplitudes) are computed on the signal measured with the ``[sensor]`` chain
(``dynamics.monitoring.analyse``: anti-alias filter, background, ADC, order tracking) and, as the
``_ideal`` twins, on the noiseless point-sampled signal; the cases' warnings also go to stderr. Stiffness tables are computed once per distinct
stiffness-relevant configuration and cached in ``DIR/tables``. Every finished case is persisted at
once (``DIR/cases``); rerunning the same spec into the same directory resumes. Results go to
``DIR/results.parquet`` and figures to ``DIR/figures`` (``docs/INTERFACES.md`` section 5).

Engines: a local process pool (default, ``--workers N``) or an existing Dask distributed cluster
(``--scheduler tcp://HOST:PORT``). With Dask the workers need ``DIR`` only for ``logs = true``.

>>> from itvms.app.sweep import run_sweep
>>> res = run_sweep("study.toml", "out/sweep", workers=2)     # doctest: +SKIP
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping
from concurrent.futures import as_completed as cf_as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from itvms.app.sweep_case import build_case_table, run_case
from itvms.app.sweep_plots import sweep_figures
from itvms.app.sweep_spec import Case, SweepSpec, load_spec
from itvms.app.sweep_store import SweepDir
from itvms.config import config_to_dict, table_config
from itvms.errors import ConfigError
from itvms.pool import process_pool

__all__ = ["SweepResult", "run_sweep", "add_arguments", "run"]


@dataclass(frozen=True)
class SweepResult:
    """Outcome of :func:`run_sweep`.

    Attributes
    ----------
    out_dir, results_path : Path
    spec_sha256 : str
    n_cases : int
        Cases of the grid.
    n_run, n_skipped : int
        Cases computed by this call, and found finished from an earlier call (resume).
    n_errors : int
        Cases with ``status = error`` (of all finished cases).
    tables_built, tables_cached : int
        Stiffness tables computed by this call, and loaded from ``DIR/tables``.
    figures : tuple of Path
    """

    out_dir: Path
    results_path: Path
    spec_sha256: str
    n_cases: int
    n_run: int
    n_skipped: int
    n_errors: int
    tables_built: int
    tables_cached: int
    figures: tuple[Path, ...] = field(default_factory=tuple)

    def read(self):
        """The results as a :class:`pyarrow.Table`."""
        import pyarrow.parquet as pq  # heavy (Arrow runtime): only when results are read

        return pq.read_table(self.results_path)


# ---------------------------------------------------------------------------------------------
# engines


class _PoolEngine:
    """``concurrent.futures.ProcessPoolExecutor`` with spawned workers (no inherited lock or state)."""

    name = "pool"

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._ex = process_pool(workers)

    def share(self, obj: Any) -> Any:
        return obj

    def submit(self, fn, *args):
        return self._ex.submit(fn, *args)

    def as_completed(self, futures):
        return cf_as_completed(futures)

    def close(self) -> None:
        self._ex.shutdown(wait=True, cancel_futures=True)


def _shared_value(obj: Any) -> Any:
    """The task that holds a shared object on a Dask cluster (its input, unchanged)."""
    return obj


class _DaskEngine:
    """Tasks submitted to an existing Dask distributed scheduler."""

    name = "dask"

    def __init__(self, address: str) -> None:
        # distributed is heavy and only needed for this engine (the "dask" extra): imported when chosen
        try:
            import distributed
        except ImportError:
            raise ConfigError(
                f"--scheduler {address}: the Dask engine needs the 'distributed' package, "
                "which is not installed; install it with: pip install 'itvms[dask]'"
            ) from None

        self._distributed = distributed
        try:
            self._client = distributed.Client(address, timeout="20s", set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise ConfigError(
                f"--scheduler: cannot connect to the Dask scheduler at {address!r}: {exc}"
            ) from None

    def share(self, obj: Any) -> Any:
        # a task that returns the table, not scattered data: the scheduler keeps the task and
        # recomputes it elsewhere when the worker holding its result is lost mid-sweep (scattered data
        # lost with its worker cannot be recovered and would fail every case that needs it)
        return self._client.submit(_shared_value, obj, pure=False)

    def submit(self, fn, *args):
        return self._client.submit(fn, *args, pure=False)

    def as_completed(self, futures):
        if not futures:
            return iter(())
        return self._distributed.as_completed(futures, loop=self._client.loop)

    def close(self) -> None:
        self._client.close()


def _engine(workers: int | None, scheduler: str | None, n_tasks: int):
    if scheduler:
        if not isinstance(scheduler, str) or "://" not in scheduler:
            raise ConfigError(f"--scheduler must be an address like tcp://HOST:PORT; got {scheduler!r}")
        return _DaskEngine(scheduler)
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= 1024:
        raise ConfigError(f"--workers must be an integer in [1, 1024]; got {workers!r}")
    return _PoolEngine(max(1, min(workers, n_tasks)))


# ---------------------------------------------------------------------------------------------
# the sweep


def _progress(total: int, initial: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=initial,
        unit="case",
        desc="sweep",
        file=sys.stderr,
        disable=not enabled,
        smoothing=0.1,
    )


def _outcome_of(fut) -> tuple[Any, BaseException | None]:
    exc = fut.exception()
    return (None, exc) if exc is not None else (fut.result(), None)


def _tables(store: SweepDir, engine, pending: list[Case]):
    """Load or build the tables of the pending cases; returns ``({key: table}, {key: error}, built, cached)``."""
    by_key: dict[str, Case] = {}
    for c in pending:
        by_key.setdefault(c.table_key, c)
    tables: dict[str, Any] = {}
    errors: dict[str, str] = {}
    warns: dict[str, list[str]] = {}
    cached = 0
    todo = {}
    for key, case in by_key.items():
        t = store.load_table(key)
        if t is not None:
            tables[key] = t
            cached += 1
        else:
            todo[key] = case
    futs = {
        engine.submit(build_case_table, config_to_dict(table_config(c.config))): k for k, c in todo.items()
    }
    for fut in engine.as_completed(list(futs)):
        key = futs[fut]
        out, exc = _outcome_of(fut)
        if exc is not None:
            errors[key] = f"{type(exc).__name__}: {exc}"
            continue
        table, err, w = out
        warns[key] = w
        if err is not None:
            errors[key] = err
        else:
            table.save(store.table_path(key))
            tables[key] = table
    return tables, errors, warns, len(todo) - len(errors), cached


def run_sweep(
    spec: str | os.PathLike | Mapping[str, Any],
    out_dir: str | os.PathLike,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
) -> SweepResult:
    """Run (or resume) a sweep.

    Parameters
    ----------
    spec : path or dict
        Sweep spec (TOML file, or the same structure as a dict); see :mod:`itvms.app.sweep_spec`.
    out_dir : path
        Output directory (created). A directory holding another spec is refused.
    workers : int, optional
        Processes of the local pool (default: the CPU count).
    scheduler : str, optional
        Address of a Dask distributed scheduler (``tcp://HOST:PORT``); replaces the local pool.
    progress : bool
        tqdm progress bar with ETA on stderr.

    Returns
    -------
    SweepResult

    Raises
    ------
    SweepSpecError, ConfigError
        Bad spec or case configuration (before any work starts), or a directory holding another spec.
    SweepBusyError
        Another sweep runs in ``out_dir``.
    """
    sp: SweepSpec = load_spec(spec)
    store = SweepDir(out_dir)
    store.create()
    with store.lock():
        store.check_spec(sp)
        done = store.finished()
        pending = [c for c in sp.cases if c.case_id not in done]
        n_skipped = len(sp.cases) - len(pending)
        built = cached = 0
        bar = _progress(len(sp.cases), n_skipped, progress)
        engine = _engine(workers, scheduler, max(1, len(pending))) if pending else None
        try:
            if pending:
                tables, t_errors, t_warns, built, cached = _tables(store, engine, pending)
                _run_cases(sp, store, engine, pending, tables, t_errors, t_warns, bar)
        finally:
            if engine is not None:
                engine.close()
            bar.close()
        results = store.write_results(sp)
        figures = _figures(sp, store)
    n_err = sum(1 for c in sp.cases if store.read_case(c.case_id)["row"]["status"] != "ok")
    return SweepResult(
        out_dir=store.root,
        results_path=results,
        spec_sha256=sp.sha256,
        n_cases=len(sp.cases),
        n_run=len(pending),
        n_skipped=n_skipped,
        n_errors=n_err,
        tables_built=built,
        tables_cached=cached,
        figures=tuple(figures),
    )


def _run_cases(sp, store: SweepDir, engine, pending, tables, t_errors, t_warns, bar) -> None:
    settings = sp.settings.to_dict()
    shared = {k: engine.share(t) for k, t in tables.items()}
    futs = {}
    for c in pending:
        info = {
            "table_file": f"tables/{c.table_key}.npz",
            "table_sha256": None,
        }
        if c.table_key in t_errors:
            row = {"status": "error", "error": t_errors[c.table_key], "wall_s": 0.0, **info}
            row["warnings"] = "; ".join(t_warns.get(c.table_key, [])) or None
            store.write_case(c, row, None)
            bar.update(1)
            continue
        payload = {
            "case_id": c.case_id,
            "key": c.key,
            "config": config_to_dict(c.config),
            "settings": settings,
            "logs_dir": str(store.logs_dir) if sp.settings.logs else None,
        }
        futs[engine.submit(run_case, payload, shared[c.table_key])] = c
    seen: set[str] = set()
    for fut in engine.as_completed(list(futs)):
        c = futs[fut]
        out, exc = _outcome_of(fut)
        if exc is not None:
            # not a physics refusal (those come back as status=error rows): still record, keep going
            out = {
                "row": {"status": "error", "error": f"{type(exc).__name__}: {exc}", "wall_s": None},
                "spectrum": None,
            }
        row = out["row"]
        table = tables[c.table_key]
        row["table_sha256"] = table.content_hash.removeprefix("sha256:")
        row["table_file"] = f"tables/{c.table_key}.npz"
        tw = t_warns.get(c.table_key) or []
        if tw:
            row["warnings"] = "; ".join(sorted(set(tw) | set(filter(None, [row.get("warnings")]))))
        store.write_case(c, row, out["spectrum"], out.get("measurement"))
        _console_warnings(c, row, seen)
        bar.update(1)
    if len(seen) > MAX_CONSOLE_WARNINGS:
        _write(f"itvms sweep: {len(seen) - MAX_CONSOLE_WARNINGS} more case warnings in the 'warnings' column")


#: distinct case warnings printed to stderr by one sweep (all of them are in the ``warnings`` column)
MAX_CONSOLE_WARNINGS = 20


def _write(text: str) -> None:
    from tqdm import tqdm

    tqdm.write(text, file=sys.stderr)  # above the progress bar


def _console_warnings(c: Case, row: dict, seen: set[str]) -> None:
    """Print a case's warnings (clipping, overload, low SNR, short records ...) once per distinct text."""
    for text in filter(None, (row.get("warnings") or "").split("; ")):
        key = text.split(" of ")[0] if text.startswith("measurement:") else text
        if key in seen:
            continue
        seen.add(key)
        if len(seen) <= MAX_CONSOLE_WARNINGS:
            values = ", ".join(f"{k}={v!r}" for k, v in c.values.items())
            _write(f"itvms sweep: warning: case {c.case_id} ({values}): {text}")


def _figures(sp: SweepSpec, store: SweepDir) -> list[Path]:
    return sweep_figures(sp, store)


# ---------------------------------------------------------------------------------------------
# command line


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``itvms sweep``."""
    parser.add_argument("spec", metavar="SPEC.toml", help="sweep specification (TOML)")
    parser.add_argument("--out", metavar="DIR", required=True, help="output directory (resumable)")
    parser.add_argument("--workers", type=int, metavar="N", default=None, help="local worker processes")
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="Dask scheduler address, e.g. tcp://127.0.0.1:8786",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    """Run ``itvms sweep``; prints a one-line summary; returns 0 (failed cases are results, see ``status``)."""
    res = run_sweep(
        args.spec,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not getattr(args, "no_progress", False),
    )
    sys.stdout.write(
        f"sweep {res.spec_sha256[:12]}: {res.n_cases} cases ({res.n_run} run, {res.n_skipped} resumed, "
        f"{res.n_errors} errors); tables built {res.tables_built}, cached {res.tables_cached}; "
        f"{res.results_path}\n"
    )
    return 0
