"""An MCAP file being written: hidden temporary file, record helpers, the status record and the move.

Every write to the OS is flushed (the ``mcap.Writer`` writes whole records and chunks at a time), so a
killed process loses at most the chunk being filled. SIGINT arriving while records are added is
deferred to the end of the step (main thread only). On close the ``itvms.status`` record, the summary
and the footer are written; status ``complete`` moves the file to its path (atomic ``os.replace``),
any other status to ``<stem>.incomplete.mcap``. A stale hidden partial of the same path left by a killed
writer is removed when the file is opened (:func:`dynamics.logs.partials.remove_stale_partials`).
"""

from __future__ import annotations

import contextlib
import gc
import io
import json
import os
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from dynamics.logs._common import LogError
from dynamics.logs.codec import Codec, MessageDef
from dynamics.logs.partials import remove_stale_partials
from dynamics.signals import signals_held
from itvms.atomic import commit_temp, unique_temp_path

__all__ = ["McapFile", "incomplete_path", "gc_paused", "package_version", "STATUSES"]

#: values of the ``itvms.status`` record written by :meth:`McapFile.close`
STATUSES = ("complete", "error", "interrupted")
_SEQ_MOD = 1 << 32


def package_version() -> str:
    """The installed itvms version (``"unknown"`` when not installed).

    Returns
    -------
    package_version : str
        The version.
    """
    try:
        from importlib.metadata import version

        return version("itvms")
    except Exception:  # pragma: no cover - not installed
        return "unknown"


def incomplete_path(path: str | os.PathLike) -> Path:
    """Where an interrupted or failed write of ``path`` is left: ``<stem>.incomplete.mcap``.

    Parameters
    ----------
    path : path
        The MCAP file.

    Returns
    -------
    incomplete_path : pathlib.Path
        The incomplete file's path.
    """
    p = Path(path)
    return p.with_name(f"{p.stem}.incomplete{p.suffix or '.mcap'}")


class _FlushingStream:
    """File wrapper that pushes every write to the OS."""

    def __init__(self, f: io.BufferedWriter):
        self._f = f

    def write(self, data: bytes) -> int:
        n = self._f.write(data)
        self._f.flush()
        return n

    def tell(self) -> int:
        return self._f.tell()

    def flush(self) -> None:
        self._f.flush()


@contextlib.contextmanager
def gc_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector while many short-lived objects are built (restored after)."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


class McapFile:
    """The MCAP file of one write: schemas and channels by name, messages, metadata, status, move.

    Parameters
    ----------
    path : Path
        Target file.
    codec : Codec
        Message encoding of every channel.
    chunk_size : int
        Chunk size, bytes (zstd-compressed chunks).
    """

    def __init__(self, path: Path, codec: Codec, *, chunk_size: int = 1 << 20) -> None:
        from mcap.writer import CompressionType, Writer

        if (
            not isinstance(chunk_size, int)
            or isinstance(chunk_size, bool)
            or not 1024 <= chunk_size <= 1 << 30
        ):
            raise LogError(f"chunk_size must be an int in [1024, 2**30] bytes; got {chunk_size!r}")
        self.path = path
        self.codec = codec
        self.written_path: Path | None = None
        self.closed = False
        remove_stale_partials(path)
        self._tmp = unique_temp_path(path, error=LogError)
        self._file = open(self._tmp, "wb")  # noqa: SIM115 - closed in close()
        self._schemas: dict[str, int] = {}
        self._defs: dict[int, MessageDef] = {}
        self._seq: dict[int, int] = {}
        try:
            stream: Any = _FlushingStream(self._file)  # a file-like object (write, tell, flush)
            self.writer = Writer(stream, chunk_size=chunk_size, compression=CompressionType.ZSTD)
            self.writer.start(
                profile="ros2" if codec.name == "cdr" else "",
                library=f"itvms {package_version()} (mcap-python)",
            )
        except BaseException:
            self.abort()
            raise

    def channel(self, topic: str, msg: MessageDef, metadata: Mapping[str, str] | None = None) -> int:
        """Register ``topic`` carrying messages of type ``msg``; returns the channel id."""
        sid = self._schemas.get(msg.name)
        if sid is None:
            sid = self.writer.register_schema(msg.name, self.codec.schema_encoding, self.codec.schema(msg))
            self._schemas[msg.name] = sid
        cid = self.writer.register_channel(topic, self.codec.message_encoding, sid, dict(metadata or {}))
        self._defs[cid] = msg
        self._seq[cid] = 0
        return cid

    def message(self, cid: int, log_time_ns: int, values: Mapping[str, Any]) -> None:
        """Encode and add one message (log time = publish time; sequence = message index)."""
        data = self.codec.encode(self._defs[cid], values)
        seq = self._seq[cid]
        with signals_held():
            self.writer.add_message(cid, int(log_time_ns), data, int(log_time_ns), seq % _SEQ_MOD)
            self._seq[cid] = seq + 1

    def metadata(self, name: str, record: Mapping[str, str]) -> None:
        with signals_held():
            self.writer.add_metadata(name, dict(record))

    def attachment(self, name: str, media_type: str, log_time_ns: int, data: bytes) -> None:
        import time

        with signals_held():
            self.writer.add_attachment(time.time_ns(), int(log_time_ns), name, media_type, data)

    def close(
        self,
        status: str = "complete",
        exception: str = "",
        *,
        n_samples: int = 0,
        t_end_s: float | None = None,
        on_complete: Callable[[], object] | None = None,
    ) -> Path:
        """Finish the file with its ``itvms.status`` record and move it (idempotent; see module doc)."""
        if self.closed:
            return self.written_path or self.path
        if status not in STATUSES:
            raise LogError(f"status must be one of {', '.join(map(repr, STATUSES))}; got {status!r}")
        self.closed = True
        target = self.path if status == "complete" else incomplete_path(self.path)
        try:
            with signals_held():
                self.writer.flush()  # the last chunk first: the status record is the data's last record
                self.writer.add_metadata(
                    "itvms.status",
                    {
                        "status": status,
                        "exception": exception,
                        "n_samples": str(n_samples),
                        "t_end_s": repr(t_end_s) if t_end_s is not None else "",
                    },
                )
                self.writer.finish()
                self._file.close()
                commit_temp(self._tmp, target)
                self.written_path = target
                if status == "complete" and on_complete is not None:
                    on_complete()
        finally:
            if not self._file.closed:
                self._file.close()
            if self.written_path is None:
                self._tmp.unlink(missing_ok=True)
        return target

    def abort(self) -> None:
        """Drop the temporary file (a failure before anything worth keeping was written)."""
        self.closed = True
        if not self._file.closed:
            self._file.close()
        self._tmp.unlink(missing_ok=True)


def json_record(values: Mapping[str, Any]) -> dict[str, str]:
    """A metadata record: each value JSON-encoded.

    Parameters
    ----------
    values : mapping
        The metadata values (JSON-serialisable).

    Returns
    -------
    json_record : dict
        ``{key: JSON text}``.
    """
    return {k: json.dumps(v) for k, v in values.items()}
