"""The spring optimisation as one library call: :func:`optimize_springs`.

It does what ``ankleopt optimize`` does, for Python users and the CLI alike: one
:class:`~ankleopt.optimize.problem.SpringProblem` per link pair (or one for two springs), the
single-objective search on each, the choice of the best pair (feasible designs first), the
full re-simulation of the optimum beside the two references (no spring; the seed's spring,
k = 1000 N/m between links 3 and 4), and a Pareto front on the best pair. Every option lives in
one frozen :class:`OptimizeSettings`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from ankleopt.errors import OptimizationError
from ankleopt.gait import GaitCycle
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.problem import (
    Limits,
    SpringProblem,
    SpringSlot,
    default_cycles,
)
from ankleopt.optimize.search import (
    OptimizationResult,
    SearchProblem,
    optimize_pareto,
    optimize_single,
)
from ankleopt.simulation import Design, SimulationResult, simulate
from ankleopt.springs import Spring, SpringMode, parse_pair

#: The seed paper's spring, the second reference every optimum is compared with.
SEED_REFERENCE = Spring(pair="3-4", stiffness=1000.0)

#: Progress callback: (phase label, generation done in this phase, generations of the phase).
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True, kw_only=True)
class OptimizeSettings:
    """Every option of a spring optimisation (the CLI's flags, in SI).

    Parameters
    ----------
    objective : str
        What to minimise, a key of :data:`~ankleopt.optimize.objectives.OBJECTIVES`.
    pareto : tuple of str
        Two or more different objectives for the Pareto front (NSGA-II).
    pairs : tuple of str
        Link pairs to try, each optimised on its own (``"3-4"``).
    mode : SpringMode
        How the springs act (linear, compression- or tension-only).
    two_springs : bool
        Design two springs at once, on the first two ``pairs``.
    robust : {None, "both-sides", "cadence"}
        Optimise over several cycles (see :func:`~ankleopt.optimize.problem.default_cycles`).
    aggregate : {"mean", "worst"}
        Over the robust cycles.
    stiffness_bounds : tuple of float
        [N/m], ``0 <= low < high``.
    free_length_bounds : tuple of float
        [m], ``0 <= low < high``.
    half_width : float
        Attachment points may lie this far across each link, anywhere along it [m].
    rms_limit : bool
        Also constrain the RMS motor current to the motor's continuous limit.
    seed : int
        Random seed (>= 0).
    generations : int
        Generations of each search (>= 1).
    population : int
        Differential evolution's population per variable (>= 4); the Pareto search uses
        ``max(4 * population, 40)`` individuals.
    """

    objective: str = "energy"
    pareto: tuple[str, ...] = ("energy", "peak_force")
    pairs: tuple[str, ...] = ("3-4",)
    mode: SpringMode = SpringMode.LINEAR
    two_springs: bool = False
    robust: Literal["both-sides", "cadence"] | None = None
    aggregate: Literal["mean", "worst"] = "mean"
    stiffness_bounds: tuple[float, float] = (0.0, 2.0e5)
    free_length_bounds: tuple[float, float] = (0.005, 0.15)
    half_width: float = 0.008
    rms_limit: bool = False
    seed: int = 0
    generations: int = 60
    population: int = 12

    def __post_init__(self) -> None:
        known = sorted(OBJECTIVES)
        if self.objective not in OBJECTIVES:
            raise OptimizationError(f"objective {self.objective!r} is not one of {known}")
        pareto = tuple(self.pareto)
        if (any(p not in OBJECTIVES for p in pareto) or len(pareto) < 2
                or len(set(pareto)) != len(pareto)):
            raise OptimizationError(f"pareto needs two or more different objectives of "
                                    f"{known}, got {list(pareto)}")
        object.__setattr__(self, "pareto", pareto)
        pairs = tuple(self.pairs)
        if not pairs:
            raise OptimizationError("pairs needs at least one link pair, e.g. 3-4")
        for pair in pairs:
            parse_pair(pair)
        if self.two_springs and len(pairs) < 2:
            raise OptimizationError("two_springs needs two pairs, e.g. pairs=('3-4', '2-3')")
        object.__setattr__(self, "pairs", pairs)
        object.__setattr__(self, "mode", SpringMode(self.mode))
        if self.robust not in (None, "both-sides", "cadence"):
            raise OptimizationError(f"robust {self.robust!r} is not one of None, "
                                    f"'both-sides', 'cadence'")
        if self.aggregate not in ("mean", "worst"):
            raise OptimizationError(f"aggregate {self.aggregate!r} is not 'mean' or 'worst'")
        if not (math.isfinite(self.half_width) and self.half_width >= 0.0):
            raise OptimizationError(f"half_width = {self.half_width!r} m must be >= 0")
        for name, low in (("seed", 0), ("generations", 1), ("population", 4)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise OptimizationError(f"{name} = {value!r} must be an integer >= {low}")

    @property
    def groups(self) -> tuple[tuple[str, ...], ...]:
        """The spring sets searched: one per pair, or the first two pairs together."""
        if self.two_springs:
            return (self.pairs[:2],)
        return tuple((p,) for p in self.pairs)

    @property
    def pareto_population(self) -> int:
        """Individuals of the NSGA-II search."""
        return max(self.population * 4, 40)

    @property
    def limits(self) -> Limits:
        """The constraints (RMS current only with ``rms_limit``)."""
        return Limits(motor_continuous_current=self.rms_limit)

    @property
    def constrained_limits(self) -> str:
        """The constrained limits, in words."""
        return ("spring force, deflection and length, peak motor current and voltage"
                + (", RMS current" if self.rms_limit else ""))

    def slot(self, design: Design, pair: str) -> SpringSlot:
        """The slot (variables and bounds) of one pair."""
        return SpringSlot.along_links(design.geometry, pair, self.half_width, mode=self.mode,
                                      stiffness_bounds=self.stiffness_bounds,
                                      free_length_bounds=self.free_length_bounds)


@dataclass(frozen=True)
class PairRun:
    """The single-objective search on one spring set."""

    name: str
    problem: SpringProblem
    result: OptimizationResult


@dataclass(frozen=True)
class SpringOptimization:
    """Everything :func:`optimize_springs` found.

    Attributes
    ----------
    design : Design
        The base design (its springs are replaced).
    settings : OptimizeSettings
    runs : tuple of PairRun
        One per spring set, in the order of ``settings.groups``.
    best : PairRun
        The best run: the lowest objective among the feasible runs (all runs when none is).
    cycles : int
        Gait cycles the objective is aggregated over (1 without ``robust``).
    no_spring, seed_spring, optimum : SimulationResult
        Full simulations on the first cycle: no spring, the seed's spring, the optimum.
    pareto : OptimizationResult
        The Pareto front on the best run's problem, with the optimum in it and no member the
        optimum dominates (:func:`with_optimum`).
    """

    design: Design
    settings: OptimizeSettings
    runs: tuple[PairRun, ...]
    best: PairRun
    cycles: int
    no_spring: SimulationResult
    seed_spring: SimulationResult
    optimum: SimulationResult
    pareto: OptimizationResult

    @property
    def best_design(self) -> Design:
        """The optimum as a whole design (base design + its springs)."""
        return self.best.result.best_design

    @property
    def cases(self) -> tuple[tuple[str, SimulationResult], ...]:
        """The three re-simulated cases with their labels."""
        return (("no spring", self.no_spring), ("seed spring (3-4, 1000 N/m)", self.seed_spring),
                (f"optimum ({self.best.name})", self.optimum))

    def resimulated(self, objective: str | None = None) -> float:
        """The optimum's objective from its full re-simulation (first cycle)."""
        key = OBJECTIVES[objective or self.settings.objective].summary_key
        return float(self.optimum.summary()[key])

    def improvement_pct(self, reference: SimulationResult, objective: str | None = None
                        ) -> float:
        """How far the optimum's objective lies below ``reference``'s [%]."""
        key = OBJECTIVES[objective or self.settings.objective].summary_key
        return 100.0 * (1.0 - self.resimulated(objective) / float(reference.summary()[key]))

    @property
    def at_bounds(self) -> list[str]:
        """The optimum's variables that sit on a bound of their range (see :func:`at_bounds`)."""
        return at_bounds(self.best.problem, self.best.result.x)

    @property
    def limits_exceeded_not_constrained(self) -> list[str]:
        """Motor limits the optimum exceeds that were not constraints."""
        return [v for v in self.optimum.summary()["motor_limits_exceeded"]
                if not (self.settings.rms_limit and v.startswith("RMS"))]


def dominated_by(values: NDArray[np.float64], point: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Which rows of ``values`` (p, k) ``point`` (k,) dominates (all <=, one <; minimised)."""
    return np.all(point <= values, axis=1) & np.any(point < values, axis=1)


def with_optimum(front: OptimizationResult, optimum: OptimizationResult
                 ) -> OptimizationResult:
    """The Pareto front with the single-objective optimum added, and every feasible member it
    dominates removed: the reported optimum is never beaten by, nor dominates, a front point.

    Only a feasible optimum is added (an infeasible one is no trade-off on offer).
    """
    if not optimum.feasible:
        return front
    evaluation = front.problem.evaluate(optimum.x)
    point = np.array([evaluation.objectives[o][0] for o in front.objectives])
    feasible = np.asarray(front.feasible, dtype=bool)
    keep = ~(dominated_by(front.values, point) & feasible)
    if np.any(np.all(front.x[keep] == optimum.x, axis=1)):
        return front if np.all(keep) else replace(
            front, x=front.x[keep], values=front.values[keep], feasible=feasible[keep])
    x = np.vstack([front.x[keep], optimum.x])
    values = np.vstack([front.values[keep], point])
    order = np.argsort(values[:, 0], kind="stable")
    return replace(front, x=x[order], values=values[order],
                   feasible=np.append(feasible[keep], True)[order])


def at_bounds(problem: SearchProblem, x: NDArray[np.float64], tolerance: float = 0.01
              ) -> list[str]:
    """The variables of ``x`` within ``tolerance`` of their range's width of a bound, e.g.
    ``spring1_3-4_stiffness at its upper bound 2e+05``: an optimum there is limited by the
    bound, not by the physics, and a wider bound may do better. A clutch's engage and release
    over the whole cycle, [0, 1], have no bound: the window wraps around (0 is 1)."""
    flags = []
    for name, value, (low, high) in zip(problem.variable_names(), x, problem.bounds,
                                        strict=True):
        if name.endswith(("_engage", "_release")) and (low, high) == (0.0, 1.0):
            continue  # a cycle fraction on the whole cycle: a circle, no end
        width = high - low
        if value - low <= tolerance * width:
            flags.append(f"{name} at its lower bound {low:.4g}")
        elif high - value <= tolerance * width:
            flags.append(f"{name} at its upper bound {high:.4g}")
    return flags


def _checkpoint(directory: Path | None, name: str) -> Path | None:
    return None if directory is None else directory / name


def optimize_springs(design: Design | None = None,
                     settings: OptimizeSettings | None = None, *,
                     gaits: list[GaitCycle] | None = None,
                     checkpoint_dir: str | Path | None = None, resume: bool = False,
                     progress: Progress | None = None) -> SpringOptimization:
    """Optimise springs for a design: every pair, the best one, references, a Pareto front.

    Parameters
    ----------
    design : Design, optional
        The base design (default: the bundled defaults). Its springs are ignored.
    settings : OptimizeSettings, optional
        Every option (default: energy, links 3-4, linear, seed 0).
    gaits : list of GaitCycle, optional
        The cycles to optimise over; default the design's own cycle, or the robust cycles of
        ``settings.robust``.
    checkpoint_dir : str or Path, optional
        Folder for a checkpoint after every generation of every search.
    resume : bool
        Continue each search from its checkpoint where one exists.
    progress : callable, optional
        ``progress(phase, generation, generations)`` after every generation.

    Returns
    -------
    SpringOptimization

    Raises
    ------
    OptimizationError
        On settings that cannot be run or a checkpoint of another problem.
    """
    design = design or Design()
    settings = settings or OptimizeSettings()
    directory = Path(checkpoint_dir) if checkpoint_dir is not None else None
    if gaits is None:
        robust_cycles = default_cycles(design, settings.robust)
        gaits = robust_cycles or [design.gait.load()]
    runs = []
    for group in settings.groups:
        name = "+".join(group)
        problem = SpringProblem(design, [settings.slot(design, p) for p in group],
                                cycles=gaits, aggregate=settings.aggregate,
                                limits=settings.limits)
        path = _checkpoint(directory, f"de_{name}_{settings.objective}.npz")

        def tick(generation: int, best: float, _name: str = name) -> None:
            if progress is not None:
                progress(f"search {_name}", generation, settings.generations)

        result = optimize_single(problem, settings.objective, seed=settings.seed,
                                 generations=settings.generations,
                                 population=settings.population, checkpoint=path,
                                 resume=resume and path is not None and path.exists(),
                                 progress=tick)
        runs.append(PairRun(name=name, problem=problem, result=result))
    feasible = [r for r in runs if r.result.feasible] or runs
    best = min(feasible, key=lambda r: float(r.result.values[0]))
    gait = gaits[0]
    no_spring = simulate(design.with_springs(), gait)
    seed_spring = simulate(design.with_springs(SEED_REFERENCE), gait)
    optimum = simulate(best.result.best_design, gait)
    pareto_path = _checkpoint(directory, f"pareto_{best.name}.npz")

    def tick_pareto(generation: int, best_value: float) -> None:
        if progress is not None:
            progress(f"Pareto front {best.name}", generation, settings.generations)

    searched = optimize_pareto(best.problem, settings.pareto, seed=settings.seed,
                               generations=settings.generations,
                               population=settings.pareto_population, checkpoint=pareto_path,
                               resume=resume and pareto_path is not None and pareto_path.exists(),
                               progress=tick_pareto)
    front = with_optimum(searched, best.result)
    return SpringOptimization(design=design, settings=settings, runs=tuple(runs), best=best,
                              cycles=len(gaits) if settings.robust else 1,
                              no_spring=no_spring, seed_spring=seed_spring, optimum=optimum,
                              pareto=front)


__all__ = ["SEED_REFERENCE", "OptimizeSettings", "PairRun", "SpringOptimization", "at_bounds",
           "dominated_by", "optimize_springs", "with_optimum"]
