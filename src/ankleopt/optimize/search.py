"""Search: scipy's differential evolution for one objective, pymoo's NSGA-II for a front.

Both are seeded, checkpoint every generation (as data, :mod:`ankleopt.optimize.checkpoint`)
and resume exactly, from any generation and from a finished run.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray
from pymoo.core.problem import Problem

from ankleopt.errors import OptimizationError
from ankleopt.optimize.checkpoint import load_checkpoint, save_checkpoint
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.problem import Evaluation
from ankleopt.simulation import Design

Array = NDArray[np.float64]


class SearchProblem(Protocol):
    """What the searches need of a problem: :class:`~ankleopt.optimize.problem.SearchProblem`
    (springs on a fixed trajectory and drive) and
    :class:`~ankleopt.optimize.codesign.CoDesignProblem` (springs, trajectory and drive)."""

    @property
    def bounds(self) -> list[tuple[float, float]]: ...
    @property
    def dimension(self) -> int: ...
    @property
    def design_limits(self) -> dict[str, float]: ...
    def evaluate(self, x: Array) -> Evaluation: ...
    def fingerprint(self) -> str: ...
    def reference_vector(self) -> Array: ...
    def variable_names(self) -> list[str]: ...
    def design_for(self, x: Array) -> Design: ...

@dataclass(frozen=True)
class OptimizationResult:
    """The outcome of an optimisation.

    Attributes
    ----------
    problem
        The :class:`SearchProblem`.
    objectives
        The objective name(s) minimised.
    x
        Best design vector (d,) (single objective) or the Pareto set (p, d).
    values
        Objective values: (k,) for the best design, or (p, k) for the front.
    feasible
        Whether the best design (or each front member) meets every limit.
    violations
        Violated limits of the best design (empty when feasible).
    generations, evaluations
        Generations run and designs evaluated (including a resumed part).
    history
        Best penalised objective after each generation (single objective).
    seed
        The random seed.
    """

    problem: SearchProblem
    objectives: tuple[str, ...]
    x: Array
    values: Array
    feasible: Any
    violations: list[str]
    generations: int
    evaluations: int
    history: list[float] = field(default_factory=list)
    seed: int = 0

    @property
    def best_design(self) -> Design:
        x = self.x if self.x.ndim == 1 else self.x[0]
        return self.problem.design_for(x)


def _penalised(problem: SearchProblem, objective: str, scale: float
               ) -> Callable[[Array], Array]:
    def func(x_columns: Array) -> Array:  # scipy's vectorised layout: (d, S)
        evaluation = problem.evaluate(x_columns.T)
        value = evaluation.objectives[objective]
        violation = sum(np.maximum(g, 0.0) for g in evaluation.constraints.values())
        return value + 1e3 * scale * np.asarray(violation)

    return func


def _de_state(solver: Any, rng: np.random.Generator, meta: dict[str, Any]
              ) -> tuple[dict[str, Any], dict[str, Array]]:
    """The checkpoint of differential evolution: the population in both scalings, its
    energies, the index array the mutation shuffles, and the generator's state."""
    return ({**meta, "rng_state": rng.bit_generator.state},
            {"population": solver._scale_parameters(solver.population),
             "unit_population": solver.population.copy(),
             "energies": np.array(solver.population_energies),
             "random_index": solver._random_population_index.copy()})


def optimize_single(problem: SearchProblem, objective: str = "energy", *, seed: int = 0,
                    generations: int = 60, population: int = 12, tolerance: float = 1e-7,
                    checkpoint: str | Path | None = None, resume: bool = False,
                    progress: Callable[[int, float], None] | None = None,
                    stop_after: int | None = None, x0: Array | None = None
                    ) -> OptimizationResult:
    """Minimise one objective with scipy's differential evolution (vectorised, seeded).

    Constraints enter as a penalty ``1e3 * |objective of no spring| * sum(max(g, 0))`` on the
    normalised constraint values ``g``, so any violation costs far more than any gain.

    Parameters
    ----------
    problem, objective
        What to minimise (a key of :data:`OBJECTIVES`).
    seed
        Random seed: the same seed gives the same result.
    generations, population
        DE's ``maxiter`` and ``popsize`` (population = popsize x dimension).
    tolerance
        DE's relative convergence tolerance.
    checkpoint
        ``.npz`` file written atomically after every generation
        (:mod:`ankleopt.optimize.checkpoint`), and once more, marked finished, at the end.
    resume
        Continue from ``checkpoint``: the result equals the uninterrupted run's, bit for bit;
        a finished checkpoint is returned as it is, without further generations.
    progress
        Called with (generation, best value) after every generation.
    stop_after
        Stop after this many generations in this call (simulates an interruption; tests).
    x0
        A design vector (d,) put into the initial population (scipy's ``x0``: it replaces its
        first member), e.g. a known optimum the search must then do at least as well as.
    """
    # The solver class rather than differential_evolution(): resuming exactly needs state
    # the callback does not see (the index array its mutation shuffles in place).
    from scipy.optimize._differentialevolution import DifferentialEvolutionSolver

    if objective not in OBJECTIVES:
        raise OptimizationError(f"objective {objective!r} is not one of {sorted(OBJECTIVES)}")
    fingerprint = problem.fingerprint() + f"-{objective}-{seed}-{population}-{tolerance}"
    if x0 is not None:
        x0 = np.asarray(x0, dtype=float)
        fingerprint += "-x0-" + hashlib.sha256(x0.tobytes()).hexdigest()[:16]
    rng = np.random.default_rng(seed)
    init: Any = "latinhypercube"
    done, history, evaluations = 0, [], 0
    saved: dict[str, Array] = {}
    if resume:
        if checkpoint is None:
            raise OptimizationError("resume needs a checkpoint file")
        meta, saved = load_checkpoint(checkpoint, kind="de", fingerprint=fingerprint)
        done, history = int(meta["generations"]), [float(v) for v in meta["history"]]
        evaluations = int(meta["evaluations"])
        if meta["finished"] or done >= generations:
            return _single_result(problem, objective, saved["population"][0], done,
                                  evaluations, history, seed)
        init = saved["population"]
        rng.bit_generator.state = meta["rng_state"]
    baseline = problem.evaluate(problem.reference_vector())
    scale = float(abs(baseline.objectives[objective][0])) or 1.0
    func = _penalised(problem, objective, scale)
    counter = {"generation": done, "evaluations": evaluations}

    def counted(x_columns: Array) -> Array:  # nfev counts calls when vectorised, not designs
        counter["evaluations"] += x_columns.shape[1]
        return func(x_columns)

    def state(finished: bool) -> None:
        if checkpoint is not None:
            meta, arrays = _de_state(solver, rng, {
                "generations": counter["generation"], "history": list(history),
                "evaluations": counter["evaluations"], "finished": finished})
            save_checkpoint(checkpoint, kind="de", fingerprint=fingerprint, meta=meta,
                            arrays=arrays)

    def callback(intermediate_result: Any) -> bool:
        counter["generation"] += 1
        history.append(float(intermediate_result.fun))
        state(finished=False)
        if progress:
            progress(counter["generation"], float(intermediate_result.fun))
        return stop_after is not None and counter["generation"] - done >= stop_after

    with DifferentialEvolutionSolver(counted, problem.bounds, rng=rng,
                                     maxiter=generations - done, popsize=population,
                                     tol=tolerance, init=init, polish=False, vectorized=True,
                                     updating="deferred", callback=callback,
                                     x0=None if resume else x0) as solver:
        if resume:  # the exact state, not a re-evaluated copy of the population
            solver.population = np.array(saved["unit_population"])
            solver.population_energies = np.array(saved["energies"])
            solver._random_population_index = np.array(saved["random_index"])
        result = solver.solve()
        interrupted = stop_after is not None and counter["generation"] - done >= stop_after
        if not interrupted or counter["generation"] >= generations:
            state(finished=True)
    return _single_result(problem, objective, np.asarray(result.x), counter["generation"],
                          counter["evaluations"], history, seed)


def _single_result(problem: SearchProblem, objective: str, x: Array, generations: int,
                   evaluations: int, history: list[float], seed: int) -> OptimizationResult:
    evaluation = problem.evaluate(x)
    feasible = bool(evaluation.feasible[0])
    return OptimizationResult(problem=problem, objectives=(objective,), x=np.asarray(x),
                              values=np.array([evaluation.objectives[objective][0]]),
                              feasible=feasible,
                              violations=evaluation.violations(0, problem.design_limits),
                              generations=generations, evaluations=evaluations,
                              history=list(history), seed=seed)


#: Per-individual data of pymoo's NSGA-II kept in a checkpoint (besides X, F, G, CV).
_INDIVIDUAL_DATA = ("n_gen", "n_iter", "rank", "crowding")


def _population_arrays(prefix: str, population: Any) -> dict[str, Array]:
    arrays = {f"{prefix}_{key}": np.asarray(population.get(key), dtype=float)
              for key in ("X", "F", "G", "CV")}
    for key in _INDIVIDUAL_DATA:
        arrays[f"{prefix}_{key}"] = np.asarray([ind.data.get(key, np.nan) for ind in population],
                                               dtype=float)
    return arrays


def _population_from(prefix: str, arrays: dict[str, Array]) -> Any:
    from pymoo.core.population import Population

    population = Population.new(X=arrays[f"{prefix}_X"], F=arrays[f"{prefix}_F"],
                                G=arrays[f"{prefix}_G"], CV=arrays[f"{prefix}_CV"])
    for i, ind in enumerate(population):
        ind.evaluated = {"F", "G", "H", "CV"}
        for key in _INDIVIDUAL_DATA:
            value = float(arrays[f"{prefix}_{key}"][i])
            if not np.isnan(value):
                ind.data[key] = int(value) if key in ("n_gen", "n_iter", "rank") else value
    return population


def _nsga2(problem: SearchProblem, objectives: tuple[str, ...], seed: int, population: int,
           generations: int) -> Any:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.termination import get_termination

    algorithm = NSGA2(pop_size=population)
    algorithm.setup(PymooAdapter(problem, objectives),
                    termination=get_termination("n_gen", generations), seed=seed,
                    verbose=False)
    return algorithm


def optimize_pareto(problem: SearchProblem, objectives: Sequence[str], *, seed: int = 0,
                    generations: int = 60, population: int = 60,
                    checkpoint: str | Path | None = None, resume: bool = False,
                    progress: Callable[[int, float], None] | None = None,
                    stop_after: int | None = None) -> OptimizationResult:
    """A Pareto front of several objectives with pymoo's NSGA-II (constraints native).

    Checkpoints (:mod:`ankleopt.optimize.checkpoint`) hold the population, the current front,
    the counters and the generator's state after every generation, so a resumed run
    continues exactly, bit for bit.
    """
    import time

    objectives = tuple(objectives)
    unknown = [o for o in objectives if o not in OBJECTIVES]
    if unknown or len(objectives) < 2:
        raise OptimizationError(f"a Pareto front needs two or more objectives of "
                                f"{sorted(OBJECTIVES)}, got {list(objectives)}")
    fingerprint = problem.fingerprint() + f"-{'-'.join(objectives)}-{seed}-{population}"
    algorithm = _nsga2(problem, objectives, seed, population, generations)
    if resume:
        if checkpoint is None:
            raise OptimizationError("resume needs a checkpoint file")
        meta, saved = load_checkpoint(checkpoint, kind="nsga2", fingerprint=fingerprint)
        algorithm.start_time = time.time()
        algorithm.pop = _population_from("pop", saved)
        algorithm.opt = _population_from("opt", saved)
        algorithm.n_iter = int(meta["n_iter"])
        algorithm.evaluator.n_eval = int(meta["evaluations"])
        algorithm.random_state.bit_generator.state = meta["rng_state"]
        algorithm.is_initialized = True
        algorithm.termination.update(algorithm)  # its progress is state of its own
    steps = 0
    while algorithm.has_next():
        algorithm.next()
        steps += 1
        if checkpoint is not None:
            save_checkpoint(checkpoint, kind="nsga2", fingerprint=fingerprint,
                            meta={"n_iter": int(algorithm.n_iter),
                                  "generations": int(algorithm.n_iter - 1),
                                  "evaluations": int(algorithm.evaluator.n_eval),
                                  "rng_state": algorithm.random_state.bit_generator.state,
                                  "finished": not algorithm.has_next()},
                            arrays={**_population_arrays("pop", algorithm.pop),
                                    **_population_arrays("opt", algorithm.opt)})
        if progress:
            best = algorithm.opt.get("F")
            progress(int(algorithm.n_iter - 1), float(np.min(best[:, 0])))
        if stop_after is not None and steps >= stop_after:
            break
    front = algorithm.opt
    x = np.asarray(front.get("X"), dtype=float)
    order = np.argsort(front.get("F")[:, 0], kind="stable")
    x = x[order]
    evaluation = problem.evaluate(x)
    values = np.column_stack([evaluation.objectives[o] for o in objectives])
    return OptimizationResult(problem=problem, objectives=objectives, x=x, values=values,
                              feasible=evaluation.feasible,
                              violations=evaluation.violations(0, problem.design_limits),
                              generations=int(algorithm.n_iter - 1),
                              evaluations=int(algorithm.evaluator.n_eval), seed=seed)


class PymooAdapter(Problem):
    """pymoo's vectorised view of a :class:`SearchProblem`: objectives F, constraints G <= 0."""

    def __init__(self, problem: SearchProblem, objectives: tuple[str, ...]) -> None:
        bounds = np.array(problem.bounds)
        n_constraints = len(problem.evaluate(bounds.mean(axis=1)).constraints)
        super().__init__(n_var=problem.dimension, n_obj=len(objectives),
                         n_ieq_constr=n_constraints, xl=bounds[:, 0], xu=bounds[:, 1])
        self.spring_problem = problem
        self.objective_names = objectives

    def _evaluate(self, x: Array, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        evaluation = self.spring_problem.evaluate(x)
        out["F"] = np.column_stack([evaluation.objectives[o] for o in self.objective_names])
        out["G"] = np.column_stack(list(evaluation.constraints.values()))




__all__ = ["OptimizationResult", "PymooAdapter", "optimize_pareto", "optimize_single"]
