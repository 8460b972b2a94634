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
import re
import sys
import time
from collections.abc import Mapping
from concurrent.futures import as_completed as cf_as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from itvms.app.sweep_case import batch_group, build_case_table, run_case, run_case_batch
from itvms.app.sweep_faults import POOL_FAILURES, Lost, dask_failures, is_machinery_failure, outcome_of
from itvms.app.sweep_plots import MIN_MAP_SPEEDS, sweep_figures
from itvms.app.sweep_spec import SPEC_FORMAT, Case, SweepSpec, load_spec
from itvms.app.sweep_store import SweepDir
from itvms.config import config_to_dict, table_config
from itvms.errors import ConfigError
from itvms.pool import process_pool, worker_count

__all__ = [
    "SweepResult",
    "run_sweep",
    "add_arguments",
    "run",
    "EPILOG",
    "warning_summary",
    "batches",
    "BATCH_SIZE",
]

#: ``itvms sweep --help`` after the options: the spec format and the example spec
EPILOG = (
    "Spec format (TOML; every key of the configuration can be a [grid] or [set] key):\n\n"
    + "\n".join("  " + line if line else "" for line in SPEC_FORMAT.splitlines())
    + "\n\nExample (crack depth x speed, 20 cases, commented line by line):\n"
    "  itvms sweep configs/sweep_crack_speed.toml --out out/sweep_crack_speed --workers 2\n\n"
    "Output in DIR: results.parquet (one row per case: grid values, measured and _ideal indicators,\n"
    "mesh-order and sideband amplitudes, status, warnings), cases/ (one file per finished case: the\n"
    "resume state), tables/ (the stiffness tables, one per distinct stiffness input), figures/\n"
    "(indicators against crack depth; spectra against speed: a map from "
    f"{MIN_MAP_SPEEDS} speeds on, else one line per speed).\n"
    "The warnings of all cases are printed at the end, each once with the number of cases."
)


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
    #: wall times of the phases of this call, s: ``tables``, ``cases``, ``results`` (Parquet),
    #: ``figures``; ``case_writes`` (the case files, part of ``cases``)
    phases: dict[str, float] = field(default_factory=dict)

    def read(self):
        """The results as a :class:`pyarrow.Table`."""
        import pyarrow.parquet as pq  # heavy (Arrow runtime): only when results are read

        return pq.read_table(self.results_path)


# ---------------------------------------------------------------------------------------------
# engines


class _PoolEngine:
    """``concurrent.futures.ProcessPoolExecutor`` with spawned workers (no inherited lock or state)."""

    name = "pool"
    #: exceptions of the machinery, not of a case (:mod:`itvms.app.sweep_faults`)
    failures = POOL_FAILURES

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
        self.failures = dask_failures()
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
    return _PoolEngine(worker_count(workers, n_tasks))


# ---------------------------------------------------------------------------------------------
# the sweep


def _progress(total: int | None, initial: int, enabled: bool, desc: str = "sweep", unit: str = "case"):
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=initial,
        unit=unit,
        desc=desc,
        file=sys.stderr,
        disable=not enabled,
        smoothing=0.1,
        leave=desc == "sweep",
    )


def _tables(store: SweepDir, engine, pending: list[Case], lost: Lost, progress: bool = False):
    """Load or build the tables of the pending cases; returns ``({key: table}, {key: error}, {key:
    warnings}, built, cached)``. A table lost to the machinery is in ``lost.tables``, not an error."""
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
    futs = {}
    for k, c in todo.items():
        try:
            futs[engine.submit(build_case_table, config_to_dict(table_config(c.config)))] = k
        except Exception as refused:  # a pool broken by an earlier task refuses new ones
            if not is_machinery_failure(refused, engine.failures):
                raise
            lost.tables[k] = refused
    bar = _progress(len(futs), 0, progress and bool(futs), "tables", "table")
    try:
        for fut in engine.as_completed(list(futs)):
            key = futs[fut]
            bar.update(1)
            out, exc = outcome_of(fut)
            if exc is not None and is_machinery_failure(exc, engine.failures):
                lost.tables[key] = exc  # not a result: its cases get no case file
                continue
            if exc is not None:  # a bug in the task: recorded as the error of its cases
                errors[key] = f"{type(exc).__name__}: {exc}"
                continue
            lost.tasks_done += 1
            table, err, w, seconds = out
            warns[key] = w
            store.table_seconds[key] = seconds
            if err is not None:
                errors[key] = err
            else:
                table.save(store.table_path(key))
                tables[key] = table
    finally:
        bar.close()
    return tables, errors, warns, len(todo) - len(errors) - len(lost.tables), cached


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
        tqdm progress bars with ETA on stderr: table building, cases, figure writing. The warnings of
        the cases are printed to stderr at the end either way (:func:`warning_summary`).

    Returns
    -------
    SweepResult

    Raises
    ------
    SweepSpecError, ConfigError
        Bad spec or case configuration (before any work starts), a directory holding another spec, or
        a local pool that cannot start its workers (:func:`itvms.pool.check_main_module`).
    SweepBusyError
        Another sweep runs in ``out_dir``.
    SweepIncompleteError
        Cases did not run because the engine failed (a broken process pool, a lost Dask worker or
        scheduler: :mod:`itvms.app.sweep_faults`), not the cases: they have no case file; the finished
        cases, ``results.parquet`` and the figures are written first (``.result`` holds their
        :class:`SweepResult`); rerunning the same call resumes the others.
    """
    sp: SweepSpec = load_spec(spec)
    store = SweepDir(out_dir)
    store.create()
    with store.lock():
        store.check_spec(sp)
        done = store.finished()
        pending = [c for c in sp.cases if c.case_id not in done]
        n_skipped = len(sp.cases) - len(pending)
        built, cached, ph, lost = _compute(sp, store, pending, workers, scheduler, progress)
        clock = time.perf_counter
        t0 = clock()
        results = store.write_results(sp)
        ph["results"] = (t1 := clock()) - t0
        figures = _figures(sp, store, progress)
        ph["figures"] = clock() - t1
        ph["case_writes"] = store.write_seconds
        for line in warning_summary(sp, store):  # every case's warnings, once, with the case counts
            sys.stderr.write(line + "\n")
    done = store.finished()
    n_err = sum(
        1 for c in sp.cases if c.case_id in done and store.read_case(c.case_id)["row"]["status"] != "ok"
    )
    res = SweepResult(
        out_dir=store.root,
        results_path=results,
        spec_sha256=sp.sha256,
        n_cases=len(sp.cases),
        n_run=len(pending) - len(lost.cases),
        n_skipped=n_skipped,
        n_errors=n_err,
        tables_built=built,
        tables_cached=cached,
        figures=tuple(figures),
        phases=ph,
    )
    if lost.cases:  # after the finished cases, results.parquet and figures are written
        raise lost.error(store.root, len(sp.cases), sum(c.case_id in done for c in sp.cases), res)
    return res


def _compute(sp: SweepSpec, store: SweepDir, pending: list[Case], workers, scheduler, progress: bool):
    """Tables, then cases, of the ``pending`` cases; returns ``(tables built, cached, phase times,
    the cases lost to the machinery)``."""
    built = cached = 0
    # the batches of the whole spec (independent of the engine and of what is finished); a batch
    # with a pending case runs whole, so a resumed case is computed as in an uninterrupted sweep
    todo_ids = {c.case_id for c in pending}
    chunks = [ch for ch in batches(sp) if any(c.case_id in todo_ids for c in ch)]
    engine = _engine(workers, scheduler, max(1, len(chunks))) if pending else None
    lost = Lost(engine.name if engine is not None else "pool")
    bar = None
    ph: dict[str, float] = {}
    clock = time.perf_counter
    try:
        if pending:
            needed = [c for ch in chunks for c in ch]
            t0 = clock()
            tables, t_errors, t_warns, built, cached = _tables(store, engine, needed, lost, progress)
            ph["tables"] = (t1 := clock()) - t0
            bar = _progress(len(sp.cases), len(sp.cases) - len(pending), progress)
            _run_cases(sp, store, engine, chunks, todo_ids, (tables, t_errors, t_warns), lost, bar)
            ph["cases"] = clock() - t1
    finally:
        if engine is not None:
            engine.close()
        if bar is not None:
            bar.close()
    return built, cached, ph, lost


def _run_cases(sp, store: SweepDir, engine, chunks, todo_ids, built, lost: Lost, bar) -> None:
    """Submit the batches (``chunks``), write the cases of ``todo_ids`` as they come back; ``built``:
    ``(tables, table errors, table warnings)`` of :func:`_tables`. A batch that the machinery fails (or
    that needs a table it lost) writes nothing: its cases go to ``lost``."""
    tables, t_errors, t_warns = built
    settings = sp.settings.to_dict()
    shared = {k: engine.share(t) for k, t in tables.items()}
    futs: dict[Any, tuple[Case, ...]] = {}
    for chunk in chunks:
        for c in chunk:
            store.table_users[c.table_key] = store.table_users.get(c.table_key, 0) + (c.case_id in todo_ids)
        gone = next((lost.tables[c.table_key] for c in chunk if c.table_key in lost.tables), None)
        if gone is not None:  # run whole later, so that its cases equal those of an uninterrupted sweep
            lost.add((c.case_id for c in chunk if c.case_id in todo_ids), gone)
            continue
        runnable = []
        for c in chunk:
            if c.table_key not in t_errors:
                runnable.append(c)
            elif c.case_id in todo_ids:
                info = {"table_file": f"tables/{c.table_key}.npz", "table_sha256": None}
                row = {"status": "error", "error": t_errors[c.table_key], "wall_s": 0.0, **info}
                row["warnings"] = "; ".join(t_warns.get(c.table_key, [])) or None
                store.write_case(c, row, None)
                bar.update(1)
        payloads = [
            {
                "case_id": c.case_id,
                "key": c.key,
                "config": config_to_dict(c.config),
                "settings": settings,
                "logs_dir": str(store.logs_dir) if sp.settings.logs else None,
            }
            for c in runnable
        ]
        try:
            if len(runnable) == 1:
                futs[engine.submit(run_case, payloads[0], shared[runnable[0].table_key])] = (runnable[0],)
            elif runnable:
                fut = engine.submit(_run_batch_task, payloads, [shared[c.table_key] for c in runnable])
                futs[fut] = tuple(runnable)
        except Exception as refused:  # a pool broken by an earlier task refuses new ones
            if not is_machinery_failure(refused, engine.failures):
                raise
            lost.add((c.case_id for c in runnable if c.case_id in todo_ids), refused)
    for fut in engine.as_completed(list(futs)):
        cases = futs[fut]
        outs, exc = outcome_of(fut)
        if exc is not None and is_machinery_failure(exc, engine.failures):
            lost.add((c.case_id for c in cases if c.case_id in todo_ids), exc)  # no case file
            continue
        if exc is not None:
            # a bug in the task (not a physics refusal: those come back as status=error rows, nor
            # the machinery): recorded, the sweep goes on (itvms.app.sweep_faults)
            err = {"status": "error", "error": f"{type(exc).__name__}: {exc}", "wall_s": None}
            outs = [{"row": dict(err), "spectrum": None} for _ in cases]
        else:
            lost.tasks_done += 1
            if len(cases) == 1:
                outs = [outs]
        for c, out in zip(cases, outs, strict=True):
            if c.case_id in todo_ids:  # a finished member of a rerun batch keeps its bytes
                _finish_case(store, tables, t_warns, c, out)
                bar.update(1)


def _run_batch_task(payloads, tables) -> list[dict]:  # pragma: no cover - runs in the workers
    """A batch of cases in one task (the tables may arrive as Dask futures' results)."""
    return run_case_batch(payloads, list(tables))


#: cases integrated as one batch (:mod:`dynamics.batch`): a fixed size, so that the batches, and with
#: them the results, do not depend on the engine or the number of workers; 4 keeps two workers busy
#: on an 8-case series
BATCH_SIZE = 4


def batches(sp: SweepSpec) -> list[list[Case]]:
    """The tasks of a sweep: cases that share everything but the table (:func:`batch_group`: a
    crack-depth series, ensemble members, healthy + cracked) in batches of :data:`BATCH_SIZE` in grid
    order; the other cases alone. Depends on the spec only.

    Parameters
    ----------
    sp : SweepSpec

    Returns
    -------
    list of list of Case
    """
    groups: dict[str, list[Case]] = {}
    out: list[list[Case]] = []
    for c in sp.cases:
        key = batch_group(c.config)
        if key is None:
            out.append([c])
        else:
            groups.setdefault(key, []).append(c)
    for g in groups.values():
        out += [g[i : i + BATCH_SIZE] for i in range(0, len(g), BATCH_SIZE)]
    return sorted(out, key=lambda ch: ch[0].index)


def _finish_case(store: SweepDir, tables: dict, t_warns: dict, c: Case, out: dict) -> None:
    """Write one finished case (its row completed with the table it used)."""
    row = out["row"]
    table = tables[c.table_key]
    row["table_sha256"] = table.content_hash.removeprefix("sha256:")
    row["table_file"] = f"tables/{c.table_key}.npz"
    tw = t_warns.get(c.table_key) or []
    if tw:
        row["warnings"] = "; ".join(sorted(set(tw) | set(filter(None, [row.get("warnings")]))))
    t0 = time.perf_counter()
    timing = dict(out.get("timing") or {})
    timing["table_s"] = store.table_seconds.get(c.table_key, 0.0)
    timing["table_shared_by"] = store.table_users.get(c.table_key, 1)
    store.write_case(c, row, out["spectrum"], out.get("measurement"), timing=timing)
    store.write_seconds += time.perf_counter() - t0


#: distinct warnings printed by :func:`warning_summary` (all of them are in the ``warnings`` column)
MAX_CONSOLE_WARNINGS = 20


_NUMBER = re.compile(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")


def _warning_key(text: str) -> str:
    """What makes two warnings the same: the text with its numbers replaced (a record length, an SNR,
    a peak that differ from case to case are the same warning)."""
    return _NUMBER.sub("#", text)


def warning_summary(sp: SweepSpec, store: SweepDir) -> list[str]:
    """The warnings of the sweep's finished cases, deduplicated, with the number of cases of each.

    One line per distinct warning (clipping, overload, low SNR, short record, table plausibility ...;
    texts that differ only in their numbers are one warning), most frequent first, naming the first case that raised it and its grid values; at most
    :data:`MAX_CONSOLE_WARNINGS` lines plus one saying how many more. Empty without warnings.

    Parameters
    ----------
    sp : SweepSpec
    store : SweepDir

    Returns
    -------
    list of str
    """
    seen: dict[str, list[Any]] = {}  # key -> [count, first case, first text, the texts]
    done = store.finished()
    for c in sp.cases:
        if c.case_id not in done:
            continue
        row = store.read_case(c.case_id)["row"]
        texts = [t for t in (row.get("warnings") or "").split("; ") if t]
        for key in dict.fromkeys(_warning_key(t) for t in texts):
            entry = seen.setdefault(key, [0, c, next(t for t in texts if _warning_key(t) == key), set()])
            entry[0] += 1
            entry[3].update(t for t in texts if _warning_key(t) == key)
    if not seen:
        return []
    n = sum(1 for c in sp.cases if c.case_id in done)
    out = [f"itvms sweep: {len(seen)} distinct warning(s) in {n} finished cases:"]
    ranked = sorted(seen.values(), key=lambda e: (-e[0], e[1].index))
    for count, case, text, variants in ranked[:MAX_CONSOLE_WARNINGS]:
        values = ", ".join(f"{k}={v!r}" for k, v in case.values.items())
        more = f"; {len(variants)} variants with other numbers" if len(variants) > 1 else ""
        out.append(f"  [{count}/{n} cases] {text} (first: case {case.case_id}, {values}{more})")
    if len(ranked) > MAX_CONSOLE_WARNINGS:
        out.append(
            f"  ... {len(ranked) - MAX_CONSOLE_WARNINGS} more in the 'warnings' column of results.parquet"
        )
    return out


def _figures(sp: SweepSpec, store: SweepDir, progress: bool = False) -> list[Path]:
    bar = _progress(None, 0, progress, "figures", "figure")
    try:
        return sweep_figures(sp, store, tick=lambda: bar.update(1))
    finally:
        bar.close()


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
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")


def run(args: argparse.Namespace) -> int:
    """Run ``itvms sweep``; prints a one-line summary; returns 0 (failed cases are results, see
    ``status``); cases lost to the engine raise :class:`~itvms.app.sweep_faults.SweepIncompleteError`."""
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
