"""Actuator stroke profiles over a gait cycle: the third input of the simulation.

The seed paper drives the linkage with three inputs over the gait cycle: hip angle, knee
angle and the ball-screw length (stroke). Hip and knee come from the gait data
(:class:`~ankleopt.gait.GaitCycle`); the stroke is chosen here, on the same grid. Three ways:

:func:`seed_stroke_profile`
    The seed's description: the screw is extended through mid-stance, shortens through
    push-off and returns in swing. Built from quintic smoothstep segments between levels,
    timed from the gait events; C2, periodic, and never outside the stroke range (a
    smoothstep cannot overshoot its end values).
:func:`tracking_stroke_profile`
    The stroke that makes the prosthesis ankle follow the data's ankle angle (plus an
    offset) as far as the linkage's range allows. With Table 1's geometry the prosthesis
    ankle spans about -9.6 to 0 deg while the data's spans -8.3 to +11.7 deg, so much of
    mid-stance dorsiflexion cannot be followed: the target is saturated smoothly at the
    limits, and how much was clipped is reported (:attr:`StrokeProfile.clipping_note`).
:func:`stroke_profile_from_file`
    A stroke column of a CSV or OpenSim file, put on the gait's grid by cycle fraction,
    with derivatives from a :class:`~ankleopt.gait.signals.PeriodicSignal`.

All results are :class:`StrokeProfile` objects with stroke [m], stroke velocity [m/s] and
stroke acceleration [m/s^2] on the gait's grid, exactly consistent with each other.

The package: :mod:`~ankleopt.stroke.profiles` (the profiles),
:mod:`~ankleopt.stroke.tracking` (the tracking profile, also batched over many trajectories) and
:mod:`~ankleopt.stroke.parameters` (their parameters as design variables). Every name is
importable from here.
"""

from ankleopt.stroke.parameters import (
    HARMONICS,
    TRAJECTORY_PARAMETERS,
    Trajectories,
    TrajectoryParameter,
    TrajectorySpec,
    check_trajectory_parameters,
    harmonics_of,
    parametric_profile,
    parametric_strokes,
    seed_timings,
    spec_with,
    trajectory_variables,
)
from ankleopt.stroke.profiles import (
    DEFAULT_MINIMUM_DELAY,
    DEFAULT_SATURATION_WIDTH,
    FILE_OVERSHOOT_TOLERANCE,
    StrokeProfile,
    peak_dorsiflexion_fraction,
    seed_stroke_profile,
    stroke_profile_from_file,
)
from ankleopt.stroke.tracking import TrackingStrokes, tracking_stroke_profile, tracking_strokes

__all__ = [
    "DEFAULT_MINIMUM_DELAY",
    "DEFAULT_SATURATION_WIDTH",
    "FILE_OVERSHOOT_TOLERANCE",
    "HARMONICS",
    "TRAJECTORY_PARAMETERS",
    "StrokeProfile",
    "TrackingStrokes",
    "Trajectories",
    "TrajectoryParameter",
    "TrajectorySpec",
    "check_trajectory_parameters",
    "harmonics_of",
    "parametric_profile",
    "parametric_strokes",
    "peak_dorsiflexion_fraction",
    "seed_stroke_profile",
    "seed_timings",
    "spec_with",
    "stroke_profile_from_file",
    "tracking_stroke_profile",
    "tracking_strokes",
    "trajectory_variables",
]
