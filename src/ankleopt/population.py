"""A design over a population of gait cycles: :func:`run_population`, what ``ankleopt
population`` runs.

Every cycle of a :class:`~ankleopt.trials.TrialSet` is simulated for each **case**: the design
as given (when it has springs), the same design with **no spring**, and with the **seed**'s
spring (k = 1000 N/m between links 3 and 4, :data:`ankleopt.study.SEED_STIFFNESS`). One row
per cycle and case (:func:`evaluate_cycle`, a pure function of the design and the cycle)
holds the electrical energy per stride (with the design's regeneration and with none), the
peak actuator force, the peak electrical power, every rating's margin, the task values and,
where the trial's speed is known, the energy per metre walked.

The rows are computed by a **map** over one task per cycle (every case's design and the
cycle, :data:`Task`): :func:`serial_map` by default, or any ``mapper(function, tasks) ->
results`` in the same order (a Dask map, for instance: the task function
:func:`evaluate_task` and its arguments pickle). Results do not depend on the mapper.

Each cycle keeps its own body mass and height: the design's ``[subject] body_mass_kg`` is not
applied (it would make every subject one mass), and its ``height_m`` only fills in for a cycle
whose data give none. A cycle that cannot be simulated (a profile the linkage cannot follow,
say) is a row with its ``error`` and no numbers: it is reported, never dropped.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, TypeVar

from ankleopt.errors import AnkleoptError
from ankleopt.parallel import TaskPool, check_scheduler
from ankleopt.simulation import Design, simulate
from ankleopt.springs import Spring
from ankleopt.study import SEED_PAIR, SEED_STIFFNESS
from ankleopt.trials import TrialCycle, TrialError, TrialSet

__all__ = [
    "CASES",
    "METRICS",
    "RATINGS",
    "PopulationResult",
    "Task",
    "case_designs",
    "evaluate_cycle",
    "evaluate_task",
    "population_summary",
    "run_population",
    "serial_map",
]

T = TypeVar("T")
R = TypeVar("R")
Mapper = Callable[[Callable[[T], R], Sequence[T]], Sequence[R]]

#: The cases, in report order.
CASES = ("design", "no_spring", "seed")

#: The ratings whose margins are reported (``SimulationResult.summary()['ratings']``).
RATINGS = ("peak_current", "bus_voltage", "motor_speed", "winding_temperature", "rms_current")

#: The numeric columns of a row, with their units in the names.
METRICS = (
    "electrical_energy_per_stride_J",
    "electrical_energy_per_stride_no_regeneration_J",
    "electrical_energy_per_metre_J_per_m",
    "peak_abs_actuator_force_N",
    "peak_actuator_power_W",
    "peak_electrical_power_W",
    "peak_motor_current_A",
    "rms_motor_current_A",
    "peak_motor_voltage_V",
    *(f"{name}_margin_pct" for name in RATINGS),
    "min_rating_margin_pct",
    "min_transmission_angle_rad",
    "min_singularity_distance_m",
    "ankle_band_worst_deviation_rad",
    "net_ankle_work_J",
    "data_net_ankle_work_J",
)

#: The columns that identify a row.
KEYS = ("cycle", "trial", "side", "cycle_number", "case", "speed_m_s", "period_s",
        "body_mass_kg", "toe_off_pct")


def case_designs(design: Design) -> tuple[tuple[str, Design], ...]:
    """The cases' designs: the design itself (only when it has springs: without, it is the
    no-spring case), no spring, the seed's spring (its other springs removed)."""
    cases = []
    if design.springs:
        cases.append(("design", design))
    cases.append(("no_spring", replace(design, springs=())))
    cases.append(("seed", replace(design, springs=(Spring(pair=SEED_PAIR,
                                                          stiffness=SEED_STIFFNESS),))))
    return tuple(cases)


def _finite(value: Any) -> float:
    return float(value) if value is not None and math.isfinite(value) else math.nan


def evaluate_cycle(design: Design, cycle: TrialCycle, *, case: str = "design"
                   ) -> dict[str, Any]:
    """One row: ``design`` simulated on one cycle (pure: the same inputs give the same row).

    Parameters
    ----------
    design : Design
        Its ``body_mass`` is not applied (the cycle's own is); its ``height`` only when the
        cycle has none.
    cycle : TrialCycle
    case : str
        The case's name, written in the row.

    Returns
    -------
    dict
        :data:`KEYS`, :data:`METRICS` (SI, units in the names; NaN where not defined),
        ``feasible`` (no deciding rating exceeded), ``limits_exceeded`` (text), ``warnings``
        (their names, ``;``-separated) and ``error`` (empty, or why the cycle could not be
        simulated: then every metric is NaN).
    """
    gait = cycle.gait
    row: dict[str, Any] = {
        "cycle": cycle.label, "trial": cycle.trial, "side": cycle.side,
        "cycle_number": cycle.cycle, "case": case,
        "speed_m_s": math.nan if cycle.speed is None else float(cycle.speed),
        "period_s": float(gait.period), "body_mass_kg": float(gait.body_mass),
        "toe_off_pct": 100.0 * float(gait.toe_off_fraction)}
    own = replace(design, body_mass=None,
                  height=design.height if gait.height is None else None)
    try:
        summary = simulate(own, gait).summary()
    except AnkleoptError as exc:
        row.update({name: math.nan for name in METRICS})
        row.update(feasible=False, limits_exceeded="", warnings="", error=str(exc))
        return row
    for name in METRICS[:9]:
        if name in summary:
            row[name] = _finite(summary[name])
    distance = row["speed_m_s"] * row["period_s"]
    row["electrical_energy_per_metre_J_per_m"] = (
        row["electrical_energy_per_stride_J"] / distance if distance > 0 else math.nan)
    ratings = {r["name"]: r for r in summary["ratings"]}
    for name in RATINGS:
        row[f"{name}_margin_pct"] = _finite(ratings[name]["margin_pct"]) if name in ratings \
            else math.nan
    deciding = [_finite(r["margin_pct"]) for r in summary["ratings"] if r["decides"]]
    row["min_rating_margin_pct"] = min(deciding) if deciding else math.nan
    for name in METRICS[-5:]:
        row[name] = _finite(summary[name])
    row["feasible"] = not any(r["exceeded"] for r in summary["ratings"] if r["decides"])
    row["limits_exceeded"] = "; ".join(summary["motor_limits_exceeded"])
    row["warnings"] = ";".join(w["name"] for w in summary["warnings"])
    row["error"] = ""
    return row


#: One task of the map: every case's ``(name, design)`` and one cycle.
Task = tuple[tuple[tuple[str, Design], ...], TrialCycle]


def evaluate_task(task: Task) -> list[dict[str, Any]]:
    """:func:`evaluate_cycle` for every case on one cycle (what a map runs): one task per
    cycle, so a worker receives each cycle once and a task lasts every case's simulation."""
    cases, cycle = task
    return [evaluate_cycle(design, cycle, case=name) for name, design in cases]


def _evaluate_shared(cases: Any, cycle: TrialCycle) -> list[dict[str, Any]]:
    """:func:`evaluate_task` with the cases sent to the worker once (a pool's shared data)."""
    return evaluate_task((cases, cycle))


def serial_map(function: Callable[[T], R], items: Sequence[T]) -> list[R]:
    """The serial map: ``[function(item) for item in items]``."""
    return [function(item) for item in items]


@dataclass(frozen=True)
class PopulationResult:
    """Every cycle of a trial set under every case.

    Attributes
    ----------
    rows : tuple of dict
        One per cycle and case, cycles in the set's order, cases in :data:`CASES` order
        (:func:`evaluate_cycle`).
    cases : tuple of str
        The cases run.
    trial_set : TrialSet
        The cycles, and the trials that could not be loaded.
    design : Design
        The design as given.
    """

    rows: tuple[dict[str, Any], ...]
    cases: tuple[str, ...]
    trial_set: TrialSet
    design: Design

    @property
    def load_errors(self) -> tuple[TrialError, ...]:
        """The trials (or sides) that could not be loaded."""
        return self.trial_set.errors

    @property
    def failures(self) -> tuple[dict[str, Any], ...]:
        """The rows whose cycle could not be simulated."""
        return tuple(r for r in self.rows if r["error"])

    def case_rows(self, case: str) -> tuple[dict[str, Any], ...]:
        """The rows of one case that were simulated, in cycle order."""
        if case not in self.cases:
            raise KeyError(f"no case {case!r}; cases: {', '.join(self.cases)}")
        return tuple(r for r in self.rows if r["case"] == case and not r["error"])

    def values(self, metric: str, case: str) -> list[float]:
        """One metric of one case over the cycles simulated [the metric's unit]."""
        return [float(r[metric]) for r in self.case_rows(case)]

    def worst(self, case: str, metric: str = "electrical_energy_per_stride_J", *,
              largest: bool = True) -> dict[str, Any] | None:
        """The row of the cycle with the largest (or smallest) finite ``metric``."""
        rows = [r for r in self.case_rows(case) if math.isfinite(r[metric])]
        if not rows:
            return None
        return (max if largest else min)(rows, key=lambda r: r[metric])


def run_population(trial_set: TrialSet, design: Design | None = None, *,
                   mapper: Mapper[Task, list[dict[str, Any]]] | None = None,
                   scheduler: str | None = "serial", workers: int | None = None
                   ) -> PopulationResult:
    """Simulate every cycle of ``trial_set`` for each case (see the module docstring).

    Parameters
    ----------
    trial_set : TrialSet
        From :func:`ankleopt.trials.load_trial_set`.
    design : Design, optional
        Default: the bundled defaults (no spring: then the cases are no spring and seed).
    mapper : callable, optional
        ``mapper(function, tasks) -> results``, in order (one task per cycle: :data:`Task`,
        :func:`evaluate_task`); default: by ``scheduler``.
    scheduler : str, optional
        Without ``mapper``: ``"serial"`` (default, :func:`serial_map`), ``"local"`` (an
        embedded Dask LocalCluster) or a scheduler's address (:class:`ankleopt.parallel.TaskPool`):
        the cases are sent to every worker once, each cycle is one task, and the rows come back
        in the set's order, the same bit for bit as the serial run's.
    workers : int, optional
        Worker processes of the local cluster (default: the cores).

    Returns
    -------
    PopulationResult
    """
    design = design or Design()
    cases = case_designs(design)
    tasks: list[Task] = [(cases, cycle) for cycle in trial_set.cycles]
    results: Sequence[list[dict[str, Any]]]
    if mapper is None and check_scheduler(scheduler) != "serial" and len(tasks) > 1:
        with TaskPool(scheduler, workers=workers) as pool:
            results = pool.map(_evaluate_shared, trial_set.cycles, pool.share(cases))
    else:
        results = (mapper or serial_map)(evaluate_task, tasks)
    if len(results) != len(tasks):
        raise AnkleoptError(f"the map returned {len(results)} results for {len(tasks)} tasks")
    rows = [row for result in results for row in result]
    return PopulationResult(rows=tuple(rows), cases=tuple(n for n, _ in cases),
                            trial_set=trial_set, design=design)


def _statistics(values: Sequence[float]) -> dict[str, float | int]:
    finite = sorted(v for v in values if math.isfinite(v))
    if not finite:
        return {"count": 0}
    n = len(finite)

    def quantile(q: float) -> float:
        position = q * (n - 1)
        low = math.floor(position)
        high = min(low + 1, n - 1)
        return finite[low] + (position - low) * (finite[high] - finite[low])

    return {"count": n, "min": finite[0], "median": quantile(0.5), "max": finite[-1],
            "mean": sum(finite) / n, "q25": quantile(0.25), "q75": quantile(0.75)}


#: What the summary names the worst cycle by: (metric, largest is worst).
WORST_BY: Mapping[str, tuple[str, bool]] = {
    "energy": ("electrical_energy_per_stride_J", True),
    "peak_force": ("peak_abs_actuator_force_N", True),
    "peak_electrical_power": ("peak_electrical_power_W", True),
    "rating_margin": ("min_rating_margin_pct", False),
}


def population_summary(result: PopulationResult, *, command: str = "") -> dict[str, Any]:
    """The numbers behind the report: per case, each metric's distribution and the worst
    cycle by energy, peak force, peak electrical power and smallest rating margin; the
    trials that failed to load and the cycles that failed to simulate."""
    from ankleopt._version import __version__

    cases: dict[str, Any] = {}
    for case in result.cases:
        rows = result.case_rows(case)
        worst = {}
        for key, (metric, largest) in WORST_BY.items():
            row = result.worst(case, metric, largest=largest)
            worst[key] = None if row is None else {"cycle": row["cycle"], metric: row[metric]}
        cases[case] = {
            "cycles": len(rows),
            "feasible_cycles": sum(bool(r["feasible"]) for r in rows),
            "statistics": {m: _statistics(result.values(m, case)) for m in METRICS},
            "worst": worst,
        }
    return {
        "ankleopt_version": __version__,
        "command": command,
        "trial_set": result.trial_set.source,
        "description": result.trial_set.description,
        "cycles": list(result.trial_set.labels),
        "cases": cases,
        "case_springs": {name: [s.label for s in d.springs]
                         for name, d in case_designs(result.design)},
        "load_errors": [{"trial": e.trial, "side": e.side, "file": e.file,
                         "message": e.message} for e in result.load_errors],
        "simulation_errors": [{"cycle": r["cycle"], "case": r["case"], "message": r["error"]}
                              for r in result.failures],
        "load_mode": result.design.load_mode.value,
    }
