"""dynamics.signals.signals_held: SIGINT and SIGTERM wait for the end of a critical section."""

from __future__ import annotations

import signal
import threading

import pytest

from dynamics.signals import signals_held


@pytest.fixture
def handlers():
    """Python's SIGINT handler and a recording SIGTERM handler (restored after)."""
    calls: list[int] = []
    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, lambda signum, frame: calls.append(signum))
    try:
        yield calls
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def test_sigint_waits_for_the_end_of_the_block(handlers):
    done = []
    with pytest.raises(KeyboardInterrupt), signals_held() as got:
        signal.raise_signal(signal.SIGINT)
        done.append(list(got))  # still runs: the interrupt is recorded, not raised
    assert done == [[signal.SIGINT]]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_sigterm_goes_to_its_handler_after_the_block_once(handlers):
    with signals_held() as got:
        signal.raise_signal(signal.SIGTERM)
        signal.raise_signal(signal.SIGTERM)
        assert handlers == [] and got == [signal.SIGTERM, signal.SIGTERM]
    assert handlers == [signal.SIGTERM]
    assert callable(signal.getsignal(signal.SIGTERM)) and signal.getsignal(signal.SIGTERM) is not None


def test_both_are_delivered_in_arrival_order(handlers):
    with pytest.raises(KeyboardInterrupt), signals_held():
        signal.raise_signal(signal.SIGTERM)
        signal.raise_signal(signal.SIGINT)
    assert handlers == [signal.SIGTERM]  # delivered first, then SIGINT raised KeyboardInterrupt


def test_outside_the_main_thread_nothing_is_held(handlers):
    out = []

    def run():
        with signals_held() as got:
            out.append((got, signal.getsignal(signal.SIGINT)))

    th = threading.Thread(target=run)
    th.start()
    th.join()
    assert out == [([], signal.default_int_handler)]


def test_ignored_sigint_stays_ignored(handlers):
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with signals_held() as got:
        signal.raise_signal(signal.SIGINT)
    assert got == [] and signal.getsignal(signal.SIGINT) == signal.SIG_IGN
