"""The one process-pool helper (itvms.pool): worker count, order, spawned workers, clean-up."""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from itvms.errors import ConfigError
from itvms.pool import MAX_WORKERS, pool_executor, run_pool, worker_count


def _square(x: int) -> int:
    return x * x


def _pid(_x: int) -> int:
    time.sleep(0.05)
    return os.getpid()


def _sleep(x: float) -> float:
    time.sleep(x)
    return x


@pytest.mark.parametrize("bad", [0, -1, MAX_WORKERS + 1, 2.0, True, "2"])
def test_worker_count_refuses_what_is_not_an_integer_in_range(bad):
    with pytest.raises(ConfigError, match=rf"--workers must be an integer in \[1, {MAX_WORKERS}\]; got"):
        worker_count(bad)


def test_worker_count_defaults_to_the_cpus_capped_at_the_tasks():
    assert worker_count(None) == (os.cpu_count() or 1)
    assert worker_count(8, 3) == 3 and worker_count(2, 0) == 1 and worker_count(1, 10) == 1


def test_run_pool_keeps_the_input_order_serial_pool_and_executor():
    items = list(range(7))
    want = [x * x for x in items]
    assert run_pool(_square, items, workers=1) == want
    assert run_pool(_square, items, workers=2) == want
    with ThreadPoolExecutor(max_workers=2) as ex:
        assert run_pool(_square, items, executor=ex, desc="t") == want


def test_run_pool_runs_in_other_processes():
    pids = set(run_pool(_pid, range(4), workers=2))
    assert os.getpid() not in pids


def test_an_interruption_terminates_the_workers():
    with pytest.raises(KeyboardInterrupt), pool_executor(2) as ex:
        ex.submit(_sleep, 30.0)
        procs = list(ex._processes.values())  # started by the submit
        raise KeyboardInterrupt
    for p in procs:
        assert not p.is_alive()
