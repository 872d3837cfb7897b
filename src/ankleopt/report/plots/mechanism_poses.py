"""The points of a mechanism drawing over samples, in the drawing frame (origin O).

:func:`mechanism_poses` places everything :mod:`ankleopt.report.plots.mechanism` draws — the
pins, the screw, the shank, the foot outline, the springs' ends, the ankle reference point and
the ground force — for every sample of a simulation (or the strokes of a design, a geometry or
a kinematics solution), in SI, vectorised over the samples. The frames are those of
:mod:`ankleopt.report.plots.mechanism`. It computes no physics: the points come from the
kinematics, the springs' attachments from :meth:`~ankleopt.springs.Spring.attachments`, the
loads from the simulation result.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from ankleopt.errors import DesignError
from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics import KinematicsResult, solve_kinematics
from ankleopt.simulation import Design, LoadMode, SimulationResult
from ankleopt.springs.laws import parse_pair

Array = NDArray[np.float64]
DrawingFrame = Literal["shank", "world"]
#: What :func:`plot_mechanism` draws: a simulation, a design or a geometry (at a stroke), or
#: a kinematics solution (at one of its strokes).
Drawable = SimulationResult | Design | LinkageGeometry | KinematicsResult

#: The foot outline drawn on link 3, in the sole's frame at B (x forward along the sole, which
#: is link 3 turned by -theta3_foot, y up) [m]: heel, toe. Schematic (an assumption for the
#: picture only): the model's foot is an inertia, not a shape.
FOOT_OUTLINE = ((-0.045, -0.05), (0.135, -0.05))
#: Length of the screw housing drawn from O along the screw [m] (a picture's assumption).
HOUSING_LENGTH = 0.045
#: Shank drawn above its distal end [m].
SHANK_DRAWN = 0.04
#: Default arrow scale of the ground reaction force [N per mm of arrow].
FORCE_SCALE_N_PER_MM = 10.0

_MM = 1e3


@dataclass(frozen=True)
class DrawnSpring:
    """One spring of a drawing: its pair label, both ends over the samples (n, 2) each [m] in
    the drawing frame, and its force (n,) [N, + tension] when simulated."""

    label: str
    end_a: Array
    end_b: Array
    force: Array | None


@dataclass(frozen=True)
class MechanismPoses:
    """Every point of the drawing over samples, SI, in the drawing frame (origin O).

    Attributes
    ----------
    geometry, frame
        The linkage and the drawing frame (``"shank"`` or ``"world"``).
    stroke, ankle_angle
        (n,) [m], [rad].
    points
        ``O, A, B, P`` and ``shank_end`` (the shank's distal end), ``shank_top``, ``housing``
        (the housing's end along the screw), each (n, 2) [m].
    foot
        The foot outline B, heel, toe, P, (n, 4, 2) [m].
    springs
        :class:`DrawnSpring` per spring of the design.
    gait_cycle, stance
        (n,) cycle fractions and stance flags of a simulation, else ``None``.
    reference_point
        The ankle reference point on link 3 (n, 2) [m] (a design's or the default midpoint).
    ground_force, ground_couple
        The ground reaction force the simulation applied, drawing-frame components (n, 2) [N],
        and its couple (n,) [N m, counter-clockwise]: zero in swing, ``None`` outside stance mode.
    actuator_force
        (n,) [N] of a simulation, else ``None``.
    """

    geometry: LinkageGeometry
    frame: str
    stroke: Array
    ankle_angle: Array
    points: dict[str, Array]
    foot: Array
    springs: tuple[DrawnSpring, ...]
    gait_cycle: Array | None
    stance: NDArray[np.bool_] | None
    reference_point: Array
    ground_force: Array | None
    ground_couple: Array | None
    actuator_force: Array | None

    @property
    def samples(self) -> int:
        """Number of samples n."""
        return int(self.stroke.size)

    def index(self, sample: int | float | None) -> int:
        """The sample index of ``sample``: an index, a gait fraction in [0, 1] (nearest sample
        on the periodic grid) or ``None`` (the largest |actuator force| of a simulation, else
        sample 0).

        Raises
        ------
        DesignError
            For an index outside ``[0, n)``, a fraction outside [0, 1], or a fraction without
            a gait cycle.
        """
        n = self.samples
        if sample is None:
            if self.actuator_force is None:
                return 0
            return int(np.argmax(np.abs(self.actuator_force)))
        if isinstance(sample, bool):
            raise DesignError(f"sample must be an index or a gait fraction, got {sample!r}")
        if isinstance(sample, int | np.integer):
            if not 0 <= int(sample) < n:
                raise DesignError(f"sample index {sample} is outside [0, {n - 1}]")
            return int(sample)
        fraction = float(sample)
        if not (math.isfinite(fraction) and 0.0 <= fraction <= 1.0):
            raise DesignError(f"sample gait fraction {sample!r} is outside [0, 1]")
        if self.gait_cycle is None:
            raise DesignError(f"sample gait fraction {sample!r} needs a simulation result "
                              f"(this drawing has no gait cycle); give an index")
        distance = np.abs(self.gait_cycle - fraction)
        return int(np.argmin(np.minimum(distance, 1.0 - distance)))

    def bounds(self, force_scale: float) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` over every sample and drawn point, the force arrow's
        tail included [m]."""
        clouds = [p for p in self.points.values()] + [self.foot.reshape(-1, 2)]
        clouds += [s.end_a for s in self.springs] + [s.end_b for s in self.springs]
        if self.ground_force is not None:
            clouds.append(self.reference_point - self.ground_force / (force_scale * _MM))
        cloud = np.concatenate(clouds, axis=0)
        low, high = cloud.min(axis=0), cloud.max(axis=0)
        return float(low[0]), float(high[0]), float(low[1]), float(high[1])


def _frame_rotation(frame: str, shank_angle: Array | None, n: int) -> Array:
    """The angle [rad] that turns mechanism-frame M vectors into the drawing frame."""
    if frame == "world" and shank_angle is not None:
        return np.asarray(shank_angle, dtype=float) + np.pi
    return np.full(n, np.pi)


def _rotate(vectors: Array, angle: Array) -> Array:
    """Rotate (n, ..., 2) vectors by (n,) angles [rad]."""
    extra = (1,) * (vectors.ndim - 2)
    c = np.cos(angle).reshape(-1, *extra)
    s = np.sin(angle).reshape(-1, *extra)
    x, y = vectors[..., 0], vectors[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def _link_frames(k: KinematicsResult) -> dict[str, tuple[Array, Array]]:
    """Origin (n, 2) [m] and angle (n,) [rad] in M of the frame of each link
    (``docs/conventions.md``, Bodies and their frames)."""
    g = k.geometry
    n = k.stroke.size
    return {"link1": (k.joint_o, np.full(n, g.theta1)),
            "link2": (k.joint_o, k.theta2 + np.pi),
            "link4": (k.joint_a, k.theta4),
            "link3": (k.joint_b, k.theta3)}


def _local_to_m(frame: tuple[Array, Array], local: Array) -> Array:
    """Body-fixed points (..., 2) of a frame (origin, angle) to M, (n, ..., 2) [m]."""
    origin, angle = frame
    n = angle.size
    local = np.broadcast_to(np.asarray(local, dtype=float), (n, *np.shape(local)))
    extra = (1,) * (local.ndim - 2)
    return origin.reshape(n, *extra, 2) + _rotate(local, angle)


def mechanism_poses(drawable: Drawable, *, frame: DrawingFrame = "shank",
                    stroke: float | Sequence[float] | Array | None = None) -> MechanismPoses:
    """Every point of the drawing of a simulation, design, geometry or kinematics solution.

    Parameters
    ----------
    drawable
        A :class:`~ankleopt.simulation.SimulationResult` (its samples over the gait cycle), a
        :class:`~ankleopt.simulation.Design` or :class:`~ankleopt.LinkageGeometry` (at
        ``stroke``), or a :class:`~ankleopt.kinematics.KinematicsResult` (its strokes).
    frame
        ``"shank"`` or ``"world"`` (module docstring).
    stroke
        For a design or a geometry: the stroke(s) to draw [m]; default the middle of its
        range. Not accepted with a simulation or a kinematics solution.

    Raises
    ------
    DesignError
        For an unknown frame, a stroke given with a simulation or kinematics, a stroke outside
        the range (:class:`~ankleopt.errors.StrokeRangeError`), or an object of another type.
    """
    if frame not in ("shank", "world"):
        raise DesignError(f"frame must be 'shank' or 'world', got {frame!r}")
    result = drawable if isinstance(drawable, SimulationResult) else None
    design: Design | None = None
    if isinstance(drawable, SimulationResult | KinematicsResult):
        if stroke is not None:
            raise DesignError("stroke is only for a design or a geometry; a simulation or a "
                              "kinematics solution is drawn at its own strokes")
        k = drawable.motion.kinematics if isinstance(drawable, SimulationResult) else drawable
        design = drawable.design if isinstance(drawable, SimulationResult) else None
    elif isinstance(drawable, Design | LinkageGeometry):
        design = drawable if isinstance(drawable, Design) else None
        geometry = drawable.geometry if isinstance(drawable, Design) else drawable
        strokes = (0.5 * (geometry.stroke_min + geometry.stroke_max) if stroke is None
                   else stroke)
        k = solve_kinematics(geometry, strokes)
    else:
        raise DesignError(f"cannot draw a {type(drawable).__name__}: give a SimulationResult, "
                          f"a Design, a LinkageGeometry or a KinematicsResult")
    g = k.geometry
    n = k.stroke.size
    shank_angle = result.motion["shank"].angle if result is not None else None
    turn = _frame_rotation(frame, shank_angle, n)

    def draw(points_m: Array) -> Array:
        return _rotate(points_m, turn)

    frames = _link_frames(k)
    # the shank's axis in M points down (-y when the shank is vertical): O -> shank end is +y
    up_m = np.array([0.0, -1.0])
    u = k.joint_p / k.stroke[:, None]
    points = {"O": draw(k.joint_o), "A": draw(k.joint_a), "B": draw(k.joint_b),
              "P": draw(k.joint_p),
              "shank_end": draw(np.broadcast_to(up_m * g.mechanism_offset, (n, 2))),
              "shank_top": draw(np.broadcast_to(up_m * (g.mechanism_offset + SHANK_DRAWN),
                                                (n, 2))),
              "housing": draw(u * min(HOUSING_LENGTH, 0.6 * g.stroke_min))}
    sole = (k.joint_b, k.theta3 - g.theta3_foot)
    foot_m = np.concatenate([k.joint_b[:, None, :], _local_to_m(sole, np.array(FOOT_OUTLINE)),
                             k.joint_p[:, None, :]], axis=1)
    springs = []
    simulated = result.springs if result is not None else ()
    for i, spring in enumerate(design.springs if design is not None else ()):
        pair = parse_pair(spring.label)
        a, b = spring.attachments(g)
        springs.append(DrawnSpring(
            label=spring.label,
            end_a=draw(_local_to_m(frames[pair[0]], np.array(a))),
            end_b=draw(_local_to_m(frames[pair[1]], np.array(b))),
            force=simulated[i].force if simulated else None))
    reference = (design.reference_point() if design is not None
                 else (g.link3_length / 2.0, 0.0))
    ground_force = couple = gait_cycle = stance = actuator = None
    if result is not None:
        gait_cycle, stance = result.gait.gait_cycle, result.gait.stance
        actuator = result.actuator_force
        if result.design.load_mode is LoadMode.STANCE:
            on = result.gait.stance.astype(float)
            force_world = result.gait.ground_reaction_force * on[:, None]
            # world -> drawing: the shank frame turns world vectors by -phi_S
            ground_force = (force_world if frame == "world"
                            else _rotate(force_world, -np.asarray(shank_angle)))
            couple = -result.gait.ankle_moment * on
    return MechanismPoses(
        geometry=g, frame=frame, stroke=k.stroke, ankle_angle=k.ankle_angle, points=points,
        foot=draw(foot_m), springs=tuple(springs), gait_cycle=gait_cycle, stance=stance,
        reference_point=draw(_local_to_m(frames["link3"], np.array(reference))),
        ground_force=ground_force, ground_couple=couple, actuator_force=actuator)


def key_instants(result: SimulationResult) -> dict[str, int]:
    """Sample indices of heel strike (0), mid-stance (half of stance), the peak |ankle moment|
    of the data and toe-off (the first swing sample)."""
    g = result.gait
    cycle = g.gait_cycle

    def nearest(fraction: float) -> int:
        distance = np.abs(cycle - fraction)
        return int(np.argmin(np.minimum(distance, 1.0 - distance)))

    return {"heel strike": 0, "mid-stance": nearest(0.5 * g.toe_off_fraction),
            "peak ankle moment": int(np.argmax(np.abs(g.ankle_moment))),
            "toe-off": nearest(g.toe_off_fraction)}


__all__ = [
    "FOOT_OUTLINE",
    "HOUSING_LENGTH",
    "SHANK_DRAWN",
    "Drawable",
    "DrawingFrame",
    "DrawnSpring",
    "MechanismPoses",
    "key_instants",
    "mechanism_poses",
]
