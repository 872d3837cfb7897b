"""Buildability of a linkage geometry: the constraints a geometry search must meet.

A geometry (:class:`~ankleopt.geometry.LinkageGeometry`) that the closed form can solve is not
yet a prosthesis one can build. These constraints say how far a candidate is from one, each a
:class:`~ankleopt.task.TaskConstraint` (value in SI, normalised violation, <= 0 met), so that
they join the task and motor constraints of the co-design:

``assembly``
    Both triangles O-A-P and O-B-P close over the whole stroke range on the chosen branch, with
    a margin: ``min(L1 + L4 - s_max, L2 + L3 - s_max, s_min - |L1 - L4|, s_min - |L2 - L3|)``
    at least :attr:`BuildLimits.min_assembly_margin` (:func:`assembly_margin`). It needs only
    the lengths, so it is evaluated for any candidate, also one that does not assemble.
``link_length``
    No link shorter than :attr:`BuildLimits.min_link_length`.
``actuator_length``
    The screw's retracted length holds its travel and a fixed body:
    ``s_min >= (s_max - s_min) + BuildLimits.actuator_body_length``.
``dyad_transmission_angle``
    The O-B-P dyad's transmission angle, the acute angle between links 2 and 3 at B, stays
    above the task's minimum over the cycle (:func:`dyad_transmission_angle`); the screw-link 4
    angle at P is the task's own ``transmission_angle`` (:func:`ankleopt.task.transmission_angle`).
``envelope_width``, ``envelope_height``
    The joints O, A, B and P over the whole stroke range fit a box of the user's width and
    height in the shank frame: the width along the shank's fore-aft axis, the height from the
    shank segment's distal end (the pylon's end, ``mechanism_offset`` above O) to the lowest
    joint, or from the highest joint if one lies above it (:func:`envelope`). The motor housing
    and the foot are not in the box.
``ankle_range``
    The prosthesis ankle's reach over the stroke range covers the task's ankle range
    (:attr:`BuildLimits.ankle_range`, default Table 1's reach): the violation is the larger
    shortfall at either end over the range's width.

Every default is an **assumption**, stated where it is defined and user-set in
:class:`BuildLimits`.

The actuator's pivots: in this model the ball screw spans O-P, pinned to the shank at O (the
origin of link 1 and link 2) and to link 3 at P (the joint of links 3 and 4), so its pivots are
two joints of the linkage and move with it: no separate pivot parameter exists. The geometry
search moves them by moving the links (their lengths, ``theta1``, the mechanism offset).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ankleopt.errors import DesignError
from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics import ankle_angle_range, closed_form_angles
from ankleopt.task import TaskConstraint, minimum_constraint

Array = NDArray[np.float64]

_MM = 1e-3
#: Default shortest link [m]: 25 mm, an assumption (a pin joint of 8 mm bearings needs about
#: three bearing diameters of link between its pins; Table 1's shortest link is 54.7 mm).
DEFAULT_MIN_LINK_LENGTH = 25.0 * _MM
#: Default envelope width [m]: 130 mm, an assumption: Table 1's own joints span 119.1 mm fore
#: and aft over the stroke, plus about 10 %.
DEFAULT_ENVELOPE_WIDTH = 130.0 * _MM
#: Default build height [m]: 105 mm, an assumption: Table 1's joints reach 94.4 mm below the
#: shank's distal end (17 mm offset + 77.4 mm), plus about 10 %.
DEFAULT_ENVELOPE_HEIGHT = 105.0 * _MM
#: Default assembly margin [m]: 1 mm, an assumption: a triangle closer than this to flat
#: somewhere in the stroke range is a near-lock.
DEFAULT_MIN_ASSEMBLY_MARGIN = 1.0 * _MM
#: Default fixed body of the actuator beyond its travel [m]: 60 mm, an assumption (nut,
#: bearings and end fittings of a small ball screw; Table 1's has 100.5 - 26 = 74.5 mm).
DEFAULT_ACTUATOR_BODY_LENGTH = 60.0 * _MM
#: Stations over the stroke range for the envelope, and again between the neighbours of the
#: best station of each extreme (:func:`envelope`).
ENVELOPE_STATIONS = 65
#: The task's ankle range when none is given: Table 1's reach [rad] (-9.61 to -0.05 deg).
TABLE1_ANKLE_RANGE = ankle_angle_range(LinkageGeometry())


@dataclass(frozen=True, kw_only=True)
class BuildLimits:
    """The bounds of the buildability constraints (all user-set; defaults are assumptions).

    Parameters
    ----------
    min_link_length : float
        [m], default 25 mm.
    envelope_width, envelope_height : float
        The box the joints must fit over the whole stroke [m]: default 130 mm x 105 mm.
    min_assembly_margin : float
        [m], default 1 mm.
    actuator_body_length : float
        The screw's fixed length beyond its travel [m], default 60 mm.
    ankle_range : tuple of float
        The ankle angles the prosthesis must reach [rad], (low, high), + dorsiflexion;
        default Table 1's reach, -9.61 to -0.05 deg (:data:`TABLE1_ANKLE_RANGE`).
    """

    min_link_length: float = DEFAULT_MIN_LINK_LENGTH
    envelope_width: float = DEFAULT_ENVELOPE_WIDTH
    envelope_height: float = DEFAULT_ENVELOPE_HEIGHT
    min_assembly_margin: float = DEFAULT_MIN_ASSEMBLY_MARGIN
    actuator_body_length: float = DEFAULT_ACTUATOR_BODY_LENGTH
    ankle_range: tuple[float, float] = TABLE1_ANKLE_RANGE

    def __post_init__(self) -> None:
        for name in ("min_link_length", "envelope_width", "envelope_height",
                     "min_assembly_margin", "actuator_body_length"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value)
                    and 0.0 < value <= 1.0):
                raise DesignError(f"{name} must be a length in (0, 1] m, got {value!r}")
        low, high = self.ankle_range
        if not (math.isfinite(low) and math.isfinite(high) and -math.pi / 2 < low < high
                < math.pi / 2):
            raise DesignError(f"ankle_range must be (low, high) with -90 deg < low < high < "
                              f"90 deg, got ({math.degrees(low):.3g}, {math.degrees(high):.3g}) "
                              f"deg")


def assembly_margin(link1: ArrayLike, link2: ArrayLike, link3: ArrayLike, link4: ArrayLike,
                    stroke_min: ArrayLike, stroke_max: ArrayLike) -> Array:
    """How far the stroke range stays from the strokes where a triangle is flat [m].

    ``min(L1 + L4 - s_max, L2 + L3 - s_max, s_min - |L1 - L4|, s_min - |L2 - L3|)``,
    elementwise; > 0 exactly when :class:`LinkageGeometry` accepts the lengths.
    """
    l1, l2, l3, l4, low, high = (np.asarray(v, dtype=float) for v in
                                 (link1, link2, link3, link4, stroke_min, stroke_max))
    return np.asarray(np.minimum.reduce([l1 + l4 - high, l2 + l3 - high,
                                         low - np.abs(l1 - l4), low - np.abs(l2 - l3)]))


def dyad_transmission_angle(geometry: LinkageGeometry, stroke: ArrayLike) -> Array:
    """The acute angle between links 2 and 3 at B [rad], (..., n).

    In triangle O-B-P (sides L2 = OB, L3 = BP and the stroke s = OP) the interior angle at B
    is ``arccos((L2^2 + L3^2 - s^2) / (2 L2 L3))``; returned is the acute one, in
    ``[0, pi/2]``. It is zero where the triangle is flat (``s = L2 + L3`` or ``|L2 - L3|``),
    where link 3 locks against link 2.
    """
    s = np.asarray(stroke, dtype=float)
    l2, l3 = geometry.link2_length, geometry.link3_length
    angle = np.arccos(np.clip((l2 * l2 + l3 * l3 - s * s) / (2.0 * l2 * l3), -1.0, 1.0))
    return np.asarray(np.minimum(angle, np.pi - angle))


def _moving_joints(geometry: LinkageGeometry, strokes: Array) -> Array:
    """B and P in M as complex numbers, (2, k)."""
    angles = closed_form_angles(geometry, strokes)
    return np.stack([-geometry.link2_length * np.exp(1j * angles["theta2"]),
                     strokes * np.exp(1j * angles["theta_ac"])])


def envelope(geometry: LinkageGeometry, stations: int = ENVELOPE_STATIONS
             ) -> tuple[float, float]:
    """Width and build height of the box holding the joints over the whole stroke [m].

    The joints O, A, B, P in the mechanism frame M (x backward, y down with the shank
    vertical) over the stroke range: width ``max x - min x``; height from
    ``min(min y, -mechanism_offset)`` (the shank segment's distal end, or the highest joint
    above it) to ``max y``. Each extreme of B and P is found on ``stations`` strokes, then
    refined on ``stations`` strokes between the neighbours of the best station.
    """
    strokes = np.linspace(geometry.stroke_min, geometry.stroke_max, stations)
    moving = _moving_joints(geometry, strokes)
    fixed = np.array([0j, geometry.link1_length * np.exp(1j * geometry.theta1)])
    extremes = []
    for part, sign in (("real", 1.0), ("real", -1.0), ("imag", 1.0), ("imag", -1.0)):
        best = -np.inf
        for joint in range(2):
            values = sign * getattr(moving[joint], part)
            i = int(np.argmax(values))
            fine = np.linspace(strokes[max(i - 1, 0)], strokes[min(i + 1, stations - 1)],
                               stations)
            refined = sign * getattr(_moving_joints(geometry, fine)[joint], part)
            best = max(best, float(values[i]), float(refined.max()))
        best = max(best, float(np.max(sign * getattr(fixed, part))))
        extremes.append(sign * best)
    max_x, min_x, max_y, min_y = extremes
    top = min(min_y, -geometry.mechanism_offset)
    return max_x - min_x, max_y - top


def _upper(name: str, value: Array, limit: float, unit: str) -> TaskConstraint:
    return TaskConstraint(name, value, limit, value / limit - 1.0, unit)


def build_constraints(lengths: ArrayLike, strokes: ArrayLike,
                      geometries: Sequence[LinkageGeometry | None],
                      cycle_strokes: Sequence[Array | None], limits: BuildLimits,
                      min_transmission_angle: float) -> dict[str, TaskConstraint]:
    """The buildability constraints of m candidates (see the module docstring).

    Parameters
    ----------
    lengths : array_like
        (m, 4): L1..L4 [m] of every candidate, also of those that do not assemble.
    strokes : array_like
        (m, 2): stroke_min, stroke_max [m].
    geometries : sequence
        The candidates' geometries, ``None`` for one that does not assemble (its other
        constraints are then reported as violated by 1, and its value as NaN).
    cycle_strokes : sequence
        Each candidate's strokes over the cycle (n,) [m] (``None`` with ``None``).
    limits : BuildLimits
    min_transmission_angle : float
        The task's minimum transmission angle [rad], held for the dyad at B too.

    Returns
    -------
    dict
        name -> :class:`~ankleopt.task.TaskConstraint` of shape (m,).
    """
    lengths = np.atleast_2d(np.asarray(lengths, dtype=float))
    strokes = np.atleast_2d(np.asarray(strokes, dtype=float))
    m = lengths.shape[0]
    margin = assembly_margin(*lengths.T, *strokes.T)
    out = {"assembly": minimum_constraint("assembly", margin[:, None],
                                          limits.min_assembly_margin, "m"),
           "link_length": minimum_constraint("link_length", lengths,
                                             limits.min_link_length, "m")}
    travel = strokes[:, 1] - strokes[:, 0]
    need = travel + limits.actuator_body_length
    out["actuator_length"] = TaskConstraint("actuator_length", strokes[:, 0], need,
                                            need / strokes[:, 0] - 1.0, "m")
    width, height, dyad = (np.full(m, np.nan) for _ in range(3))
    shortfall = np.full(m, np.nan)
    low, high = limits.ankle_range
    for i, (geometry, stroke) in enumerate(zip(geometries, cycle_strokes, strict=True)):
        if geometry is None or stroke is None:
            continue
        width[i], height[i] = envelope(geometry)
        dyad[i] = float(np.min(dyad_transmission_angle(geometry, stroke)))
        reach_low, reach_high = ankle_angle_range(geometry)
        shortfall[i] = max(reach_low - low, high - reach_high)
    out["dyad_transmission_angle"] = TaskConstraint(
        "dyad_transmission_angle", dyad, min_transmission_angle,
        1.0 - dyad / min_transmission_angle, "rad")
    out["envelope_width"] = _upper("envelope_width", width, limits.envelope_width, "m")
    out["envelope_height"] = _upper("envelope_height", height, limits.envelope_height, "m")
    out["ankle_range"] = TaskConstraint("ankle_range", shortfall, 0.0,
                                        shortfall / (high - low), "rad")
    for name in ("dyad_transmission_angle", "envelope_width", "envelope_height", "ankle_range"):
        c = out[name]
        out[name] = TaskConstraint(name, c.value, c.limit,
                                   np.where(np.isnan(c.violation), 1.0, c.violation), c.unit)
    return out


__all__ = [
    "DEFAULT_ACTUATOR_BODY_LENGTH", "DEFAULT_ENVELOPE_HEIGHT", "DEFAULT_ENVELOPE_WIDTH",
    "DEFAULT_MIN_ASSEMBLY_MARGIN", "DEFAULT_MIN_LINK_LENGTH", "ENVELOPE_STATIONS",
    "TABLE1_ANKLE_RANGE", "BuildLimits", "assembly_margin", "build_constraints",
    "dyad_transmission_angle", "envelope",
]
