"""Robust designs over a set of gait cycles: the aggregates and :class:`CycleSetProblem`.

A trial set gives many cycles (trials, sides, speeds, people). A design is judged on each
cycle by that cycle's own problem (:class:`~ankleopt.optimize.problem.SpringProblem` or
:class:`~ankleopt.optimize.codesign.CoDesignProblem` built on it), and over the set by:

objective
    aggregated over the cycles (:func:`aggregate`): ``mean``, ``worst`` (the largest) or
    ``cvar`` — the conditional value at risk, the mean of the worst ``alpha`` share of the
    cycles (alpha = 0.2: the worst fifth; with ``alpha * c`` not a whole number the boundary
    cycle counts by its fraction, so alpha = 1 is the mean and alpha -> 0 the worst);
constraints
    the worst over the cycles: a design must meet every limit on **every** cycle (a
    prosthesis cannot exceed its motor's rating on a fast stride because the slow ones are
    fine).

Evaluating a generation is a set of independent tasks, each one group of cycles × one chunk of
designs, mapped by :class:`ankleopt.parallel.TaskPool` (serially or on Dask); the per-cycle
problems (their baselines and spring bases, built once) are shared with the workers once.
Every design's numbers on a cycle depend only on that design and that cycle — not on which
other designs or cycles share its task — and the results are assembled in cycle order, so the
result is the same bit for bit whatever the scheduler and the number of workers.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ankleopt.errors import OptimizationError
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.problem import Evaluation, SpringProblem
from ankleopt.optimize.search import SearchProblem
from ankleopt.parallel import Shared, TaskPool, chunks
from ankleopt.simulation import Design

Array = NDArray[np.float64]
Aggregate = Literal["mean", "worst", "cvar"]
#: The aggregates over cycles.
AGGREGATES = ("mean", "worst", "cvar")
#: Constraint-detail quantities whose worst case is the smallest (the rest: the largest).
LOWER_IS_WORSE = ("spring_length", "ankle_work", "transmission_angle", "singularity_distance")
#: Design-cycle pairs per task of the spring fast path: ~1e5 designs x samples per ms on one
#: core, so 2e4 pairs of a 1000-sample cycle are ~100 ms, enough to pay for a task's overhead.
SPRING_TASK_SIZE = 20_000
#: The co-design's candidates cost far more each (a full-chain solve on its 250-sample grid
#: and a drive law per design: ~0.3-0.7 ms per design and cycle on one core).
CODESIGN_TASK_SIZE = 150


def check_aggregate(how: str, alpha: float = 0.2) -> None:
    """A :class:`OptimizationError` naming a bad aggregate or CVaR share."""
    if how not in AGGREGATES:
        raise OptimizationError(f"aggregate {how!r} is not one of {', '.join(AGGREGATES)}")
    if not (isinstance(alpha, int | float) and math.isfinite(alpha) and 0.0 < alpha <= 1.0):
        raise OptimizationError(f"cvar_alpha = {alpha!r} must be within (0, 1] (the share "
                                f"of the worst cycles averaged)")


def aggregate(values: Array, how: str = "mean", alpha: float = 0.2) -> Array:
    """Aggregate per-cycle values (m, c) (or one design's (c,)) over the cycles.

    Parameters
    ----------
    values : array (m, c) or (c,)
        A minimised quantity per design and cycle, in its own unit.
    how : {"mean", "worst", "cvar"}
        The mean, the largest, or the mean of the largest ``alpha`` share: with the values
        sorted from the largest, ``sum_i w_i v_(i) / (alpha c)``, ``w_i = clip(alpha c - i, 0,
        1)`` for ``i = 0 .. c-1`` (the empirical distribution's conditional value at risk).
    alpha : float
        The share of the worst cycles of ``cvar``, in (0, 1].

    Returns
    -------
    array (m,) or float, in the values' unit.
    """
    check_aggregate(how, alpha)
    v = np.asarray(values, dtype=float)
    if v.shape[-1] == 0:
        raise OptimizationError("aggregate over no cycles")
    if how == "mean":
        return np.mean(v, axis=-1)
    if how == "worst":
        return np.max(v, axis=-1)
    count = v.shape[-1]
    ordered = -np.sort(-v, axis=-1)
    weights = np.clip(alpha * count - np.arange(count), 0.0, 1.0)
    return np.sum(ordered * weights, axis=-1) / np.sum(weights)


@dataclass(frozen=True)
class CycleSetEvaluation(Evaluation):
    """An :class:`Evaluation` over cycles that knows, per constraint and design, the cycle
    where it is worst: its violations name that cycle and that cycle's own limit (a limit
    such as the net ankle work differs from cycle to cycle)."""

    worst_cycle: dict[str, NDArray[np.intp]] = field(default_factory=dict)
    labels: tuple[str, ...] = ()
    cycle_limits: tuple[dict[str, float], ...] = ()

    def violations(self, index: int, design_limits: dict[str, float]) -> list[str]:
        out = []
        for key in self.constraints:
            if self.constraints[key][index] <= 0:
                continue
            j = int(self.worst_cycle[key][index])
            limits = {**design_limits, **self.cycle_limits[j]}
            single = Evaluation(objectives={}, per_cycle={},
                                constraints={key: self.constraints[key][index:index + 1]},
                                details={key: self.details[key][index:index + 1]})
            out += [f"{text} (cycle {self.labels[j]})" for text in single.violations(0, limits)]
        return out


def _samples(problem: Any) -> int:
    """Samples per cycle of a per-cycle problem (its grid), for sizing tasks."""
    cycles = getattr(problem, "cycles", None)
    if cycles:
        return int(sum(c.stroke.size for c in cycles))
    gait = getattr(problem, "gait", None)
    return int(gait.samples) if gait is not None else 1000


def plan_tasks(designs: int, cycles: int, task_size: int) -> list[tuple[slice, slice]]:
    """The tasks of one evaluation: (cycles, designs) slices, each about ``task_size`` pairs.

    With at least ``task_size`` designs, one cycle and a chunk of designs per task; with
    fewer, every design and a group of consecutive cycles. Depends only on the sizes.
    """
    task_size = max(1, int(task_size))
    if designs >= task_size:
        return [(slice(j, j + 1), part) for j in range(cycles)
                for part in chunks(designs, task_size)]
    group = max(1, task_size // max(designs, 1))
    return [(part, slice(0, designs)) for part in chunks(cycles, group)]


def evaluate_task(problems: Sequence[SearchProblem], item: tuple[slice, Array]
                  ) -> list[Evaluation]:
    """One task: designs ``x`` on each cycle of a group (module level: the workers import it)."""
    group, x = item
    # without its per-cycle copy of the objectives (a one-cycle problem's are the same
    # numbers): less to send back and unpickle
    return [replace(problems[j].evaluate(x), per_cycle={})
            for j in range(group.start, group.stop)]


class CycleSetProblem:
    """A design problem over many gait cycles, one per-cycle problem each (a SearchProblem).

    Parameters
    ----------
    problems : sequence of SearchProblem
        One per cycle, the same variables and bounds; the first gives the design of a vector.
    labels : sequence of str
        A unique name per cycle.
    aggregate : {"mean", "worst", "cvar"}
        How the objectives are aggregated (:func:`aggregate`); constraints are always the
        worst over the cycles.
    cvar_alpha : float
        The share of the worst cycles of ``cvar``.
    pool : TaskPool, optional
        Where the tasks run (default: in this process, no Dask).
    task_size : int, optional
        Design-cycle pairs per task (default about 100 ms of work: :data:`SPRING_TASK_SIZE`
        per 1000 samples for spring problems, :data:`CODESIGN_TASK_SIZE` for the co-design).
    """

    def __init__(self, problems: Sequence[SearchProblem], labels: Sequence[str], *,
                 aggregate: str = "mean", cvar_alpha: float = 0.2,
                 pool: TaskPool | None = None, task_size: int | None = None) -> None:
        check_aggregate(aggregate, cvar_alpha)
        if not problems:
            raise OptimizationError("a cycle set needs at least one cycle")
        if len(labels) != len(problems) or len(set(labels)) != len(labels):
            raise OptimizationError(f"{len(labels)} labels for {len(problems)} cycles: give "
                                    f"one unique label per cycle")
        first = problems[0]
        for label, problem in zip(labels, problems, strict=True):
            if (problem.variable_names() != first.variable_names()
                    or list(problem.bounds) != list(first.bounds)):
                raise OptimizationError(f"cycle {label!r}: its problem's variables or bounds "
                                        f"differ from the first cycle's")
        self.problems = tuple(problems)
        self.labels = tuple(labels)
        self.aggregate = aggregate
        self.cvar_alpha = float(cvar_alpha)
        self.pool = pool
        if task_size is None:  # about 100 ms of work per task
            task_size = (max(1, int(SPRING_TASK_SIZE * 1000 / max(_samples(first), 1)))
                         if isinstance(first, SpringProblem) else CODESIGN_TASK_SIZE)
        self.task_size = int(task_size)
        self._shared: Shared[Any] | None = None

    # -- the SearchProblem protocol -----------------------------------------------------------
    @property
    def bounds(self) -> list[tuple[float, float]]:
        return list(self.problems[0].bounds)

    @property
    def dimension(self) -> int:
        return self.problems[0].dimension

    @property
    def design_limits(self) -> dict[str, float]:
        return self.problems[0].design_limits

    def variable_names(self) -> list[str]:
        return self.problems[0].variable_names()

    def reference_vector(self) -> Array:
        return self.problems[0].reference_vector()

    def design_for(self, x: Array) -> Design:
        return self.problems[0].design_for(x)

    def fingerprint(self) -> str:
        text = json.dumps({"cycles": [p.fingerprint() for p in self.problems],
                           "labels": list(self.labels), "aggregate": self.aggregate,
                           "cvar_alpha": self.cvar_alpha})
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    # -- evaluation ---------------------------------------------------------------------------
    def _run(self, items: list[tuple[slice, Array]]) -> list[list[Evaluation]]:
        pool = self.pool
        if pool is None or pool.is_serial:
            return [evaluate_task(self.problems, item) for item in items]
        if self._shared is None or self._shared.session != pool.session:
            self._shared = pool.share(self.problems)  # once per pool, not per generation
        return pool.map(evaluate_task, items, self._shared)

    def per_cycle(self, x: Array) -> list[Evaluation]:
        """Each cycle's own evaluation of designs ``x`` (m, d), in cycle order."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        m, count = x.shape[0], len(self.problems)
        plan = plan_tasks(m, count, self.task_size)
        results = self._run([(group, x[designs]) for group, designs in plan])
        parts: list[list[tuple[slice, Evaluation]]] = [[] for _ in range(count)]
        for (group, designs), evaluations in zip(plan, results, strict=True):
            for j, evaluation in zip(range(group.start, group.stop), evaluations, strict=True):
                parts[j].append((designs, evaluation))
        out = []
        for pieces in parts:
            if len(pieces) == 1:
                out.append(pieces[0][1])
                continue
            join = {field: {key: np.concatenate([getattr(e, field)[key] for _, e in pieces])
                            for key in getattr(pieces[0][1], field)}
                    for field in ("objectives", "per_cycle", "constraints", "details")}
            out.append(Evaluation(**join))
        return out

    def evaluate(self, x: Array) -> Evaluation:
        """Objectives aggregated over the cycles, constraints the worst over them.

        ``per_cycle`` holds each objective per design and cycle (m, c); ``details`` the raw
        quantity of each constraint on the cycle where that constraint is worst.
        """
        x = np.atleast_2d(np.asarray(x, dtype=float))
        cycles = self.per_cycle(x)
        per_cycle = {name: np.column_stack([e.objectives[name] for e in cycles])
                     for name in OBJECTIVES}
        objectives = {name: aggregate(values, self.aggregate, self.cvar_alpha)
                      for name, values in per_cycle.items()}
        rows = np.arange(x.shape[0])
        constraints, details, where = {}, {}, {}
        for key in cycles[0].constraints:
            stacked = np.column_stack([e.constraints[key] for e in cycles])
            worst = np.argmax(stacked, axis=1)
            where[key] = worst
            constraints[key] = stacked[rows, worst]
            if key in cycles[0].details:
                details[key] = np.column_stack([e.details[key] for e in cycles])[rows, worst]
        for key in cycles[0].details:
            if key not in details:
                stacked = np.column_stack([e.details[key] for e in cycles])
                details[key] = (stacked.min(axis=1) if key in LOWER_IS_WORSE
                                else stacked.max(axis=1))
        return CycleSetEvaluation(objectives=objectives, per_cycle=per_cycle,
                                  constraints=constraints, details=details, worst_cycle=where,
                                  labels=self.labels,
                                  cycle_limits=tuple(p.design_limits for p in self.problems))


__all__ = ["AGGREGATES", "CODESIGN_TASK_SIZE", "SPRING_TASK_SIZE", "CycleSetEvaluation",
           "CycleSetProblem",
           "aggregate", "check_aggregate", "evaluate_task", "plan_tasks"]
