"""Benchmark (not a test): the batched full chain over geometries, and MuJoCo on the same job.

Run: ``python benchmarks/bench_geometry.py [--geometries G]``. Target: >= 1e7 geometry-samples
per second on 2 cores (<= 0.1 ms per 1000-sample cycle per geometry), kinematics and the 21
Newton-Euler equations of :func:`ankleopt.dynamics.batched.batched_inverse_dynamics`, each
geometry with its own seed trajectory, inertia and ankle reference point, stance loads.

MuJoCo (the ``bench`` extra) does the same inverse dynamics of Table 1's design over the same
samples in the same run: an MJCF of the seven bodies as a tree (thigh, shank, link 2 and link 3
on it, link 4, housing and the rod on a slide joint), cut open at P; ``mj_inverse`` gives the
tree's generalised forces for the given joint positions, velocities and accelerations, and
the two cuts at P (link 4 - link 3 pin, rod - link 3 pin) are closed by solving, per sample,
the 7 generalised-force equations for the hip torque, knee torque, actuator force and the two
pin forces at P, with the cut points' Jacobians (``mj_jac``) and the ground wrench on link 3
mapped by its Jacobians. MuJoCo does not solve the loop's kinematics: it is given the joint
motion that ankleopt's closed form computes. The script prints its actuator force's largest
difference from ankleopt's (relative), so the two are checked to compute the same thing.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ankleopt.dynamics.batched import GeometryBatch, batched_inertia, batched_inverse_dynamics
from ankleopt.geometry import LinkageGeometry
from ankleopt.simulation import Design, resolve_subject
from mujoco_chain import mujoco_inverse_dynamics


def _geometries(count: int, rng: np.random.Generator) -> list[LinkageGeometry]:
    """Random valid geometries within +-10 % of Table 1 (lengths, stroke ends), +-10 deg."""
    base, out = LinkageGeometry(), []
    while len(out) < count:
        f = 1 + 0.1 * (2 * rng.random(6) - 1)
        try:
            out.append(LinkageGeometry(
                link1_length=base.link1_length * f[0], link2_length=base.link2_length * f[1],
                link3_length=base.link3_length * f[2], link4_length=base.link4_length * f[3],
                theta1=base.theta1 + math.radians(10) * (2 * rng.random() - 1),
                stroke_min=base.stroke_min * f[4],
                stroke_max=min(base.stroke_max * f[5], 0.97 * (base.link1_length * f[0]
                                                               + base.link4_length * f[3]))))
        except ValueError:
            continue
    return out


def _batched(design: Design, gait, geometries, unknowns: str) -> tuple[float, np.ndarray]:
    gait, body_mass, height, _, segments = resolve_subject(design, gait)
    batch = GeometryBatch.of(geometries)
    profiles = [design.stroke.build(gait, g) for g in geometries]
    stroke = np.stack([p.stroke for p in profiles])
    velocity = np.stack([p.stroke_velocity for p in profiles])
    acceleration = np.stack([p.stroke_acceleration for p in profiles])
    stance = gait.stance.astype(float)
    args = (segments, (gait.thigh_angle(0), gait.thigh_angle(1), gait.thigh_angle(2)),
            (gait.knee_flexion, gait.knee_flexion_velocity, gait.knee_flexion_acceleration),
            (stroke, velocity, acceleration))
    kwargs = {"ground_force": gait.ground_reaction_force * stance[:, None],
              "ground_couple": -gait.ankle_moment * stance, "unknowns": unknowns}

    def run() -> np.ndarray:  # inertia per geometry included in the time
        inertia = batched_inertia(batch, body_mass=body_mass, height=height, segments=segments)
        return batched_inverse_dynamics(batch, inertia, *args, **kwargs)  # type: ignore[arg-type]

    run()  # compile / load the cache
    best = math.inf
    for _ in range(5):
        start = time.perf_counter()
        out = run()
        best = min(best, time.perf_counter() - start)
    return len(geometries) * gait.samples / best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--geometries", type=int, default=2000)
    args = parser.parse_args()
    design = Design()
    gait = design.gait.load()
    geometries = [design.geometry, *_geometries(args.geometries - 1, np.random.default_rng(0))]
    from numba import get_num_threads

    print(f"cores: {os.cpu_count()}; numba threads: {get_num_threads()}; geometries: "
          f"{len(geometries)}; samples per cycle: {gait.samples}")
    rate, forces = _batched(design, gait, geometries, "actuator")
    rate_all, _ = _batched(design, gait, geometries, "all")
    per_cycle = 1e3 * gait.samples / rate
    print(f"batched full chain, actuator force: {rate:.3g} geometry-samples/s "
          f"({per_cycle:.3f} ms per 1000-sample cycle per geometry; target >= 1e7 /s)")
    print(f"batched full chain, all 21 unknowns: {rate_all:.3g} geometry-samples/s")
    found = mujoco_inverse_dynamics(design, gait)
    if found is None:
        print("MuJoCo not installed (the 'bench' extra): no comparison")
        return
    closed, tree, actuator = found
    difference = float(np.max(np.abs(actuator - forces[0])) / np.max(np.abs(forces[0])))
    print(f"MuJoCo {__import__('mujoco').__version__}, Table 1's design, same samples: "
          f"{closed:.3g} samples/s with the loop closed (mj_inverse + mj_jac + 7x7 solve), "
          f"{tree:.3g} samples/s for mj_inverse of the open tree alone")
    print(f"MuJoCo's actuator force against ankleopt's: largest difference "
          f"{difference:.2e} of the peak")
    print(f"ratio, batched engine (actuator force) / MuJoCo: {rate / closed:.0f}x with the loop "
          f"closed, {rate / tree:.0f}x against mj_inverse alone")


if __name__ == "__main__":
    main()
