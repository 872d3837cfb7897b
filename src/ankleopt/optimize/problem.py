"""Continuous spring design against motor objectives: single-objective, Pareto, robust.

Design variables, per spring slot (a link pair): stiffness [N/m], free length [m] and both
attachment points (x, y in each link's own frame) [m], each within bounds the user can set; a
nonlinear slot adds the exponent [-] (its reference deflection is fixed by the slot), a clutched
slot has no free length (its clutch sets the rest length) and adds the window's engage and
release cycle fractions [-] (:attr:`SpringSlot.variables`).
Objectives (all minimised): ``energy`` (electrical energy per stride [J]), ``peak_power``
(peak electrical power [W]), ``peak_force`` (peak |actuator force| [N]), ``rms_current``
(RMS motor current [A]). Constraints: spring force and deflection limits, a minimum spring
length, the motor's peak current and voltage limits (and, opt-in, its continuous RMS current
limit); an infeasible design is reported with the limit it violates.

Everything is built on the exact fast path of a massless spring: for every gait cycle the
no-spring actuator force ``F0`` comes from one full simulation, and a design's force is
``F0 + sum_s F_s dl_s/d(stroke)`` (:mod:`ankleopt.springs`), evaluated for thousands of designs
× samples at once, then the drive model (:func:`ankleopt.drive.drive_summary`). Single
objectives use scipy's differential evolution (vectorised); several objectives a Pareto front
from pymoo's NSGA-II. Both are seeded, checkpoint every generation and resume exactly.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ankleopt.drive import SUMS, DriveSummary, drive_summary, sample_terms
from ankleopt.errors import OptimizationError
from ankleopt.geometry import LinkageGeometry
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.simulation import Design, simulate
from ankleopt.springs import (
    DEFAULT_REFERENCE_DEFLECTION,
    MAX_EXPONENT,
    MAX_REFERENCE_DEFLECTION,
    MIN_EXPONENT,
    Spring,
    SpringBasis,
    SpringMode,
    parse_pair,
    spring_mass_estimate,
    stored_energy,
)

Array = NDArray[np.float64]

CONSTRAINTS = ("spring_force", "spring_deflection", "spring_length", "motor_current",
               "motor_voltage", "motor_rms_current")
#: The variables of a slot of a linear mode, in their order in the design vector.
VARIABLES = ("stiffness", "free_length", "a_x", "a_y", "b_x", "b_y")
#: A nonlinear slot's: the linear ones and the exponent ``p``.
NONLINEAR_VARIABLES = (*VARIABLES, "exponent")
#: A clutched slot's: no free length (the clutch sets the rest length), the window instead.
CLUTCHED_VARIABLES = ("stiffness", "a_x", "a_y", "b_x", "b_y", "engage", "release")
#: Every parameter of a slot, in the order of the compiled kernel's layout, and the value of
#: those a slot's kind has no variable for (a clutched slot's free length is not used).
PARAMETERS = ("stiffness", "free_length", "a_x", "a_y", "b_x", "b_y", "exponent", "engage",
              "release")
FIXED_VALUES = {"free_length": 0.0, "exponent": 1.0, "engage": 0.0, "release": 1.0}


@dataclass(frozen=True, kw_only=True)
class AttachmentRegion:
    """A rectangle in a link's own frame where an attachment point may lie [m]."""

    x: tuple[float, float]
    y: tuple[float, float]

    @classmethod
    def on_link(cls, geometry: LinkageGeometry, link: str,
                half_width: float = 0.008) -> AttachmentRegion:
        """Default: along the physical link (x from 0 to its length), +-8 mm across it."""
        length = geometry.link_length(int(link[-1]))
        return cls(x=(0.0, length), y=(-half_width, half_width))


@dataclass(frozen=True, kw_only=True)
class SpringSlot:
    """One spring to design, between a fixed link pair, and the bounds of its variables.

    The slot's mode decides its variables (:attr:`variables`): :data:`VARIABLES` for the linear
    modes, :data:`NONLINEAR_VARIABLES` (``exponent`` within ``exponent_bounds``; the reference
    deflection fixed at ``reference_deflection`` [m], since with ``k`` free it only scales
    ``k``) and :data:`CLUTCHED_VARIABLES` (``engage`` and ``release`` within their bounds,
    cycle fractions; a window may wrap around the end of the cycle).
    """

    pair: str
    mode: SpringMode = SpringMode.LINEAR
    stiffness_bounds: tuple[float, float] = (0.0, 2.0e5)
    free_length_bounds: tuple[float, float] = (0.005, 0.15)
    region_a: AttachmentRegion | None = None
    region_b: AttachmentRegion | None = None
    # the kinds' own settings; left out of the repr (and so of a linear problem's fingerprint)
    exponent_bounds: tuple[float, float] = field(default=(MIN_EXPONENT, MAX_EXPONENT),
                                                 repr=False)
    reference_deflection: float = field(default=DEFAULT_REFERENCE_DEFLECTION, repr=False)
    engage_bounds: tuple[float, float] = field(default=(0.0, 1.0), repr=False)
    release_bounds: tuple[float, float] = field(default=(0.0, 1.0), repr=False)

    def __post_init__(self) -> None:
        parse_pair(self.pair)
        for name in ("stiffness_bounds", "free_length_bounds"):
            low, high = getattr(self, name)
            if not (math.isfinite(low) and math.isfinite(high) and 0.0 <= low < high):
                raise OptimizationError(f"{name} = {(low, high)} must satisfy 0 <= low < high")
        for name, least, most in (("exponent_bounds", MIN_EXPONENT, MAX_EXPONENT),
                                  ("engage_bounds", 0.0, 1.0), ("release_bounds", 0.0, 1.0)):
            low, high = getattr(self, name)
            if not least <= low < high <= most:
                raise OptimizationError(f"{name} = {(low, high)} must satisfy {least:g} <= low "
                                        f"< high <= {most:g}")
        if not (math.isfinite(self.reference_deflection)
                and 0.0 < self.reference_deflection <= MAX_REFERENCE_DEFLECTION):
            raise OptimizationError(f"reference_deflection = {self.reference_deflection!r} m "
                                    f"must be within (0, {MAX_REFERENCE_DEFLECTION:g}]")
        object.__setattr__(self, "mode", SpringMode(self.mode))

    @classmethod
    def along_links(cls, geometry: LinkageGeometry, pair: str, half_width: float = 0.008,
                    **fields: Any) -> SpringSlot:
        """A slot whose attachment points may lie anywhere along both links, ``half_width``
        [m] across them (:meth:`AttachmentRegion.on_link`); ``fields`` as the constructor's."""
        a, b = parse_pair(pair)
        return cls(pair=pair, region_a=AttachmentRegion.on_link(geometry, a, half_width),
                   region_b=AttachmentRegion.on_link(geometry, b, half_width), **fields)

    @property
    def variables(self) -> tuple[str, ...]:
        """The slot's variables, in their order in the design vector."""
        if self.mode.is_clutched:
            return CLUTCHED_VARIABLES
        if self.mode.is_nonlinear:
            return NONLINEAR_VARIABLES
        return VARIABLES

    def kind_settings(self) -> dict[str, Any]:
        """The settings of the slot's kind (the fingerprint's, beside the repr)."""
        if self.mode.is_clutched:
            return {"engage_bounds": self.engage_bounds, "release_bounds": self.release_bounds}
        if self.mode.is_nonlinear:
            return {"exponent_bounds": self.exponent_bounds,
                    "reference_deflection": self.reference_deflection}
        return {}

    def bounds(self, geometry: LinkageGeometry) -> list[tuple[float, float]]:
        a_link, b_link = parse_pair(self.pair)
        ra = self.region_a or AttachmentRegion.on_link(geometry, a_link)
        rb = self.region_b or AttachmentRegion.on_link(geometry, b_link)
        every = {"stiffness": self.stiffness_bounds, "free_length": self.free_length_bounds,
                 "a_x": ra.x, "a_y": ra.y, "b_x": rb.x, "b_y": rb.y,
                 "exponent": self.exponent_bounds, "engage": self.engage_bounds,
                 "release": self.release_bounds}
        return [every[name] for name in self.variables]

    def spring(self, values: Sequence[float] | Array) -> Spring:
        """The spring of this slot's variable values (in :attr:`variables` order)."""
        v = dict(zip(self.variables, (float(value) for value in values), strict=True))
        kind: dict[str, float] = {}
        if self.mode.is_nonlinear:
            kind = {"exponent": v["exponent"],
                    "reference_deflection": float(self.reference_deflection)}
        elif self.mode.is_clutched:
            kind = {"engage": v["engage"], "release": v["release"]}
        return Spring(pair=self.pair, stiffness=v["stiffness"],
                      free_length=v.get("free_length"), attachment_a=(v["a_x"], v["a_y"]),
                      attachment_b=(v["b_x"], v["b_y"]), mode=self.mode, **kind)

    def values(self, spring: Spring, geometry: LinkageGeometry) -> list[float]:
        """The variable values of a spring (inverse of :meth:`spring`); a spring of another
        kind gives the neutral values of the parameters it lacks (exponent 1, window 0-1)."""
        if (spring.mode.is_nonlinear and self.mode.is_nonlinear
                and spring.resolved_reference_deflection != self.reference_deflection):
            raise OptimizationError(
                f"spring {spring.label}: its reference deflection "
                f"{spring.resolved_reference_deflection:g} m is not the slot's "
                f"{self.reference_deflection:g} m")
        a, b = spring.attachments(geometry)
        engage, release = spring.window
        every = {"stiffness": spring.stiffness, "a_x": a[0], "a_y": a[1], "b_x": b[0],
                 "b_y": b[1], "exponent": spring.resolved_exponent, "engage": engage,
                 "release": release}
        if "free_length" in self.variables:
            every["free_length"] = spring.resolved_free_length(geometry)
        return [every[name] for name in self.variables]


@dataclass(frozen=True, kw_only=True)
class Limits:
    """Design limits; every one is a constraint (``None`` switches one off).

    Defaults are assumptions for a small die-spring/extension spring and the drive's motor.
    """

    max_spring_force: float | None = 3000.0  # [N]
    max_spring_deflection: float | None = 0.03  # [m]
    min_spring_length: float | None = 0.010  # [m]
    motor_current: bool = True  # peak |i| <= the motor's current_limit
    motor_voltage: bool = True  # peak |V| <= the motor's voltage_limit
    motor_continuous_current: bool = False  # RMS current <= continuous_current_limit (opt-in)


@dataclass(frozen=True)
class CycleData:
    """What the fast path needs from one gait cycle (a full no-spring simulation)."""

    label: str
    baseline_force: Array
    stroke: Array
    velocity: Array
    acceleration: Array
    period: float
    bases: tuple[SpringBasis, ...]
    length_at_stroke_min: tuple[SpringBasis, ...]
    fractions: Array


def objective_values(summary: DriveSummary, peak_force: Array, spring_peak_energy: Array,
                     motor_mass: float) -> dict[str, Array]:
    """Every objective of :data:`~ankleopt.optimize.objectives.OBJECTIVES` for m designs: the
    one place they are formed, for every problem.

    Parameters
    ----------
    summary : DriveSummary
        The designs' drive over the stride (the drive objectives are its attributes).
    peak_force : ndarray
        (m,) the largest |actuator force| [N].
    spring_peak_energy : ndarray
        (m,) the springs' peak stored energies, summed over the springs [J] (zero: no spring).
    motor_mass : float
        [kg].

    Returns
    -------
    dict
        name -> (m,); the drive's mass is the motor's plus
        :func:`ankleopt.springs.spring_mass_estimate` of the springs' peak stored energy (the
        estimate is linear in it, so the sum over springs is the springs' total).
    """
    values = {name: np.asarray(getattr(summary, o.drive_attribute), dtype=float)
              for name, o in OBJECTIVES.items() if o.drive_attribute is not None}
    values["peak_force"] = np.asarray(peak_force, dtype=float)
    values["drive_mass"] = motor_mass + spring_mass_estimate(spring_peak_energy)
    return {name: values[name] for name in OBJECTIVES}


@dataclass(frozen=True)
class Evaluation:
    """Objectives and constraints for m designs.

    Attributes
    ----------
    objectives
        name -> (m,) aggregated over cycles (mean or worst).
    per_cycle
        name -> (m, c) for each cycle.
    constraints
        name -> (m,) normalised, <= 0 feasible (e.g. ``peak force / limit - 1``).
    details
        name -> (m,) the raw quantities behind the constraints (worst over cycles).
    """

    objectives: dict[str, Array]
    per_cycle: dict[str, Array]
    constraints: dict[str, Array]
    details: dict[str, Array]

    @property
    def feasible(self) -> NDArray[np.bool_]:
        return np.all(np.stack(list(self.constraints.values())) <= 0.0, axis=0)

    def violations(self, index: int, design_limits: dict[str, float]) -> list[str]:
        """Plain-English violated limits of design ``index``."""
        out = []
        names = {"spring_force": ("peak |spring force|", "N", "max_spring_force"),
                 "spring_deflection": ("largest |deflection|", "m", "max_spring_deflection"),
                 "spring_length": ("shortest spring length", "m", "min_spring_length"),
                 "motor_current": ("peak motor current", "A", "current_limit"),
                 "motor_voltage": ("peak motor voltage", "V", "voltage_limit"),
                 "motor_rms_current": ("RMS motor current", "A", "continuous_current_limit"),
                 "motor_speed": ("peak motor speed", "rad/s", "speed_limit"),
                 "winding_temperature": ("steady-state winding temperature", "C",
                                         "max_winding_temperature"),
                 "ankle_band": ("largest ankle deviation from the target", "rad", "ankle_band"),
                 "ankle_work": ("net ankle work", "J", "ankle_work"),
                 "transmission_angle": ("smallest transmission angle", "rad",
                                        "transmission_angle"),
                 "singularity_distance": ("closest stroke to the singular end", "m",
                                          "singularity_distance")}
        for key, value in self.constraints.items():
            if value[index] > 0:
                label, unit, limit_name = names.get(key, (key.replace("_", " "), "", key))
                op = "<" if key in ("spring_length", "ankle_work", "transmission_angle",
                                    "singularity_distance") else ">"
                out.append(f"{label} {self.details[key][index]:.4g} {unit} {op} "
                           f"{limit_name} {design_limits[limit_name]:.4g} {unit}")
        return out


class SpringProblem:
    """The design problem: variables, bounds, fast evaluation, and the design for a vector.

    Parameters
    ----------
    design
        The base design (its springs are ignored); load mode, gait, stroke and drive are used.
    slots
        The springs to design (one or two).
    cycles
        Gait cycles to evaluate over (robust mode); default the design's own cycle.
    aggregate
        ``"mean"`` or ``"worst"`` over the cycles.
    limits
        The constraints.
    threads
        Worker threads of the numpy engine (numpy releases the GIL). The compiled engine
        uses numba's own threads (``NUMBA_NUM_THREADS``).
    chunk_designs
        Designs evaluated together by the numpy engine (memory: ~12 arrays of chunk x samples
        doubles); the compiled engine needs no per-sample temporaries.
    engine
        ``"compiled"`` (default): the fused numba kernel of :mod:`ankleopt.optimize.kernel`;
        ``"numpy"``: the vectorised numpy path, the reference the tests compare against.
    """

    def __init__(self, design: Design, slots: Sequence[SpringSlot], *,
                 cycles: Sequence[Any] | None = None, aggregate: Literal["mean", "worst"] = "mean",
                 limits: Limits = Limits(), threads: int | None = None,
                 chunk_designs: int = 32,
                 engine: Literal["compiled", "numpy"] = "compiled") -> None:
        if not slots:
            raise OptimizationError("give at least one spring slot (a link pair) to design")
        if engine not in ("compiled", "numpy"):
            raise OptimizationError(f"engine must be 'compiled' or 'numpy', got {engine!r}")
        self.engine = engine
        if aggregate not in ("mean", "worst"):
            raise OptimizationError(f"aggregate must be 'mean' or 'worst', got {aggregate!r}")
        self.design = replace(design, springs=())
        self.slots = tuple(slots)
        self.aggregate = aggregate
        self.limits = limits
        self.threads = threads or min(2, os.cpu_count() or 1)
        self.chunk_designs = int(chunk_designs)
        gaits = list(cycles) if cycles else [self.design.gait.load()]
        self.cycles = tuple(self._cycle(g, i) for i, g in enumerate(gaits))
        self.bounds = [b for slot in self.slots for b in slot.bounds(self.design.geometry)]
        sizes = [len(slot.variables) for slot in self.slots]
        #: Where each slot's variables start in the design vector.
        self.offsets = tuple(int(o) for o in np.cumsum([0, *sizes[:-1]]))
        #: Each slot's variable -> its column in the design vector.
        self.columns = tuple({name: offset + k for k, name in enumerate(slot.variables)}
                             for slot, offset in zip(self.slots, self.offsets, strict=True))
        motor = self.design.drive.motor
        self.design_limits = {"max_spring_force": limits.max_spring_force or math.inf,
                              "max_spring_deflection": limits.max_spring_deflection or math.inf,
                              "min_spring_length": limits.min_spring_length or 0.0,
                              "current_limit": motor.current_limit,
                              "voltage_limit": motor.voltage_limit,
                              "continuous_current_limit": motor.continuous_current_limit}

    def _cycle(self, gait: Any, index: int) -> CycleData:
        base = simulate(self.design, gait)
        stroke = base.motion.kinematics.stroke
        geometry = self.design.geometry
        bases = tuple(SpringBasis.build(geometry, s.pair, stroke) for s in self.slots)
        at_min = tuple(SpringBasis.build(geometry, s.pair, [geometry.stroke_min])
                       for s in self.slots)
        return CycleData(label=f"cycle {index}: {getattr(gait, 'source', '')}",
                         baseline_force=base.actuator_force, stroke=stroke,
                         velocity=base.stroke_velocity,
                         acceleration=base.stroke.stroke_acceleration, period=gait.period,
                         bases=bases, length_at_stroke_min=at_min,
                         fractions=np.ascontiguousarray(base.gait.gait_cycle, dtype=float))

    # -- variables <-> design --------------------------------------------------------------
    @property
    def dimension(self) -> int:
        return len(self.bounds)

    def variable_names(self) -> list[str]:
        return [f"spring{i + 1}_{s.pair}_{v}" for i, s in enumerate(self.slots)
                for v in s.variables]

    def springs_for(self, x: Array) -> tuple[Spring, ...]:
        """The springs a variable vector (d,) stands for."""
        x = np.asarray(x, dtype=float)
        return tuple(slot.spring(x[offset:offset + len(slot.variables)])
                     for slot, offset in zip(self.slots, self.offsets, strict=True))

    def vector_for(self, springs: Sequence[Spring]) -> Array:
        """The variable vector of springs (inverse of :meth:`springs_for`)."""
        if len(springs) != len(self.slots):
            raise OptimizationError(f"{len(springs)} springs for {len(self.slots)} slots")
        values = []
        for spring, slot in zip(springs, self.slots, strict=True):
            if spring.label != parse_pair(slot.pair)[0][-1] + "-" + parse_pair(slot.pair)[1][-1]:
                raise OptimizationError(f"spring {spring.label} does not fit slot {slot.pair}")
            values += slot.values(spring, self.design.geometry)
        return np.array(values)

    def reference_vector(self) -> Array:
        """The vector of the reference design the penalty is scaled by: no spring (k = 0)."""
        return self.vector_for([Spring(pair=s.pair, stiffness=0.0) for s in self.slots])

    def design_for(self, x: Array) -> Design:
        """The full design (base design + springs) for a variable vector."""
        return self.design.with_springs(*self.springs_for(x))

    def fingerprint(self) -> str:
        """A hash of everything that defines the problem (checkpoints must match it)."""
        from ankleopt.design_file import design_to_dict

        text = json.dumps({"design": design_to_dict(self.design),
                           "slots": [repr(s) + (json.dumps(s.kind_settings())
                                                if s.kind_settings() else "")
                                     for s in self.slots],
                           "aggregate": self.aggregate, "limits": repr(self.limits),
                           "cycles": [c.label for c in self.cycles]}, sort_keys=True,
                          default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    # -- evaluation -------------------------------------------------------------------------
    def actuator_force(self, x: Array, cycle: int = 0, *, out: Array | None = None,
                       stats: dict[str, Array] | None = None) -> Array:
        """The fast path: actuator force (m, n) [N] of designs ``x`` (m, d) on one cycle.

        ``F = F0 + sum_s F_s dl_s/d(stroke)``, the shares from
        :meth:`ankleopt.springs.SpringBasis.state`. With ``stats``, also records per design
        the largest |spring force| [N], the largest |deflection| [m], the shortest spring
        length [m] and the springs' peak stored energies, summed over the springs [J].
        """
        c = self.cycles[cycle]
        m, n = x.shape[0], c.stroke.size
        force = out if out is not None else np.empty((m, n))
        force[...] = c.baseline_force
        worst_force, worst_deflection = np.zeros(m), np.zeros(m)
        shortest, energy = np.full(m, np.inf), np.zeros(m)
        for i, slot in enumerate(self.slots):
            columns = self.columns[i]

            def value(name: str, columns: dict[str, int] = columns) -> Array | float:
                if name in columns:
                    return x[:, columns[name]:columns[name] + 1]
                return FIXED_VALUES[name]

            a, b = columns["a_x"], columns["b_x"]
            weights = SpringBasis.weights(x[:, a:a + 2], x[:, b:b + 2])
            state = c.bases[i].state(weights, value("stiffness"), value("free_length"),
                                     slot.mode, exponent=value("exponent"),
                                     reference_deflection=slot.reference_deflection,
                                     engage=value("engage"), release=value("release"),
                                     cycle=c.fractions)
            force += state.share
            if stats is not None:
                energy += stored_energy(state.stretch, state.force, slot.mode.code,
                                        np.asarray(value("exponent"), dtype=float)).max(axis=1)
                shortest = np.minimum(shortest, state.length.min(axis=1))
                worst_deflection = np.maximum(worst_deflection,
                                              np.abs(state.stretch).max(axis=1))
                worst_force = np.maximum(worst_force, np.abs(state.force).max(axis=1))
        if stats is not None:
            stats.update(spring_force=worst_force, spring_deflection=worst_deflection,
                         spring_length=shortest, spring_energy=energy)
        return force

    def _record(self, out: dict[str, Array], j: int, summary: DriveSummary,
                peak_force: Array, spring_energy: Array) -> None:
        """The objectives (:func:`objective_values`) and the motor's constraints of cycle
        ``j`` into ``out``."""
        for name, value in objective_values(summary, peak_force, spring_energy,
                                            self.design.drive.motor.mass).items():
            out[name][:, j] = value
        out["motor_current"][:, j] = summary.peak_current
        out["motor_voltage"][:, j] = summary.peak_voltage

    def _outputs(self, m: int) -> dict[str, Array]:
        return {name: np.empty((m, len(self.cycles))) for name in
                (*OBJECTIVES, "spring_force", "spring_deflection", "spring_length",
                 "motor_current", "motor_voltage")}

    def _evaluate_chunk(self, x: Array) -> dict[str, Array]:
        out = self._outputs(x.shape[0])
        for j, cycle in enumerate(self.cycles):
            stats: dict[str, Array] = {}
            force = self.actuator_force(x, j, stats=stats)
            self._record(out, j, drive_summary(self.design.drive, force, cycle.velocity,
                                               cycle.acceleration, period=cycle.period),
                         np.maximum(force.max(axis=1), -force.min(axis=1)),
                         stats["spring_energy"])
            for key in ("spring_force", "spring_deflection", "spring_length"):
                out[key][:, j] = stats[key]
        return out

    def _evaluate_compiled(self, x: Array) -> dict[str, Array]:
        """The same reductions as :meth:`_evaluate_chunk`, by the fused numba kernel."""
        from ankleopt.optimize.kernel import COLUMNS, evaluate_designs

        drive = self.design.drive
        modes = np.array([slot.mode.code for slot in self.slots], dtype=np.int64)
        layout = np.array([[columns.get(name, -1) for name in PARAMETERS]
                           for columns in self.columns], dtype=np.int64)
        fixed = np.array([FIXED_VALUES.get(name, 0.0) for name in PARAMETERS])
        references = np.array([float(slot.reference_deflection) for slot in self.slots])
        out = self._outputs(x.shape[0])
        drive_columns = len(SUMS)
        for j, cycle in enumerate(self.cycles):
            values = np.ascontiguousarray(np.stack([b.values.T for b in cycle.bases], axis=1))
            derivatives = np.ascontiguousarray(np.stack([b.derivatives.T for b in cycle.bases],
                                                        axis=1))
            inertia_torque, back_emf = sample_terms(drive, cycle.velocity, cycle.acceleration)
            raw = evaluate_designs(np.ascontiguousarray(x, dtype=float), values, derivatives,
                                   modes, cycle.baseline_force, cycle.velocity,
                                   np.broadcast_to(inertia_torque, cycle.velocity.shape).copy(),
                                   back_emf, drive.law_constants, layout, fixed, references,
                                   cycle.fractions)
            extremes = {name: raw[:, drive_columns + offset]
                        for offset, name in enumerate(COLUMNS[drive_columns:])}
            self._record(out, j, DriveSummary.from_sums(drive, raw[:, :drive_columns],
                                                        cycle.stroke.size, cycle.period),
                         extremes["max_abs_force"], extremes["peak_stored_energy"])
            for column, key in (("max_abs_spring_force", "spring_force"),
                                ("max_abs_deflection", "spring_deflection"),
                                ("min_length", "spring_length")):
                out[key][:, j] = extremes[column]
        return out

    def evaluate(self, x: Array) -> Evaluation:
        """Objectives and constraints of designs ``x`` (m, d) (or one design (d,))."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        if x.shape[1] != self.dimension:
            raise OptimizationError(f"design vectors must have {self.dimension} entries "
                                    f"({', '.join(self.variable_names())}), got {x.shape[1]}")
        if not np.all(np.isfinite(x)):
            raise OptimizationError("design vectors must be finite")
        if self.engine == "compiled":
            parts = [self._evaluate_compiled(x)]
        else:
            chunks = [x[i:i + self.chunk_designs]
                      for i in range(0, x.shape[0], self.chunk_designs)]
            if self.threads > 1 and len(chunks) > 1:
                with ThreadPoolExecutor(self.threads) as pool:
                    parts = list(pool.map(self._evaluate_chunk, chunks))
            else:
                parts = [self._evaluate_chunk(chunk) for chunk in chunks]
        raw = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
        reduce = np.mean if self.aggregate == "mean" else np.max
        objectives = {name: reduce(raw[name], axis=1) for name in OBJECTIVES}
        lim = self.design_limits
        details = {"spring_force": raw["spring_force"].max(axis=1),
                   "spring_deflection": raw["spring_deflection"].max(axis=1),
                   "spring_length": raw["spring_length"].min(axis=1),
                   "motor_current": raw["motor_current"].max(axis=1),
                   "motor_voltage": raw["motor_voltage"].max(axis=1),
                   "motor_rms_current": raw["rms_current"].max(axis=1)}
        constraints = {}
        if self.limits.max_spring_force is not None:
            constraints["spring_force"] = details["spring_force"] / lim["max_spring_force"] - 1
        if self.limits.max_spring_deflection is not None:
            constraints["spring_deflection"] = (details["spring_deflection"]
                                                / lim["max_spring_deflection"] - 1)
        if self.limits.min_spring_length is not None:
            constraints["spring_length"] = 1 - details["spring_length"] / lim["min_spring_length"]
        if self.limits.motor_current:
            constraints["motor_current"] = details["motor_current"] / lim["current_limit"] - 1
        if self.limits.motor_voltage:
            constraints["motor_voltage"] = details["motor_voltage"] / lim["voltage_limit"] - 1
        if self.limits.motor_continuous_current:
            constraints["motor_rms_current"] = (details["motor_rms_current"]
                                                / lim["continuous_current_limit"] - 1)
        return Evaluation(objectives=objectives,
                          per_cycle={name: raw[name] for name in OBJECTIVES},
                          constraints=constraints, details=details)


def default_cycles(design: Design, robust: str | None) -> list[Any] | None:
    """Gait cycles for robust mode: ``"both-sides"`` (the right and left cycles of the
    trial), ``"cadence"`` (the cycle at 0.9x, 1x and 1.1x its period), or ``None``."""
    if robust is None:
        return None
    gait = design.gait.load()
    if robust == "both-sides":
        other = replace(design.gait, side="left" if design.gait.side == "right" else "right")
        return [gait, other.load()]
    if robust == "cadence":
        return [gait.scaled(period=gait.period * f) for f in (0.9, 1.0, 1.1)]
    raise OptimizationError(f"robust mode {robust!r} is not one of 'both-sides', 'cadence'")


__all__ = [
    "CLUTCHED_VARIABLES",
    "CONSTRAINTS",
    "NONLINEAR_VARIABLES",
    "PARAMETERS",
    "VARIABLES",
    "AttachmentRegion",
    "CycleData",
    "Evaluation",
    "Limits",
    "SpringProblem",
    "SpringSlot",
    "default_cycles",
    "objective_values",
]
