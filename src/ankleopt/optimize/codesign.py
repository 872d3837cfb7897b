"""Co-design: the spring, the stroke trajectory and the transmission chosen together, per motor.

Variables, in this order, for the parts named in ``vary``:

``trajectory``
    the stroke profile's parameters (:func:`ankleopt.stroke.trajectory_variables`: for the seed
    profile its margins from both stroke ends [m], heel-strike level and timings), under the
    task constraints of :mod:`ankleopt.task` (the ankle within a band of the target motion, the
    net ankle work, the transmission angle and the distance from the singular end);
``drive``
    the screw lead [m] (continuous, or snapped to a list of standard leads; the efficiencies in
    both power directions follow the lead angle, :meth:`~ankleopt.drive.BallScrew.with_lead`),
    or one row of a table of real screws (``screws``: the variable ``drive_screw``, rounded to
    a row of the table sorted by lead; that row's own efficiencies and inertia), and the
    reduction ratio [-] (the reflected inertia follows it,
    :attr:`~ankleopt.drive.Drive.reflected_inertia`);
``spring``
    one spring's stiffness, free length and attachment points, as :class:`SpringSlot`.

Every candidate is exact: its no-spring actuator force comes from the batched full chain
(:func:`ankleopt.optimize.chain.baseline_forces`, only when the trajectory varies; otherwise
once), its spring's share from :class:`~ankleopt.springs.SpringBasis` on its own stroke, and
its motor from the one drive law (:func:`ankleopt.drive.drive_summary`) with its own lead and
ratio. The search runs on a coarser grid of the cycle (``samples``); the chosen design is then
simulated in full, and those are the numbers reported.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from ankleopt.drive import BallScrew, Drive, Motor, drive_summary
from ankleopt.drive.thermal import winding_temperature_bound
from ankleopt.errors import DesignError, OptimizationError
from ankleopt.gait import GaitCycle
from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics import ankle_angle_from_stroke
from ankleopt.optimize.chain import Baselines, baseline_forces
from ankleopt.optimize.geometry_space import GeometrySettings
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.problem import Evaluation, Limits, SpringSlot, objective_values
from ankleopt.simulation import Design, StrokeSpec
from ankleopt.springs import (
    SQUARED_LENGTH_FLOOR,
    Spring,
    SpringBasis,
    spring_state,
    stored_energy,
)
from ankleopt.stroke import Trajectories, parametric_strokes, spec_with, trajectory_variables
from ankleopt.task import (
    TaskConstraint,
    TaskLimits,
    ankle_band_constraint,
    ankle_target,
    ankle_work_constraint,
    data_ankle_work,
    delivered_ankle_work,
    minimum_constraint,
    singularity_distance,
    transmission_angle,
)

Array = NDArray[np.float64]

#: The parts of a design the co-design can vary (``geometry``:
#: :class:`ankleopt.optimize.geometry_codesign.GeometryCoDesignProblem`).
PARTS = ("spring", "trajectory", "drive", "geometry")
#: Mode codes below this are the linear law's (linear, compression-only, tension-only).
LINEAR_FAMILY_CODES = 4
#: The trajectory parameters varied by default (seed profile).
DEFAULT_TRAJECTORY = ("long_margin", "short_margin", "heel_strike_level", "peak_delay_fraction",
                      "minimum_delay_fraction")


@dataclass(frozen=True, kw_only=True)
class CoDesignSettings:
    """What to vary and within which bounds (SI).

    Parameters
    ----------
    vary : tuple of str
        Any of :data:`PARTS`; without ``"spring"`` the design has no spring (the fair baseline
        for what a spring buys).
    slot : SpringSlot
        The spring's pair, kind and bounds.
    trajectory : tuple of str, optional
        The trajectory parameters to vary (default: the seed profile's margins, heel-strike
        level and the timings of its peak and minimum; :data:`DEFAULT_TRAJECTORY`), with the
        default bounds of :data:`ankleopt.stroke.TRAJECTORY_PARAMETERS` or ``trajectory_bounds``.
    trajectory_bounds : dict, optional
        name -> (low, high) [SI], replacing default bounds.
    task : TaskLimits
        The task constraints' bounds, applied when the trajectory varies (assumptions:
        :class:`ankleopt.task.TaskLimits`).
    lead_bounds : tuple of float
        Screw lead [m] (default 1-10 mm, small ground ball screws).
    leads : tuple of float, optional
        Standard leads [m] to snap to (e.g. 1, 2, 2.5, 3, 4, 5, 6, 8, 10 mm), each within
        ``lead_bounds`` (the lead variable's range, snapped to the nearest); ``None`` for a
        continuous lead.
    ratio_bounds : tuple of float
        Reduction ratio (default 1-5, one belt stage), ``1 <= low < high``.
    screws : tuple of BallScrew, optional
        Real screws to choose one of (e.g. :func:`ankleopt.drive.screws.load_screws`), each
        named (names unique); the chosen row's efficiencies and inertia are used as they are.
        With it, ``lead_bounds`` and ``leads`` are not used (``leads`` must then be ``None``).
    limits : Limits
        Spring and motor limits. ``motor_continuous_current`` (default on) constrains the
        continuous rating thermally: the steady-state winding temperature within the motor's
        maximum (:mod:`ankleopt.drive.thermal`). Peak current (the amplifier's), bus voltage
        and motor speed are constrained too.
    samples : int, optional
        Samples of the search grid when the trajectory varies (default 250: every candidate
        then needs its own full-chain solve); otherwise the cycle's own grid. The chosen design
        is always simulated on the full grid, and those are the numbers reported.
    search_margin : float
        On a coarse grid the motor's limits and the task constraints are tightened by this
        fraction in the search (default 0.02; the net ankle work by this fraction of
        ``max(|required work|, 1 J)``), so that the design found also meets them on the full
        grid; the full simulation decides and reports.
    trajectory_profile : {"track", "seed"} or None
        The stroke profile whose parameters vary when the trajectory does (default
        ``"track"``: the data's ankle angle, offset and reshaped by three harmonics of the
        stride, followed as far as the stroke allows); ``None`` keeps the design's own. The
        seed's profile (one opening and closing of the screw) cannot keep the bundled trial's
        ankle within the default 5 deg band in any of our searches (README, "Co-design").
    geometry : GeometrySettings
        With ``"geometry"`` in ``vary``: the geometry variables, their bounds and the build
        limits (:mod:`ankleopt.optimize.geometry_space`).
    """

    vary: tuple[str, ...] = PARTS
    slot: SpringSlot = field(default_factory=lambda: SpringSlot(pair="3-4"))
    trajectory: tuple[str, ...] | None = None
    trajectory_bounds: dict[str, tuple[float, float]] | None = None
    task: TaskLimits = field(default_factory=TaskLimits)
    lead_bounds: tuple[float, float] = (0.001, 0.010)
    leads: tuple[float, ...] | None = None
    ratio_bounds: tuple[float, float] = (1.0, 5.0)
    screws: tuple[BallScrew, ...] | None = None
    limits: Limits = field(default_factory=lambda: Limits(motor_continuous_current=True))
    samples: int | None = None
    search_margin: float = 0.02
    trajectory_profile: Literal["track", "seed"] | None = "track"
    geometry: GeometrySettings = field(default_factory=GeometrySettings)

    def __post_init__(self) -> None:
        vary = tuple(dict.fromkeys(self.vary))
        unknown = [v for v in vary if v not in PARTS]
        if unknown or not vary:
            raise OptimizationError(f"--vary {','.join(self.vary)!r}: give one or more of "
                                    f"{', '.join(PARTS)}")
        object.__setattr__(self, "vary", vary)
        for name in ("lead_bounds", "ratio_bounds"):
            low, high = getattr(self, name)
            if not (math.isfinite(low) and math.isfinite(high) and 0.0 <= low < high):
                raise OptimizationError(f"{name} = {(low, high)} must satisfy 0 <= low < high")
        if self.leads is not None and (not self.leads or min(self.leads) <= 0.0):
            raise OptimizationError(f"leads = {self.leads} must be positive lengths [m]")
        if self.ratio_bounds[0] < 1.0:
            raise OptimizationError(f"ratio_bounds = {self.ratio_bounds}: a reduction ratio is "
                                    f">= 1 (motor turns per screw turn)")
        if self.leads is not None:
            low, high = self.lead_bounds
            outside = [lead for lead in self.leads if not low <= lead <= high]
            if outside:
                raise OptimizationError(f"leads {outside} [m] are outside lead_bounds = "
                                        f"{self.lead_bounds} [m]: the search could not reach "
                                        f"them")
        if self.screws is not None:
            self._check_screws()
        if self.samples is not None and self.samples < 32:
            raise OptimizationError(f"samples = {self.samples} must be >= 32")
        if not 0.0 <= self.search_margin < 0.5:
            raise OptimizationError(f"search_margin = {self.search_margin} must be in [0, 0.5)")
        if self.trajectory_profile not in (None, "track", "seed"):
            raise OptimizationError(f"trajectory profile {self.trajectory_profile!r} is not one "
                                    f"of 'track', 'seed' (or None: the design's own)")

    def _check_screws(self) -> None:
        screws = self.screws
        assert screws is not None
        if self.leads is not None:
            raise OptimizationError("leads and screws are two ways to give the screw: give one")
        if not isinstance(screws, tuple) or not screws:
            raise OptimizationError(f"screws = {screws!r} must be a non-empty tuple of "
                                    f"BallScrew")
        names: set[str] = set()
        for i, screw in enumerate(screws):
            if not isinstance(screw, BallScrew) or screw.name is None:
                raise OptimizationError(f"screws[{i}] = {screw!r} must be a BallScrew with a "
                                        f"name")
            if screw.name in names:
                raise OptimizationError(f"screws[{i}].name = {screw.name!r} repeats (names "
                                        f"must be unique)")
            names.add(screw.name)

    @property
    def search_samples(self) -> int | None:
        """The search grid's samples (``None``: the cycle's own)."""
        if self.samples is not None:
            return self.samples
        return 250 if "trajectory" in self.vary or "geometry" in self.vary else None


class CoDesignProblem:
    """Spring, trajectory and drive for one motor, as a problem for the searches.

    Parameters
    ----------
    design : Design
        The base design: geometry, gait, load mode, inertia and the motor's electrical
        model (``drive.motor`` unless ``motor`` is given). Its springs are replaced.
    settings : CoDesignSettings
    motor : Motor, optional
        The motor of this run (a catalogue row).
    gait : GaitCycle, optional
        The cycle (default the design's own), put on the search grid.
    """

    #: Whether this class varies the geometry (its subclass in ``geometry_codesign`` does).
    varies_geometry = False

    def __init__(self, design: Design, settings: CoDesignSettings, *,
                 motor: Motor | None = None, gait: GaitCycle | None = None) -> None:
        if "geometry" in settings.vary and not self.varies_geometry:
            raise OptimizationError("--vary geometry needs GeometryCoDesignProblem "
                                    "(ankleopt.optimize.geometry_codesign)")
        drive = design.drive if motor is None else replace(design.drive, motor=motor)
        stroke = design.stroke
        if "trajectory" in settings.vary and settings.trajectory_profile not in (
                None, stroke.profile):
            stroke = replace(stroke, profile=settings.trajectory_profile)
        self.design = replace(design, springs=(), drive=drive, stroke=stroke)
        self.settings = settings
        full = gait if gait is not None else self.design.gait.load()
        samples = settings.search_samples
        self.coarse = samples is not None and samples < full.samples
        self.gait = full.resampled(samples) if samples is not None and self.coarse else full
        self.slot = settings.slot
        names: list[str] = []
        bounds: list[tuple[float, float]] = []
        self.trajectory: list[str] = []
        if "trajectory" in settings.vary:
            chosen = settings.trajectory or (DEFAULT_TRAJECTORY if stroke.profile == "seed"
                                             else None)
            table = trajectory_variables(self.design.stroke, chosen, settings.trajectory_bounds)
            self.trajectory = [name for name, _, _, _ in table]
            names += [f"trajectory_{name}" for name in self.trajectory]
            bounds += [limits for _, _, limits, _ in table]
        #: The screw table sorted by lead (stable), so that the index ``drive_screw`` runs
        #: over leads in order; ``None``: the lead varies (:meth:`_lead`).
        self.screws = (None if settings.screws is None else
                       tuple(sorted(settings.screws, key=lambda screw: screw.lead)))
        if "drive" in settings.vary and self.screws is not None:
            names += ["drive_screw", "drive_ratio"]
            bounds += [(-0.5, len(self.screws) - 0.5), settings.ratio_bounds]
        elif "drive" in settings.vary:
            names += ["drive_lead", "drive_ratio"]
            bounds += [settings.lead_bounds, settings.ratio_bounds]
            finest = min(settings.leads) if settings.leads else settings.lead_bounds[0]
            try:  # the finest lead the search can reach must back-drive this screw
                self.design.drive.screw.with_lead(finest)
            except DesignError as error:
                raise OptimizationError(f"the finest lead {finest * 1e3:g} mm of the search "
                                        f"(lead_bounds = {settings.lead_bounds} m): "
                                        f"{error}") from None
        if "spring" in settings.vary:
            names += [f"spring1_{self.slot.pair}_{v}" for v in self.slot.variables]
            bounds += self.slot.bounds(self.design.geometry)
        self.names, self.bounds = names, bounds
        motor_now = self.design.drive.motor
        limits = settings.limits
        tighten = 1.0 - settings.search_margin if self.coarse else 1.0
        drive_now = self.design.drive
        ambient = drive_now.ambient_temperature
        self.design_limits = {
            "max_spring_force": limits.max_spring_force or math.inf,
            "max_spring_deflection": limits.max_spring_deflection or math.inf,
            "min_spring_length": limits.min_spring_length or 0.0,
            "current_limit": tighten * drive_now.peak_current_limit,
            "voltage_limit": tighten * motor_now.voltage_limit,
            "speed_limit": tighten * motor_now.speed_limit,
            "max_winding_temperature": ambient + tighten * (
                motor_now.max_winding_temperature - ambient),
            "continuous_current_limit": motor_now.continuous_current_limit}
        if "trajectory" in settings.vary:
            self._task_setup()
        self._fixed = None if "trajectory" in settings.vary else baseline_forces(
            self.design, self.gait, [self.design.stroke.build(self.gait, self.design.geometry)])

    # -- the vector <-> the design ------------------------------------------------------------
    @property
    def dimension(self) -> int:
        return len(self.bounds)

    def variable_names(self) -> list[str]:
        return list(self.names)

    def _part(self, x: Array, prefix: str) -> Array:
        return np.array([x[..., i] for i, n in enumerate(self.names) if n.startswith(prefix)])

    def _lead(self, lead: Array) -> Array:
        leads = self.settings.leads
        if leads is None:
            return lead
        table = np.sort(np.asarray(leads))
        return table[np.argmin(np.abs(lead[..., None] - table), axis=-1)]

    def screw_index(self, value: Array) -> NDArray[np.intp]:
        """The row of :attr:`screws` (sorted by lead) of the variable ``drive_screw``: the
        nearest index, within the table."""
        assert self.screws is not None
        return np.clip(np.rint(value), 0, len(self.screws) - 1).astype(np.intp)

    def drive_for(self, x: Array) -> Drive:
        """The drive of one vector (d,)."""
        base = self.design.drive
        if "drive" not in self.settings.vary:
            return base
        first, ratio = self._part(x, "drive_")
        screw = (base.screw.with_lead(float(self._lead(first))) if self.screws is None
                 else self.screws[int(self.screw_index(first))])
        return replace(base, screw=screw,
                       reduction=replace(base.reduction, ratio=float(ratio)))

    def stroke_for(self, x: Array) -> StrokeSpec:
        """The trajectory of one vector (d,)."""
        if "trajectory" not in self.settings.vary:
            return self.design.stroke
        return spec_with(self.design.stroke, [float(v) for v in self._part(x, "trajectory_")],
                         self.trajectory)

    def springs_for(self, x: Array) -> tuple[Spring, ...]:
        if "spring" not in self.settings.vary:
            return ()
        return (self.slot.spring(self._part(x, "spring1_")),)

    def design_for(self, x: Array) -> Design:
        """The whole design of one vector: trajectory, drive (motor included) and springs."""
        x = np.asarray(x, dtype=float)
        return replace(self.design, stroke=self.stroke_for(x), drive=self.drive_for(x),
                       springs=self.springs_for(x))

    def reference_vector(self) -> Array:
        """The base design's values (no spring), the scale of the search's penalty."""
        drive, pair = self.design.drive, self.slot.pair
        known = {**{f"trajectory_{n}": v for n, v, _, _ in
                    trajectory_variables(self.design.stroke, self.trajectory or [])},
                 "drive_lead": drive.screw.lead, "drive_ratio": drive.reduction.ratio,
                 "drive_screw": self._nearest_screw(drive.screw.lead),
                 f"spring1_{pair}_stiffness": 0.0, f"spring1_{pair}_exponent": 1.0,
                 f"spring1_{pair}_release": 1.0}
        return np.array([min(max(known.get(name, (low + high) / 2), low), high)
                         for name, (low, high) in zip(self.names, self.bounds, strict=True)])

    def _nearest_screw(self, lead: float) -> float:
        """The index of the row of :attr:`screws` with the lead nearest ``lead`` [m]."""
        if self.screws is None:
            return 0.0
        return float(np.argmin(np.abs(np.array([s.lead for s in self.screws]) - lead)))

    def without_spring(self, known: dict[str, float]) -> Array:
        """A design vector with the values ``known`` (name -> value; e.g. the optimum of the
        same search without a spring) and a spring that does nothing: zero stiffness, the
        reference vector's attachments, a free length midway between the shortest and longest
        the spring reaches on that trajectory (so that no spring limit is met by a spring
        that exerts no force). A search seeded with it never ends worse than ``known``."""
        x = np.array([known.get(name, value) for name, value in
                      zip(self.names, self.reference_vector(), strict=True)])
        name = f"spring1_{self.slot.pair}_free_length"
        if "spring" not in self.settings.vary or name not in self.names:
            return x
        trajectory = (self._fixed or baseline_forces(self.design, self.gait,
                                                     self._profiles(x[None])))
        spring = self.slot.spring(self._part(x, "spring1_"))
        a, b = spring.attachments(self.design.geometry)
        basis = SpringBasis.build(self.design.geometry, self.slot.pair,
                                  trajectory.stroke.reshape(-1))
        weights = SpringBasis.weights(np.array([a]), np.array([b]))[0]
        length = np.sqrt(np.maximum(weights @ basis.values, SQUARED_LENGTH_FLOOR))
        low, high = self.bounds[self.names.index(name)]
        x[self.names.index(name)] = min(max(0.5 * (length.min() + length.max()), low), high)
        return x

    def fingerprint(self) -> str:
        from ankleopt.design_file import design_to_dict

        text = json.dumps({"design": design_to_dict(self.design),
                           "settings": repr(self.settings), "names": self.names},
                          sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    # -- evaluation ---------------------------------------------------------------------------
    def _spring_kinds(self, x: Array, values: Array, slopes: Array
                      ) -> tuple[Array, Array, Array, Array]:
        """Length, stretch, force and share (m, n) of springs of a clutched or nonlinear kind,
        one design at a time through :meth:`Spring.state` (the laws of the full simulation)."""
        geometry, cycle = self.design.geometry, self.gait.gait_cycle
        out = [np.empty(values.shape[1:]) for _ in range(4)]
        for i, row in enumerate(x):
            spring = self.springs_for(row)[0]
            a, b = spring.attachments(geometry)
            weights = SpringBasis.weights(np.array([a]), np.array([b]))[0]
            squared = np.maximum(weights @ values[:, i], SQUARED_LENGTH_FLOOR)
            length = np.sqrt(squared)
            slope = 0.5 * (weights @ slopes[:, i]) / length
            free = spring.free_length if spring.free_length is not None else float(length[0])
            state = spring.state(length, slope, free, cycle=cycle)
            for target, value in zip(out, (length, state.stretch, state.force, state.share),
                                     strict=True):
                target[i] = value
        return out[0], out[1], out[2], out[3]

    def _task_setup(self) -> None:
        """What the task constraints need that no candidate changes: their limits (tightened
        on a coarse grid, as the motor limits are, so that the full grid meets them), the
        target ankle motion and the data's net ankle work."""
        task, gait = self.settings.task, self.gait
        self._data_work = float(data_ankle_work(gait.ankle_moment, gait.ankle_angle_velocity,
                                                gait.period))
        if self.coarse:
            margin = self.settings.search_margin
            required = task.work_fraction * self._data_work
            required += margin * max(abs(required), 1.0)  # [J]
            task = replace(task, ankle_band=task.ankle_band * (1.0 - margin),
                           work_fraction=(required / self._data_work if self._data_work > 0.0
                                          else task.work_fraction),
                           min_transmission_angle=min(task.min_transmission_angle
                                                      * (1.0 + margin), np.pi / 2),
                           min_singularity_distance=task.min_singularity_distance
                           * (1.0 + margin))
        self._task_limits = task
        self._target, _, _ = ankle_target(gait.ankle_angle, self.design.geometry)
        self.design_limits.update(ankle_band=task.ankle_band,
                                  ankle_work=task.work_fraction * self._data_work,
                                  transmission_angle=task.min_transmission_angle,
                                  singularity_distance=task.min_singularity_distance)

    def _task(self, chain: Baselines, rows: NDArray[np.intp], force: Array,
              share: Array | None = None) -> dict[str, TaskConstraint]:
        """The task constraints of each candidate's trajectory (normalised, <= 0 met), the
        spring's share of the actuator force (if any) in the delivered work."""
        return self._task_constraints(self.design.geometry, chain.stroke[rows], self._target,
                                      force, chain.stroke_velocity[rows], share)

    def _task_constraints(self, geometry: LinkageGeometry, stroke: Array, target: Array,
                          force: Array, velocity: Array, share: Array | None = None
                          ) -> dict[str, TaskConstraint]:
        """The four task constraints of strokes (m, n) on ``geometry`` against the ankle
        ``target``, with the actuator ``force`` and, when a spring's ``share`` of it is given,
        the spring's power on the linkage, ``-share v`` (a clutched spring's loss at release
        included), in the delivered work, as the full simulation counts it; the limits are the
        search's (:meth:`_task_setup`)."""
        task, period = self._task_limits, self.gait.period
        spring_power = None if share is None else -share * velocity
        band = ankle_band_constraint(ankle_angle_from_stroke(geometry, stroke), target,
                                     task.ankle_band)
        work = ankle_work_constraint(delivered_ankle_work(force, velocity, period,
                                                          spring_power),
                                     self._data_work, task.work_fraction)
        angle = minimum_constraint("transmission_angle", transmission_angle(geometry, stroke),
                                   task.min_transmission_angle, "rad")
        distance = minimum_constraint("singularity_distance",
                                      singularity_distance(geometry, stroke),
                                      task.min_singularity_distance, "m")
        return {c.name: c for c in (band, work, angle, distance)}

    def _profiles(self, x: Array) -> Trajectories:
        """The trajectories of designs ``x`` (m, d), built in one batch."""
        return parametric_strokes(self.design.stroke, self.trajectory,
                                  x[:, [self.names.index(f"trajectory_{n}")
                                        for n in self.trajectory]],
                                  self.gait, self.design.geometry)

    def _design_vectors(self, x: Array) -> Array:
        """``x`` as (m, d) design vectors, or an error naming the entries wanted."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        if x.shape[1] != self.dimension:
            raise OptimizationError(f"design vectors must have {self.dimension} entries "
                                    f"({', '.join(self.names)}), got {x.shape[1]}")
        return x

    def evaluate(self, x: Array) -> Evaluation:
        """Objectives and constraints of designs ``x`` (m, d) (or one (d,))."""
        x = self._design_vectors(x)
        m = x.shape[0]
        chain = self._fixed or baseline_forces(self.design, self.gait, self._profiles(x))
        rows = np.arange(m) if chain.force.shape[0] == m else np.zeros(m, dtype=int)
        force = chain.force[rows].copy()
        stats = {"spring_force": np.zeros(m), "spring_deflection": np.zeros(m),
                 "spring_length": np.full(m, np.inf)}
        share = None
        if "spring" in self.settings.vary:
            unique = chain.stroke.shape[0]
            basis = SpringBasis.build(self.design.geometry, self.slot.pair,
                                      chain.stroke.reshape(-1))
            values = basis.values.reshape(8, unique, -1)[:, rows]
            slopes = basis.derivatives.reshape(8, unique, -1)[:, rows]
            share, stats = self._spring_share(x, values, slopes)
            force += share
        raw, constraints, details = self._drive_and_limits(
            x, force, chain.stroke_velocity[rows], chain.stroke_acceleration[rows], stats)
        if "trajectory" in self.settings.vary:
            for name, task in self._task(chain, rows, force, share).items():
                constraints[name] = np.asarray(task.violation, dtype=float)
                details[name] = np.asarray(task.value, dtype=float)
        objectives = {name: raw[name] for name in OBJECTIVES}
        return Evaluation(objectives=objectives,
                          per_cycle={name: raw[name][:, None] for name in OBJECTIVES},
                          constraints=constraints, details=details)

    def _spring_share(self, x: Array, values: Array, slopes: Array
                      ) -> tuple[Array, dict[str, Array]]:
        """The spring's share of the actuator force (m, n) [N] of designs ``x`` (m, d) on their
        spring bases (8, m, n), and its extremes (peak force, deflection, shortest length,
        peak stored energy)."""
        if self.slot.mode.code < LINEAR_FAMILY_CODES:  # linear laws: all designs at once
            k, l0, ax, ay, bx, by = self._part(x, "spring1_")
            weights = SpringBasis.weights(np.column_stack([ax, ay]), np.column_stack([bx, by]))
            length, _, stretch, spring_force, share = spring_state(
                np.einsum("ik,kin->in", weights, values),
                np.einsum("ik,kin->in", weights, slopes), k[:, None], l0[:, None],
                self.slot.mode.code)
        else:  # clutched and nonlinear springs: each through its own law, on its stroke
            length, stretch, spring_force, share = self._spring_kinds(x, values, slopes)
        name = f"spring1_{self.slot.pair}_exponent"  # the power law's; else linear
        exponent = x[:, self.names.index(name)][:, None] if name in self.names else 1.0
        energy = stored_energy(stretch, spring_force, self.slot.mode.code, exponent)
        return share, {"spring_force": np.max(np.abs(spring_force), axis=1),
                       "spring_deflection": np.max(np.abs(stretch), axis=1),
                       "spring_length": np.min(length, axis=1),
                       "spring_energy": np.max(energy, axis=1)}

    def _drive_and_limits(self, x: Array, force: Array, velocity: Array, acceleration: Array,
                          stats: dict[str, Array]
                          ) -> tuple[dict[str, Array], dict[str, Array], dict[str, Array]]:
        """The drive of each design (m, d) on its actuator force, stroke velocity and
        acceleration (m, n), and the spring and motor constraints: (raw objectives and motor
        quantities, constraints, details)."""
        m = x.shape[0]
        raw = {name: np.empty(m) for name in (*OBJECTIVES, "motor_current", "motor_voltage",
                                             "motor_speed", "winding_temperature")}
        motor = self.design.drive.motor
        ambient = self.design.drive.ambient_temperature
        spring_energy = stats.get("spring_energy", np.zeros(m))
        for i in range(m):  # one call of the compiled drive law per design (its own lead/ratio)
            drive = self.drive_for(x[i])
            s = drive_summary(drive, force[i], velocity[i], acceleration[i],
                              period=self.gait.period)
            for name, value in objective_values(s, np.max(np.abs(force[i])),
                                                spring_energy[i], motor.mass).items():
                raw[name][i] = float(value)
            raw["motor_current"][i] = float(s.peak_current)
            raw["motor_voltage"][i] = float(s.peak_voltage)
            raw["motor_speed"][i] = drive.motor_speed_per_velocity * float(
                np.max(np.abs(velocity[i])))
        samples = force.shape[1]
        # the continuous rating is thermal: a conservative bound on the steady-state peak
        # winding temperature from the stride's sum of i^2 (drive.thermal), exact for the
        # design kept, which the full simulation checks
        raw["winding_temperature"] = winding_temperature_bound(
            motor, raw["rms_current"] ** 2 * samples, samples, self.gait.period,
            ambient_temperature=ambient)
        limits, lim = self.settings.limits, self.design_limits
        details = {**stats, "motor_current": raw["motor_current"],
                   "motor_voltage": raw["motor_voltage"], "motor_speed": raw["motor_speed"],
                   "winding_temperature": raw["winding_temperature"],
                   "motor_rms_current": raw["rms_current"]}
        constraints: dict[str, Array] = {}
        if "spring" in self.settings.vary:
            if limits.max_spring_force is not None:
                constraints["spring_force"] = stats["spring_force"] / lim["max_spring_force"] - 1
            if limits.max_spring_deflection is not None:
                constraints["spring_deflection"] = (stats["spring_deflection"]
                                                    / lim["max_spring_deflection"] - 1)
            if limits.min_spring_length is not None:
                constraints["spring_length"] = 1 - stats["spring_length"] / lim[
                    "min_spring_length"]
        if limits.motor_current:
            constraints["motor_current"] = raw["motor_current"] / lim["current_limit"] - 1
        if limits.motor_voltage:
            constraints["motor_voltage"] = raw["motor_voltage"] / lim["voltage_limit"] - 1
        constraints["motor_speed"] = raw["motor_speed"] / lim["speed_limit"] - 1
        if limits.motor_continuous_current:  # thermal: the rise over ambient within its limit
            constraints["winding_temperature"] = ((raw["winding_temperature"] - ambient)
                                                  / (lim["max_winding_temperature"] - ambient)
                                                  - 1)
        return raw, constraints, details


def motors_for(design: Design, motors: Sequence[Motor] | None) -> tuple[Motor, ...]:
    """The motors to co-design for: the given catalogue rows, or the design's own motor."""
    return tuple(motors) if motors else (design.drive.motor,)


def catalogue_motors(extra: str | None = None) -> tuple[Motor, ...]:
    """The bundled catalogue's motors (:func:`ankleopt.drive.catalogue.load_motor_catalogue`),
    plus the rows of a user's CSV file."""
    from ankleopt.drive.catalogue import load_motor_catalogue

    return tuple(load_motor_catalogue(extra=extra).values())


__all__ = ["PARTS", "CoDesignProblem", "CoDesignSettings", "catalogue_motors", "motors_for"]
