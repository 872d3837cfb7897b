"""The no-spring full chain of many designs that differ in their geometry, in one compiled call.

:func:`ankleopt.optimize.chain.baseline_forces` batches many trajectories on one geometry; this
batches many geometries, each with its own trajectory, through
:func:`ankleopt.dynamics.batched.batched_inverse_dynamics`, with each geometry's own inertia
(:func:`ankleopt.dynamics.batched.batched_inertia`) and ankle reference point, under the
design's load mode and gravity exactly as :func:`ankleopt.simulate` applies them. The tests hold
every unknown equal to a full simulation of each design to 1e-9 relative.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from ankleopt.dynamics.batched import GeometryBatch, batched_inertia, batched_inverse_dynamics
from ankleopt.gait import GaitCycle
from ankleopt.geometry import LinkageGeometry
from ankleopt.optimize.chain import Baselines
from ankleopt.simulation import Design, LoadMode, resolve_subject
from ankleopt.stroke import StrokeProfile


def geometry_forces(design: Design, gait: GaitCycle, geometries: Sequence[LinkageGeometry],
                    profiles: Sequence[StrokeProfile] | None = None, *,
                    unknowns: Literal["actuator", "all"] = "actuator") -> Baselines:
    """The no-spring chain of ``design`` with each geometry in turn, batched.

    Parameters
    ----------
    design : Design
        Gait, subject, inertia overrides, load mode, ankle reference point (``None``: each
        geometry's link-3 midpoint), rod pivot and gravity; its geometry and springs are not
        used.
    gait : GaitCycle
        The cycle.
    geometries : sequence of LinkageGeometry
        G geometries.
    profiles : sequence of StrokeProfile, optional
        One trajectory per geometry on ``gait``'s grid; default ``design.stroke`` built on each
        geometry.
    unknowns : {"actuator", "all"}
        As :func:`~ankleopt.dynamics.batched.batched_inverse_dynamics`.

    Returns
    -------
    Baselines
    """
    gait, body_mass, height, _, segments = resolve_subject(design, gait)
    batch = GeometryBatch.of(geometries)
    if profiles is None:
        profiles = [design.stroke.build(gait, g) for g in batch.geometries]
    inertia = batched_inertia(batch, body_mass=body_mass, height=height, segments=segments,
                              overrides=design.inertia_overrides)
    stroke = np.stack([p.stroke for p in profiles])
    velocity = np.stack([p.stroke_velocity for p in profiles])
    acceleration = np.stack([p.stroke_acceleration for p in profiles])
    force = couple = None
    if design.load_mode is LoadMode.STANCE:  # as in simulate: the ground wrench in stance only
        in_stance = gait.stance.astype(float)
        force = gait.ground_reaction_force * in_stance[:, None]
        couple = -gait.ankle_moment * in_stance
    out = batched_inverse_dynamics(
        batch, inertia, segments, (gait.thigh_angle(0), gait.thigh_angle(1),
                                   gait.thigh_angle(2)),
        (gait.knee_flexion, gait.knee_flexion_velocity, gait.knee_flexion_acceleration),
        (stroke, velocity, acceleration), ground_force=force, ground_couple=couple,
        reference_point=design.ankle_reference_point, gravity=design.gravity,
        rod_pivot=design.rod_pivot, unknowns=unknowns)
    return Baselines(force=out, stroke=stroke, stroke_velocity=velocity,
                     stroke_acceleration=acceleration, gait=gait)


__all__ = ["geometry_forces"]
