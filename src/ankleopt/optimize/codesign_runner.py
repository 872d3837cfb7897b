"""The co-design as one library call: :func:`codesign`, what ``ankleopt optimize --vary`` runs.

Each motor (a catalogue row, or the design's own) is optimised on its own by differential
evolution over the parts named in ``vary``; every optimum is then simulated in full on the
design's own cycle, and only that full simulation decides whether it is within every rating.
The best design is the feasible one with the lowest objective; all motors are tabulated.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ankleopt.drive import Motor
from ankleopt.errors import OptimizationError
from ankleopt.gait import GaitCycle
from ankleopt.optimize.codesign import CoDesignProblem, CoDesignSettings, motors_for
from ankleopt.optimize.geometry_codesign import GeometryCoDesignProblem, geometry_violations
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.search import OptimizationResult, optimize_single
from ankleopt.parallel import TaskPool, check_scheduler
from ankleopt.simulation import Design, SimulationResult, simulate
from ankleopt.task import task_constraints

#: Progress callback: (phase label, generation, generations of the phase).
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class MotorRun:
    """The co-design for one motor.

    Attributes
    ----------
    motor : Motor
    problem : CoDesignProblem
    result : OptimizationResult
        The search's optimum (on the search grid).
    simulation : SimulationResult
        The optimum simulated in full; its numbers are the ones reported.
    violations : tuple of str
        Ratings and limits the full simulation exceeds (empty: within every rating).
    warm_start : OptimizationResult or None
        When a spring is co-designed with other parts: the same search without the spring
        (its optimum, with a spring of zero stiffness, seeds the spring's search, so the design
        with a spring is never worse on the search grid than the best found without). It is
        exactly the search ``--vary`` without ``spring`` runs: the fair baseline.
    no_spring : SimulationResult or None
        The warm start's optimum simulated in full (the fair baseline's numbers).
    no_spring_violations : tuple of str
        What that design exceeds.
    """

    motor: Motor
    problem: CoDesignProblem
    result: OptimizationResult
    simulation: SimulationResult
    violations: tuple[str, ...]
    warm_start: OptimizationResult | None = None
    no_spring: SimulationResult | None = None
    no_spring_violations: tuple[str, ...] = ()

    @property
    def at_bounds(self) -> list[str]:
        """The optimum's variables within 1 % of their range of a bound (the bound, not the
        physics, may limit it: widen it to search on)."""
        from ankleopt.optimize.runner import at_bounds

        x = np.asarray(self.result.x, dtype=float)
        flags = at_bounds(self.problem, x)
        screws = self.problem.screws
        if screws is None or "drive_screw" not in self.problem.names:
            return flags
        # a table of screws: the bound is its first or last row, not the index's range
        flags = [f for f in flags if not f.startswith("drive_screw ")]
        row = int(self.problem.screw_index(x[self.problem.names.index("drive_screw")]))
        if len(screws) > 1 and row in (0, len(screws) - 1):
            end = "finest" if row == 0 else "coarsest"
            flags.append(f"drive_screw at the {end} screw of the table ({screws[row].name}, "
                         f"lead {1e3 * screws[row].lead:.4g} mm)")
        return flags

    @property
    def no_spring_feasible(self) -> bool:
        return self.no_spring is not None and not self.no_spring_violations

    def no_spring_value(self, objective: str) -> float:
        """The objective of the fair baseline from its full simulation (nan without one)."""
        if self.no_spring is None:
            return float("nan")
        return float(self.no_spring.summary()[OBJECTIVES[objective].summary_key])

    @property
    def feasible(self) -> bool:
        return not self.violations

    def value(self, objective: str) -> float:
        """The objective from the full simulation."""
        return float(self.simulation.summary()[OBJECTIVES[objective].summary_key])


@dataclass(frozen=True)
class CoDesign:
    """Everything :func:`codesign` found.

    Attributes
    ----------
    design : Design
        The base design as given (its springs, trajectory and drive are the reference).
    settings : CoDesignSettings
    objective : str
    runs : tuple of MotorRun
        One per motor, in the catalogue's order.
    reference : SimulationResult
        The base design as given, simulated in full.
    """

    design: Design
    settings: CoDesignSettings
    objective: str
    runs: tuple[MotorRun, ...]
    reference: SimulationResult

    @property
    def best(self) -> MotorRun:
        """The feasible run with the lowest objective (the lowest of all when none is); ties
        (motors of the same mass, with ``drive_mass``) go to the lower energy per stride."""
        candidates = [r for r in self.runs if r.feasible] or list(self.runs)
        return min(candidates, key=lambda r: (r.value(self.objective), r.value("energy")))

    @property
    def feasible(self) -> bool:
        return self.best.feasible

    @property
    def best_without_spring(self) -> MotorRun | None:
        """The run whose fair baseline (the same search without the spring) is best among the
        feasible ones (``None`` when no spring was co-designed or none is feasible)."""
        candidates = [r for r in self.runs if r.no_spring_feasible]
        if not candidates:
            return None
        return min(candidates, key=lambda r: (r.no_spring_value(self.objective),
                                              r.no_spring_value("energy")))


def full_violations(result: SimulationResult, problem: CoDesignProblem) -> tuple[str, ...]:
    """The limits a full simulation exceeds: every motor rating, the spring limits and, when
    the trajectory varies, the task constraints."""
    summary = result.summary()
    out = list(summary["motor_limits_exceeded"])
    if "trajectory" in problem.settings.vary:  # the trajectory must still do the job
        for task in task_constraints(result, problem.settings.task).values():
            if float(task.violation) > 0:
                out.append(f"task: {task.name} {float(task.value):.4g} {task.unit} against "
                           f"its limit {float(task.limit):.4g} {task.unit}")
    limits = problem.settings.limits
    for sp in result.springs:
        peak = float(abs(sp.force).max())
        if limits.max_spring_force is not None and peak > limits.max_spring_force:
            out.append(f"peak |spring force| {peak:.4g} N > {limits.max_spring_force:.4g} N")
        held = sp.engaged if sp.engaged is not None else slice(None)  # a clutch: while held
        deflection = float(abs(sp.length - sp.free_length)[held].max(initial=0.0))
        if limits.max_spring_deflection is not None and deflection > limits.max_spring_deflection:
            out.append(f"largest |deflection| {deflection:.4g} m > "
                       f"{limits.max_spring_deflection:.4g} m")
        shortest = float(sp.length.min())
        if limits.min_spring_length is not None and shortest < limits.min_spring_length:
            out.append(f"shortest spring length {shortest:.4g} m < "
                       f"{limits.min_spring_length:.4g} m")
    return tuple(out)


def codesign(design: Design | None = None, settings: CoDesignSettings | None = None, *,
             objective: str = "energy", motors: Sequence[Motor] | None = None, seed: int = 0,
             generations: int = 60, population: int = 8,
             checkpoint_dir: str | Path | None = None, resume: bool = False,
             progress: Progress | None = None, scheduler: str | None = "serial",
             workers: int | None = None) -> CoDesign:
    """Co-design spring, trajectory and drive for each motor; simulate every optimum in full.

    Parameters
    ----------
    design : Design, optional
        The base design (default: the bundled defaults).
    settings : CoDesignSettings, optional
        What to vary and the bounds (default: spring, trajectory and drive).
    objective : str
        A key of :data:`~ankleopt.optimize.objectives.OBJECTIVES`.
    motors : sequence of Motor, optional
        The motors to try (default: the design's own).
    seed, generations, population
        Differential evolution's seed, ``maxiter`` and ``popsize``.
    checkpoint_dir : path, optional
        A checkpoint per motor after every generation; ``resume`` continues them.
    progress : callable, optional
        ``progress(phase, generation, generations)`` (on a cluster: once per motor, at its
        end).
    scheduler : str, optional
        Where the motors run, one task each (:class:`ankleopt.parallel.TaskPool`):
        ``"serial"`` (default: here, one after the other), ``"local"`` (an embedded Dask
        LocalCluster, a worker process per core) or a scheduler's address. The results are
        the same, bit for bit: each motor's search is a pure function of its inputs.
    workers : int, optional
        Worker processes of the local cluster (default: the cores).

    Returns
    -------
    CoDesign
    """
    design = design or Design()
    settings = settings or CoDesignSettings()
    if objective not in OBJECTIVES:
        raise OptimizationError(f"objective {objective!r} is not one of {sorted(OBJECTIVES)}")
    gait = design.gait.load()
    job = _MotorJob(design=design, settings=settings, objective=objective, seed=seed,
                    generations=generations, population=population, gait=gait,
                    directory=Path(checkpoint_dir) if checkpoint_dir is not None else None,
                    resume=resume)
    items = list(enumerate(motors_for(design, motors)))
    if len(items) == 1 or check_scheduler(scheduler) == "serial":
        runs = [run_motor(job, item, progress) for item in items]
    else:  # one task per motor: coarse (seconds each), identical to the serial run
        with TaskPool(scheduler, workers=workers) as pool:
            runs = pool.map(run_motor, items, pool.share(job))
        if progress is not None:
            for index, motor in items:
                progress(f"motor {index + 1}: {motor.name}", generations, generations)
    return CoDesign(design=design, settings=settings, objective=objective, runs=tuple(runs),
                    reference=simulate(design, gait))


@dataclass(frozen=True)
class _MotorJob:
    """What every motor's co-design shares (sent to each worker once)."""

    design: Design
    settings: CoDesignSettings
    objective: str
    seed: int
    generations: int
    population: int
    gait: GaitCycle
    directory: Path | None
    resume: bool


def run_motor(job: _MotorJob, item: tuple[int, Motor], progress: Progress | None = None
              ) -> MotorRun:
    """The co-design of one motor (``item``: its index in the list and the motor): a pure
    function of its inputs, so it runs the same here or on a worker."""
    index, motor = item
    design, settings, gait = job.design, job.settings, job.gait
    objective, generations = job.objective, job.generations
    if "geometry" in settings.vary:
        return _run_motor_geometry(job, item, progress)
    kind = GeometryCoDesignProblem if "geometry" in settings.vary else CoDesignProblem
    problem = kind(design, settings, motor=motor, gait=gait)
    phase = f"motor {index + 1}: {motor.name}"
    directory = job.directory
    path = None if directory is None else directory / f"codesign_{index + 1}_{objective}.npz"

    def tick(generation: int, best: float, _phase: str = phase) -> None:
        if progress is not None:
            progress(_phase, generation, generations)

    warm, x0, plain = None, None, None
    if "spring" in settings.vary and len(settings.vary) > 1:
        plain = kind(design, replace(settings, vary=tuple(
            v for v in settings.vary if v != "spring")), motor=motor, gait=gait)
        start = None if path is None else path.with_name(path.stem + "_no_spring.npz")

        def plain_tick(generation: int, best: float, _phase: str = phase) -> None:
            tick(generation, best, _phase + " (no spring)")

        warm = optimize_single(plain, objective, seed=job.seed, generations=generations,
                               population=job.population, checkpoint=start,
                               resume=job.resume and start is not None and start.exists(),
                               progress=plain_tick)
        known = dict(zip(plain.names, np.asarray(warm.x, dtype=float), strict=True))
        if problem.varies_geometry:  # zero stiffness; the spring's other entries as referenced
            x0 = np.array([known.get(name, value) for name, value in
                           zip(problem.names, problem.reference_vector(), strict=True)])
        else:
            x0 = problem.without_spring(known)
    result = optimize_single(problem, objective, seed=job.seed, generations=generations,
                             population=job.population, checkpoint=path,
                             resume=job.resume and path is not None and path.exists(),
                             progress=tick, x0=x0)
    full = simulate(result.best_design, gait)
    baseline = None if warm is None else simulate(warm.best_design, gait)
    return MotorRun(motor=motor, problem=problem, result=result, simulation=full,
                    violations=design_violations(full, problem), warm_start=warm,
                    no_spring=baseline,
                    no_spring_violations=() if baseline is None or plain is None
                    else design_violations(baseline, plain))


def _run_motor_geometry(job: _MotorJob, item: tuple[int, Motor],
                        progress: Progress | None = None) -> MotorRun:
    """The co-design of one motor with the linkage varied, seeded by the same co-design on the
    base design's linkage: that search runs first (with its own fair baseline), and its optima
    — on the base linkage, a candidate of the geometry search too — start the geometry searches
    with and without the spring, so neither ends worse on the search grid than the linkage it
    started from."""
    index, motor = item
    design, settings, gait = job.design, job.settings, job.gait
    fixed = run_motor(replace(job, settings=replace(settings, vary=tuple(
        v for v in settings.vary if v != "geometry"))), item, progress)
    phase = f"motor {index + 1}: {motor.name} (linkage varied)"
    directory = job.directory
    path = (None if directory is None
            else directory / f"codesign_{index + 1}_{job.objective}_geometry.npz")

    def tick(generation: int, best: float) -> None:
        if progress is not None:
            progress(phase, generation, job.generations)

    def search(problem: GeometryCoDesignProblem, start: OptimizationResult,
               checkpoint: Path | None) -> OptimizationResult:
        known = dict(zip(start.problem.variable_names(), np.asarray(start.x, dtype=float),
                         strict=True))
        x0 = np.array([known.get(name, value) for name, value in
                       zip(problem.names, problem.reference_vector(), strict=True)])
        return optimize_single(problem, job.objective, seed=job.seed,
                               generations=job.generations, population=job.population,
                               checkpoint=checkpoint,
                               resume=job.resume and checkpoint is not None
                               and checkpoint.exists(), progress=tick, x0=x0)

    problem = GeometryCoDesignProblem(design, settings, motor=motor, gait=gait)
    result = search(problem, fixed.result, path)
    full = simulate(result.best_design, gait)
    warm, baseline, plain = None, None, None
    if fixed.warm_start is not None:
        plain = GeometryCoDesignProblem(design, replace(settings, vary=tuple(
            v for v in settings.vary if v != "spring")), motor=motor, gait=gait)
        warm = search(plain, fixed.warm_start,
                      None if path is None else path.with_name(path.stem + "_no_spring.npz"))
        baseline = simulate(warm.best_design, gait)
    return MotorRun(motor=motor, problem=problem, result=result, simulation=full,
                    violations=design_violations(full, problem), warm_start=warm,
                    no_spring=baseline,
                    no_spring_violations=() if baseline is None or plain is None
                    else design_violations(baseline, plain))


def design_violations(result: SimulationResult, problem: CoDesignProblem) -> tuple[str, ...]:
    """What a full simulation exceeds: ratings, spring limits, task and (when the geometry
    varies) the build constraints."""
    if isinstance(problem, GeometryCoDesignProblem):
        return tuple(geometry_violations(result, problem))
    return full_violations(result, problem)


__all__ = ["CoDesign", "MotorRun", "codesign", "design_violations", "full_violations",
           "run_motor"]
