"""The full chain for many stroke trajectories at once: kinematics and the 21 equations, batched.

When the trajectory is a design variable the no-spring actuator force changes with every
candidate, so the spring fast path needs it anew. The steps of :func:`ankleopt.simulate` are
all vectorised over samples, so candidates are stacked along the sample axis and solved in one
call of each step: the same functions, the same numbers (the tests hold each row equal to a
full simulation to round-off), at the per-sample cost of one long cycle.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ankleopt.dynamics import ExternalLoads, chain_motion, ground_wrench, newton_euler
from ankleopt.gait import GaitCycle
from ankleopt.kinematics import solve_kinematics
from ankleopt.simulation import Design, LoadMode, resolve_subject
from ankleopt.stroke import StrokeProfile, Trajectories

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Baselines:
    """No-spring actuator forces of m trajectories on one gait cycle, (m, n) arrays: of one
    geometry (:func:`baseline_forces`) or each of its own
    (:func:`ankleopt.optimize.geometry_chain.geometry_forces`).

    Attributes
    ----------
    force : ndarray
        Actuator force without springs [N], + pushes O and P apart (from
        :func:`~ankleopt.optimize.geometry_chain.geometry_forces` with ``unknowns="all"``:
        (m, n, 21), :data:`ankleopt.dynamics.UNKNOWNS`).
    stroke, stroke_velocity, stroke_acceleration : ndarray
        The trajectories [m], [m/s], [m/s^2].
    gait : GaitCycle
        The cycle, scaled to the design's body mass.
    """

    force: Array
    stroke: Array
    stroke_velocity: Array
    stroke_acceleration: Array
    gait: GaitCycle


def baseline_forces(design: Design, gait: GaitCycle,
                    profiles: Sequence[StrokeProfile] | Trajectories) -> Baselines:
    """The no-spring actuator force of ``design`` for each stroke profile, in one batched solve.

    Parameters
    ----------
    design : Design
        Geometry, inertia, load mode and gravity (its springs and stroke are not used).
    gait : GaitCycle
        The cycle the profiles are on (each profile has its samples).
    profiles : sequence of StrokeProfile, or Trajectories
        m trajectories on ``gait``'s grid (:class:`~ankleopt.stroke.Trajectories`: (m, n)
        arrays, as :func:`ankleopt.stroke.parametric_strokes` builds them).

    Returns
    -------
    Baselines
    """
    gait, _, _, inertia, segments = resolve_subject(design, gait)
    n = gait.samples
    if isinstance(profiles, Trajectories):
        m = profiles.stroke.shape[0]
        stroke = profiles.stroke.reshape(-1)
        velocity = profiles.stroke_velocity.reshape(-1)
        acceleration = profiles.stroke_acceleration.reshape(-1)
    else:
        m = len(profiles)
        stroke = np.concatenate([p.stroke for p in profiles])
        velocity = np.concatenate([p.stroke_velocity for p in profiles])
        acceleration = np.concatenate([p.stroke_acceleration for p in profiles])

    def tile(values: Array) -> Array:
        return np.tile(values, (m, *([1] * (values.ndim - 1))))

    kinematics = solve_kinematics(design.geometry, stroke, velocity, acceleration)
    motion = chain_motion(design.geometry, segments, tile(gait.thigh_angle(0)),
                          tile(gait.thigh_angle(1)), tile(gait.thigh_angle(2)),
                          tile(gait.knee_flexion), tile(gait.knee_flexion_velocity),
                          tile(gait.knee_flexion_acceleration), kinematics.stroke, velocity,
                          acceleration, kinematics=kinematics)
    loads = ExternalLoads()
    if design.load_mode is LoadMode.STANCE:  # as in simulate: the ground wrench in stance only
        in_stance = gait.stance.astype(float)
        loads = loads + ground_wrench(tile(gait.ground_reaction_force * in_stance[:, None]),
                                      tile(-gait.ankle_moment * in_stance),
                                      design.reference_point())
    force = newton_euler(motion, inertia, loads=loads, gravity=design.gravity,
                         rod_pivot=design.rod_pivot)["actuator_force"]
    return Baselines(force=force.reshape(m, n), stroke=kinematics.stroke.reshape(m, n),
                     stroke_velocity=velocity.reshape(m, n),
                     stroke_acceleration=acceleration.reshape(m, n), gait=gait)


__all__ = ["Baselines", "baseline_forces"]
