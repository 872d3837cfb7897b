"""Robust optimisation over a trial set as one library call: what ``optimize --trials`` runs.

:func:`robust_springs` (the spring optimisation) and :func:`robust_codesign` (any ``--vary``
of the co-design) do the same three things for each candidate (a link pair, or a motor):

1. the **single-trial optimum**: the search on the trial set's *first* cycle alone (what
   ``ankleopt optimize`` does on one cycle);
2. the **robust optimum**: the search on every cycle at once (:class:`CycleSetProblem`: the
   objective aggregated by ``mean``, ``worst`` or ``cvar``, every limit met on every cycle),
   started from a population that holds the single-trial optimum, so its aggregate is never
   worse than that optimum's;
3. both optima of the best candidate simulated **in full on every cycle**: their spread (per
   cycle energy, power, current, the limits exceeded) is what the report compares.

The searches' evaluations and the full simulations run on one :class:`ankleopt.parallel.
TaskPool` opened for the whole run (serial, an embedded LocalCluster, or a cluster's address).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ankleopt.drive import Motor
from ankleopt.errors import OptimizationError
from ankleopt.gait import GaitCycle
from ankleopt.optimize.codesign import CoDesignProblem, CoDesignSettings, motors_for
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.problem import SpringProblem
from ankleopt.optimize.robust import CycleSetProblem, aggregate, check_aggregate
from ankleopt.optimize.runner import OptimizeSettings
from ankleopt.optimize.search import OptimizationResult, SearchProblem, optimize_single
from ankleopt.parallel import TaskPool, check_scheduler, chunks
from ankleopt.simulation import Design, simulate
from ankleopt.trials import load_trial_set

Array = NDArray[np.float64]
#: Progress callback: (phase label, generation, generations of the phase).
Progress = Callable[[str, int, int], None]
#: The full simulation's numbers kept per cycle (summary keys).
CYCLE_KEYS = tuple(o.summary_key for o in OBJECTIVES.values()) + (
    "peak_motor_current_A", "peak_motor_voltage_V")


@dataclass(frozen=True, kw_only=True)
class RobustSettings:
    """How a design is judged over the cycles, and where the work runs.

    Parameters
    ----------
    aggregate : {"mean", "worst", "cvar"}
        The objective over the cycles (:func:`ankleopt.optimize.robust.aggregate`).
    cvar_alpha : float
        With ``cvar``: the share of the worst cycles averaged, in (0, 1] (default 0.2).
    scheduler : {"local", "serial"} or str
        :class:`ankleopt.parallel.TaskPool`'s: an embedded LocalCluster (default), this
        process only, or a scheduler's address.
    workers : int, optional
        Worker processes of the embedded cluster (default: the cores).
    task_size : int, optional
        Design-cycle pairs per task (default: about 100 ms of work each).
    """

    aggregate: str = "mean"
    cvar_alpha: float = 0.2
    scheduler: str | None = "local"
    workers: int | None = None
    task_size: int | None = None

    def __post_init__(self) -> None:
        check_aggregate(self.aggregate, self.cvar_alpha)
        object.__setattr__(self, "scheduler", check_scheduler(self.scheduler))
        if self.task_size is not None and self.task_size < 1:
            raise OptimizationError(f"task_size = {self.task_size!r} must be >= 1")

    @property
    def described(self) -> str:
        """The aggregate in words."""
        if self.aggregate == "cvar":
            return f"CVaR: mean of the worst {100 * self.cvar_alpha:g} % of the cycles"
        return {"mean": "mean over the cycles", "worst": "worst cycle"}[self.aggregate]

    def of(self, values: Array) -> Array:
        """This aggregate of per-cycle values (m, c) or (c,)."""
        return aggregate(values, self.aggregate, self.cvar_alpha)


@dataclass(frozen=True)
class TrialCycles:
    """The cycles of a trial set: a unique label and a gait cycle each, and what failed."""

    labels: tuple[str, ...]
    gaits: tuple[GaitCycle, ...]
    errors: tuple[str, ...] = ()
    source: str = ""

    def __post_init__(self) -> None:
        if not self.gaits:
            raise OptimizationError(f"trial set {self.source!r} holds no usable cycle"
                                    + (": " + "; ".join(self.errors) if self.errors else ""))
        if len(self.labels) != len(self.gaits) or len(set(self.labels)) != len(self.labels):
            raise OptimizationError("a trial set needs one unique label per cycle")


def bundled_trial_cycles(design: Design | None = None) -> TrialCycles:
    """A small set from the design's own trial: its right and left cycles, each at 0.9x, 1x
    and 1.1x its period (cadence, as ``--robust cadence``): six cycles."""
    design = design or Design()
    labels, gaits = [], []
    for side in ("right", "left"):
        gait = replace(design.gait, side=side).load()
        for factor in (1.0, 0.9, 1.1):  # the recorded cycle first: the single-trial one
            labels.append(f"{side}, period x{factor:g}")
            gaits.append(gait if factor == 1.0 else gait.scaled(period=gait.period * factor))
    return TrialCycles(labels=tuple(labels), gaits=tuple(gaits), source="bundled")


def load_trial_cycles(source: str | Path | None, design: Design | None = None) -> TrialCycles:
    """The cycles of a trial set: ``"bundled"`` (:func:`bundled_trial_cycles`), or a manifest,
    folder, glob or bundled set read by :func:`ankleopt.trials.load_trial_set` (a trial that
    cannot be used is an error string in :attr:`TrialCycles.errors`; the others are used)."""
    if source is None or str(source) == "bundled":
        return bundled_trial_cycles(design)
    trial_set = load_trial_set(source)
    cycles = tuple(trial_set.cycles)
    errors = tuple(str(e) for e in getattr(trial_set, "errors", ()))
    return TrialCycles(labels=tuple(c.label for c in cycles),
                       gaits=tuple(c.gait for c in cycles), errors=errors, source=str(source))


@dataclass(frozen=True)
class CycleNumbers:
    """One design simulated in full on every cycle: ``values[key]`` (c,) per summary key (SI,
    the unit in the key) and the limits exceeded on each cycle."""

    values: dict[str, Array]
    exceeded: tuple[tuple[str, ...], ...]

    @property
    def cycles_within_limits(self) -> int:
        return sum(1 for e in self.exceeded if not e)


def simulate_task(gaits: Sequence[GaitCycle], item: tuple[Design, slice, Any]
                  ) -> list[tuple[dict[str, float], tuple[str, ...]]]:
    """One task: a design simulated in full on a group of cycles (the workers import it)."""
    from ankleopt.optimize.codesign_runner import design_violations

    design, group, problem = item
    out = []
    for gait in gaits[group]:
        result = simulate(design, gait)
        summary = result.summary()
        exceeded = (design_violations(result, problem) if problem is not None
                    else tuple(summary["motor_limits_exceeded"]))
        out.append(({key: float(summary[key]) for key in CYCLE_KEYS}, tuple(exceeded)))
    return out


def simulate_cycles(design: Design, trials: TrialCycles, pool: TaskPool,
                    problem: CoDesignProblem | None = None, group: int = 4) -> CycleNumbers:
    """``design`` simulated in full on every cycle of ``trials``, on ``pool``."""
    shared = pool.share(trials.gaits)
    results = pool.map(simulate_task, [(design, part, problem)
                                       for part in chunks(len(trials.gaits), group)], shared)
    rows = [row for part in results for row in part]
    return CycleNumbers(values={key: np.array([r[0][key] for r in rows]) for key in CYCLE_KEYS},
                        exceeded=tuple(r[1] for r in rows))


@dataclass(frozen=True)
class RobustCandidate:
    """One candidate (a link pair, or a motor): its single-trial and robust optima."""

    name: str
    problem: CycleSetProblem
    robust: OptimizationResult
    single: OptimizationResult

    @property
    def value(self) -> float:
        """The robust optimum's aggregate (the search's own evaluation)."""
        return float(self.robust.values[0])

    def single_aggregate(self, objective: str) -> float:
        """The single-trial optimum's aggregate on the same cycles (same evaluation)."""
        return float(self.problem.evaluate(self.single.x).objectives[objective][0])

    @property
    def single_violations(self) -> list[str]:
        """The limits the single-trial optimum misses on some cycle of the set (the search's
        evaluation; empty: within every constrained limit on every cycle)."""
        evaluation = self.problem.evaluate(self.single.x)
        return evaluation.violations(0, self.problem.design_limits)


@dataclass(frozen=True)
class RobustOptimization:
    """Everything a robust run found (:func:`robust_springs`, :func:`robust_codesign`)."""

    kind: str
    design: Design
    objective: str
    settings: RobustSettings
    trials: TrialCycles
    candidates: tuple[RobustCandidate, ...]
    best: RobustCandidate
    robust_cycles: CycleNumbers
    single_cycles: CycleNumbers
    workers: int
    options: dict[str, Any] = field(default_factory=dict)

    @property
    def best_design(self) -> Design:
        return self.best.robust.best_design

    @property
    def single_design(self) -> Design:
        return self.best.single.best_design

    @property
    def feasible(self) -> bool:
        """The robust optimum meets every constrained limit on every cycle (the search's)."""
        return bool(self.best.robust.feasible)

    def spread(self, key: str | None = None) -> dict[str, dict[str, float]]:
        """Statistics over the cycles of a full-simulation quantity (default the objective),
        for the robust and the single-trial optimum: mean, median, min, max, the aggregate."""
        key = key or OBJECTIVES[self.objective].summary_key
        out = {}
        for name, numbers in (("robust", self.robust_cycles), ("single", self.single_cycles)):
            v = numbers.values[key]
            out[name] = {"mean": float(np.mean(v)), "median": float(np.median(v)),
                         "min": float(np.min(v)), "max": float(np.max(v)),
                         "aggregate": float(self.settings.of(v)),
                         "cycles_within_limits": float(numbers.cycles_within_limits)}
        return out


def _search(name: str, build: Callable[[GaitCycle], SearchProblem], trials: TrialCycles,
            settings: RobustSettings, pool: TaskPool, *, objective: str, seed: int,
            generations: int, population: int, directory: Path | None, resume: bool,
            progress: Progress | None, tag: str | None = None) -> RobustCandidate:
    problems = [build(gait) for gait in trials.gaits]

    def path(prefix: str) -> Path | None:
        return None if directory is None else directory / f"{prefix}_{tag or name}_{objective}.npz"

    def run(problem: SearchProblem, phase: str, x0: Array | None) -> OptimizationResult:
        checkpoint = path(phase)

        def tick(generation: int, best: float) -> None:
            if progress is not None:
                progress(f"{phase} {name}", generation, generations)

        return optimize_single(problem, objective, seed=seed, generations=generations,
                               population=population, checkpoint=checkpoint,
                               resume=resume and checkpoint is not None and checkpoint.exists(),
                               progress=tick, x0=x0)

    single = run(problems[0], "single", None)
    problem = CycleSetProblem(problems, trials.labels, aggregate=settings.aggregate,
                              cvar_alpha=settings.cvar_alpha, pool=pool,
                              task_size=settings.task_size)
    robust = run(problem, "robust", single.x)
    return RobustCandidate(name=name, problem=problem, robust=robust, single=single)


def _detach(candidates: list[RobustCandidate]) -> None:
    """After the pool closes, the problems evaluate in this process (the same numbers)."""
    for candidate in candidates:
        candidate.problem.pool = None


def _best(candidates: list[RobustCandidate]) -> RobustCandidate:
    feasible = [c for c in candidates if c.robust.feasible] or candidates
    return min(feasible, key=lambda c: c.value)


def robust_springs(design: Design | None = None, settings: OptimizeSettings | None = None,
                   trials: TrialCycles | None = None, robust: RobustSettings | None = None, *,
                   checkpoint_dir: str | Path | None = None, resume: bool = False,
                   progress: Progress | None = None) -> RobustOptimization:
    """Robust springs over a trial set: for each spring set of ``settings`` (a pair, or two
    springs) the single-trial and the robust optimum; the best robust one in full.

    Parameters
    ----------
    design : Design, optional
        The base design (default: the bundled defaults); its springs are ignored.
    settings : OptimizeSettings, optional
        The spring optimisation's options (``robust`` must be unset: the trials replace it;
        ``aggregate`` is ``robust.aggregate``'s). No Pareto front is searched.
    trials : TrialCycles, optional
        Default :func:`bundled_trial_cycles`.
    robust : RobustSettings, optional
        Aggregate and scheduler (default: mean, an embedded LocalCluster).

    Returns
    -------
    RobustOptimization
    """
    design = design or Design()
    settings = settings or OptimizeSettings()
    robust = robust or RobustSettings()
    trials = trials or bundled_trial_cycles(design)
    if settings.robust is not None:
        raise OptimizationError("--robust and --trials are two ways to give the cycles: "
                                "give one")
    directory = Path(checkpoint_dir) if checkpoint_dir is not None else None
    with TaskPool(robust.scheduler, workers=robust.workers) as pool:
        candidates = []
        for group in settings.groups:
            slots = [settings.slot(design, pair) for pair in group]

            def build(gait: GaitCycle, slots: list[Any] = slots) -> SearchProblem:
                return SpringProblem(design, slots, cycles=[gait], limits=settings.limits)

            candidates.append(_search(
                "+".join(group), build, trials, robust, pool, objective=settings.objective,
                seed=settings.seed, generations=settings.generations,
                population=settings.population, directory=directory, resume=resume,
                progress=progress))
        best = _best(candidates)
        result = RobustOptimization(
            kind="springs", design=design, objective=settings.objective, settings=robust,
            trials=trials, candidates=tuple(candidates), best=best,
            robust_cycles=simulate_cycles(best.robust.best_design, trials, pool),
            single_cycles=simulate_cycles(best.single.best_design, trials, pool),
            workers=pool.worker_count,
            options={"pairs": list(settings.pairs), "mode": settings.mode.value,
                     "seed": settings.seed, "generations": settings.generations,
                     "population": settings.population,
                     "constrained_limits": settings.constrained_limits})
    _detach(candidates)
    return result


def robust_codesign(design: Design | None = None, settings: CoDesignSettings | None = None,
                    trials: TrialCycles | None = None, robust: RobustSettings | None = None, *,
                    objective: str = "energy", motors: Sequence[Motor] | None = None,
                    seed: int = 0, generations: int = 60, population: int = 8,
                    checkpoint_dir: str | Path | None = None, resume: bool = False,
                    progress: Progress | None = None) -> RobustOptimization:
    """The co-design (any ``vary``) made robust over a trial set, per motor; the best motor's
    robust and single-trial optima simulated in full on every cycle (the task constraints
    and every rating checked there, :func:`~ankleopt.optimize.codesign_runner.
    full_violations`). Arguments as :func:`~ankleopt.optimize.codesign_runner.codesign`'s
    and :func:`robust_springs`'."""
    design = design or Design()
    settings = settings or CoDesignSettings()
    robust = robust or RobustSettings()
    trials = trials or bundled_trial_cycles(design)
    if objective not in OBJECTIVES:
        raise OptimizationError(f"objective {objective!r} is not one of {sorted(OBJECTIVES)}")
    directory = Path(checkpoint_dir) if checkpoint_dir is not None else None
    with TaskPool(robust.scheduler, workers=robust.workers) as pool:
        candidates = []
        for index, motor in enumerate(motors_for(design, motors)):
            def build(gait: GaitCycle, motor: Motor = motor) -> SearchProblem:
                if "geometry" in settings.vary:  # the linkage varied: its own problem class
                    from ankleopt.optimize.geometry_codesign import GeometryCoDesignProblem

                    return GeometryCoDesignProblem(design, settings, motor=motor, gait=gait)
                return CoDesignProblem(design, settings, motor=motor, gait=gait)

            candidates.append(_search(
                motor.name, build, trials, robust, pool, objective=objective,
                seed=seed, generations=generations, population=population,
                directory=directory, resume=resume, progress=progress,
                tag=f"motor{index + 1}"))
        best = _best(candidates)
        check = best.problem.problems[0]
        assert isinstance(check, CoDesignProblem)
        result = RobustOptimization(
            kind="codesign", design=design, objective=objective, settings=robust,
            trials=trials, candidates=tuple(candidates), best=best,
            robust_cycles=simulate_cycles(best.robust.best_design, trials, pool, check),
            single_cycles=simulate_cycles(best.single.best_design, trials, pool, check),
            workers=pool.worker_count,
            options={"vary": list(settings.vary), "seed": seed, "generations": generations,
                     "population": population,
                     "motors": [m.name for m in motors_for(design, motors)]})
    _detach(candidates)
    return result


__all__ = ["CYCLE_KEYS", "CycleNumbers", "RobustCandidate", "RobustOptimization",
           "RobustSettings", "TrialCycles", "bundled_trial_cycles", "load_trial_cycles",
           "robust_codesign", "robust_springs", "simulate_cycles", "simulate_task"]
