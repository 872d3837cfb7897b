"""The tracking stroke profile: the prosthesis ankle follows the data's ankle angle (offset and
reshaped by harmonics of the stride) as far as the stroke allows; one trajectory or a whole
optimiser generation at once."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ankleopt.errors import DesignError
from ankleopt.gait import GaitCycle
from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics import (
    angular_rates,
    ankle_angle_from_stroke,
    closed_form_angles,
    stroke_from_ankle_angle,
)
from ankleopt.stroke.profiles import (
    DEFAULT_SATURATION_WIDTH,
    StrokeProfile,
    _profile,
    _smoothstep,
    _stroke_limits,
)

# --------------------------------------------------------------------------------------------
# (b) tracking the data's ankle angle
# --------------------------------------------------------------------------------------------


def _antiderivative_smoothstep(u: NDArray[np.float64]) -> NDArray[np.float64]:
    """``P(u) = integral of S from 0 to u = 2.5 u^4 - 3 u^5 + u^6``."""
    return u ** 4 * (2.5 - 3.0 * u + u ** 2)


def _smooth_saturation(x: NDArray[np.float64], low: float | NDArray[np.float64],
                       high: float | NDArray[np.float64], width: float | NDArray[np.float64]
                       ) -> tuple[NDArray[np.float64], ...]:
    """A C3 monotone map of the real line onto ``[low, high]``, identity in the middle.

    It is the identity on ``[low + width, high - width]`` and equals ``high`` above
    ``high + width`` (``low`` below ``low - width``). In between its slope falls from 1 to 0
    along ``1 - S(u)``, S the quintic smoothstep, so it never leaves ``[low, high]``.
    Returns the value and its first two derivatives with respect to ``x``. ``low``, ``high``
    and ``width`` broadcast against ``x`` (one range per row of many trajectories).
    """
    upper = x > high - width
    u = np.clip((x - (high - width)) / (2.0 * width), 0.0, 1.0)
    s, ds, _ = _smoothstep(u)
    g = np.where(upper, high - width + 2.0 * width * (u - _antiderivative_smoothstep(u)), x)
    g1 = np.where(upper, np.clip(1.0 - s, 0.0, 1.0), 1.0)
    g2 = np.where(upper, -ds / (2.0 * width), 0.0)
    lower = x < low + width
    v = np.clip(((low + width) - x) / (2.0 * width), 0.0, 1.0)
    s, ds, _ = _smoothstep(v)
    g = np.where(lower, low + width - 2.0 * width * (v - _antiderivative_smoothstep(v)), g)
    g1 = np.where(lower, np.clip(1.0 - s, 0.0, 1.0), g1)
    g2 = np.where(lower, ds / (2.0 * width), g2)
    return g, g1, g2


@dataclass(frozen=True)
class TrackingStrokes:
    """Tracking strokes of m trajectories on one gait grid, (m, n) arrays (SI).

    Attributes
    ----------
    stroke, stroke_velocity, stroke_acceleration : numpy.ndarray
        [m], [m/s], [m/s^2].
    target : numpy.ndarray
        The ankle angle each row asks for, before the saturation [rad].
    angle : numpy.ndarray
        The saturated ankle angle the stroke gives [rad].
    low, high : numpy.ndarray
        (m,) the reachable ankle range of each row's usable stroke range [rad].
    """

    stroke: NDArray[np.float64]
    stroke_velocity: NDArray[np.float64]
    stroke_acceleration: NDArray[np.float64]
    target: NDArray[np.float64]
    angle: NDArray[np.float64]
    low: NDArray[np.float64]
    high: NDArray[np.float64]


def tracking_strokes(gait: GaitCycle, geometry: LinkageGeometry, *,
                     ankle_offset: ArrayLike = 0.0,
                     saturation_width: ArrayLike = DEFAULT_SATURATION_WIDTH,
                     long_margin: ArrayLike = 0.0, short_margin: ArrayLike = 0.0,
                     harmonics: ArrayLike | None = None) -> TrackingStrokes:
    """The strokes of :func:`tracking_stroke_profile` for many parameter sets at once.

    Each parameter is a scalar or an (m,) array (``harmonics`` (K, 2) or (m, K, 2): cosine and
    sine amplitudes of harmonics 1..K [rad]); the law is :func:`tracking_stroke_profile`'s,
    vectorised over the m rows (that function is this one with m = 1).

    Raises
    ------
    DesignError
        A row whose margins leave no stroke range, or whose saturation is wider than half its
        reachable range (the first such row is named).
    """
    columns = [np.atleast_1d(np.asarray(v, dtype=float)) for v in
               (ankle_offset, saturation_width, long_margin, short_margin)]
    shaped = None if harmonics is None else np.asarray(harmonics, dtype=float)
    if shaped is not None and shaped.ndim == 2:
        shaped = shaped[None]
    m = max([c.size for c in columns] + [1 if shaped is None else shaped.shape[0]])
    offset, width, long_m, short_m = (np.broadcast_to(c, (m,)).copy() for c in columns)
    stroke_low = geometry.stroke_min + short_m
    stroke_high = geometry.stroke_max - long_m
    bad = ~((long_m >= 0.0) & (short_m >= 0.0) & (stroke_high > stroke_low))
    if np.any(bad):
        row = int(np.flatnonzero(bad)[0])
        _stroke_limits(geometry, 0.0, float(long_m[row]), float(short_m[row]))  # raises
    # the ankle angle is monotonic over the stroke (stroke_from_ankle_angle checks it), so the
    # reach of a narrower stroke range is the ankle angle at its ends
    ends = ankle_angle_from_stroke(geometry, np.stack([stroke_low, stroke_high], axis=-1))
    low, high = ends.min(axis=-1), ends.max(axis=-1)
    bad = ~((width > 0.0) & (width <= (high - low) / 2.0))
    if np.any(bad):
        row = int(np.flatnonzero(bad)[0])
        raise DesignError(
            f"saturation_width must lie in (0, {math.degrees(high[row] - low[row]) / 2:.3f}] "
            f"deg, got {math.degrees(width[row]):.3f} deg")
    target = gait.ankle_angle[None, :] + offset[:, None]
    target_velocity = np.broadcast_to(gait.ankle_angle_velocity, target.shape)
    target_acceleration = np.broadcast_to(gait.ankle_angle_acceleration, target.shape)
    if shaped is not None:
        amplitudes = np.broadcast_to(shaped, (m, *shaped.shape[1:]))
        for k in range(amplitudes.shape[1]):
            a, b = amplitudes[:, k, 0:1], amplitudes[:, k, 1:2]
            if not (np.any(a) or np.any(b)):
                continue
            omega = 2.0 * math.pi * (k + 1) / gait.period  # [rad/s]
            cos, sin = np.cos(omega * gait.time), np.sin(omega * gait.time)
            target = target + (a * cos + b * sin)
            target_velocity = target_velocity + omega * (b * cos - a * sin)
            target_acceleration = target_acceleration - omega ** 2 * (a * cos + b * sin)
    lo, hi, w = low[:, None], high[:, None], width[:, None]
    angle, slope, curvature = _smooth_saturation(target, lo, hi, w)
    velocity = slope * target_velocity
    acceleration = curvature * target_velocity ** 2 + slope * target_acceleration
    # the saturation reaches the limits to within round-off; the inverse allows no more
    stroke = stroke_from_ankle_angle(geometry, np.clip(angle, lo, hi)).reshape(target.shape)
    rates = angular_rates(geometry, stroke, closed_form_angles(geometry, stroke),
                          np.ones_like(stroke), np.zeros_like(stroke))
    slope_a, curvature_a = rates["theta3_velocity"], rates["theta3_acceleration"]  # A', A''
    stroke_velocity = velocity / slope_a
    stroke_acceleration = (acceleration - curvature_a * stroke_velocity ** 2) / slope_a
    return TrackingStrokes(stroke=stroke, stroke_velocity=stroke_velocity,
                           stroke_acceleration=stroke_acceleration, target=target, angle=angle,
                           low=low, high=high)


def tracking_stroke_profile(gait: GaitCycle, geometry: LinkageGeometry, *,
                            ankle_offset: float = 0.0,
                            saturation_width: float = DEFAULT_SATURATION_WIDTH,
                            long_margin: float = 0.0,
                            short_margin: float = 0.0,
                            harmonics: Sequence[tuple[float, float]] = ()) -> StrokeProfile:
    """The stroke that makes the prosthesis ankle follow the data's ankle angle.

    The target is ``gait.ankle_angle + ankle_offset + sum_k (a_k cos(2 pi k u) + b_k sin(2 pi
    k u))``, ``u`` the cycle fraction and ``(a_k, b_k) = harmonics[k - 1]`` [rad]: a smooth,
    periodic reshaping of the data's motion that an optimiser can use to time and size the
    push-off within the ankle band (with no harmonics, the data's own motion). Where it lies
    outside the reachable range ``[a_min, a_max]`` (the ankle angles at the ends of the stroke
    range less the margins, ``[stroke_min + short_margin, stroke_max - long_margin]``) the
    ankle is held at the limit, through a smooth saturation ``g`` (C3, monotone, identity farther
    than ``saturation_width`` inside the range, see ``_smooth_saturation``). The stroke is
    ``s = L(g(target))`` with ``L`` the kinematics' own inverse
    (:func:`ankleopt.kinematics.stroke_from_ankle_angle`). Derivatives by the chain rule from
    the gait's exact ankle derivatives and the linkage's exact transmission ``A(s)`` (the
    ankle angle of a stroke, :func:`ankleopt.kinematics.ankle_angle_from_stroke`) and its
    derivatives ``A' = dA/ds``, ``A'' = d2A/ds2`` from the loop equations::

        a = g(x),   a' = g'(x) x',   a'' = g''(x) x'^2 + g'(x) x''
        s = L(a),   s' = a' / A'(s), s'' = (a'' - A''(s) s'^2) / A'(s)

    Parameters
    ----------
    gait : GaitCycle
        The data's ankle angle and its derivatives.
    geometry : LinkageGeometry
        The linkage.
    ankle_offset : float, optional
        Added to the data's ankle angle [rad] (e.g. to move the data's range toward the
        prosthesis's).
    saturation_width : float, optional
        Half-width of the saturation band [rad], > 0 and at most half the range.
        Default :data:`DEFAULT_SATURATION_WIDTH` (2 deg).
    long_margin, short_margin : float, optional
        Distance kept from ``stroke_max`` and from ``stroke_min`` [m], >= 0. Default 0 (the
        whole stroke range).
    harmonics : sequence of (float, float), optional
        Cosine and sine amplitudes [rad] of harmonics 1, 2, ... of the stride added to the
        target (exact derivatives). Default none.

    Returns
    -------
    StrokeProfile
        ``kind="tracking"``; ``clipped_fraction`` and ``largest_clip`` [rad] measure where
        and by how much the target was out of range; ``clipping_note`` says so in words
        (degrees).
    """
    batch = tracking_strokes(gait, geometry, ankle_offset=ankle_offset,
                             saturation_width=saturation_width, long_margin=long_margin,
                             short_margin=short_margin,
                             harmonics=np.asarray(harmonics, dtype=float).reshape(-1, 2)
                             if len(harmonics) else None)
    low, high = float(batch.low[0]), float(batch.high[0])
    target, angle = batch.target[0], batch.angle[0]
    stroke, stroke_velocity = batch.stroke[0], batch.stroke_velocity[0]
    stroke_acceleration = batch.stroke_acceleration[0]

    excess = np.maximum(target - high, low - target)
    clipped = excess > 0.0
    largest_clip = float(max(excess.max(), 0.0))
    deviation = float(np.max(np.abs(angle - target)))
    reach = f"[{math.degrees(low):.2f}, {math.degrees(high):.2f}] deg"
    shaped = " reshaped by its harmonics" if any(a or b for a, b in harmonics) else ""
    wanted = (f"the data's ankle angle{shaped} {'+ ' if ankle_offset >= 0 else '- '}"
              f"{abs(math.degrees(ankle_offset)):.2f} deg spans "
              f"[{math.degrees(target.min()):.2f}, {math.degrees(target.max()):.2f}] deg")
    if clipped.any():
        above = float(np.mean(target > high))
        below = float(np.mean(target < low))
        note = (f"CLIPPED: {wanted}, the prosthesis reaches {reach}; the target is out of "
                f"range over {100 * clipped.mean():.1f} % of the cycle ({100 * above:.1f} % "
                f"above, {100 * below:.1f} % below), by up to "
                f"{math.degrees(largest_clip):.2f} deg, and is held at the limit there "
                f"(smooth saturation over +-{math.degrees(saturation_width):.2f} deg); largest "
                f"difference from the target {math.degrees(deviation):.2f} deg")
    else:
        note = (f"no clipping: {wanted}, inside the prosthesis range {reach}; the smooth "
                f"saturation near the limits changes it by at most "
                f"{math.degrees(deviation):.3f} deg")
    return _profile(gait, geometry, stroke, stroke_velocity, stroke_acceleration,
                    kind="tracking", target_ankle_angle=target,
                    clipped_fraction=float(clipped.mean()), largest_clip=largest_clip,
                    clipping_note=note,
                    parameters={"ankle_offset": ankle_offset,
                                "saturation_width": saturation_width,
                                "long_margin": long_margin, "short_margin": short_margin,
                                **{f"ankle_{kind}{k}": value
                                   for k, pair in enumerate(harmonics, start=1)
                                   for kind, value in zip(("cos", "sin"), pair, strict=True)},
                                "ankle_angle_min": low, "ankle_angle_max": high,
                                "largest_deviation": deviation},
                    source=f"tracking of the data's ankle angle on: {gait.source}")
