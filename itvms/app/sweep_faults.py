"""Failures of the sweep's execution machinery, told apart from the results of its cases.

A case refused by the physics (an :class:`~itvms.errors.ItvmsError` in the worker) is a result: it is
written as a ``status = "error"`` row, and a rerun skips it (it would be refused again). A task lost to
the machinery is not: a broken process pool (a worker died: killed, out of memory, or unable to start),
a cancelled task, a Dask worker killed too often or a lost connection to the scheduler, and, in a task,
a ``MemoryError`` or a storage fault (full device, quota, read-only, permission: a
:class:`~itvms.errors.StorageError` writing the case's logs, which ``run_case`` does not record). Such
cases get no case file; the sweep writes the cases that finished, ``results.parquet`` and the figures
of those, and then raises :class:`SweepIncompleteError`; rerunning the same command resumes them.

Any other exception raised inside a task (a bug: ``TypeError``, ``KeyError``, ``ValueError`` ...)
stays a recorded error row, as before: it is deterministic (the same input fails the same way on any
worker), so recording it keeps the sweep going and its row names the error, as for a physics refusal.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from concurrent.futures import BrokenExecutor, CancelledError
from dataclasses import dataclass, field
from typing import Any

from itvms.errors import ItvmsError, StorageError, storage_error

__all__ = [
    "SweepIncompleteError",
    "POOL_FAILURES",
    "dask_failures",
    "is_machinery_failure",
    "outcome_of",
    "Lost",
]

#: exceptions of the local process pool's machinery (``BrokenProcessPool`` is a ``BrokenExecutor``)
POOL_FAILURES: tuple[type[BaseException], ...] = (BrokenExecutor, CancelledError)


def dask_failures() -> tuple[type[BaseException], ...]:
    """The exceptions of a lost Dask worker or scheduler in the installed ``distributed``.

    ``KilledWorker`` (a task's workers died ``distributed.scheduler.allowed-failures`` times),
    ``CommClosedError`` (and ``FatalCommClosedError``, ``RPCClosed``: a connection lost),
    ``FutureCancelledError`` / ``FuturesCancelledError`` (``CancelledError`` subclasses, e.g. the
    scheduler connection lost), ``NoWorkerError`` / ``NoValidWorkerError`` (no worker left),
    ``WorkerStartTimeoutError``, ``ClosedClientError``. A worker killed once is not one of them: the
    scheduler reruns its tasks on the others.

    Returns
    -------
    tuple of type
        With :data:`POOL_FAILURES`; the classes the installed version does not have are left out.
    """
    import importlib  # the classes live in distributed's submodules (imported with the engine)

    out: list[type[BaseException]] = list(POOL_FAILURES)
    for module, name in (
        ("distributed.scheduler", "KilledWorker"),
        ("distributed.scheduler", "NoWorkerError"),
        ("distributed.scheduler", "NoValidWorkerError"),
        ("distributed.comm.core", "CommClosedError"),
        ("distributed.core", "RPCClosed"),
        ("distributed.client", "ClosedClientError"),
        ("distributed.client", "FutureCancelledError"),
        ("distributed.exceptions", "WorkerStartTimeoutError"),
    ):
        try:
            cls = getattr(importlib.import_module(module), name, None)
        except ImportError:  # pragma: no cover - another distributed layout
            cls = None
        if isinstance(cls, type) and issubclass(cls, BaseException):
            out.append(cls)
    return tuple(out)


def is_machinery_failure(exc: BaseException, kinds: tuple[type[BaseException], ...]) -> bool:
    """Whether ``exc`` (of a task's future) is a failure of the machinery, not a result of the case.

    Parameters
    ----------
    exc : BaseException
        The exception of the future (or of its submission).
    kinds : tuple of type
        The engine's machinery exceptions (:data:`POOL_FAILURES`, :func:`dask_failures`).

    Returns
    -------
    bool
        True for ``kinds``, ``MemoryError`` and a storage fault (a :class:`~itvms.errors.StorageError`,
        or an ``OSError`` that :func:`itvms.errors.storage_error` names).
    """
    if isinstance(exc, (*kinds, MemoryError, StorageError)):
        return True
    return isinstance(exc, OSError) and storage_error(exc) is not None


def outcome_of(fut: Any) -> tuple[Any, BaseException | None]:
    """``(result, None)`` or ``(None, exception)`` of a done future (``concurrent.futures`` or Dask).

    Parameters
    ----------
    fut : Future
        A done future.

    Returns
    -------
    tuple
        The result and None, or None and the exception of the task; a cancelled future gives its
        ``CancelledError`` (which ``exception()`` or ``result()`` raise rather than return).
    """
    try:
        exc = fut.exception()
        if exc is None:
            return fut.result(), None
    except Exception as raised:
        return None, raised
    return None, exc


class SweepIncompleteError(ItvmsError):
    """Cases of a sweep did not run because the execution machinery failed (not the cases).

    The finished cases are written (with ``results.parquet`` and the figures of those); rerunning the
    same command resumes the others. ``missing``: the ids of the cases that did not run; ``result``:
    the :class:`~itvms.app.sweep.SweepResult` of the finished ones.
    """

    def __init__(self, message: str, *, missing: Sequence[str] = (), result: Any = None) -> None:
        super().__init__(message)
        self.missing = tuple(missing)
        self.result = result


#: the hint added when the local pool broke before any of its tasks finished
GUARD_HINT = (
    "The pool broke before any task finished: the likely cause is workers that die while starting. "
    "Each spawned worker re-imports the main module and runs its top-level code, so a script that "
    'calls run_sweep must do it under `if __name__ == "__main__":` (the worker\'s traceback on stderr '
    "names the error); a worker killed by the system (out of memory) breaks the pool too."
)


@dataclass
class Lost:
    """The cases of one run that did not run, with the machinery failures that lost them."""

    engine: str
    #: case id -> ``"Type: message"`` of the failure
    cases: dict[str, str] = field(default_factory=dict)
    #: distinct causes in the order seen
    causes: dict[str, BaseException] = field(default_factory=dict)
    #: tasks (tables and cases) whose result came back
    tasks_done: int = 0
    #: table key -> the failure that lost its build
    tables: dict[str, BaseException] = field(default_factory=dict)

    def add(self, case_ids: Iterable[str], exc: BaseException) -> None:
        """Record ``case_ids`` as not run because of ``exc``."""
        text = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
        self.causes.setdefault(text, exc)
        for cid in case_ids:
            self.cases.setdefault(cid, text)

    def error(self, out_dir: Any, n_cases: int, n_finished: int, result: Any = None) -> SweepIncompleteError:
        """The :class:`SweepIncompleteError` that ends the sweep."""
        n = len(self.cases)
        causes = list(self.causes)
        cause = causes[0] + (
            f" (and {len(causes) - 1} other cause(s): {'; '.join(causes[1:3])}"
            + (" ..." if len(causes) > 3 else "")
            + ")"
            if len(causes) > 1
            else ""
        )
        what = "the local process pool" if self.engine == "pool" else "the Dask cluster"
        kept = (
            f"the {n_finished} finished cases are kept in {out_dir} (their case files, results.parquet "
            "and figures)"
            if n_finished
            else f"no case finished ({out_dir} holds no case file)"
        )
        msg = (
            f"sweep incomplete: {n} of {n_cases} cases did not run because {what} failed, not the "
            f"cases ({cause.rstrip('.')}); {kept}; rerun the same command to resume the {n} that did "
            "not run."
        )
        broken = any(isinstance(e, BrokenExecutor) for e in self.causes.values())
        if self.engine == "pool" and broken and self.tasks_done == 0:
            msg += " " + GUARD_HINT
        return SweepIncompleteError(msg, missing=sorted(self.cases), result=result)
