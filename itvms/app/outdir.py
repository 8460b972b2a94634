"""An output directory that appears only complete: staging directory, lock file and swap.

``itvms run --out DIR`` (:func:`staged_output`):

1. takes the lock ``DIR.lock`` (a sibling file created with ``O_EXCL`` holding the pid, host and start
   time). A second run into the same DIR while the first holds it is refused with
   :class:`OutputBusyError` naming the holder. A lock whose process is gone (same host, pid not alive)
   is stale: it is removed and taken;
2. removes leftovers of killed runs (``.DIR.staging.*`` and ``.DIR.old.*`` siblings), safe under the lock;
3. yields a fresh staging directory ``.DIR.staging.<pid>.<random>`` beside DIR to write into;
4. on success writes the marker file :data:`MARKER` and swaps: DIR is renamed aside to
   ``.DIR.old.<pid>.<random>``, the staging directory is renamed to DIR, the old one removed. On any
   error or interruption the staging directory is removed and DIR is left as it was.

A reader therefore sees the previous complete result, or the new complete result; after a kill
between the two renames of step 4 (a window of two system calls) DIR is missing and the next run
cleans up. An existing DIR is only replaced when it is empty or an earlier ``itvms run`` output
(it holds :data:`MARKER` or ``summary.json``, or only the run's subdirectories): a user's directory
is never deleted.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import shutil
import socket
import time
from collections.abc import Iterator
from pathlib import Path

from itvms.errors import ConfigError, ItvmsError

__all__ = ["OutputBusyError", "MARKER", "RUN_SUBDIRS", "staged_output", "output_lock", "lock_path"]

#: file written into a finished output directory (JSON: pid, host, finish time)
MARKER = ".itvms-run"
#: subdirectories an ``itvms run`` writes (a directory holding only these may be replaced)
RUN_SUBDIRS = frozenset({"stiffness", "tables", "figures", "sim", "fmu"})


class OutputBusyError(ItvmsError, RuntimeError):
    """Another live process holds the lock of the output directory."""


def lock_path(out: Path) -> Path:
    """The lock file of ``out``: ``<out>.lock`` beside it."""
    return out.with_name(out.name + ".lock")


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else
        return True
    return True


def _read_lock(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


@contextlib.contextmanager
def output_lock(out: Path) -> Iterator[Path]:
    """Hold ``<out>.lock`` for the body; refuse (``OutputBusyError``) when a live process holds it."""
    lock = lock_path(out)
    info = {"pid": os.getpid(), "host": socket.gethostname(), "started": time.time()}
    for _attempt in range(3):
        try:
            fd = os.open(lock, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            held = _read_lock(lock)
            if held is None:
                # being written this instant, or garbage: a lock younger than a few seconds is live
                try:
                    young = time.time() - lock.stat().st_mtime < 5.0
                except FileNotFoundError:
                    continue
                if young:
                    time.sleep(0.2)
                    continue
            elif held.get("host") != info["host"] or _pid_alive(int(held.get("pid", -1))):
                started = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(float(held.get("started", 0))))
                raise OutputBusyError(
                    f"--out {out} is in use by another itvms run (pid {held.get('pid')} on "
                    f"{held.get('host')}, started {started}; lock file {lock}): wait for it to finish or "
                    "choose another --out"
                ) from None
            with contextlib.suppress(FileNotFoundError):  # stale: its process is gone
                lock.unlink()
            continue
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(info, fh)
        break
    else:
        raise OutputBusyError(
            f"--out {out}: could not take the lock file {lock}; remove it if no run is active"
        )
    try:
        yield lock
    finally:
        held = _read_lock(lock)
        if held is not None and held.get("pid") == info["pid"]:
            with contextlib.suppress(FileNotFoundError):
                lock.unlink()


def _replaceable(out: Path) -> bool:
    if not out.exists():
        return True
    names = {p.name for p in out.iterdir()}
    return not names or MARKER in names or "summary.json" in names or names <= RUN_SUBDIRS


def _cleanup_leftovers(out: Path) -> None:
    for pattern in (f".{out.name}.staging.*", f".{out.name}.old.*"):
        for p in out.parent.glob(pattern):
            shutil.rmtree(p, ignore_errors=True)


@contextlib.contextmanager
def staged_output(out) -> Iterator[Path]:
    """Lock ``out``, yield a fresh staging directory, and swap it in when the body succeeded."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out expects a directory; got {str(out)!r}, which is a file")
    out.parent.mkdir(parents=True, exist_ok=True)
    with output_lock(out):
        if not _replaceable(out):
            raise ConfigError(
                f"--out {out} exists and is not the output of an itvms run (no {MARKER} or summary.json): "
                "choose a new or empty directory"
            )
        _cleanup_leftovers(out)
        stage = out.with_name(f".{out.name}.staging.{os.getpid()}.{secrets.token_hex(4)}")
        stage.mkdir()
        try:
            yield stage
            marker = {"pid": os.getpid(), "host": socket.gethostname(), "finished": time.time()}
            (stage / MARKER).write_text(json.dumps(marker) + "\n", encoding="utf-8")
            old = out.with_name(f".{out.name}.old.{os.getpid()}.{secrets.token_hex(4)}")
            if out.exists():
                os.rename(out, old)
            os.rename(stage, out)
            shutil.rmtree(old, ignore_errors=True)
        except BaseException:
            shutil.rmtree(stage, ignore_errors=True)
            raise
