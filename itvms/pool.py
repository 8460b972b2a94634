"""The one process-pool helper of the package: spawned workers, a checked worker count, clean-up on
Ctrl-C / SIGTERM and a progress bar.

Every local process pool (the studies, the surface ensemble, the validation trends, the sweep's
``pool`` engine) is made here; the sweep's Dask engine is separate (a scheduler, not a pool).

* :func:`worker_count`: the number of worker processes, ``None`` meaning ``min(tasks, CPUs)``; a
  count that is not an integer in ``[1, MAX_WORKERS]`` is refused before any work
  (:class:`~itvms.errors.ConfigError` naming ``--workers``, the range and the value).
* :func:`process_pool`: a :class:`concurrent.futures.ProcessPoolExecutor` with the ``spawn`` start
  method (a worker inherits no lock, thread or open file of the parent) whose workers exit when the
  parent dies (a SIGKILLed run leaves none behind). A main module that the spawned workers cannot
  re-import (a script fed on stdin) is refused first (:func:`check_main_module`).
* :func:`pool_executor`: that pool as a context manager: shut down on exit; on ``KeyboardInterrupt``
  (Ctrl-C, and SIGTERM raised as one by the command line) the pending tasks are cancelled and the
  workers terminated before the exception goes on.
* :func:`run_pool`: ``[fn(item) for item in items]`` on such a pool (or a given executor, or serially
  with one worker), in input order, with a tqdm bar on stderr.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from typing import Any, TypeVar

from itvms.errors import ConfigError

__all__ = ["MAX_WORKERS", "worker_count", "check_main_module", "process_pool", "pool_executor", "run_pool"]

#: largest accepted worker count (the ``--workers`` range of the command line)
MAX_WORKERS = 1024
#: how often a worker checks that its parent is alive, s
_WATCH_PERIOD_S = 0.5

T = TypeVar("T")
R = TypeVar("R")


def worker_count(workers: int | None, n_tasks: int | None = None, *, name: str = "--workers") -> int:
    """The number of worker processes for ``n_tasks`` tasks.

    Parameters
    ----------
    workers : int or None
        Requested processes, an integer in ``[1, MAX_WORKERS]``; None: ``os.cpu_count()``.
    n_tasks : int, optional
        Tasks to run; the count is capped at it (at least 1). None: no cap.
    name : str
        Name of the setting in the error message.

    Returns
    -------
    int
        Worker processes, >= 1.

    Raises
    ------
    ConfigError
        ``workers`` is not an integer in ``[1, MAX_WORKERS]``.
    """
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
        raise ConfigError(f"{name} must be an integer in [1, {MAX_WORKERS}]; got {workers!r}")
    return workers if n_tasks is None else max(1, min(workers, int(n_tasks)))


def _watch_parent(parent: int) -> None:  # pragma: no cover - runs in the worker processes
    """Exit a pool worker when its parent dies (a SIGKILLed run must not leave workers behind)."""

    def loop() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(1)
            time.sleep(_WATCH_PERIOD_S)

    threading.Thread(target=loop, daemon=True).start()


def check_main_module() -> None:
    """Refuse a main module that spawned workers cannot re-import, before a pool is made.

    A spawned worker re-imports the parent's main module: by name when it was run as a module
    (``python -m ...``, whose ``__spec__`` names it), else from its file (``__main__.__file__``). A
    script fed on stdin (``python - < script.py``: ``__file__ == "<stdin>"``) or a file that no
    longer exists cannot be re-imported: every worker would die while starting. The same rule as
    :func:`multiprocessing.spawn.get_preparation_data` (Python's ``spawn`` start method); an
    interactive session (no ``__file__``) is not re-imported and passes.

    Raises
    ------
    ConfigError
        The main module is run from something that is not an existing file; the message names the
        fix.
    """
    main = sys.modules.get("__main__")
    if main is None or getattr(getattr(main, "__spec__", None), "name", None) is not None:
        return
    path = getattr(main, "__file__", None)
    if path is None:
        return
    full = path
    original = getattr(multiprocessing.process, "ORIGINAL_DIR", None)
    if not os.path.isabs(full) and original is not None:
        full = os.path.join(original, full)
    if os.path.isfile(full):
        return
    raise ConfigError(
        f"cannot start worker processes: the main module is {path!r}, not an existing file, and "
        "each spawned worker re-imports the main module from its file (a script fed on stdin, "
        "`python - < script.py`, cannot work). Save the script to a file and run it as "
        '`python script.py`, with its calls under `if __name__ == "__main__":`; or pass workers=1 '
        "where one worker runs in this process without a pool (the studies, the surface ensemble, "
        "the validation trends: itvms.pool.run_pool); a sweep's local engine is always a pool (or "
        "use scheduler= with a Dask cluster)"
    )


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A process pool of ``workers`` spawned processes that exit with their parent.

    Parameters
    ----------
    workers : int
        Worker processes (checked with :func:`worker_count`).

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        The pool; the caller shuts it down (or uses :func:`pool_executor`).

    Raises
    ------
    ConfigError
        ``workers`` out of range, or a main module the workers cannot re-import
        (:func:`check_main_module`).
    """
    n = worker_count(workers)
    check_main_module()
    return ProcessPoolExecutor(
        max_workers=n,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_watch_parent,
        initargs=(os.getpid(),),
    )


def terminate(ex: ProcessPoolExecutor) -> None:
    """Cancel the pending tasks of ``ex`` and end its workers now (after Ctrl-C / SIGTERM).

    Parameters
    ----------
    ex : concurrent.futures.ProcessPoolExecutor
        The pool to stop.
    """
    processes = list((getattr(ex, "_processes", None) or {}).values())
    # the pool's manager thread reaps the ended workers too (its own join): until it has set their
    # exit codes, a worker's is_alive() can still say True (its waitpid lost the race: ECHILD); it
    # is forgotten by shutdown(), so it is taken first and waited for at the end
    manager = getattr(ex, "_executor_manager_thread", None)
    ex.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        with contextlib.suppress(Exception):
            p.terminate()
    for p in processes:
        with contextlib.suppress(Exception):
            p.join(timeout=5)
    for p in processes:  # still alive 5 s after SIGTERM: SIGKILL, so none outlives the interruption
        with contextlib.suppress(Exception):
            if p.is_alive():
                p.kill()
                p.join(timeout=5)
    if manager is not None:
        with contextlib.suppress(Exception):
            manager.join(timeout=5)


@contextlib.contextmanager
def pool_executor(workers: int) -> Iterator[ProcessPoolExecutor]:
    """:func:`process_pool` for a ``with`` block: shut down at its end, terminated on an interruption.

    Parameters
    ----------
    workers : int
        Worker processes.

    Yields
    ------
    concurrent.futures.ProcessPoolExecutor
        The pool.
    """
    ex = process_pool(workers)
    try:
        yield ex
    except BaseException:  # KeyboardInterrupt (also SIGTERM from the CLI), SystemExit, errors
        terminate(ex)
        raise
    ex.shutdown(wait=True, cancel_futures=True)


def run_pool(
    fn: Callable[[T], R],
    items: Iterable[T],
    *,
    workers: int | None = None,
    executor: Executor | None = None,
    desc: str | None = None,
    weights: Callable[[T], int] | None = None,
) -> list[R]:
    """``[fn(item) for item in items]`` in worker processes, in input order.

    Parameters
    ----------
    fn : callable
        A picklable (module-level) function of one item.
    items : iterable
        Picklable inputs.
    workers : int, optional
        Worker processes (:func:`worker_count`, capped at the number of items); 1 runs serially in
        this process. Ignored when ``executor`` is given.
    executor : concurrent.futures.Executor, optional
        Run there instead (not shut down here).
    desc : str, optional
        Label of a progress bar on stderr (tqdm, shown on a terminal only); None: no bar.
    weights : callable, optional
        Progress units of an item (default 1 each).

    Returns
    -------
    list
        ``fn(item)`` of every item, in the order of ``items``.
    """
    jobs: Sequence[T] = list(items)
    weight = weights or (lambda _item: 1)
    if executor is not None:
        return _collect(executor, fn, jobs, desc, weight)
    nw = worker_count(workers, len(jobs))
    if nw == 1:
        with _bar(desc, sum(weight(j) for j in jobs)) as bar:
            out = []
            for j in jobs:
                out.append(fn(j))
                bar.update(weight(j))
            return out
    with pool_executor(nw) as ex:
        return _collect(ex, fn, jobs, desc, weight)


def _collect(ex: Executor, fn: Callable[[T], R], jobs: Sequence[T], desc, weight) -> list[R]:
    futs: dict[Future, int] = {ex.submit(fn, j): i for i, j in enumerate(jobs)}
    out: dict[int, R] = {}
    try:
        with _bar(desc, sum(weight(j) for j in jobs)) as bar:
            for f in as_completed(futs):
                i = futs[f]
                out[i] = f.result()
                bar.update(weight(jobs[i]))
    except BaseException:
        for f in futs:
            f.cancel()
        raise
    return [out[i] for i in range(len(jobs))]


def _bar(desc: str | None, total: int) -> Any:
    from tqdm import tqdm  # light, but only needed with a pool

    return tqdm(total=total, desc=desc, file=sys.stderr, disable=None if desc else True, leave=False)
