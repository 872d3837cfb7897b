"""Benchmark (not a test): the pictures ``ankleopt simulate`` writes, target < 3 s for the GIF.

Run: ``python benchmarks/bench_pictures.py [--frames N]``. It simulates the seed's design with
the 3-4 spring once, then times each picture the simulate report writes (the mechanism at four
instants and the transmission, PNG and SVG; the GIF of one design) and a GIF of two designs
side by side, and prints the times (wall clock and this process's CPU time: on a shared
machine the wall clock grows with the load) and the GIFs' sizes.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from ankleopt import Design, LinkageGeometry, Spring, simulate
from ankleopt.report.plots.common import save_figure
from ankleopt.report.plots.mechanism import (
    animate_mechanism,
    plot_mechanism_instants,
    plot_transmission,
)

TARGET_S = 3.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=40)
    args = parser.parse_args()
    seed = simulate(Design(springs=(Spring(pair="3-4", stiffness=1000.0),)))
    other = simulate(Design(geometry=LinkageGeometry.from_mm_deg(link1_length=60.0,
                                                                 link4_length=80.0,
                                                                 stroke_max=124.0)))
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder)
        jobs = {
            "mechanism.png/.svg": lambda: save_figure(plot_mechanism_instants(seed), out,
                                                      "mechanism"),
            "transmission.png/.svg": lambda: save_figure(plot_transmission(seed), out,
                                                         "transmission"),
            "mechanism.gif (one design)": lambda: animate_mechanism(
                [seed], ["Table 1"], out / "one.gif", frames=args.frames),
            "GIF of two designs": lambda: animate_mechanism(
                [seed, other], ["Table 1", "other"], out / "two.gif", frames=args.frames),
        }
        for name, job in jobs.items():
            started, cpu = time.perf_counter(), time.process_time()
            job()
            elapsed = time.perf_counter() - started
            cpu = time.process_time() - cpu
            verdict = ""
            if name.endswith("gif (one design)"):  # judged on CPU time, not the machine's load
                verdict = (f"; target < {TARGET_S:g} s of CPU "
                           f"[{'meets target' if cpu < TARGET_S else 'ABOVE TARGET'}]")
            print(f"{name}: {elapsed:.2f} s ({cpu:.2f} s of CPU){verdict}")
        for gif in ("one.gif", "two.gif"):
            print(f"{gif}: {(out / gif).stat().st_size / 1e6:.2f} MB, {args.frames} frames")
    print(f"{os.cpu_count()} cores")


if __name__ == "__main__":
    main()
