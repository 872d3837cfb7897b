"""ankleopt.parallel: the serial path and a real LocalCluster of two worker processes give the
same results, in the items' order; a worker killed mid-run costs a retry; bad schedulers are
one-line errors."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from ankleopt.parallel import SchedulerError, TaskPool, check_scheduler, chunks, map_tasks


def weighted_sums(shared: np.ndarray, item: tuple[int, int]) -> np.ndarray:
    """A task: a reduction that depends on the order of the additions (float round-off)."""
    start, stop = item
    rows = shared[start:stop]
    return np.cumsum(rows * np.sin(rows), axis=1)[:, -1]


def die_once(shared: tuple[str, np.ndarray], item: int) -> float:
    """A task whose first run on item 3 kills its own worker process (marker file)."""
    marker, values = shared
    if item == 3 and not os.path.exists(marker):
        Path(marker).write_text("killed once")
        os._exit(1)
    return float(np.sum(values[item] ** 2))


def pid_of(shared: None, item: int) -> int:
    return os.getpid()


def failing(shared: None, item: int) -> int:
    raise ValueError(f"bad item {item}")


@pytest.fixture(scope="module")
def cluster() -> TaskPool:
    pool = TaskPool("local", workers=2)
    with pool:
        yield pool


def test_local_cluster_equals_serial_bit_for_bit(cluster: TaskPool) -> None:
    rng = np.random.default_rng(1)
    data = rng.normal(size=(400, 257))
    items = [(s.start, s.stop) for s in chunks(400, 37)]
    serial = map_tasks(weighted_sums, items, scheduler="serial", shared=data)
    parallel = cluster.map(weighted_sums, items, cluster.share(data))
    assert cluster.worker_count == 2
    assert len(parallel) == len(items)
    assert np.array_equal(np.concatenate(serial), np.concatenate(parallel))
    # and the serial path is the plain loop
    assert np.array_equal(np.concatenate(serial), np.cumsum(data * np.sin(data), axis=1)[:, -1])


def test_tasks_run_in_worker_processes_not_here(cluster: TaskPool) -> None:
    pids = set(cluster.map(pid_of, range(20)))
    assert os.getpid() not in pids
    assert 1 <= len(pids) <= 2


def test_a_worker_killed_mid_run_costs_a_retry(cluster: TaskPool, tmp_path: Path) -> None:
    values = np.linspace(0.0, 1.0, 80).reshape(8, 10)
    marker = tmp_path / "killed"
    shared = (str(marker), values)
    expected = [float(np.sum(v ** 2)) for v in values]
    result = cluster.map(die_once, range(8), cluster.share(shared))
    assert marker.exists()  # the worker did die
    assert result == expected
    # the cluster is whole again for the next test
    assert sorted(cluster.map(weighted_sums, [(0, 2)], cluster.share(np.ones((2, 3)))))[0].size


def test_a_task_that_raises_is_retried_then_raises_here(cluster: TaskPool) -> None:
    with pytest.raises(ValueError, match="bad item 1"):
        cluster.map(failing, [1])


def test_serial_pool_runs_here_in_order() -> None:
    with TaskPool("serial") as pool:
        assert pool.client is None and pool.worker_count == 1
        assert pool.map(pid_of, range(3)) == [os.getpid()] * 3
        assert pool.map(lambda s, i: s[i], [2, 0, 1], pool.share("abc")) == ["c", "a", "b"]


@pytest.mark.parametrize("bad", ["parallel", "", "tcp//host"])
def test_bad_scheduler_is_named(bad: str) -> None:
    with pytest.raises(SchedulerError, match="is not 'serial', 'local' or a scheduler address"):
        check_scheduler(bad)


def test_named_and_address_schedulers() -> None:
    assert check_scheduler(None) == "local"
    assert check_scheduler("serial") == "serial"
    assert check_scheduler("tcp://127.0.0.1:8786") == "tcp://127.0.0.1:8786"
    assert check_scheduler("127.0.0.1:8786") == "127.0.0.1:8786"
    with pytest.raises(SchedulerError, match="workers = 0"):
        TaskPool("local", workers=0)


def test_unreachable_scheduler_is_one_error() -> None:
    with pytest.raises(SchedulerError, match="could not start or reach"):
        TaskPool("tcp://127.0.0.1:9", retries=0, timeout=1.0).open()


def test_chunks_cover_every_item_once() -> None:
    assert chunks(7, 3) == [slice(0, 3), slice(3, 6), slice(6, 7)]
    assert chunks(0, 3) == []
    assert chunks(2, 0) == [slice(0, 1), slice(1, 2)]


def numba_threads(shared: None, item: int) -> str:
    return os.environ.get("NUMBA_NUM_THREADS", "")


def test_workers_use_one_core_each(cluster: TaskPool) -> None:
    assert set(cluster.map(numba_threads, range(4))) == {"1"}


def start_environment(shared: None, item: int) -> dict[str, str]:
    """The environment the worker process was started with (glibc reads MALLOC_* then)."""
    raw = Path("/proc/self/environ").read_bytes().split(b"\0")
    pairs = (entry.decode(errors="replace").partition("=") for entry in raw if entry)
    return {key: value for key, _, value in pairs}


@pytest.mark.skipif(not Path("/proc/self/environ").exists(), reason="Linux's /proc only")
def test_workers_start_with_the_allocator_settings_and_leave_ours_alone() -> None:
    from ankleopt.parallel import WORKER_ALLOCATOR

    before = dict(os.environ)
    with TaskPool("local", workers=1) as pool:
        environments = pool.map(start_environment, range(2))
        assert dict(os.environ) == before  # the nanny's pre-spawn settings were undone here
    for environment in environments:
        for key, value in WORKER_ALLOCATOR.items():  # before the process started
            assert environment.get(key) == value, key
        # numba's thread count goes to the worker alone, after its start (set before the
        # spawn, the nanny would set it here too, against this process's running threads)
        assert environment.get("NUMBA_NUM_THREADS") == before.get("NUMBA_NUM_THREADS")
    assert dict(os.environ) == before


INTERRUPTED_RUN = """
import sys, time
from ankleopt.parallel import TaskPool

def slow(shared, item):
    time.sleep(30)
    return item

if __name__ == "__main__":
    try:
        with TaskPool("local", workers=2) as pool:
            print("ready", flush=True)
            pool.map(slow, range(4))
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
"""


def test_ctrl_c_to_the_whole_process_group_closes_the_cluster_cleanly(tmp_path: Path) -> None:
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "run.py"
    script.write_text(INTERRUPTED_RUN)
    def as_a_terminal_job() -> None:
        # a terminal's foreground job takes SIGINT by its default action; a child inherits
        # whatever its parent has (a background run ignores it): reset both here
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})

    process = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True,
                               preexec_fn=as_a_terminal_job)
    assert process.stdout is not None
    assert process.stdout.readline().strip() == "ready"
    time.sleep(1.0)  # the tasks are running in the workers
    os.killpg(process.pid, signal.SIGINT)  # as a terminal's Ctrl-C: every process of the group
    out, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert out.strip() == "interrupted"
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err


def test_the_only_worker_dying_loses_the_shared_data_and_they_are_sent_again(
        tmp_path: Path) -> None:
    values = np.arange(40.0).reshape(8, 5)
    marker = tmp_path / "killed"
    with TaskPool("local", workers=1) as pool:
        shared = pool.share((str(marker), values))
        result = pool.map(die_once, range(8), shared)
        assert marker.exists()
        assert result == [float(np.sum(v ** 2)) for v in values]
        assert pool.map(die_once, [0], shared) == [float(np.sum(values[0] ** 2))]
