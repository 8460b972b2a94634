"""Decoding ``.rrd`` files in a child process, so that a decoder abort is an error, not a crash.

rerun-sdk's chunk decoder (0.41) can abort the interpreter on a chunk damaged inside (a Rust panic:
SIGABRT, which no Python handler can catch). :func:`decode` therefore runs the in-process reader of
:mod:`dynamics.logs.rerun_reader` in a worker process of its own (``python -m dynamics.logs.rrd_decode``,
started on first use and kept for later reads); when the worker dies mid-request, the request ends in
one :class:`~dynamics.logs.LogError` naming the file, and the next read starts a new worker.

Protocol (pipes, :mod:`pickle` frames with an 8-byte length): request ``(function name, args,
kwargs)``; reply ``("ok", value)`` or ``("error", LogError message)``; other exceptions are re-raised
as they were pickled.
"""

from __future__ import annotations

import atexit
import importlib
import os
import pickle
import signal
import struct
import subprocess
import sys
import tempfile
import threading
from typing import IO, Any

__all__ = ["decode"]

_LEN = struct.Struct("<Q")
_lock = threading.Lock()
_worker: list[Any] = []  # [Popen, stderr file] of the live worker


def _send(f: IO[bytes], obj: Any) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    f.write(_LEN.pack(len(data)) + data)
    f.flush()


def _recv(f: IO[bytes]) -> Any:
    head = f.read(_LEN.size)
    if len(head) < _LEN.size:
        raise EOFError
    (n,) = _LEN.unpack(head)
    data = f.read(n)
    if len(data) < n:
        raise EOFError
    return pickle.loads(data)


def _start() -> tuple[subprocess.Popen, IO[bytes]]:
    err = tempfile.TemporaryFile()
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)  # the parent's packages
    proc = subprocess.Popen(
        [sys.executable, "-m", "dynamics.logs.rrd_decode"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=err,
        env=env,
    )
    return proc, err


def _stop() -> None:
    if _worker:
        proc, err = _worker[:2]
        _worker.clear()
        try:
            if proc.stdin:
                proc.stdin.close()
            proc.wait(timeout=5)
        except Exception:  # pragma: no cover - a stuck worker
            proc.kill()
        err.close()


atexit.register(_stop)


def _abort_text(proc: subprocess.Popen, err: IO[bytes]) -> str:
    try:
        rc = proc.wait(timeout=10)
    except subprocess.TimeoutExpired:  # pragma: no cover - alive but silent
        proc.kill()
        rc = proc.wait()
    how = f"signal {signal.Signals(-rc).name}" if rc < 0 else f"exit code {rc}"
    err.seek(0)
    lines = [ln.strip() for ln in err.read().decode("utf-8", "replace").splitlines() if ln.strip()]
    panic = next((ln for ln in lines if "panicked" in ln), lines[-1] if lines else "")
    return how + (f"; {panic[:300]}" if panic else "")


def decode(function: str, path: Any, *args: Any, **kwargs: Any) -> Any:
    """``dynamics.logs.rerun_reader.<function>(path, *args, **kwargs)`` run in the worker process.

    Parameters
    ----------
    function : str
        Name of the reader function in :mod:`dynamics.logs.rerun_reader`.
    path : path-like
        The ``.rrd`` file.
    *args, **kwargs
        Passed to the reader function.

    Returns
    -------
    object
        The reader function's result.

    Raises
    ------
    LogError
        The reader's own (a corrupt, incomplete or foreign file), or: the decoder aborted the worker
        ("corrupt or unreadable .rrd: the decoder aborted ...", naming the file).
    """
    from dynamics.logs._common import LogError

    with _lock:
        if not _worker or _worker[0].poll() is not None:
            _stop()
            _worker[:] = _start()
        proc, err = _worker
        try:
            _send(proc.stdin, (function, (os.fspath(path), *args), kwargs))
            kind, value = _recv(proc.stdout)
        except (EOFError, BrokenPipeError, OSError):
            _worker.clear()
            why = _abort_text(proc, err)
            err.close()
            raise LogError(
                f"{str(path)!r}: corrupt or unreadable .rrd: the decoder aborted ({why}); rewrite the file"
            ) from None
        except BaseException:  # interrupted mid-request: the pipe state is unknown
            _worker.clear()
            proc.kill()
            err.close()
            raise
    if kind == "ok":
        return value
    if kind == "error":
        raise LogError(value)
    raise value


def _serve() -> None:
    """The worker: answer requests on stdin until it is closed."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C (and stops the worker)
    from dynamics.logs._common import LogError

    # by name: the reader imports this module for decode(); the worker only dispatches to it
    rerun_reader = importlib.import_module("dynamics.logs.rerun_reader")

    fin, fout = sys.stdin.buffer, sys.stdout.buffer
    while True:
        try:
            name, args, kwargs = _recv(fin)
        except EOFError:
            return
        try:
            reply = ("ok", getattr(rerun_reader, name)(*args, **kwargs))
        except LogError as exc:
            reply = ("error", str(exc))
        except Exception as exc:
            try:
                pickle.dumps(exc)
                reply = ("raise", exc)
            except Exception:
                reply = ("raise", RuntimeError(f"{type(exc).__name__}: {exc}"))
        _send(fout, reply)


if __name__ == "__main__":
    _serve()
