"""Task constraints on a stroke trajectory: what the prosthesis must do, and how far it is.

A stroke profile (:mod:`ankleopt.stroke`) is free to choose; these functions say whether it
does the job of an ankle and how safely the linkage does it. Each constraint is a
:class:`TaskConstraint`: a ``value`` in SI and a normalised ``violation``, <= 0 feasible, like
:attr:`ankleopt.optimize.problem.Evaluation.constraints`.

``ankle_band``
    The prosthesis ankle angle stays within ``band`` of the target motion: the gait data's
    ankle angle clipped to the prosthesis's reachable range (:func:`ankle_target`).
``ankle_work``
    The net mechanical work the prosthesis delivers at the ankle per stride is at least
    ``fraction`` times the data's own ``\\oint M_ankle \\omega_ankle dt``
    (:func:`delivered_ankle_work`, :func:`data_ankle_work`).
``transmission_angle``
    The acute angle between the screw and link 4 at P stays above a minimum over the cycle
    (:func:`transmission_angle`).
``singularity_distance``
    The stroke stays at least a minimum away from the nearest singular stroke (for Table 1's
    geometry the long end ``L1 + L4`` = 132.1 mm; :func:`singularity_distance`).

The functions on arrays take the cycle on the last axis, so they evaluate many designs
``(..., n)`` at once; :func:`task_constraints` and :func:`task_summary` apply them to one
simulation result.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ankleopt.drive import stride_energy
from ankleopt.dynamics import ChainMotion
from ankleopt.errors import DesignError
from ankleopt.gait import GaitCycle
from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics import (
    KinematicsResult,
    ankle_angle_from_stroke,
    ankle_angle_range,
    ankle_angle_rate,
)
from ankleopt.stroke import StrokeProfile

__all__ = [
    "DEFAULT_ANKLE_BAND",
    "DEFAULT_MIN_SINGULARITY_DISTANCE",
    "DEFAULT_MIN_TRANSMISSION_ANGLE",
    "DEFAULT_WORK_FRACTION",
    "SimulatedCycle",
    "TaskConstraint",
    "TaskLimits",
    "ankle_band_constraint",
    "ankle_target",
    "ankle_work_bound",
    "ankle_work_constraint",
    "data_ankle_work",
    "delivered_ankle_work",
    "ground_wrench_ankle_power",
    "minimum_constraint",
    "singular_strokes",
    "singularity_distance",
    "stroke_average_transmission_ratio",
    "task_constraints",
    "task_summary",
    "transmission_angle",
]

Array = NDArray[np.float64]

#: Default half-width of the ankle band [rad]: 5 deg, an assumption (about a quarter of the
#: data's 20 deg range; the seed profile's worst deviation from the clipped data is 8.8 deg).
DEFAULT_ANKLE_BAND = math.radians(5.0)
#: Default share of the data's net ankle work per stride the prosthesis must deliver: all of it.
DEFAULT_WORK_FRACTION = 1.0
#: Default minimum transmission angle [rad]: 15 deg, an assumption (Table 1's linkage has
#: 14.0 deg at the longest stroke, 15.2 deg 1 mm short of it, 32.7 deg at the shortest).
DEFAULT_MIN_TRANSMISSION_ANGLE = math.radians(15.0)
#: Default minimum distance from the nearest singular stroke [m]: 6 mm, an assumption (Table 1's
#: stroke_max is 5.6 mm short of L1 + L4).
DEFAULT_MIN_SINGULARITY_DISTANCE = 0.006
#: Scale of the work constraint's violation when the required work is near zero [J].
_WORK_SCALE_FLOOR = 1.0


@dataclass(frozen=True)
class TaskConstraint:
    """One task constraint, evaluated.

    Attributes
    ----------
    name : str
        ``ankle_band``, ``ankle_work``, ``transmission_angle`` or ``singularity_distance``.
    value : numpy.ndarray
        The quantity constrained, of the leading shape (0-d for one design), in ``unit``.
    limit : float or numpy.ndarray
        The bound it is held to, in ``unit`` (an upper bound for ``ankle_band``, lower bounds
        for the others).
    violation : numpy.ndarray
        Normalised: ``value / limit - 1`` for an upper bound, ``1 - value / limit`` for a lower
        bound (``ankle_work``: ``(limit - value) / max(|limit|, 1 J)``); <= 0 feasible.
    unit : str
        ``"rad"``, ``"J"`` or ``"m"``.
    """

    name: str
    value: Array
    limit: float | Array
    violation: Array
    unit: str

    @property
    def feasible(self) -> NDArray[np.bool_]:
        """``violation <= 0``."""
        return np.asarray(self.violation <= 0.0)

    @property
    def excess(self) -> Array:
        """How far the value is past its limit, in ``unit`` (0 where feasible)."""
        return np.asarray(np.where(self.feasible, 0.0, np.abs(self.value - self.limit)))


def minimum_constraint(name: str, values: ArrayLike, minimum: float, unit: str
                       ) -> TaskConstraint:
    """The smallest of ``values`` over the last axis against a lower bound ``minimum`` > 0.

    ``value = min(values, axis=-1)``, ``violation = 1 - value / minimum``.
    """
    if not minimum > 0.0:
        raise DesignError(f"the minimum {name} must be > 0, got {minimum!r}")
    value = np.asarray(np.min(np.asarray(values, dtype=float), axis=-1))
    return TaskConstraint(name, value, minimum, 1.0 - value / minimum, unit)


# --------------------------------------------------------------------------------------------
# the ankle angle within a band of the target motion
# --------------------------------------------------------------------------------------------


def ankle_target(data_ankle_angle: ArrayLike, geometry: LinkageGeometry
                 ) -> tuple[Array, float, float]:
    """The target ankle motion: the data's ankle angle clipped to the prosthesis's reach.

    The reachable range ``[a_min, a_max]`` is :func:`ankleopt.kinematics.ankle_angle_range`
    over the whole stroke range (Table 1: -9.61 to -0.05 deg). The clip is hard
    (``numpy.clip``): a prosthesis is not asked to go where it cannot, and the band then
    measures how well it follows what it can reach. (The data's +11.7 deg of stance
    dorsiflexion is far outside Table 1's reach: the data are outside the reach over 68 % of
    the bundled cycle, nearly all of it above.)

    Parameters
    ----------
    data_ankle_angle : array_like
        The gait data's ankle angle (..., n) [rad], + dorsiflexion.
    geometry : LinkageGeometry
        The linkage.

    Returns
    -------
    target : numpy.ndarray
        (..., n) [rad].
    clipped_fraction : float
        Share of the samples (0-1) where the data is outside the reach.
    largest_clip : float
        Largest distance of the data outside the reach [rad] (0 if none).
    """
    data = np.asarray(data_ankle_angle, dtype=float)
    low, high = ankle_angle_range(geometry)
    excess = np.maximum(data - high, low - data)
    return (np.clip(data, low, high), float(np.mean(excess > 0.0)),
            float(max(np.max(excess), 0.0)))


def ankle_band_constraint(ankle_angle: ArrayLike, target: ArrayLike,
                          band: float = DEFAULT_ANKLE_BAND) -> TaskConstraint:
    """The prosthesis ankle angle within ``band`` of the target over the whole cycle.

    ``value = max |ankle_angle - target|`` over the last axis [rad] (the worst deviation),
    ``limit = band``, ``violation = value / band - 1``; the worst excursion beyond the band is
    ``TaskConstraint.excess = max(value - band, 0)``.

    Parameters
    ----------
    ankle_angle : array_like
        The prosthesis ankle angle (..., n) [rad].
    target : array_like
        The target (..., n) or (n,) [rad] (:func:`ankle_target`).
    band : float
        Half-width of the band [rad], > 0. Default :data:`DEFAULT_ANKLE_BAND` (5 deg).
    """
    if not band > 0.0:
        raise DesignError(f"the ankle band must be > 0 rad, got {band!r}")
    deviation = np.abs(np.asarray(ankle_angle, dtype=float) - np.asarray(target, dtype=float))
    value = np.asarray(np.max(deviation, axis=-1))
    return TaskConstraint("ankle_band", value, band, value / band - 1.0, "rad")


# --------------------------------------------------------------------------------------------
# net ankle work per stride
# --------------------------------------------------------------------------------------------


def data_ankle_work(ankle_moment: ArrayLike, ankle_angle_velocity: ArrayLike,
                    period: float) -> Array:
    """The gait data's net ankle work per stride, ``\\oint M_ankle \\omega_ankle dt`` [J].

    ``M_ankle`` is the internal ankle moment (+ dorsiflexor, OpenSim's sign) [N m] and
    ``\\omega_ankle`` the ankle angle's rate (+ dorsiflexion) [rad/s], both (..., n) over one
    stride sampled uniformly (endpoint excluded); the integral is
    :func:`ankleopt.drive.stride_energy` (the mean times the period, exact for every periodic
    trigonometric polynomial the grid resolves). Positive: the ankle delivers energy (push-off
    exceeds the absorption of mid-stance).
    """
    return stride_energy(np.asarray(ankle_moment, dtype=float)
                         * np.asarray(ankle_angle_velocity, dtype=float), period)


def delivered_ankle_work(actuator_force: ArrayLike, stroke_velocity: ArrayLike, period: float,
                         spring_power: ArrayLike | None = None) -> Array:
    """The net mechanical work the prosthesis delivers at the ankle per stride [J].

    ``\\oint (F v + P_springs) dt``: the actuator's net work on the linkage (``F`` [N], +
    pushing O and P apart, ``v`` the stroke velocity [m/s]) plus the springs' net work on it
    (``P_springs`` [W], each spring's ``-F_spring dl/dt``; zero net over a stride for elastic
    springs). These are the only sources of net energy in the prosthesis: the links' kinetic
    and potential energies return to their values after a stride, so over a stride this is
    what the prosthesis gives to the foot's load. It equals
    ``\\oint`` :func:`ground_wrench_ankle_power` ``dt`` exactly when the shank is still and
    differs by the energy the moving shank exchanges with the links' inertia otherwise (tests
    check both). Arrays (..., n), the cycle last; integral as :func:`data_ankle_work`.
    """
    power = np.asarray(actuator_force, dtype=float) * np.asarray(stroke_velocity, dtype=float)
    if spring_power is not None:
        power = power + np.asarray(spring_power, dtype=float)
    return stride_energy(power, period)


def _perp(angle: Array) -> Array:
    """``d e(angle) / d angle = (-sin, cos)``, (n, 2)."""
    return np.stack([-np.sin(angle), np.cos(angle)], axis=-1)


def ground_wrench_ankle_power(kinematics: KinematicsResult, shank_angle: ArrayLike,
                              force: ArrayLike, moment: ArrayLike,
                              reference_point: tuple[float, float]) -> Array:
    """Power the prosthesis delivers against the ground wrench through its ankle [W].

    The ground acts on the foot (link 3) with ``force`` at ``reference_point`` and a couple
    ``moment``. Its power on the foot's motion *relative to the shank* (link 1) is
    ``F . v_rel + M omega_rel``, with ``omega_rel = d theta3/dt`` and ``v_rel`` the reference
    point's velocity in the mechanism frame M (fixed to the shank): for
    ``r = B + x e(theta3) + y e'(theta3)``, ``B = -L2 e(theta2)``,
    ``v_rel = -L2 omega2 e'(theta2) + omega3 (x e'(theta3) - y e(theta3))``. The prosthesis
    delivers minus that. For a pin ankle this is the usual ``M_ankle omega_ankle``; here the
    reference point also slides relative to the shank, so the ground force does work too.

    Parameters
    ----------
    kinematics : KinematicsResult
        Solved with the stroke velocity (``theta2_velocity``, ``theta3_velocity``).
    shank_angle : array_like
        World angle of the shank (n,) [rad]; M is the shank frame turned by pi.
    force : array_like
        Ground force on the foot, world (n, 2) [N].
    moment : array_like
        Ground couple on the foot (n,) [N m], counter-clockwise (from gait data: minus the
        internal ankle moment).
    reference_point : tuple of float
        Where ``force`` acts, in link 3's frame (x from B toward P) [m].
    """
    k = kinematics
    if k.theta2_velocity is None or k.theta3_velocity is None:
        raise ValueError("ground_wrench_ankle_power needs kinematics solved with the stroke "
                         "velocity")
    x, y = reference_point
    velocity = (-k.geometry.link2_length * k.theta2_velocity[:, None] * _perp(k.theta2)
                + k.theta3_velocity[:, None]
                * (x * _perp(k.theta3) - y * np.stack([np.cos(k.theta3), np.sin(k.theta3)],
                                                      axis=-1)))
    phi = np.asarray(shank_angle, dtype=float) + np.pi  # world angle of M
    f = np.asarray(force, dtype=float)
    fx = np.cos(phi) * f[:, 0] + np.sin(phi) * f[:, 1]  # the force in M
    fy = -np.sin(phi) * f[:, 0] + np.cos(phi) * f[:, 1]
    ground = fx * velocity[:, 0] + fy * velocity[:, 1] \
        + np.asarray(moment, dtype=float) * k.theta3_velocity
    return np.asarray(-ground)


def ankle_work_constraint(delivered: ArrayLike, data_work: float,
                          fraction: float = DEFAULT_WORK_FRACTION) -> TaskConstraint:
    """The prosthesis delivers at least ``fraction`` of the data's net ankle work per stride.

    ``value = delivered`` [J] (:func:`delivered_ankle_work`), ``limit = fraction * data_work``
    (:func:`data_ankle_work`), ``violation = (limit - value) / max(|limit|, 1 J)`` (the floor
    keeps the scale finite when the data's net work is near zero).
    """
    if not (math.isfinite(fraction) and fraction >= 0.0):
        raise DesignError(f"the ankle work fraction must be >= 0, got {fraction!r}")
    value = np.asarray(delivered, dtype=float)
    limit = fraction * float(data_work)
    return TaskConstraint("ankle_work", value, limit,
                          (limit - value) / max(abs(limit), _WORK_SCALE_FLOOR), "J")


# --------------------------------------------------------------------------------------------
# transmission angle and the distance from the singular configuration
# --------------------------------------------------------------------------------------------


def transmission_angle(geometry: LinkageGeometry, stroke: ArrayLike) -> Array:
    """The acute angle between the screw (P-O) and link 4 (P-A) at P [rad], (..., n).

    In triangle O-A-P (sides L1 = OA, L4 = AP and the stroke s = OP) the interior angle at P
    is ``mu = arccos((s^2 + L4^2 - L1^2) / (2 s L4))``; returned is ``min(mu, pi - mu)`` in
    ``[0, pi/2]``. Why this angle: link 4 turns about A, the screw pushes P along O-P, and only
    the screw force's component across link 4, ``F sin mu``, turns it (the rest loads pin A):
    exactly ``ds/dt = L4 sin(mu) d(theta4)/dt``. It is zero where the triangle is flat, at the
    singular strokes ``L1 + L4`` and ``|L1 - L4|``, where the screw force needed for a load
    grows without bound. (Triangle O-B-P's angle at P stays above 30 deg over Table 1's range.)
    """
    s = np.asarray(stroke, dtype=float)
    l1, l4 = geometry.link1_length, geometry.link4_length
    mu = np.arccos(np.clip((s * s + l4 * l4 - l1 * l1) / (2.0 * s * l4), -1.0, 1.0))
    return np.minimum(mu, np.pi - mu)


def singular_strokes(geometry: LinkageGeometry) -> Array:
    """The strokes where a triangle of the linkage is flat [m]:
    ``L1 + L4, |L1 - L4|`` (O-A-P) and ``L2 + L3, |L2 - L3|`` (O-B-P)."""
    l1, l2, l3, l4 = (geometry.link1_length, geometry.link2_length, geometry.link3_length,
                      geometry.link4_length)
    return np.array([l1 + l4, abs(l1 - l4), l2 + l3, abs(l2 - l3)])


def singularity_distance(geometry: LinkageGeometry, stroke: ArrayLike) -> Array:
    """Distance of each stroke from the nearest singular stroke [m], (..., n).

    ``min_k |s - s_k|`` over :func:`singular_strokes`. For Table 1 (range 100.5-126.5 mm) the
    nearest is always ``L1 + L4`` = 132.1 mm, so this is ``132.1 mm - s``.
    """
    s = np.asarray(stroke, dtype=float)
    return np.asarray(np.min(np.abs(s[..., None] - singular_strokes(geometry)), axis=-1))


def stroke_average_transmission_ratio(geometry: LinkageGeometry) -> float:
    """The ankle angle's rate with respect to the stroke averaged over the stroke range
    [rad/m]: ``(A(stroke_max) - A(stroke_min)) / (stroke_max - stroke_min)`` with ``A`` the
    ankle angle of a stroke (Table 1: 9.56 deg over 26 mm, 6.41 rad/m)."""
    ends = ankle_angle_from_stroke(geometry, [geometry.stroke_min, geometry.stroke_max])
    return float((ends[1] - ends[0]) / (geometry.stroke_max - geometry.stroke_min))


# --------------------------------------------------------------------------------------------
# on a simulation result
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class TaskLimits:
    """The bounds of the task constraints (all user-set; defaults are assumptions).

    Parameters
    ----------
    ankle_band : float
        Half-width of the band about the target ankle motion [rad]. Default 5 deg.
    work_fraction : float
        Share of the data's net ankle work per stride to deliver, >= 0. Default 1.
    min_transmission_angle : float
        [rad], in (0, pi/2]. Default 15 deg.
    min_singularity_distance : float
        [m], > 0. Default 6 mm.
    """

    ankle_band: float = DEFAULT_ANKLE_BAND
    work_fraction: float = DEFAULT_WORK_FRACTION
    min_transmission_angle: float = DEFAULT_MIN_TRANSMISSION_ANGLE
    min_singularity_distance: float = DEFAULT_MIN_SINGULARITY_DISTANCE

    def __post_init__(self) -> None:
        checks = (("ankle_band", 0.0, math.pi), ("work_fraction", 0.0, 1e3),
                  ("min_transmission_angle", 0.0, math.pi / 2),
                  ("min_singularity_distance", 0.0, 1.0))
        for name, low, high in checks:
            value = getattr(self, name)
            ok = math.isfinite(value) and low <= value <= high
            if not ok or (name != "work_fraction" and value == 0.0):
                raise DesignError(f"{name} must lie in {'[' if name == 'work_fraction' else '('}"
                                  f"{low:g}, {high:g}], got {value!r}")


class _LoadedDesign(Protocol):
    @property
    def load_mode(self) -> str: ...
    def reference_point(self) -> tuple[float, float]: ...


class _SpringCycle(Protocol):
    @property
    def force(self) -> Array: ...
    @property
    def length_slope(self) -> Array: ...


class SimulatedCycle(Protocol):
    """What the task constraints read of a simulation
    (:class:`ankleopt.simulation.SimulationResult` is one)."""

    @property
    def design(self) -> _LoadedDesign: ...
    @property
    def gait(self) -> GaitCycle: ...
    @property
    def stroke(self) -> StrokeProfile: ...
    @property
    def motion(self) -> ChainMotion: ...
    @property
    def actuator_force(self) -> Array: ...
    @property
    def springs(self) -> Sequence[_SpringCycle]: ...


def _spring_power(result: SimulatedCycle) -> Array:
    """The springs' power on the linkage, ``sum -F dl/d(stroke) v`` (n,) [W]."""
    power = np.zeros_like(result.actuator_force)
    for spring in result.springs:
        power -= spring.force * spring.length_slope * result.stroke.stroke_velocity
    return power


def _ground_power(result: SimulatedCycle) -> Array:
    """:func:`ground_wrench_ankle_power` of the wrench the simulation applied (zero in
    free-swing mode, stance samples only in stance mode)."""
    g = result.gait
    if result.design.load_mode != "stance":
        return np.zeros_like(result.actuator_force)
    in_stance = g.stance.astype(float)
    return ground_wrench_ankle_power(result.motion.kinematics, result.motion["shank"].angle,
                                     g.ground_reaction_force * in_stance[:, None],
                                     -g.ankle_moment * in_stance,
                                     result.design.reference_point())



def ankle_work_bound(result: SimulatedCycle, band: float = DEFAULT_ANKLE_BAND, *,
                     long_margin: float = 0.0, short_margin: float = 0.0,
                     strokes: int = 400) -> float:
    """An upper bound on the net work per stride any trajectory within ``band`` of the target
    can deliver against the ground wrench [J] (quasi-static: the links' inertia left out).

    The ground wrench's power on the foot relative to the shank is ``g(s, t) ds/dt``
    (:func:`ground_wrench_ankle_power` at unit stroke velocity; the shank's motion, from the
    hip and knee, does not depend on the stroke). With ``Phi(s, t) = int g ds``, a periodic
    stroke ``s(t)`` delivers ``oint g ds/dt dt = -oint d(Phi)/dt(s(t), t) dt``, so no
    trajectory within the band delivers more than ``-oint min_s d(Phi)/dt dt``, the minimum
    over the strokes ``s`` whose ankle angle is within ``band`` of the target
    (:func:`ankle_target`) and inside ``[stroke_min + short_margin, stroke_max -
    long_margin]``. A trajectory that jumps to that stroke at every instant attains it; a
    smooth one cannot quite. It tells whether a task is impossible for a linkage or only for a
    family of trajectories.

    Parameters
    ----------
    result : SimulatedCycle
        Any simulation of the design on the gait (its stroke is not used), stance mode.
    band : float
        Half-width of the ankle band [rad], > 0.
    long_margin, short_margin : float
        Distance kept from the stroke's ends [m], >= 0.
    strokes : int
        Strokes sampled over the range (>= 50; the integral in ``s`` is by the trapezoid rule).

    Returns
    -------
    float
        [J]; ``-inf`` if at some instant no stroke is within the band.
    """
    from ankleopt.kinematics import solve_kinematics

    if not band > 0.0:
        raise DesignError(f"the ankle band must be > 0 rad, got {band!r}")
    if strokes < 50:
        raise DesignError(f"strokes = {strokes} must be >= 50")
    g, geometry = result.gait, result.motion.kinematics.geometry
    n = g.samples
    s = np.linspace(geometry.stroke_min, geometry.stroke_max, strokes)
    grid = np.repeat(s, n)
    kinematics = solve_kinematics(geometry, grid, np.ones_like(grid), np.zeros_like(grid))
    in_stance = g.stance.astype(float) if result.design.load_mode == "stance" else np.zeros(n)
    power = ground_wrench_ankle_power(
        kinematics, np.tile(result.motion["shank"].angle, strokes),
        np.tile(g.ground_reaction_force * in_stance[:, None], (strokes, 1)),
        np.tile(-g.ankle_moment * in_stance, strokes), result.design.reference_point())
    power = power.reshape(strokes, n)  # g(s, t) [N]: power per unit stroke velocity
    phi = np.concatenate([np.zeros((1, n)), np.cumsum(0.5 * (power[1:] + power[:-1])
                                                      * np.diff(s)[:, None], axis=0)])
    frequency = np.fft.rfftfreq(n, d=g.period / n)  # [Hz]
    rate = np.fft.irfft(np.fft.rfft(phi, axis=1) * (2j * np.pi * frequency), n, axis=1)
    target, _, _ = ankle_target(g.ankle_angle, geometry)
    angle = ankle_angle_from_stroke(geometry, s)
    allowed = ((np.abs(angle[:, None] - target[None, :]) <= band)
               & (s[:, None] >= geometry.stroke_min + short_margin)
               & (s[:, None] <= geometry.stroke_max - long_margin))
    if not np.all(allowed.any(axis=0)):
        return -math.inf
    best = np.min(np.where(allowed, rate, np.inf), axis=0)
    return float(-np.mean(best) * g.period)

def task_constraints(result: SimulatedCycle, limits: TaskLimits | None = None
                     ) -> dict[str, TaskConstraint]:
    """The four task constraints of one simulation, by name (see the module docstring)."""
    limits = limits or TaskLimits()
    g = result.gait
    k = result.motion.kinematics
    target, _, _ = ankle_target(g.ankle_angle, k.geometry)
    delivered = delivered_ankle_work(result.actuator_force, result.stroke.stroke_velocity,
                                     g.period, _spring_power(result))
    data = float(data_ankle_work(g.ankle_moment, g.ankle_angle_velocity, g.period))
    return {
        "ankle_band": ankle_band_constraint(k.ankle_angle, target, limits.ankle_band),
        "ankle_work": ankle_work_constraint(delivered, data, limits.work_fraction),
        "transmission_angle": minimum_constraint("transmission_angle",
                                                 transmission_angle(k.geometry, k.stroke),
                                                 limits.min_transmission_angle, "rad"),
        "singularity_distance": minimum_constraint("singularity_distance",
                                                   singularity_distance(k.geometry, k.stroke),
                                                   limits.min_singularity_distance, "m"),
    }


def task_summary(result: SimulatedCycle, limits: TaskLimits | None = None) -> dict[str, Any]:
    """The trajectory's operating point and task constraints as summary keys (SI, units in
    the keys): the keys :meth:`ankleopt.simulation.SimulationResult.summary` adds.

    ``transmission_ratio_at_peak_load_rad_per_m`` is ``d(ankle angle)/d(stroke)`` at the sample
    of largest |actuator force| (there also ``stroke_at_peak_load_m`` and
    ``gait_cycle_at_peak_load_pct``); ``transmission_ratio_stroke_average_rad_per_m`` its
    average over the stroke range (:func:`stroke_average_transmission_ratio`).
    """
    limits = limits or TaskLimits()
    g = result.gait
    k = result.motion.kinematics
    c = task_constraints(result, limits)
    peak = int(np.argmax(np.abs(result.actuator_force)))
    _, clipped, largest = ankle_target(g.ankle_angle, k.geometry)
    return {
        "stroke_at_peak_load_m": float(k.stroke[peak]),
        "gait_cycle_at_peak_load_pct": 100.0 * float(g.gait_cycle[peak]),
        "transmission_ratio_at_peak_load_rad_per_m":
            float(ankle_angle_rate(k.geometry, k.stroke[peak])[0]),
        "transmission_ratio_stroke_average_rad_per_m":
            stroke_average_transmission_ratio(k.geometry),
        "min_transmission_angle_rad": float(c["transmission_angle"].value),
        "min_singularity_distance_m": float(c["singularity_distance"].value),
        "ankle_band_rad": limits.ankle_band,
        "ankle_band_worst_deviation_rad": float(c["ankle_band"].value),
        "ankle_band_excursion_rad": float(c["ankle_band"].excess),
        "ankle_target_clipped_fraction": clipped,
        "ankle_target_largest_clip_rad": largest,
        "net_ankle_work_J": float(c["ankle_work"].value),
        "net_ankle_work_from_ground_wrench_J":
            float(stride_energy(_ground_power(result), g.period)),
        "data_net_ankle_work_J": float(data_ankle_work(g.ankle_moment, g.ankle_angle_velocity,
                                                       g.period)),
        "task_violations": {name: float(t.violation) for name, t in c.items()},
        "task_limits": {"ankle_band_rad": limits.ankle_band,
                        "work_fraction": limits.work_fraction,
                        "min_transmission_angle_rad": limits.min_transmission_angle,
                        "min_singularity_distance_m": limits.min_singularity_distance},
    }
