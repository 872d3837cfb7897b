"""The prosthesis ankle angle over the stroke range: the map, its range, its inverse.

The ankle angle is the sole relative to the shank, + dorsiflexion [rad], a function ``A(s)``
of the ball-screw stroke ``s`` [m] through the closed-form linkage
(:func:`~ankleopt.kinematics.linkage.closed_form_angles`). Over the stroke range it is
monotonic for the seed's geometry, so it has an inverse: the stroke that puts the ankle at a
wanted angle, bracketed on a table of ``A`` and found by Newton's method on ``A`` itself with
its analytic rate, to round-off (a bracketed root finder where Newton does not settle). Its rate
``dA/ds`` is :func:`~ankleopt.kinematics.linkage.ankle_angle_rate`.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike

from ankleopt.errors import AnkleAngleRangeError
from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics.linkage import (
    Array,
    angular_rates,
    ankle_angle_from_theta3,
    closed_form_angles,
)

__all__ = ["ankle_angle_from_stroke", "ankle_angle_range", "stroke_from_ankle_angle"]

#: Strokes sampled over the range to find the ankle angle's range and bracket the inverse.
_TABLE_SAMPLES = 2001


def ankle_angle_from_stroke(geometry: LinkageGeometry, stroke: ArrayLike) -> Array:
    """Prosthesis ankle angle (sole relative to shank, + dorsiflexion) for strokes [rad].

    Examples
    --------
    >>> from ankleopt import LinkageGeometry
    >>> g = LinkageGeometry()
    >>> [round(float(a), 2) for a in np.rad2deg(ankle_angle_from_stroke(g, [0.1005, 0.1265]))]
    [-9.61, -0.05]
    """
    return ankle_angle_from_theta3(geometry, closed_form_angles(geometry, stroke)["theta3"])


@functools.lru_cache(maxsize=64)
def _ankle_angle_table(geometry: LinkageGeometry, samples: int) -> tuple[Array, Array]:
    """``samples`` strokes evenly over the range [m] and their ankle angles [rad] (read-only,
    kept for the geometries used last: an optimiser asks for the same one many times)."""
    strokes = np.linspace(geometry.stroke_min, geometry.stroke_max, samples)
    angles = ankle_angle_from_stroke(geometry, strokes)
    strokes.setflags(write=False)
    angles.setflags(write=False)
    return strokes, angles


def ankle_angle_range(geometry: LinkageGeometry, samples: int = _TABLE_SAMPLES
                      ) -> tuple[float, float]:
    """Smallest and largest prosthesis ankle angle over the stroke range [rad].

    With the default ``samples`` these are the bounds :func:`stroke_from_ankle_angle` accepts.
    """
    angle = _ankle_angle_table(geometry, samples)[1]
    return float(angle.min()), float(angle.max())


def stroke_from_ankle_angle(geometry: LinkageGeometry, ankle_angle: ArrayLike) -> Array:
    """The stroke that puts the prosthesis ankle at ``ankle_angle`` [m].

    Parameters
    ----------
    geometry
        The linkage; its ankle angle must be monotonic over the stroke range.
    ankle_angle
        Wanted ankle angle(s), + dorsiflexion [rad].

    Raises
    ------
    AnkleAngleRangeError
        If an angle is outside the reachable range, or the map is not monotonic.
    """
    from scipy.optimize.elementwise import find_root

    target = np.atleast_1d(np.asarray(ankle_angle, dtype=float))
    grid, along = _ankle_angle_table(geometry, _TABLE_SAMPLES)
    steps = np.diff(along)
    if not (np.all(steps > 0) or np.all(steps < 0)):
        raise AnkleAngleRangeError("the prosthesis ankle angle is not monotonic over the stroke "
                                   "range, so it has no unique inverse")
    low, high = float(along.min()), float(along.max())
    bad = ~np.isfinite(target) | (target < low) | (target > high)
    if np.any(bad):
        index = int(np.flatnonzero(bad)[0])
        raise AnkleAngleRangeError(
            f"ankle_angle[{index}] = {np.rad2deg(target[index]):.3f} deg is outside the "
            f"reachable range [{np.rad2deg(low):.3f}, {np.rad2deg(high):.3f}] deg of this "
            f"geometry (stroke {geometry.stroke_min * 1e3:.1f}-"
            f"{geometry.stroke_max * 1e3:.1f} mm)")
    increasing = along if steps[0] > 0 else along[::-1]
    strokes = grid if steps[0] > 0 else grid[::-1]
    bracket = np.clip(np.searchsorted(increasing, target) - 1, 0, grid.size - 2)
    left, right = strokes[bracket], strokes[bracket + 1]
    a_left, a_right = increasing[bracket], increasing[bracket + 1]
    # the table's interval is a few micrometres: linear interpolation, then Newton on A(s)
    stroke = left + (right - left) * (target - a_left) / (a_right - a_left)
    low_s, high_s = np.minimum(left, right), np.maximum(left, right)
    for _ in range(_NEWTON_STEPS):
        angles = closed_form_angles(geometry, stroke)
        residual = ankle_angle_from_theta3(geometry, angles["theta3"]) - target
        rate = angular_rates(geometry, stroke, angles, np.ones_like(stroke))["theta3_velocity"]
        stroke = np.clip(stroke - residual / rate, low_s, high_s)
    residual = ankle_angle_from_stroke(geometry, stroke) - target
    unsettled = np.abs(residual) > _NEWTON_TOLERANCE * np.maximum(1.0, np.abs(target))
    if np.any(unsettled):  # a bracketed root finder for what Newton did not settle
        result = find_root(lambda s, t: ankle_angle_from_stroke(geometry, s) - t,
                           (low_s[unsettled], high_s[unsettled]), args=(target[unsettled],),
                           tolerances={"xatol": 1e-15, "xrtol": 4 * np.finfo(float).eps})
        stroke[unsettled] = result.x
    return np.asarray(stroke, dtype=float)


#: Newton steps of the inverse after the table's interpolation (the interval is ~13 um for
#: Table 1's range: the first step leaves ~1e-12 rad, the second round-off).
_NEWTON_STEPS = 3
#: |A(s) - target| [rad] (relative above 1 rad) below which Newton's answer is kept.
_NEWTON_TOLERANCE = 1e-13
