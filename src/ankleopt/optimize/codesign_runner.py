"""The co-design as one library call: :func:`codesign`, what ``ankleopt optimize --vary`` runs.

Each motor (a catalogue row, or the design's own) is optimised on its own by differential
evolution over the parts named in ``vary``; every optimum is then simulated in full on the
design's own cycle, and only that full simulation decides whether it is within every rating.
The best design is the feasible one with the lowest objective; all motors are tabulated.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from ankleopt.drive import Motor
from ankleopt.errors import OptimizationError
from ankleopt.optimize.codesign import CoDesignProblem, CoDesignSettings, motors_for
from ankleopt.optimize.geometry_codesign import GeometryCoDesignProblem, geometry_violations
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.search import OptimizationResult, optimize_single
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
    """

    motor: Motor
    problem: CoDesignProblem
    result: OptimizationResult
    simulation: SimulationResult
    violations: tuple[str, ...]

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
        """The feasible run with the lowest objective (the lowest of all when none is)."""
        candidates = [r for r in self.runs if r.feasible] or list(self.runs)
        return min(candidates, key=lambda r: r.value(self.objective))

    @property
    def feasible(self) -> bool:
        return self.best.feasible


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
             progress: Progress | None = None) -> CoDesign:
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
        ``progress(phase, generation, generations)``.

    Returns
    -------
    CoDesign
    """
    design = design or Design()
    settings = settings or CoDesignSettings()
    if objective not in OBJECTIVES:
        raise OptimizationError(f"objective {objective!r} is not one of {sorted(OBJECTIVES)}")
    gait = design.gait.load()
    directory = Path(checkpoint_dir) if checkpoint_dir is not None else None
    runs = []
    for index, motor in enumerate(motors_for(design, motors)):
        problem: CoDesignProblem
        if "geometry" in settings.vary:
            problem = GeometryCoDesignProblem(design, settings, motor=motor, gait=gait)
        else:
            problem = CoDesignProblem(design, settings, motor=motor, gait=gait)
        phase = f"motor {index + 1}: {motor.name}"
        path = None if directory is None else directory / f"codesign_{index + 1}_{objective}.npz"

        def tick(generation: int, best: float, _phase: str = phase) -> None:
            if progress is not None:
                progress(_phase, generation, generations)

        result = optimize_single(problem, objective, seed=seed, generations=generations,
                                 population=population, checkpoint=path,
                                 resume=resume and path is not None and path.exists(),
                                 progress=tick)
        full = simulate(result.best_design, gait)
        if isinstance(problem, GeometryCoDesignProblem):
            violations = geometry_violations(full, problem)
        else:
            violations = full_violations(full, problem)
        runs.append(MotorRun(motor=motor, problem=problem, result=result, simulation=full,
                             violations=violations))
    return CoDesign(design=design, settings=settings, objective=objective, runs=tuple(runs),
                    reference=simulate(design, gait))


__all__ = ["CoDesign", "MotorRun", "codesign", "full_violations"]
