"""Benchmark (not a test): the co-design on the bundled defaults, target < 60 s on 2 cores.

Run: ``python benchmarks/bench_codesign.py [--generations N] [--scheduler local|serial]
[--dask-default-allocator]``. It
times what ``ankleopt optimize --vary spring,trajectory,drive`` runs (every catalogue motor
optimised on its own, with and without the spring, every optimum simulated in full; by default
each motor one task on an embedded Dask LocalCluster, as the command does) and prints the time
per motor and in all, with the machine's core count and load.
"""

from __future__ import annotations

import argparse
import os
import time

from ankleopt import Design
from ankleopt.optimize.codesign import CoDesignSettings, catalogue_motors
from ankleopt.optimize.codesign_runner import codesign


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--generations", type=int, default=60)
    parser.add_argument("--vary", default="spring,trajectory,drive")
    parser.add_argument("--scheduler", default="local")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--dask-default-allocator", action="store_true",
                        help="start the workers with Dask's own allocator settings (the heap "
                             "trimmed past 64 KiB), not ankleopt.parallel.WORKER_ALLOCATOR: "
                             "what the latter saves")
    args = parser.parse_args()
    if args.dask_default_allocator:
        import ankleopt.parallel

        ankleopt.parallel.WORKER_ALLOCATOR.clear()
    motors = catalogue_motors()
    before = os.getloadavg()[0]
    started = time.perf_counter()
    result = codesign(Design(), CoDesignSettings(vary=tuple(args.vary.split(","))),
                      motors=motors, generations=args.generations, scheduler=args.scheduler,
                      workers=args.workers)
    elapsed = time.perf_counter() - started
    load = os.getloadavg()[0]
    print(f"co-design --vary {args.vary}, {len(motors)} motors, {args.generations} generations, "
          f"scheduler {args.scheduler}"
          f"{', Dask default allocator' if args.dask_default_allocator else ''}, "
          f"{os.cpu_count()} cores (load average "
          f"{before:.1f} before, {load:.1f} after): {elapsed:.1f} s "
          f"({elapsed / len(motors):.1f} s per motor); "
          f"target < 60 s [{'meets target' if elapsed < 60 else 'ABOVE TARGET'}]")
    best = result.best
    print(f"best: {best.motor.name}, {best.value('energy'):.3f} J per stride, within every "
          f"rating and task constraint: {best.feasible}")


if __name__ == "__main__":
    main()
