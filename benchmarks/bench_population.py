"""Benchmark (not a test): 100 gait cycles x 1e5 spring designs, serial against 1 and 2 Dask
workers, wall time and peak memory, and how it extrapolates to N workers.

Run: ``python benchmarks/bench_population.py [--cycles 100] [--designs 100000]``.

The cycles are the bundled trial's right and left cycles, each at ten cadences (0.85x to
1.15x its period) and five body masses (60 to 90 kg): 100 different cycles of 1000 samples.
The designs are one linear spring between links 3 and 4 (6 variables), uniformly random within
the optimiser's bounds. Each design is evaluated exactly on every cycle's fixed stroke by the
fast path (:class:`ankleopt.optimize.SpringProblem`'s compiled kernel), aggregated over the
cycles (the worst cycle, constraints on every cycle) by
:class:`ankleopt.optimize.robust.CycleSetProblem`: the tasks are one cycle x a chunk of
designs (``SPRING_TASK_SIZE``), the per-cycle data shared with the workers once.

Three runs: ``serial`` (this process, numba's threads over the designs: all cores), a
LocalCluster of 1 and of 2 worker processes (one thread each). Every run's aggregate is
checked bit for bit against the serial one. Peak memory: this process's Python allocations
(``tracemalloc``, per run) and peak resident size (over the whole benchmark), each worker's
peak resident size (``VmHWM``, in the worker).

Extrapolation: with the 1- and 2-worker wall times ``T1 = W + O`` and ``T2 = W / 2 + O``
(``W`` the work that divides among workers, ``O`` what does not: the driver's assembly of the
results, the task round trips), ``T(N) = W / N + O``; the cluster's start-up is timed apart.
On a machine shared with other work the wall times are unreliable, so the same model is also
given in CPU time: ``W`` the workers' CPU seconds over the run, ``O`` the driver's.
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import tracemalloc
from dataclasses import replace
from typing import Any

import numpy as np

from ankleopt.optimize.problem import SpringProblem, SpringSlot
from ankleopt.optimize.robust import CycleSetProblem
from ankleopt.parallel import TaskPool
from ankleopt.simulation import Design


def peak_rss_mib() -> float:
    """This process's peak resident set size [MiB]: ``VmHWM`` of ``/proc/self/status`` (Linux;
    unlike ``ru_maxrss`` it is not inherited from the parent by a spawned worker), else
    ``ru_maxrss``."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def cpu_seconds() -> float:
    """CPU time of this process so far, all its threads [s]."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def cycles(count: int) -> tuple[list[str], list[Any]]:
    design = Design()
    labels, gaits = [], []
    periods = np.linspace(0.85, 1.15, 10)
    masses = np.linspace(60.0, 90.0, 5)
    for side in ("right", "left"):
        gait = replace(design.gait, side=side).load()
        for factor in periods:
            for mass in masses:
                labels.append(f"{side}, period x{factor:.3f}, {mass:.1f} kg")
                gaits.append(gait.scaled(body_mass=float(mass), period=gait.period * factor))
    if count > len(gaits):
        raise SystemExit(f"--cycles {count}: at most {len(gaits)}")
    return labels[:count], gaits[:count]


def run(problem: CycleSetProblem, x: np.ndarray, block: int) -> tuple[np.ndarray, np.ndarray]:
    """The aggregate and feasibility of every design, a block of designs per evaluation (the
    driver holds one block's per-cycle results at a time)."""
    values, feasible = np.empty(x.shape[0]), np.empty(x.shape[0], dtype=bool)
    for start in range(0, x.shape[0], block):
        evaluation = problem.evaluate(x[start:start + block])
        values[start:start + block] = evaluation.objectives["energy"]
        feasible[start:start + block] = evaluation.feasible
    return values, feasible


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cycles", type=int, default=100)
    parser.add_argument("--designs", type=int, default=100_000)
    parser.add_argument("--block", type=int, default=20_000,
                        help="designs per evaluation call (driver memory)")
    args = parser.parse_args()
    cores = os.cpu_count() or 1
    started = time.perf_counter()
    labels, gaits = cycles(args.cycles)
    design = Design()
    slot = SpringSlot.along_links(design.geometry, "3-4")
    problems = [SpringProblem(design, [slot], cycles=[g]) for g in gaits]
    setup = time.perf_counter() - started
    bounds = np.array(problems[0].bounds)
    x = bounds[:, 0] + np.random.default_rng(0).random((args.designs, bounds.shape[0])) * (
        bounds[:, 1] - bounds[:, 0])
    samples = gaits[0].samples
    work = args.designs * args.cycles * samples
    print(f"{args.cycles} cycles x {args.designs:.0e} designs x {samples} samples = {work:.2e} "
          f"design-samples; {cores} cores; set-up (one full simulation per cycle, spring "
          f"bases) {setup:.1f} s; load average {os.getloadavg()[0]:.1f} (other work on the "
          f"machine slows every run)")
    CycleSetProblem(problems[:1], labels[:1]).evaluate(x[:10])  # compile / load the kernel
    reference: np.ndarray | None = None
    times: dict[str, float] = {}
    cpu: dict[str, tuple[float, float]] = {}
    for name, workers in (("serial", None), ("1 worker", 1), ("2 workers", 2)):
        tracemalloc.start()
        pool = TaskPool("serial" if workers is None else "local", workers=workers)
        opened = time.perf_counter()
        pool.open()
        start_up = time.perf_counter() - opened
        problem = CycleSetProblem(problems, labels, aggregate="worst", pool=pool)
        if workers is not None:  # warm: every worker loads the kernel and gets the data
            size, problem.task_size = problem.task_size, 1
            problem.evaluate(x[:4 * workers])
            problem.task_size = size
        worker_cpu = (sum(pool.client.run(cpu_seconds).values())
                      if pool.client is not None else 0.0)
        driver_cpu = cpu_seconds()
        began = time.perf_counter()
        values, feasible = run(problem, x, args.block)
        elapsed = time.perf_counter() - began
        driver_cpu = cpu_seconds() - driver_cpu
        worker_cpu = (sum(pool.client.run(cpu_seconds).values()) - worker_cpu
                      if pool.client is not None else 0.0)
        cpu[name] = (driver_cpu, worker_cpu)
        worker_rss = (list(pool.client.run(peak_rss_mib).values())
                      if pool.client is not None else [])
        pool.close()
        _, driver_peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        same = "reference" if reference is None else (
            "identical to serial" if np.array_equal(values, reference) else "DIFFERS FROM SERIAL")
        reference = values if reference is None else reference
        times[name] = elapsed
        print(f"{name:>9}: {elapsed:7.1f} s wall ({work / elapsed:.2e} design-samples/s; "
              f"cluster start {start_up:.1f} s apart), CPU {cpu[name][0]:.1f} s here + "
              f"{cpu[name][1]:.1f} s in the workers; {int(feasible.sum())} feasible; driver "
              f"peak {driver_peak / 2**20:.0f} MiB traced, {peak_rss_mib():.0f} MiB resident"
              + (f"; workers' peak resident {', '.join(f'{r:.0f}' for r in worker_rss)} MiB"
                 if worker_rss else "") + f"; {same}")
    t1, t2 = times["1 worker"], times["2 workers"]
    divisible, fixed = 2.0 * (t1 - t2), 2.0 * t2 - t1
    print(f"wall-time model T(N) = W/N + O from 1 and 2 workers: W = {divisible:.1f} s, "
          f"O = {fixed:.1f} s; speed-up at 2 workers {t1 / t2:.2f}x on {cores} cores "
          f"(load average now {os.getloadavg()[0]:.1f})")
    work_cpu = cpu["2 workers"][1]  # what divides among workers: their CPU time
    driver = cpu["2 workers"][0]    # what does not: the driver's (assembly, serialisation)
    print(f"CPU-time model (not slowed by other work on the machine): the tasks' CPU time "
          f"W = {work_cpu:.1f} s (serial's numba threads: {cpu['serial'][0]:.1f} s), the "
          f"driver's O = {driver:.1f} s; T(N) ~ W/N + O on N free cores:")
    for n in (1, 2, 4, 8, 16, 64):
        print(f"  N = {n:>2} workers: T ~ {work_cpu / n + driver:.1f} s")
    print("(W/N assumes a free core per worker and tasks >= 2N; O grows with the number of "
          "designs: the driver assembles every design's per-cycle results)")


if __name__ == "__main__":
    main()
