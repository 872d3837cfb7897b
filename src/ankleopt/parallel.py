"""Independent tasks, in this process or on Dask distributed: :class:`TaskPool`, :func:`map_tasks`.

Generic: it knows nothing of the physics. A *task* is ``fn(shared, item)``: ``shared`` is
read-only data every task needs (sent to each worker once, :meth:`TaskPool.share`), ``item``
what this task computes on (small). Results come back **in the order of the items**, whatever
the order the tasks finish in, so a reduction over them is the same, bit for bit, as a serial
run's: the same function runs on the same inputs, only elsewhere.

Schedulers (``scheduler=``):

``"serial"``
    No Dask: the tasks run one after the other in this process (small runs; the reference).
``"local"``
    An embedded :class:`distributed.LocalCluster` of worker *processes* (one thread each, as
    many as cores unless ``workers`` says otherwise, one thread each for numba and BLAS too:
    :data:`WORKER_ENVIRONMENT`; no dashboard, quiet logs), started when
    the pool opens and closed when it closes: nothing to set up.
ADDRESS (e.g. ``"tcp://10.0.0.5:8786"``)
    An existing cluster's scheduler (``dask scheduler`` + ``dask worker``, or a
    ``dask_jobqueue.SLURMCluster``'s ``scheduler_address``); the pool connects a client and
    leaves the cluster running when it closes.

A task that raises is retried ``retries`` times; a worker process that dies mid-task (killed,
out of memory) is replaced by its nanny and its tasks are run again elsewhere (the scheduler's
``distributed.scheduler.allowed-failures``, default 3), so it costs a retry, not the run. The
shared data are broadcast to every worker; should every worker holding them die, they are sent
again from here and the map is run again (the same results: every task is a pure function).

Ctrl-C: the workers of an embedded cluster are started with SIGINT blocked, so the
interrupt reaches only this process (also one sent to the whole process group, as a terminal
does); the pool then closes the cluster and re-raises :class:`KeyboardInterrupt` (the CLI
turns it into exit code 130). An interrupt while the cluster starts is kept and raised as soon
as it has started.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import CancelledError
from contextlib import contextmanager
from dataclasses import dataclass
from types import TracebackType
from typing import Any, Generic, TypeVar

from ankleopt.errors import AnkleoptError

S = TypeVar("S")
T = TypeVar("T")
R = TypeVar("R")

#: The schedulers by name; anything else is a scheduler address.
NAMED_SCHEDULERS = ("serial", "local")
#: One core per worker process: numba's, OpenMP's and BLAS's threads (the kernel is
#: parallel over designs within a process; across workers the tasks are the parallelism).
WORKER_ENVIRONMENT = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
                      "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
#: glibc's allocator in each worker process, set before the process starts (Dask's
#: ``distributed.nanny.pre-spawn-environ``, whose own default trims the heap back to the
#: system past 64 KiB): the numpy temporaries of a generation (megabytes each) are reused from
#: the heap instead of being mapped, faulted in page by page and unmapped again, and the heap
#: is not trimmed. Two workers of the co-design on 2 cores ran 2x slower without it, in system
#: time (``benchmarks/bench_codesign.py``). A worker's memory stays at its peak instead. Only
#: these go before the spawn: the nanny sets them in this process first (here they are read at
#: start only, so they do nothing), while :data:`WORKER_ENVIRONMENT` goes to the worker alone
#: (``NUMBA_NUM_THREADS`` set here would clash with this process's running numba threads).
WORKER_ALLOCATOR = {"MALLOC_TRIM_THRESHOLD_": str(2**31),
                    "MALLOC_MMAP_THRESHOLD_": str(2**25),  # glibc's largest: 32 MiB
                    "MALLOC_TOP_PAD_": str(2**26)}
#: Retries of a task that raised (a dead worker's tasks are rerun by the scheduler as well).
DEFAULT_RETRIES = 2


class SchedulerError(AnkleoptError):
    """A scheduler that cannot be used: a bad name or address, a cluster that does not start."""


@dataclass
class Shared(Generic[S]):
    """Read-only data shared by every task: the value itself (serial) or its Dask future,
    valid while the pool stays open (``session``: which opening of the pool made it);
    ``local`` keeps the value here, to send it again should every worker holding it die."""

    value: Any
    session: int = 0
    local: Any = None


def check_scheduler(scheduler: str | None) -> str:
    """The scheduler's canonical form (``None`` is ``"local"``), or a :class:`SchedulerError`
    naming the value and what is accepted."""
    if scheduler is None:
        return "local"
    text = str(scheduler).strip()
    if text in NAMED_SCHEDULERS:
        return text
    if "://" in text or (":" in text and text.rsplit(":", 1)[1].isdigit()):
        return text
    raise SchedulerError(f"scheduler {scheduler!r} is not 'serial', 'local' or a scheduler "
                         f"address such as tcp://HOST:8786")


def _check_workers(workers: int | None) -> int | None:
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise SchedulerError(f"workers = {workers!r} must be an integer >= 1")
    return workers


@contextmanager
def _sigint_deferred() -> Iterator[None]:
    """While an embedded cluster starts: SIGINT ignored, so the worker processes spawned
    meanwhile inherit the ignored signal (an interrupt reaches this process only), and
    blocked in this thread (and the threads it starts), so that an interrupt meanwhile is
    kept pending and raised here once the handler is back, not lost."""
    if (threading.current_thread() is not threading.main_thread()
            or not hasattr(signal, "pthread_sigmask")):
        yield
        return
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, handler)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)


@contextmanager
def _environment_kept() -> Iterator[None]:
    """This process's environment as it was before the block: Dask's nanny sets its
    pre-spawn variables here before it spawns a worker, for the worker to inherit."""
    saved = dict(os.environ)
    try:
        yield
    finally:
        os.environ.clear()
        os.environ.update(saved)


@contextmanager
def _sigint_held() -> Iterator[None]:
    """SIGINT blocked in this (the main) thread while the block runs and delivered as soon as
    it ends: a Ctrl-C while the Dask client works on its event loop would otherwise be caught
    there and lost (seen under load: the run went on to its end)."""
    if (threading.current_thread() is not threading.main_thread()
            or not hasattr(signal, "pthread_sigmask")):
        yield
        return
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)


def _ignore_interrupts_plugin() -> Any:
    """A worker plugin that ignores SIGINT in every worker, also one its nanny restarts."""
    from distributed.diagnostics.plugin import WorkerPlugin

    class IgnoreInterrupts(WorkerPlugin):
        name = "ankleopt-ignore-sigint"

        def setup(self, worker: Any) -> None:
            if threading.current_thread() is threading.main_thread():
                signal.signal(signal.SIGINT, signal.SIG_IGN)

    return IgnoreInterrupts()


class TaskPool:
    """Where tasks run: in this process, an embedded cluster, or an existing one.

    Open it once for a whole optimisation (``with TaskPool("local") as pool: ...``): the
    cluster starts once and every generation's tasks run on it; :meth:`share` the read-only
    data once and pass the handle to every :meth:`map`.

    Parameters
    ----------
    scheduler : {"serial", "local"} or str, optional
        See the module's docstring; ``None`` is ``"local"``.
    workers : int, optional
        Worker processes of an embedded cluster (default: the cores of this machine).
    retries : int
        Times a task that raised is retried before the error is raised here.
    timeout : float
        How long to try reaching a scheduler at an address [s].
    """

    def __init__(self, scheduler: str | None = "local", *, workers: int | None = None,
                 retries: int = DEFAULT_RETRIES, timeout: float = 30.0) -> None:
        self.scheduler = check_scheduler(scheduler)
        self.workers = _check_workers(workers)
        if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
            raise SchedulerError(f"retries = {retries!r} must be an integer >= 0")
        self.retries = retries
        self.timeout = float(timeout)
        self._cluster: Any = None
        self._client: Any = None
        self._open = False
        self.session = 0

    # -- lifetime -----------------------------------------------------------------------------
    @property
    def is_serial(self) -> bool:
        return self.scheduler == "serial"

    @property
    def client(self) -> Any:
        """The :class:`distributed.Client` (``None`` on the serial path)."""
        return self._client

    @property
    def worker_count(self) -> int:
        """Workers the tasks are spread over (1 on the serial path)."""
        if self._client is None:
            return 1
        return max(1, len(self._client.scheduler_info()["workers"]))

    def open(self) -> TaskPool:
        """Start (or connect to) the cluster; a no-op on the serial path or when open."""
        if self._open:
            return self
        self._open = True
        self.session += 1
        if self.is_serial:
            return self
        import dask
        from distributed import Client, LocalCluster

        try:
            if self.scheduler == "local":
                with _sigint_deferred(), _environment_kept(), dask.config.set(
                        {"distributed.nanny.pre-spawn-environ": {
                            **dask.config.get("distributed.nanny.pre-spawn-environ", {}),
                            **WORKER_ALLOCATOR}}):
                    self._cluster = LocalCluster(
                        n_workers=self.workers or os.cpu_count() or 1, threads_per_worker=1,
                        processes=True, dashboard_address=None, silence_logs=logging.ERROR,
                        env=dict(WORKER_ENVIRONMENT),
                        # no dashboard; the scheduler's small HTTP server (health checks)
                        # on a free port, not 8787, which another cluster may hold
                        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
                    self._client = Client(self._cluster)
                    self._client.register_plugin(_ignore_interrupts_plugin())
            else:
                self._client = Client(self.scheduler, timeout=self.timeout)
        except KeyboardInterrupt:
            self.close()
            raise
        except (OSError, TimeoutError, RuntimeError, ValueError) as exc:
            self.close()
            raise SchedulerError(f"scheduler {self.scheduler!r}: could not start or reach "
                                 f"the cluster: {exc}") from None
        return self

    def close(self) -> None:
        """Close the client and an embedded cluster (an external cluster keeps running)."""
        client, cluster = self._client, self._cluster
        self._client = self._cluster = None
        self._open = False
        try:
            if client is not None:
                client.close()
        finally:
            if cluster is not None:
                cluster.close()

    def __enter__(self) -> TaskPool:
        return self.open()

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()

    # -- data and tasks -----------------------------------------------------------------------
    def share(self, value: S) -> Shared[S]:
        """Send read-only ``value`` to every worker once; the handle goes to :meth:`map`."""
        self.open()
        if self._client is None:
            return Shared(value, self.session)
        [future] = self._client.scatter([value], broadcast=True, hash=False)
        return Shared(future, self.session, value)

    def map(self, fn: Callable[[Any, T], R], items: Iterable[T],
            shared: Shared[S] | None = None) -> list[R]:
        """``[fn(shared, item) for item in items]``, on the pool; results in the items' order.

        ``fn`` must be importable by the workers (a module-level function). Without
        ``shared``, ``fn`` gets ``None`` as its first argument.
        """
        self.open()
        items = list(items)
        if shared is not None and shared.session != self.session:
            raise SchedulerError("shared data of a pool since closed: share them again")
        if self._client is None:
            return [fn(None if shared is None else shared.value, item) for item in items]
        try:
            return self._submit(fn, items, shared)
        except CancelledError:  # the shared data were lost with every worker holding them
            if shared is None:
                raise
            [shared.value] = self._client.scatter([shared.local], broadcast=True, hash=False)
            return self._submit(fn, items, shared)

    def _submit(self, fn: Callable[[Any, T], R], items: list[T],
                shared: Shared[Any] | None) -> list[R]:
        data = None if shared is None else shared.value
        futures: list[Any] = []
        try:
            with _sigint_held():  # an interrupt while the client submits (or gathers, below)
                futures += [self._client.submit(fn, data, item, pure=False,  # would be lost in
                                                retries=self.retries)  # its event loop: it
                            for item in items]  # is held and raised here, after it
            _wait_here(futures)
            with _sigint_held():
                results = list(self._client.gather(futures))
            return results
        finally:
            for future in futures:
                future.release()


def _wait_here(futures: Sequence[Any]) -> None:
    """Wait for every future by polling from this thread (from 0.5 ms to 20 ms apart): an
    interrupt then arrives here, not inside a wait running on the client's event loop (which
    would be left behind and logged as an exception nobody retrieved)."""
    pause = 0.0005
    pending = list(futures)
    while pending:
        pending = [f for f in pending if not f.done()]
        if pending:
            time.sleep(pause)
            pause = min(2 * pause, 0.02)


def map_tasks(fn: Callable[[S, T], R], items: Sequence[T], *, scheduler: str | None = "local",
              workers: int | None = None, shared: S | None = None,
              retries: int = DEFAULT_RETRIES) -> list[R]:
    """Run ``fn(shared, item)`` for every item on a pool opened for this call only.

    See :class:`TaskPool` for the arguments; to run many maps on one cluster (an
    optimisation's generations), open a :class:`TaskPool` once instead.
    """
    with TaskPool(scheduler, workers=workers, retries=retries) as pool:
        return pool.map(fn, items, None if shared is None else pool.share(shared))


def chunks(count: int, size: int) -> list[slice]:
    """``count`` items in consecutive slices of at most ``size`` (>= 1)."""
    size = max(1, int(size))
    return [slice(start, min(start + size, count)) for start in range(0, count, size)]


__all__ = ["DEFAULT_RETRIES", "NAMED_SCHEDULERS", "WORKER_ENVIRONMENT", "SchedulerError",
           "Shared", "TaskPool", "check_scheduler", "chunks", "map_tasks"]
