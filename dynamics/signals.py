"""Holding SIGINT and SIGTERM over a critical section and delivering them afterwards.

Two places must not be interrupted half-way: scipy's compiled DOP853 calling back into Python (a
``KeyboardInterrupt`` raised inside the Fortran callback crashes ``scipy.integrate.ode``: a hang, a
segmentation fault or a wrong ``ValueError``) and the MCAP writer updating its state (a message
half-added leaves a file that cannot be finished). :func:`signals_held` replaces the Python-level
handlers of SIGINT and SIGTERM by ones that only record the signal, and on leaving restores them and
raises each recorded signal again (:func:`signal.raise_signal`), so that its own handler runs then:
``KeyboardInterrupt`` for Ctrl-C, the command line's SIGTERM handler, or the default action.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

__all__ = ["HELD_SIGNALS", "signals_held"]

#: the signals :func:`signals_held` holds (when a Python-level handler or the default SIGINT one is set)
HELD_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _holdable(sig: int) -> bool:
    h = signal.getsignal(sig)
    if sig == signal.SIGINT:
        return h is signal.default_int_handler or callable(h) or h == signal.SIG_DFL
    return callable(h)  # SIGTERM: a Python handler (the command line's); the default kills at once


@contextlib.contextmanager
def signals_held() -> Iterator[list[int]]:
    """Hold SIGINT and SIGTERM for the ``with`` block; yields the list of the signals that arrived
    (in order), so that a loop inside can stop early; on leaving, each is raised again once.

    Outside the main thread (where Python cannot set handlers) nothing is held. A signal whose
    handler is ignore (``SIG_IGN``) is left alone, and so is SIGTERM without a Python handler.
    """
    got: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield got
        return
    held = [s for s in HELD_SIGNALS if _holdable(s)]
    previous = {}
    try:
        for s in held:
            previous[s] = signal.signal(s, lambda signum, frame: got.append(signum))
    except (ValueError, OSError):  # pragma: no cover - embedded interpreters
        for s, h in previous.items():
            signal.signal(s, h)
        yield got
        return
    try:
        yield got
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        for signum in dict.fromkeys(got):  # each once, in arrival order, now to its own handler
            signal.raise_signal(signum)
