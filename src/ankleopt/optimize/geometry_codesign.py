"""Co-design with the linkage itself varying: ``ankleopt optimize --vary geometry,...``.

:class:`GeometryCoDesignProblem` is :class:`~ankleopt.optimize.codesign.CoDesignProblem`
with the geometry variables (:mod:`ankleopt.optimize.geometry_space`) appended to the design
vector. Every candidate is exact, on its own geometry:

* its trajectory built on its own stroke range (the same stroke profile parameters);
* its no-spring actuator force from the batched full chain over geometries
  (:func:`ankleopt.optimize.geometry_chain.geometry_forces`: kinematics and the 21 equations
  compiled, with its own inertia and ankle reference point);
* its spring's share from a :class:`~ankleopt.springs.SpringBasis` rebuilt on its geometry;
* its drive from the one drive law, as the other co-designs;
* the task constraints on its geometry, as :func:`ankleopt.task.task_constraints` computes
  them for a simulation (the ankle band against the data clipped to the candidate's own reach,
  which must cover the task's ankle range, :attr:`ankleopt.buildability.BuildLimits.ankle_range`;
  the net ankle work; the transmission angle; the distance from the singular strokes) and the
  buildability constraints (:func:`ankleopt.buildability.build_constraints`).

A candidate whose links cannot close over its stroke range has no kinematics: its objectives
are the base design's and every constraint other than ``assembly`` counts as violated by 1,
so the penalty rejects it.

:func:`evaluate_geometry_chunk` is the unit of work for a parallel map: a chunk of candidates
on the problem's cycle, a pure function of its arguments.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from ankleopt.buildability import build_constraints
from ankleopt.drive import Motor
from ankleopt.errors import AnkleoptError
from ankleopt.gait import GaitCycle
from ankleopt.geometry import LinkageGeometry
from ankleopt.optimize.codesign import CoDesignProblem, CoDesignSettings
from ankleopt.optimize.geometry_chain import geometry_forces
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.problem import Evaluation
from ankleopt.simulation import Design, SimulationResult
from ankleopt.springs import SpringBasis, parse_pair
from ankleopt.task import (
    TaskConstraint,
    ankle_target,
    task_constraints,
)

Array = NDArray[np.float64]

#: The constraints a geometry candidate adds to the co-design's, in their order.
GEOMETRY_CONSTRAINTS = ("assembly", "link_length", "actuator_length", "dyad_transmission_angle",
                        "envelope_width", "envelope_height", "ankle_range",
                        "spring_attachment")
_TASK = ("ankle_band", "ankle_work", "transmission_angle", "singularity_distance")


class GeometryCoDesignProblem(CoDesignProblem):
    """Geometry, spring, trajectory and drive for one motor (see the module docstring).

    Parameters
    ----------
    design, settings, motor, gait
        As :class:`~ankleopt.optimize.codesign.CoDesignProblem`; ``settings.vary`` holds
        ``"geometry"`` and ``settings.geometry`` says which variables and limits.
    """

    varies_geometry = True

    def __init__(self, design: Design, settings: CoDesignSettings, *,
                 motor: Motor | None = None, gait: GaitCycle | None = None) -> None:
        super().__init__(design, settings, motor=motor, gait=gait)
        if "trajectory" not in settings.vary:
            self._task_setup()
        self.geometry_settings = settings.geometry
        table = self.geometry_settings.table(self.design.geometry)
        self.names += [f"geometry_{name}" for name, _, _ in table]
        self.bounds += [limits for _, _, limits in table]
        self._fixed = None
        self._invalid: dict[str, float] | None = None
        build = self.geometry_settings.build
        self.design_limits.update(
            assembly=build.min_assembly_margin, link_length=build.min_link_length,
            actuator_length=build.actuator_body_length,
            dyad_transmission_angle=self._task_limits.min_transmission_angle,
            envelope_width=build.envelope_width, envelope_height=build.envelope_height,
            ankle_range=0.0, spring_attachment=0.0)

    # -- the vector <-> the design ------------------------------------------------------------
    def geometry_for(self, x: Array) -> LinkageGeometry:
        """The geometry of one vector (d,) (raises GeometryError if it does not assemble)."""
        return self.geometry_settings.geometry(self.design.geometry,
                                               [float(v) for v in self._part(x, "geometry_")])

    def design_for(self, x: Array) -> Design:
        x = np.asarray(x, dtype=float)
        return replace(super().design_for(x), geometry=self.geometry_for(x))

    def reference_vector(self) -> Array:
        known = {f"geometry_{name}": value for name, value, _ in
                 self.geometry_settings.table(self.design.geometry)}
        base = super().reference_vector()
        return np.array([known.get(name, base[i]) for i, name in enumerate(self.names)])

    # -- evaluation ---------------------------------------------------------------------------
    def _candidates(self, x: Array) -> tuple[list[LinkageGeometry | None], Array, Array]:
        """Each row's geometry (``None`` if it does not assemble or its trajectory cannot be
        built), its link lengths (m, 4) and stroke range (m, 2) [m]."""
        base = self.design.geometry
        values = [self.geometry_settings.values(base, list(self._part(row, "geometry_")))
                  for row in x]
        lengths = np.array([[v[f"link{k}_length"] for k in range(1, 5)] for v in values])
        strokes = np.array([[v["stroke_min"], v["stroke_max"]] for v in values])
        geometries: list[LinkageGeometry | None] = []
        for v in values:
            try:
                geometries.append(replace(base, **v))
            except AnkleoptError:
                geometries.append(None)
        return geometries, lengths, strokes

    def _attachment(self, x: Array, geometries: list[LinkageGeometry | None]) -> Array:
        """How far the spring's attachment points lie past the end of their links, over the
        link's length (<= 0: on the link)."""
        out = np.full(x.shape[0], -1.0)
        if "spring" not in self.settings.vary:
            return out
        links = parse_pair(self.slot.pair)
        names = self.names
        for i, (row, geometry) in enumerate(zip(x, geometries, strict=True)):
            if geometry is None:
                out[i] = 1.0
                continue
            worst = -1.0
            for end, link in zip(("a", "b"), links, strict=True):
                column = names.index(f"spring1_{self.slot.pair}_{end}_x")
                length = geometry.link_length(int(link[-1]))
                worst = max(worst, (row[column] - length) / length)
            out[i] = worst
        return out

    def _task_of(self, geometry: LinkageGeometry, stroke: Array, force: Array,
                 velocity: Array, share: Array) -> dict[str, TaskConstraint]:
        target, _, _ = ankle_target(self.gait.ankle_angle, geometry)  # within its own reach
        return self._task_constraints(geometry, stroke, target, force, velocity, share)

    def evaluate(self, x: Array) -> Evaluation:
        """Objectives and constraints of designs ``x`` (m, d) (or one (d,))."""
        x = self._design_vectors(x)
        m = x.shape[0]
        geometries, lengths, strokes = self._candidates(x)
        profiles = {}
        for i, geometry in enumerate(geometries):
            if geometry is None:
                continue
            try:
                profiles[i] = self.stroke_for(x[i]).build(self.gait, geometry)
            except AnkleoptError:
                geometries[i] = None
        valid = np.array(sorted(profiles), dtype=int)
        constraints: dict[str, Array] = {}
        details: dict[str, Array] = {}
        raw: dict[str, Array] = {name: np.full(m, np.nan) for name in OBJECTIVES}
        cycle_strokes: list[Array | None] = [None] * m
        if valid.size:
            chosen = [geometries[i] for i in valid]
            assert all(g is not None for g in chosen)
            chain = geometry_forces(self.design, self.gait,
                                    [g for g in chosen if g is not None],
                                    [profiles[i] for i in valid])
            force = chain.force.copy()
            stats = {"spring_force": np.zeros(valid.size),
                     "spring_deflection": np.zeros(valid.size),
                     "spring_length": np.full(valid.size, np.inf)}
            if "spring" in self.settings.vary:
                bases = [SpringBasis.build(g, self.slot.pair, s)
                         for g, s in zip(chosen, chain.stroke, strict=True) if g is not None]
                values = np.stack([b.values for b in bases], axis=1)
                slopes = np.stack([b.derivatives for b in bases], axis=1)
                share, stats = self._spring_share(x[valid], values, slopes)
                force += share
            else:
                share = np.zeros_like(force)
            part_raw, part_constraints, part_details = self._drive_and_limits(
                x[valid], force, chain.stroke_velocity, chain.stroke_acceleration, stats)
            tasks: dict[str, list[TaskConstraint]] = {name: [] for name in _TASK}
            for k, g in enumerate(chosen):
                assert g is not None
                cycle_strokes[int(valid[k])] = chain.stroke[k]
                for name, c in self._task_of(g, chain.stroke[k], force[k],
                                             chain.stroke_velocity[k], share[k]).items():
                    tasks[name].append(c)
            for name, items in tasks.items():
                part_constraints[name] = np.array([float(c.violation) for c in items])
                part_details[name] = np.array([float(c.value) for c in items])
            for target, part in ((raw, part_raw), (constraints, part_constraints),
                                 (details, part_details)):
                for name, values_ in part.items():
                    target.setdefault(name, np.full(m, np.nan))[valid] = values_
        invalid = np.setdiff1d(np.arange(m), valid)
        if invalid.size:
            reference = self._invalid_objectives()
            for name in OBJECTIVES:
                raw[name][invalid] = reference[name]
            for name in constraints:
                constraints[name][invalid] = 1.0
        build = build_constraints(lengths, strokes, geometries, cycle_strokes,
                                  self.geometry_settings.build,
                                  self._task_limits.min_transmission_angle)
        for name, c in build.items():
            constraints[name] = np.asarray(c.violation, dtype=float)
            details[name] = np.asarray(c.value, dtype=float)
        constraints["spring_attachment"] = self._attachment(x, geometries)
        details["spring_attachment"] = constraints["spring_attachment"]
        objectives = {name: raw[name] for name in OBJECTIVES}
        return Evaluation(objectives=objectives,
                          per_cycle={name: raw[name][:, None] for name in OBJECTIVES},
                          constraints=constraints, details=details)

    def _invalid_objectives(self) -> dict[str, float]:
        """The base design's objectives: what a candidate that does not assemble scores."""
        if self._invalid is None:
            evaluation = self.evaluate(self.reference_vector())
            self._invalid = {name: float(v[0]) for name, v in evaluation.objectives.items()}
        return self._invalid


def evaluate_geometry_chunk(problem: GeometryCoDesignProblem, x: Array) -> Evaluation:
    """Evaluate a chunk of candidates ``x`` (m, d) on ``problem``'s cycle: the unit of work of
    a parallel map over candidates (a pure function of its arguments; the problem is not
    changed except for its cached base-design objectives)."""
    return problem.evaluate(x)


def geometry_violations(result: SimulationResult, problem: GeometryCoDesignProblem
                        ) -> tuple[str, ...]:
    """The limits a full simulation of a geometry candidate exceeds: every motor rating, the
    spring limits, the task constraints (:func:`ankleopt.task.task_constraints`) and every
    buildability constraint, on the full grid."""
    from ankleopt.optimize.codesign_runner import full_violations

    out = [v for v in full_violations(result, problem) if not v.startswith("task: ")]
    geometry = result.design.geometry
    k = result.motion.kinematics
    task = problem.settings.task
    for c in task_constraints(result, task).values():
        if float(c.violation) > 0:
            out.append(f"task: {c.name} {float(c.value):.4g} {c.unit} against its limit "
                       f"{float(c.limit):.4g} {c.unit}")
    g = geometry
    build = build_constraints([[g.link1_length, g.link2_length, g.link3_length,
                                g.link4_length]], [[g.stroke_min, g.stroke_max]], [g],
                              [k.stroke], problem.geometry_settings.build,
                              task.min_transmission_angle)
    for c in build.values():
        if float(c.violation[0]) > 0:
            out.append(f"build: {c.name} {float(c.value[0]):.4g} {c.unit} against its limit "
                       f"{float(np.asarray(c.limit).ravel()[0]):.4g} {c.unit}")
    return tuple(out)


__all__ = ["GEOMETRY_CONSTRAINTS", "GeometryCoDesignProblem", "evaluate_geometry_chunk",
           "geometry_violations"]
