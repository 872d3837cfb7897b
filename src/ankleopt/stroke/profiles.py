"""The stroke profiles: the seed's opening and closing and a file (tracking the data's ankle:
:mod:`ankleopt.stroke.tracking`)."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ankleopt.errors import DesignError, GaitDataError, StrokeRangeError
from ankleopt.gait import GaitCycle
from ankleopt.gait.signals import PeriodicSignal, resample_periodic
from ankleopt.geometry import LinkageGeometry
from ankleopt.io.csv import UNITS, read_csv_table, split_unit_suffix
from ankleopt.io.opensim import read_opensim_table
from ankleopt.kinematics import (
    ankle_angle_from_stroke,
)

#: Half-width of the smooth saturation of :func:`tracking_stroke_profile` [rad]: 2 deg, a
#: choice. Following the bundled ankle with Table 1's geometry, the peak stroke acceleration
#: is 31 m/s^2 with 2 deg, 57 m/s^2 with 1 deg and 23 m/s^2 with 3 deg (the stroke velocity,
#: 0.46 m/s, does not depend on it); 2 deg still leaves the middle 5.6 deg of the 9.6 deg range
#: untouched.
DEFAULT_SATURATION_WIDTH = math.radians(2.0)

#: Default shortest-stroke timing of :func:`seed_stroke_profile`, after toe-off (cycle
#: fraction): 0.03, just after toe-off, where the data's ankle is most plantarflexed.
DEFAULT_MINIMUM_DELAY = 0.03

_ROUND_OFF = 1e-12  # [m] strokes this close outside the range are round-off, not clipping
#: Largest overshoot of the stroke range [m] that :func:`stroke_profile_from_file` accepts from
#: its interpolation and smoothing (1 um, far below a ball screw's positioning accuracy); it is
#: clipped and stated in the profile's note. A larger one is a StrokeRangeError.
FILE_OVERSHOOT_TOLERANCE = 1e-6


@dataclass(frozen=True, kw_only=True, eq=False)
class StrokeProfile:
    """A ball-screw stroke over one gait cycle, on the gait's uniform grid.

    Attributes
    ----------
    time : numpy.ndarray
        (n,) cycle time, 0 at heel strike [s] (the gait's grid).
    gait_cycle : numpy.ndarray
        (n,) cycle fraction (0-1).
    period : float
        [s].
    stroke : numpy.ndarray
        (n,) ball-screw length O-P [m], inside ``[stroke_min, stroke_max]``.
    stroke_velocity : numpy.ndarray
        (n,) [m/s].
    stroke_acceleration : numpy.ndarray
        (n,) [m/s^2].
    ankle_angle : numpy.ndarray
        (n,) the prosthesis ankle angle this stroke gives [rad], + dorsiflexion.
    kind : str
        ``"seed"``, ``"tracking"`` or ``"file"``.
    target_ankle_angle : numpy.ndarray or None
        (n,) for ``"tracking"``: the ankle angle asked for (data + offset) [rad].
    clipped_fraction : float
        Fraction of the cycle (0-1) where the wanted motion is outside the reachable range
        and was held at the limit (0 for ``"seed"`` and ``"file"``).
    largest_clip : float
        Largest amount by which the wanted ankle angle was outside the range [rad].
    clipping_note : str
        A sentence saying what was clipped, by how much, or that nothing was.
    parameters : Mapping[str, float]
        The parameters used (timings as cycle fractions, levels, offsets, cut-off).
    source : str
        How the profile was made (and from which gait cycle / file).
    """

    time: NDArray[np.float64]
    gait_cycle: NDArray[np.float64]
    period: float
    stroke: NDArray[np.float64]
    stroke_velocity: NDArray[np.float64]
    stroke_acceleration: NDArray[np.float64]
    ankle_angle: NDArray[np.float64]
    kind: str
    target_ankle_angle: NDArray[np.float64] | None = None
    clipped_fraction: float = 0.0
    largest_clip: float = 0.0
    clipping_note: str = ""
    parameters: Mapping[str, float] = field(default_factory=dict)
    source: str = ""

    def __post_init__(self) -> None:
        n = np.shape(self.time)
        for name in ("time", "gait_cycle", "stroke", "stroke_velocity", "stroke_acceleration",
                     "ankle_angle", "target_ankle_angle"):
            value = getattr(self, name)
            if value is None:
                continue
            array = np.array(value, dtype=float, copy=True)
            if array.shape != n or array.ndim != 1:
                raise ValueError(f"StrokeProfile.{name} must have shape {n}, got {array.shape}")
            array.setflags(write=False)
            object.__setattr__(self, name, array)
        object.__setattr__(self, "parameters", MappingProxyType(dict(self.parameters)))


def _profile(gait: GaitCycle, geometry: LinkageGeometry, stroke: NDArray[np.float64],
             velocity: NDArray[np.float64], acceleration: NDArray[np.float64], *,
             tolerance: float = _ROUND_OFF, **fields: Any) -> StrokeProfile:
    """Check the range (only overshoot below ``tolerance`` may be clipped), build the profile."""
    low, high = geometry.stroke_min, geometry.stroke_max
    outside = np.maximum(low - stroke, stroke - high)
    worst = int(np.argmax(outside))
    if outside[worst] > tolerance:
        raise StrokeRangeError(
            f"{fields.get('source', 'stroke profile')}: stroke {stroke[worst] * 1e3:.4f} mm at "
            f"{gait.gait_cycle[worst] * 100:.1f} % of the cycle is outside the range "
            f"[{low * 1e3:.1f}, {high * 1e3:.1f}] mm")
    stroke = np.clip(stroke, low, high)
    return StrokeProfile(time=gait.time, gait_cycle=gait.gait_cycle, period=gait.period,
                         stroke=stroke, stroke_velocity=velocity,
                         stroke_acceleration=acceleration,
                         ankle_angle=ankle_angle_from_stroke(geometry, stroke), **fields)


# --------------------------------------------------------------------------------------------
# (a) the seed's profile
# --------------------------------------------------------------------------------------------


def _smoothstep(u: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    """Quintic smoothstep ``S(u) = 10u^3 - 15u^4 + 6u^5`` and its first two derivatives."""
    u = np.clip(u, 0.0, 1.0)
    return (u ** 3 * (10.0 - 15.0 * u + 6.0 * u ** 2),
            30.0 * u ** 2 * (1.0 - u) ** 2,
            60.0 * u * (1.0 - u) * (1.0 - 2.0 * u))


def peak_dorsiflexion_fraction(gait: GaitCycle) -> float:
    """Cycle fraction (0-1) of the data's largest ankle dorsiflexion in stance.

    The grid sample of ``max(gait.ankle_angle)`` over the stance samples (49.0 % for the bundled
    trial): the default time of the seed profile's longest stroke.
    """
    in_stance = np.where(gait.stance, gait.ankle_angle, -np.inf)
    return float(gait.gait_cycle[int(np.argmax(in_stance))])


def _stroke_limits(geometry: LinkageGeometry, margin: float, long_margin: float | None,
                   short_margin: float | None) -> tuple[float, float, float, float]:
    """(low, high, long margin, short margin) [m]: the usable stroke range after the margins."""
    long_margin = margin if long_margin is None else long_margin
    short_margin = margin if short_margin is None else short_margin
    low = geometry.stroke_min + short_margin
    high = geometry.stroke_max - long_margin
    if not (long_margin >= 0.0 and short_margin >= 0.0 and high > low):
        raise DesignError(f"margin: {long_margin * 1e3:.3f} mm from the long end and "
                          f"{short_margin * 1e3:.3f} mm from the short end must be >= 0 and "
                          f"leave a stroke range (the range is "
                          f"{(geometry.stroke_max - geometry.stroke_min) * 1e3:.1f} mm)")
    return low, high, long_margin, short_margin


def seed_stroke_profile(gait: GaitCycle, geometry: LinkageGeometry, *,
                        heel_strike_level: float = 0.9,
                        dwell_end_fraction: float = 0.05,
                        peak_fraction: float | None = None,
                        minimum_fraction: float | None = None,
                        return_fraction: float = 0.9,
                        margin: float = 0.0,
                        long_margin: float | None = None,
                        short_margin: float | None = None) -> StrokeProfile:
    """One smooth opening and closing of the screw per cycle, as the seed paper describes.

    The stroke holds a heel-strike level through heel strike (a dwell), extends to its
    maximum in mid-stance, shortens to its minimum through push-off, and returns to the
    heel-strike level in swing::

        fraction  0 ........ dwell_end ... peak ....... minimum ..... return ...... 1
        stroke    heel-strike level ----/ max \\------- min ------/ heel-strike level

    Each move is a quintic smoothstep (zero velocity and acceleration at both ends), so the
    profile is C2 and periodic and never leaves
    ``[stroke_min + short_margin, stroke_max - long_margin]``: its maximum is
    ``stroke_max - long_margin`` and its minimum ``stroke_min + short_margin``.

    Parameters
    ----------
    gait : GaitCycle
        The cycle whose grid and events time the profile.
    geometry : LinkageGeometry
        Gives ``stroke_min``, ``stroke_max`` [m].
    heel_strike_level : float, optional
        The dwell level as a fraction of the usable range, 0 = shortest, 1 = longest.
        Default 0.9 (an assumption: the prosthesis ankle near neutral at heel strike; with
        Table 1's geometry 0.9 is 123.9 mm and -1.9 deg, the data's ankle is at -0.6 deg).
    dwell_end_fraction : float, optional
        End of the heel-strike dwell (0-1). Default 0.05 (assumption: the dwell covers the
        impact of heel strike, and the screw starts to extend during loading response, which
        for the bundled trial lasts to the other foot's toe-off at 13.8 %).
    peak_fraction : float, optional
        Longest stroke (0-1). Default: peak dorsiflexion of the data's ankle in stance
        (:func:`peak_dorsiflexion_fraction`, 49.0 % for the bundled trial).
    minimum_fraction : float, optional
        Shortest stroke (0-1). Default: toe-off + :data:`DEFAULT_MINIMUM_DELAY` (0.03), just
        after toe-off, where the data's ankle is most plantarflexed (67.1 % for the bundled
        trial, data 67.3 %).
    return_fraction : float, optional
        Back at the heel-strike level (0-1). Default 0.9 (assumption: late swing).
    margin : float, optional
        Distance kept from both stroke limits [m], >= 0. Default 0.
    long_margin, short_margin : float, optional
        Distance kept from ``stroke_max`` (the long end, near the singular stroke
        ``L1 + L4``) and from ``stroke_min`` [m], >= 0; each defaults to ``margin``.

    Returns
    -------
    StrokeProfile
        ``kind="seed"``; ``parameters`` holds the timings and levels used.

    Raises
    ------
    DesignError
        Timings not in the order ``0 < dwell_end < peak < minimum < return < 1``, a level
        outside 0-1 or margins that leave no range.
    """
    if peak_fraction is None:
        peak_fraction = peak_dorsiflexion_fraction(gait)
    if minimum_fraction is None:
        minimum_fraction = gait.toe_off_fraction + DEFAULT_MINIMUM_DELAY
    knots = (dwell_end_fraction, peak_fraction, minimum_fraction, return_fraction)
    if not 0.0 < knots[0] < knots[1] < knots[2] < knots[3] < 1.0:
        raise DesignError(
            f"seed profile timings must satisfy 0 < dwell_end ({knots[0]:.3f}) < peak "
            f"({knots[1]:.3f}) < minimum ({knots[2]:.3f}) < return ({knots[3]:.3f}) < 1")
    if not 0.0 <= heel_strike_level <= 1.0:
        raise DesignError(f"heel_strike_level must lie in [0, 1], got {heel_strike_level}")
    low, high, long_margin, short_margin = _stroke_limits(geometry, margin, long_margin,
                                                          short_margin)
    level = low + heel_strike_level * (high - low)

    # piecewise: (start fraction, end fraction, start stroke, end stroke)
    segments = ((knots[0], knots[1], level, high), (knots[1], knots[2], high, low),
                (knots[2], knots[3], low, level))
    f = gait.gait_cycle
    stroke = np.full_like(f, level)
    velocity = np.zeros_like(f)
    acceleration = np.zeros_like(f)
    for f0, f1, s0, s1 in segments:  # three segments, vectorised over the samples
        duration = (f1 - f0) * gait.period
        inside = (f >= f0) & (f < f1)
        value, slope, curvature = _smoothstep((f[inside] - f0) / (f1 - f0))
        stroke[inside] = s0 + (s1 - s0) * value
        velocity[inside] = (s1 - s0) * slope / duration
        acceleration[inside] = (s1 - s0) * curvature / duration ** 2
    parameters = {"heel_strike_level": heel_strike_level, "dwell_end_fraction": knots[0],
                  "peak_fraction": knots[1], "minimum_fraction": knots[2],
                  "return_fraction": knots[3], "margin": margin,
                  "long_margin": long_margin, "short_margin": short_margin,
                  "heel_strike_stroke": level, "maximum_stroke": high, "minimum_stroke": low}
    return _profile(gait, geometry, stroke, velocity, acceleration, kind="seed",
                    clipping_note="no clipping: the seed profile stays inside the stroke "
                                  "range by construction",
                    parameters=parameters,
                    source=f"seed profile (quintic smoothstep segments) on: {gait.source}")


# --------------------------------------------------------------------------------------------
# (c) a stroke column of a file
# --------------------------------------------------------------------------------------------


def _file_stroke(path: Path, column: str) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                   bool, NDArray[np.int64], str]:
    """(fraction or time, stroke [m], is_fraction, line numbers, file column) of a file."""
    if path.suffix.lower() in (".mot", ".sto"):
        opensim = read_opensim_table(path)
        candidates = [c for c in opensim.columns
                      if c == column or split_unit_suffix(c)[0] == column]
        if not candidates:
            raise GaitDataError(f"{path}: no column '{column}' (columns: "
                                f"{', '.join(opensim.columns)})")
        name = candidates[0]
        token = split_unit_suffix(name)[1]
        if token not in ("", "m", "mm"):
            raise GaitDataError(f"{path}, column '{name}': a stroke needs a length unit (none "
                                f"for metres, or _mm), got {token!r}")
        factor = UNITS[token][1] if token else 1.0
        return opensim.time, opensim.columns[name] * factor, False, opensim.line_numbers, name
    csv = read_csv_table(path)
    quantity = column if column in csv.columns else split_unit_suffix(column)[0]
    if quantity in csv.bad_units:  # a unit suffix that is not a length (stroke_deg)
        csv.column(quantity)
    if quantity not in csv.columns:
        raise GaitDataError(f"{path}: no column '{column}' (quantities: "
                            f"{', '.join(csv.columns)})")
    if csv.units[quantity] not in ("m", ""):
        raise GaitDataError(f"{path}, column '{csv.file_columns[quantity]}': a stroke needs "
                            f"a length unit (_m or _mm), got {csv.file_units[quantity]!r}")
    if "gait_cycle" in csv.columns:
        base, is_fraction = csv.columns["gait_cycle"], True
    else:
        base, is_fraction = csv.column("time"), False
    return (base, csv.columns[quantity], is_fraction, csv.line_numbers,
            csv.file_columns[quantity])


def stroke_profile_from_file(path: str | os.PathLike[str], gait: GaitCycle,
                             geometry: LinkageGeometry, *, column: str = "stroke",
                             cutoff_frequency: float | None = None) -> StrokeProfile:
    """A stroke profile read from a CSV or OpenSim file, on the gait's grid.

    Parameters
    ----------
    path : path-like
        A CSV with units in its column names (``stroke_mm``, ``stroke_m``) and a
        ``gait_cycle_pct`` (or ``gait_cycle`` fraction) or ``time_s`` column, or an OpenSim
        ``.mot`` / ``.sto`` with a ``time`` column and a stroke column in metres (or named
        with ``_mm``). A time column is cycle time [s] from heel strike, over one cycle of
        ``gait.period``; a cycle-fraction column maps directly.
    gait : GaitCycle
        Its grid and period.
    geometry : LinkageGeometry
        The stroke range.
    column : str, optional
        The stroke column: its quantity name (``"stroke"``) or its full name.
    cutoff_frequency : float, optional
        Low-pass cut-off of the stroke [Hz]. Default None: no smoothing beyond the grid (all
        the harmonics the gait's grid resolves), so the values on the grid are the file's
        values interpolated by a periodic cubic spline.

    Returns
    -------
    StrokeProfile
        ``kind="file"``.

    Raises
    ------
    GaitDataError
        A missing file or column, NaN, non-increasing or out-of-cycle time.
    StrokeRangeError
        A file value outside ``[stroke_min, stroke_max]`` (naming the file, the line and the
        value), or a smoothed profile that leaves the range by more than
        :data:`FILE_OVERSHOOT_TOLERANCE` (1 um; a smaller overshoot is clipped and stated in
        ``clipping_note``).
    """
    path = Path(path)
    base, stroke, is_fraction, lines, name = _file_stroke(path, column)
    bad = ~np.isfinite(stroke)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise GaitDataError(f"{path}, line {lines[k]}, column '{name}': value {stroke[k]} is "
                            f"not finite")
    outside = (stroke < geometry.stroke_min) | (stroke > geometry.stroke_max)
    if outside.any():
        k = int(np.flatnonzero(outside)[0])
        raise StrokeRangeError(
            f"{path}, line {lines[k]}, column '{name}': stroke {stroke[k] * 1e3:.4f} mm is "
            f"outside the range [{geometry.stroke_min * 1e3:.1f}, "
            f"{geometry.stroke_max * 1e3:.1f}] mm ({int(outside.sum())} of {stroke.size} "
            f"rows outside)")
    fraction = base if is_fraction else base / gait.period
    steps = np.diff(fraction)
    if not np.all(steps > 0):
        k = int(np.flatnonzero(~(steps > 0))[0]) + 1
        raise GaitDataError(f"{path}, line {lines[k]}: the "
                            f"{'cycle fraction' if is_fraction else 'time'} does not increase")
    if fraction[0] < -1e-9 or fraction[-1] > 1.0 + 1e-9:
        k = 0 if fraction[0] < -1e-9 else fraction.size - 1
        raise GaitDataError(
            f"{path}, line {lines[k]}: {'cycle fraction' if is_fraction else 'time'} "
            f"{base[k]:.6g} is outside one cycle ("
            f"{'0-1' if is_fraction else f'0-{gait.period:.4f} s'})")
    fraction = np.clip(fraction, 0.0, 1.0)
    grid_values, mismatch = resample_periodic(fraction, stroke, gait.samples, method="cubic")
    n = gait.samples
    cutoff = cutoff_frequency if cutoff_frequency is not None else (
        ((n - 1) // 2) / gait.period)
    signal = PeriodicSignal.fit(gait.time, grid_values, gait.period, cutoff)
    values = signal.evaluate(gait.time)
    overshoot = np.maximum(geometry.stroke_min - values, values - geometry.stroke_max)
    worst = int(np.argmax(overshoot))
    if overshoot[worst] > FILE_OVERSHOOT_TOLERANCE:
        raise StrokeRangeError(
            f"{path}, column '{name}': the interpolated and smoothed profile leaves the stroke "
            f"range by {overshoot[worst] * 1e3:.4f} mm at {gait.gait_cycle[worst] * 100:.1f} % "
            f"of the cycle (stroke {values[worst] * 1e3:.4f} mm, range "
            f"[{geometry.stroke_min * 1e3:.1f}, {geometry.stroke_max * 1e3:.1f}] mm); keep the "
            f"file's profile farther from the limits or sample it more finely")
    note = "no clipping: the file's strokes are inside the range"
    if overshoot[worst] > 0.0:
        note += (f"; interpolation and smoothing overshoot the range by up to "
                 f"{overshoot[worst] * 1e6:.3g} um (at {gait.gait_cycle[worst] * 100:.1f} %), "
                 f"clipped to the limit")
    if mismatch is not None and mismatch != 0.0:
        note += (f"; the file's cycle does not close by {mismatch * 1e3:.4f} mm (100 % minus "
                 f"0 %), removed as a linear drift")
    return _profile(gait, geometry, values, signal.evaluate(gait.time, 1),
                    signal.evaluate(gait.time, 2), tolerance=FILE_OVERSHOOT_TOLERANCE,
                    kind="file", clipping_note=note,
                    parameters={"cutoff_frequency": signal.cutoff_frequency,
                                "largest_overshoot": float(max(overshoot[worst], 0.0)),
                                "n_harmonics": float(signal.n_harmonics),
                                "periodicity_mismatch": mismatch if mismatch is not None
                                else math.nan},
                    source=f"{path}, column '{name}', on: {gait.source}")


