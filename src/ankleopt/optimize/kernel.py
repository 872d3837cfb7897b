"""Compiled kernel of the spring-design fast path (numba), fused over designs x samples.

For each design (in parallel over designs) it evaluates, slot by slot over the samples (so
that a slot's kind of law is fixed over its inner loop) into one actuator-force buffer per
design: the springs' lengths from the basis ``l^2 = W @ G``, their forces and shares
``F_s dl_s/d(stroke)``; then over the samples the drive model, reducing to per-design sums and
extremes. It writes none of these laws itself: the weights, the length, the clutch's
window, the force law and share of every kind and the stored energy are
:func:`ankleopt.springs.basis_weights`, :func:`ankleopt.springs.length_and_slope`,
:func:`ankleopt.springs.clutch_window`, :func:`ankleopt.springs.in_window`,
:func:`ankleopt.springs.spring_law` and :func:`ankleopt.springs.stored_energy`,
the drive is :func:`ankleopt.drive.drive_step` (the per-sample law and the per-stride sums of
:func:`ankleopt.drive.drive_summary`), and :meth:`ankleopt.drive.DriveSummary.from_sums`
turns the sums into energies and peaks. :class:`ankleopt.optimize.SpringProblem` uses it by
default and keeps the numpy spring path (``engine="numpy"``) as its reference.

The kernel is cached (``cache=True``), and numba keys that cache on this file only: after
editing the laws in ``drive/law.py`` or ``springs.py``, touch this file (or delete its ``*.nbi`` /
``*.nbc`` files in ``__pycache__``) so the kernel is compiled again.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ankleopt.drive import SUMS, drive_step, start_sums
from ankleopt.springs import (
    CLUTCHED_KIND,
    basis_weights,
    clutch_window,
    in_window,
    length_and_slope,
    spring_law,
    stored_energy,
)

#: Columns of the kernel's per-design output: the drive's :data:`ankleopt.drive.SUMS`, then
#: the spring and force extremes and the springs' peak stored energies summed over the springs.
COLUMNS = (*SUMS, "max_abs_force", "max_abs_spring_force", "max_abs_deflection", "min_length",
           "peak_stored_energy")


@njit(parallel=True, cache=True, error_model="numpy", fastmath={"contract"})
def evaluate_designs(x: np.ndarray, values: np.ndarray, derivatives: np.ndarray,
                     modes: np.ndarray, base_force: np.ndarray, velocity: np.ndarray,
                     inertia_torque: np.ndarray, back_emf: np.ndarray,
                     constants: tuple[float, ...], layout: np.ndarray, fixed: np.ndarray,
                     references: np.ndarray,
                     cycle: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """Per-design reductions (m, len(COLUMNS)) for designs ``x`` (m, d).

    A clutched slot's rest length is its length at the engaging sample
    (:func:`ankleopt.springs.clutch_window`), from the same sum as every sample's length.

    ``values``/``derivatives``: (n, s, 8) spring bases (sample-major, for locality);
    ``modes``: (s,) :attr:`ankleopt.springs.SpringMode.code`; ``base_force``, ``velocity``:
    the no-spring actuator force [N] and stroke velocity [m/s] (n,); ``inertia_torque``,
    ``back_emf``: :func:`ankleopt.drive.sample_terms` [N m], [V] (n,); ``constants``:
    :attr:`ankleopt.drive.Drive.law_constants`. ``layout``: (s, 9) the column in ``x`` of each
    slot's :data:`ankleopt.optimize.problem.PARAMETERS`, -1 where its kind has no such
    variable and ``fixed`` (9,) gives the value; ``references``: (s,) the nonlinear slots'
    reference deflections [m]; ``cycle``: (n,) the samples' cycle fractions (clutch windows).
    """
    m = x.shape[0]
    slots = values.shape[1]
    n = base_force.shape[0]
    drive_columns = len(SUMS)
    out = np.empty((m, len(COLUMNS)))
    for i in prange(m):
        params = np.empty((slots, 9))
        weights = np.empty((slots, 8))
        rest = np.empty(slots)
        start = np.zeros(slots, dtype=np.int64)
        count = np.zeros(slots, dtype=np.int64)
        for s in range(slots):
            for c in range(9):
                column = layout[s, c]
                params[s, c] = x[i, column] if column >= 0 else fixed[c]
            w = basis_weights(params[s, 2], params[s, 3], params[s, 4], params[s, 5])
            for k in range(8):
                weights[s, k] = w[k]
            rest[s] = params[s, 1]
            if modes[s] >> 2 == CLUTCHED_KIND:  # the rest length: the engaging sample's length
                start[s], count[s] = clutch_window(cycle, params[s, 7], params[s, 8])
                j = start[s]
                squared = 0.0
                squared_slope = 0.0
                for k in range(8):  # the same sum as every sample's below
                    squared += weights[s, k] * values[j, s, k]
                    squared_slope += weights[s, k] * derivatives[j, s, k]
                rest[s] = length_and_slope(squared, squared_slope)[0]
        total = base_force.copy()
        max_spring = 0.0
        max_defl = 0.0
        min_len = np.inf
        stored = 0.0
        for s in range(slots):  # slot-major: the slot's kind is fixed over its samples
            mode = modes[s]
            clutched = mode >> 2 == CLUTCHED_KIND
            peak_energy = 0.0
            for j in range(n):
                squared = 0.0
                squared_slope = 0.0
                for k in range(8):
                    squared += weights[s, k] * values[j, s, k]
                    squared_slope += weights[s, k] * derivatives[j, s, k]
                length, slope = length_and_slope(squared, squared_slope)
                engaged = 1.0
                if clutched:
                    engaged = 1.0 if in_window(j, start[s], count[s], n) else 0.0
                stretch, spring, share = spring_law(length, slope, params[s, 0], rest[s],
                                                    mode, params[s, 6], references[s],
                                                    engaged)
                min_len = min(min_len, length)
                max_defl = max(max_defl, abs(stretch))
                max_spring = max(max_spring, abs(spring))
                peak_energy = max(peak_energy, stored_energy(stretch, spring, mode,
                                                             params[s, 6]))
                total[j] += share
            stored += peak_energy
        sums = start_sums()
        max_force = 0.0
        for j in range(n):
            force = total[j]
            max_force = max(max_force, abs(force))
            sums = drive_step(sums, force, velocity[j], inertia_torque[j], back_emf[j],
                              constants)
        for k in range(drive_columns):
            out[i, k] = sums[k]
        out[i, drive_columns] = max_force
        out[i, drive_columns + 1] = max_spring
        out[i, drive_columns + 2] = max_defl
        out[i, drive_columns + 3] = min_len
        out[i, drive_columns + 4] = stored
    return out
