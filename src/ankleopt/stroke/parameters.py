"""The trajectory as design variables: the profiles' named, bounded parameters."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol, TypeVar

import numpy as np

from ankleopt.errors import DesignError
from ankleopt.gait import GaitCycle
from ankleopt.geometry import LinkageGeometry
from ankleopt.stroke.profiles import (
    DEFAULT_MINIMUM_DELAY,
    DEFAULT_SATURATION_WIDTH,
    StrokeProfile,
    peak_dorsiflexion_fraction,
    seed_stroke_profile,
)
from ankleopt.stroke.tracking import tracking_stroke_profile, tracking_strokes

# --------------------------------------------------------------------------------------------
# (d) the trajectory as a design element: named, bounded parameters
# --------------------------------------------------------------------------------------------


class TrajectorySpec(Protocol):
    """What :func:`parametric_profile` reads (:class:`ankleopt.simulation.StrokeSpec` is one).

    Every attribute but ``profile`` is a parameter of :data:`TRAJECTORY_PARAMETERS`.
    """

    @property
    def profile(self) -> str: ...
    @property
    def heel_strike_level(self) -> float: ...
    @property
    def dwell_end_fraction(self) -> float: ...
    @property
    def peak_delay_fraction(self) -> float: ...
    @property
    def minimum_delay_fraction(self) -> float: ...
    @property
    def return_fraction(self) -> float: ...
    @property
    def long_margin(self) -> float: ...
    @property
    def short_margin(self) -> float: ...
    @property
    def ankle_offset(self) -> float: ...
    @property
    def saturation_width(self) -> float: ...
    @property
    def ankle_cos1(self) -> float: ...
    @property
    def ankle_sin1(self) -> float: ...
    @property
    def ankle_cos2(self) -> float: ...
    @property
    def ankle_sin2(self) -> float: ...
    @property
    def ankle_cos3(self) -> float: ...
    @property
    def ankle_sin3(self) -> float: ...


@dataclass(frozen=True)
class TrajectoryParameter:
    """One parameter of a parametric stroke profile.

    Attributes
    ----------
    name : str
        The field of :class:`~ankleopt.simulation.StrokeSpec` (and the key stem of the design
        file's ``[stroke]`` section).
    profiles : tuple of str
        The profiles it shapes (``"seed"``, ``"track"``).
    unit : str
        SI unit: ``"1"`` (a fraction of the cycle or of the stroke range), ``"m"``, ``"rad"``.
    default : float
        The value of :class:`~ankleopt.simulation.StrokeSpec` () (the seed's profile as
        ankleopt has always built it).
    limits : tuple of float
        The values a spec accepts (inclusive).
    bounds : tuple of float
        Default bounds for an optimiser, inside ``limits`` and containing ``default``.
    description : str
        What it is, and why the bounds are where they are.
    """

    name: str
    profiles: tuple[str, ...]
    unit: str
    default: float
    limits: tuple[float, float]
    bounds: tuple[float, float]
    description: str


_DEG = math.pi / 180.0
#: Harmonics of the stride the tracking profile can add to the data's ankle angle.
HARMONICS = 3
#: Default optimiser bound of each harmonic amplitude [deg] (an assumption: twice the default
#: 5 deg ankle band, so that the band, not this bound, limits the reshaping; at 6 deg the
#: co-design's optima sat on it).
HARMONIC_BOUND_DEG = 10.0
HARMONIC_BOUND = HARMONIC_BOUND_DEG * _DEG
_SEED, _TRACK, _BOTH = ("seed",), ("track",), ("seed", "track")

#: The parameters of the seed and tracking profiles, with their defaults and bounds. The
#: timings' bounds keep each knot inside the phase of walking it belongs to (Perry and
#: Burnfield's phases of normal walking: loading response 0-12 %, single support 12-50 %,
#: pre-swing 50-62 %, swing 62-100 %); the peak and the minimum are timed relative to the data's
#: own events (peak stance dorsiflexion, toe-off), so they follow the gait given. For the bundled
#: trial every move then lasts at least 8 % of the cycle (the seed's push-off move: 18 %), so
#: no corner of the bounds asks for a full stroke in a few tens of milliseconds. Margins of up
#: to 8 mm at each end leave at least 10 mm of Table 1's 26 mm stroke; for tracking the default
#: bounds stop at 6 mm, where the reachable ankle range (4.5 deg) still holds the default
#: 2 deg saturation on each side (8 + 8 mm leave 3.2 deg).
TRAJECTORY_PARAMETERS: tuple[TrajectoryParameter, ...] = (
    TrajectoryParameter("heel_strike_level", _SEED, "1", 0.9, (0.0, 1.0), (0.0, 1.0),
                        "seed: the stroke during the heel-strike dwell, as a fraction of the "
                        "usable range (0 shortest, 1 longest)"),
    TrajectoryParameter("dwell_end_fraction", _SEED, "1", 0.05, (1e-3, 0.999), (0.01, 0.12),
                        "seed: end of the heel-strike dwell (cycle fraction); bounds: the "
                        "loading response"),
    TrajectoryParameter("peak_delay_fraction", _SEED, "1", 0.0, (-0.5, 0.5), (-0.15, 0.04),
                        "seed: time of the longest stroke after the data's peak stance "
                        "dorsiflexion (cycle fraction); bounds: terminal stance to early "
                        "pre-swing (34-53 % for the bundled trial)"),
    TrajectoryParameter("minimum_delay_fraction", _SEED, "1", DEFAULT_MINIMUM_DELAY,
                        (-0.5, 0.5), (-0.03, 0.08),
                        "seed: time of the shortest stroke after toe-off (cycle fraction); "
                        "bounds: late pre-swing to initial swing (61-72 % for the bundled "
                        "trial)"),
    TrajectoryParameter("return_fraction", _SEED, "1", 0.9, (1e-3, 0.999), (0.80, 0.98),
                        "seed: back at the heel-strike level (cycle fraction); bounds: mid "
                        "to terminal swing"),
    TrajectoryParameter("long_margin", _BOTH, "m", 0.0, (0.0, 0.05), (0.0, 0.008),
                        "distance kept from stroke_max, the end near the singular stroke "
                        "L1 + L4 [m]"),
    TrajectoryParameter("short_margin", _BOTH, "m", 0.0, (0.0, 0.05), (0.0, 0.008),
                        "distance kept from stroke_min [m]"),
    TrajectoryParameter("ankle_offset", _TRACK, "rad", 0.0, (-1.0, 1.0),
                        (-15.0 * _DEG, 15.0 * _DEG),
                        "track: added to the data's ankle angle before following it [rad]"),
    TrajectoryParameter("saturation_width", _TRACK, "rad", DEFAULT_SATURATION_WIDTH,
                        (1e-4, 0.5), (0.5 * _DEG, 3.0 * _DEG),
                        "track: half-width of the smooth saturation at the reachable limits "
                        "[rad]; at most half the reachable range"),
    *(TrajectoryParameter(f"ankle_{kind}{k}", _TRACK, "rad", 0.0, (-0.5, 0.5),
                          (-HARMONIC_BOUND, HARMONIC_BOUND),
                          f"track: {kind}ine amplitude of harmonic {k} of the stride added to "
                          f"the data's ankle angle [rad]; bounds +-{HARMONIC_BOUND_DEG:g} deg, "
                          f"twice the default ankle band")
      for k in range(1, HARMONICS + 1) for kind in ("cos", "sin")),
)

_BY_NAME = {p.name: p for p in TRAJECTORY_PARAMETERS}
#: Default design variables of each profile (``saturation_width`` only when asked for).
_DEFAULT_VARIABLES = {
    "seed": ("heel_strike_level", "dwell_end_fraction", "peak_delay_fraction",
             "minimum_delay_fraction", "return_fraction", "long_margin", "short_margin"),
    "track": ("ankle_offset", "long_margin", "short_margin",
              *(f"ankle_{kind}{k}" for k in range(1, HARMONICS + 1) for kind in ("cos", "sin"))),
}
#: Tracking's margins stop at 6 mm by default (see :data:`TRAJECTORY_PARAMETERS`).
_TRACK_MARGIN_BOUNDS = (0.0, 0.006)


def check_trajectory_parameters(spec: TrajectorySpec) -> None:
    """Raise :class:`~ankleopt.errors.DesignError` for a parameter outside its ``limits``.

    The checks that need the gait (the order of the timings) are made when the profile is
    built (:func:`seed_stroke_profile`).
    """
    for p in TRAJECTORY_PARAMETERS:
        value = getattr(spec, p.name)
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and p.limits[0] <= value <= p.limits[1]):
            raise DesignError(f"stroke {p.name} must be a number within [{p.limits[0]:g}, "
                              f"{p.limits[1]:g}] {p.unit}, got {value!r}")


def seed_timings(gait: GaitCycle, peak_delay_fraction: float = 0.0,
                 minimum_delay_fraction: float = DEFAULT_MINIMUM_DELAY) -> tuple[float, float]:
    """The seed profile's longest- and shortest-stroke times (cycle fractions) on a gait.

    ``peak = peak_dorsiflexion_fraction(gait) + peak_delay_fraction`` and
    ``minimum = gait.toe_off_fraction + minimum_delay_fraction``; with the default delays these
    are exactly :func:`seed_stroke_profile`'s defaults.
    """
    return (peak_dorsiflexion_fraction(gait) + peak_delay_fraction,
            gait.toe_off_fraction + minimum_delay_fraction)


def harmonics_of(spec: TrajectorySpec) -> tuple[tuple[float, float], ...]:
    """The tracking profile's harmonics ``((ankle_cos1, ankle_sin1), ...)`` of a spec [rad]."""
    return tuple((float(getattr(spec, f"ankle_cos{k}")), float(getattr(spec, f"ankle_sin{k}")))
                 for k in range(1, HARMONICS + 1))


@dataclass(frozen=True)
class Trajectories:
    """m stroke trajectories on one gait grid, (m, n) arrays [m], [m/s], [m/s^2]."""

    stroke: np.ndarray
    stroke_velocity: np.ndarray
    stroke_acceleration: np.ndarray


def parametric_strokes(spec: TrajectorySpec, names: Sequence[str], values: np.ndarray,
                       gait: GaitCycle, geometry: LinkageGeometry) -> Trajectories:
    """The strokes of many parameter sets of one spec's profile at once (an optimiser's
    generation): row i is ``parametric_profile(spec_with(spec, values[i], names), ...)``.

    The tracking profile is built for all rows in one vectorised call
    (:func:`~ankleopt.stroke.tracking.tracking_strokes`); the seed profile row by row.

    Parameters
    ----------
    spec : TrajectorySpec
        The base spec; parameters not in ``names`` keep its values.
    names : sequence of str
        Trajectory parameters, one per column of ``values``.
    values : numpy.ndarray
        (m, len(names)) [SI].
    gait, geometry
        The grid and the linkage.
    """
    values = np.atleast_2d(np.asarray(values, dtype=float))
    if spec.profile == "track":
        column = dict(zip(names, values.T, strict=True))

        def get(name: str) -> np.ndarray:
            return np.broadcast_to(column.get(name, getattr(spec, name)), (values.shape[0],))

        harmonics = np.stack([np.stack([get(f"ankle_cos{k}"), get(f"ankle_sin{k}")], axis=-1)
                              for k in range(1, HARMONICS + 1)], axis=1)  # (m, K, 2)
        batch = tracking_strokes(gait, geometry, ankle_offset=get("ankle_offset"),
                                 saturation_width=get("saturation_width"),
                                 long_margin=get("long_margin"),
                                 short_margin=get("short_margin"), harmonics=harmonics)
        return Trajectories(batch.stroke, batch.stroke_velocity, batch.stroke_acceleration)
    profiles = [parametric_profile(spec_with(spec, row, names), gait, geometry)
                for row in values]
    return Trajectories(np.stack([p.stroke for p in profiles]),
                        np.stack([p.stroke_velocity for p in profiles]),
                        np.stack([p.stroke_acceleration for p in profiles]))


def parametric_profile(spec: TrajectorySpec, gait: GaitCycle,
                       geometry: LinkageGeometry) -> StrokeProfile:
    """The seed (``spec.profile == "seed"``) or tracking (``"track"``) profile of a spec.

    Raises
    ------
    DesignError
        Another profile, or parameters that build no profile (disordered timings, margins
        that leave no range, a saturation wider than half the reachable range).
    """
    if spec.profile == "seed":
        peak, minimum = seed_timings(gait, spec.peak_delay_fraction, spec.minimum_delay_fraction)
        return seed_stroke_profile(gait, geometry, heel_strike_level=spec.heel_strike_level,
                                   dwell_end_fraction=spec.dwell_end_fraction,
                                   peak_fraction=peak, minimum_fraction=minimum,
                                   return_fraction=spec.return_fraction,
                                   long_margin=spec.long_margin, short_margin=spec.short_margin)
    if spec.profile == "track":
        return tracking_stroke_profile(gait, geometry, ankle_offset=spec.ankle_offset,
                                       saturation_width=spec.saturation_width,
                                       long_margin=spec.long_margin,
                                       short_margin=spec.short_margin,
                                       harmonics=harmonics_of(spec))
    raise DesignError(f"stroke profile {spec.profile!r} has no parameters (only 'seed' and "
                      f"'track' do)")


def trajectory_variables(spec: TrajectorySpec, names: Sequence[str] | None = None,
                         bounds: Mapping[str, tuple[float, float]] | None = None
                         ) -> list[tuple[str, float, tuple[float, float], str]]:
    """The design variables of a spec's stroke profile, for an optimiser.

    Parameters
    ----------
    spec : TrajectorySpec
        A :class:`~ankleopt.simulation.StrokeSpec`; its ``profile`` chooses the variables.
    names : sequence of str, optional
        The parameters to vary, in order. Default: every parameter of the profile but the
        tracking's ``saturation_width`` (seed: ``heel_strike_level, dwell_end_fraction,
        peak_delay_fraction, minimum_delay_fraction, return_fraction, long_margin,
        short_margin``; track: ``ankle_offset, long_margin, short_margin``); none for
        ``"file"``.
    bounds : mapping, optional
        Bounds replacing the defaults of :data:`TRAJECTORY_PARAMETERS`, name -> (low, high)
        in SI, inside the parameter's limits.

    Returns
    -------
    list of (name, value, (low, high), unit)
        ``value`` is the spec's current value [SI]; ``unit`` ``"1"``, ``"m"`` or ``"rad"``.

    Raises
    ------
    DesignError
        An unknown name, a parameter of another profile, or bounds outside the limits.
    """
    chosen = tuple(names) if names is not None else _DEFAULT_VARIABLES.get(spec.profile, ())
    bounds = dict(bounds or {})
    unknown = (set(chosen) | set(bounds)) - set(_BY_NAME)
    if unknown:
        raise DesignError(f"unknown trajectory parameters {sorted(unknown)}; they are "
                          f"{[p.name for p in TRAJECTORY_PARAMETERS]}")
    out = []
    for name in chosen:
        p = _BY_NAME[name]
        if spec.profile not in p.profiles:
            raise DesignError(f"{name} does not shape the {spec.profile!r} stroke profile")
        default = _TRACK_MARGIN_BOUNDS if (spec.profile == "track" and p.unit == "m") \
            else p.bounds
        low, high = bounds.get(name, default)
        if not (p.limits[0] <= low < high <= p.limits[1]):
            raise DesignError(f"bounds ({low:g}, {high:g}) of {name} must satisfy "
                              f"{p.limits[0]:g} <= low < high <= {p.limits[1]:g} {p.unit}")
        out.append((name, float(getattr(spec, name)), (float(low), float(high)), p.unit))
    return out


_Spec = TypeVar("_Spec", bound=TrajectorySpec)


def spec_with(spec: _Spec, values: Sequence[float] | Mapping[str, float],
              names: Sequence[str] | None = None) -> _Spec:
    """A copy of ``spec`` with trajectory parameters set: the spec of a variable vector.

    Parameters
    ----------
    spec : StrokeSpec
        A frozen dataclass (:class:`~ankleopt.simulation.StrokeSpec`).
    values : sequence of float or mapping
        A vector in the order of :func:`trajectory_variables` ``(spec, names)``, or a mapping
        name -> value [SI].
    names : sequence of str, optional
        As for :func:`trajectory_variables`; only with a vector.

    Returns
    -------
    StrokeSpec
        ``spec_with(spec, [v for _, v, _, _ in trajectory_variables(spec)]) == spec``.
    """
    import dataclasses

    if isinstance(values, Mapping):
        changes = {str(k): float(v) for k, v in values.items()}
        unknown = set(changes) - set(_BY_NAME)
        if unknown:
            raise DesignError(f"unknown trajectory parameters {sorted(unknown)}")
    else:
        chosen = [name for name, _, _, _ in trajectory_variables(spec, names)]
        vector = np.asarray(values, dtype=float).ravel()
        if vector.size != len(chosen):
            raise DesignError(f"{vector.size} values for {len(chosen)} trajectory variables "
                              f"({', '.join(chosen)})")
        changes = {name: float(v) for name, v in zip(chosen, vector, strict=True)}
    return dataclasses.replace(spec, **changes)  # type: ignore[type-var]
