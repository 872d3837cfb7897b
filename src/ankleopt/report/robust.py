"""The writer of ``ankleopt optimize --trials``: the robust design and its spread over the cycles.

It consumes a :class:`~ankleopt.optimize.robust_runner.RobustOptimization`; it computes
nothing. Writes ``best_design.toml`` (the robust optimum), ``single_trial_design.toml`` (the
optimum on the first cycle alone), ``per_cycle.csv``, ``spread.png/.svg``, ``robust.json`` and
``report.html``.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

import numpy as np

from ankleopt._version import __version__
from ankleopt.design_file import design_to_dict, write_design
from ankleopt.io.atomic import write_json, write_text
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.robust_runner import CYCLE_KEYS, RobustOptimization
from ankleopt.report import html
from ankleopt.report.plots.common import save_figure
from ankleopt.report.plots.robust import plot_spread

#: The per-cycle quantities in the report's table: summary key -> (heading, format).
SHOWN = {"electrical_energy_per_stride_J": ("energy per stride [J]", ".3f"),
         "peak_electrical_power_W": ("peak electrical power [W]", ".1f"),
         "rms_motor_current_A": ("RMS current [A]", ".2f"),
         "peak_motor_current_A": ("peak current [A]", ".1f")}


def robust_summary(result: RobustOptimization, *, command: str = "") -> dict[str, Any]:
    """Every number of the robust run (``robust.json``), SI, units in the keys."""
    s = result.settings
    key = OBJECTIVES[result.objective].summary_key
    best = result.best
    return {
        "ankleopt_version": __version__, "command": command, "kind": result.kind,
        "objective": result.objective, "objective_unit": OBJECTIVES[result.objective].unit,
        "aggregate": s.aggregate, "cvar_alpha": s.cvar_alpha, "aggregate_means": s.described,
        "constraints_mean": "every constrained limit met on every cycle (the worst cycle)",
        "scheduler": s.scheduler, "workers": result.workers,
        "trials": {"source": result.trials.source, "cycles": len(result.trials.labels),
                   "labels": list(result.trials.labels), "errors": list(result.trials.errors)},
        "single_trial_means": f"the optimum on the first cycle alone "
                              f"({result.trials.labels[0]})",
        "candidates": [{"name": c.name, "robust_value": c.value,
                        "single_trial_value_on_set": c.single_aggregate(result.objective),
                        "single_trial_value_on_first_cycle": float(c.single.values[0]),
                        "single_trial_violated_limits_on_set": c.single_violations,
                        "feasible": bool(c.robust.feasible),
                        "violated_limits": c.robust.violations,
                        "generations": c.robust.generations,
                        "evaluations": c.robust.evaluations,
                        "variables": dict(zip(c.problem.variable_names(),
                                              map(float, c.robust.x), strict=True)),
                        "single_trial_variables": dict(zip(c.problem.variable_names(),
                                                           map(float, c.single.x),
                                                           strict=True))}
                       for c in result.candidates],
        "best": {"name": best.name, "feasible": result.feasible,
                 "violated_limits": best.robust.violations,
                 "robust_value": best.value,
                 "single_trial_value_on_set": best.single_aggregate(result.objective),
                 "single_trial_violated_limits_on_set": best.single_violations,
                 "value_means": f"{s.described} of the search's evaluation",
                 "spread_full_simulation": result.spread(key),
                 "cycles_within_every_rating": {
                     "robust": result.robust_cycles.cycles_within_limits,
                     "single": result.single_cycles.cycles_within_limits}},
        "per_cycle": [{"label": label,
                       "robust": {k: float(result.robust_cycles.values[k][j]) for k in CYCLE_KEYS},
                       "single": {k: float(result.single_cycles.values[k][j]) for k in CYCLE_KEYS},
                       "robust_limits_exceeded": list(result.robust_cycles.exceeded[j]),
                       "single_limits_exceeded": list(result.single_cycles.exceeded[j])}
                      for j, label in enumerate(result.trials.labels)],
        "options": result.options,
        "inputs": design_to_dict(result.design),
    }


def robust_text(result: RobustOptimization) -> str:
    """The console summary."""
    unit = OBJECTIVES[result.objective].unit
    spread = result.spread()
    errors = "".join(f"error (trial set): {e}\n" for e in result.trials.errors)
    best = result.best
    return errors + (
        f"optimize --trials ({len(result.trials.labels)} cycles, {result.objective}, "
        f"{result.settings.described}; {result.workers} worker(s), "
        f"{result.settings.scheduler}): best {best.name}: robust {best.value:.4g} {unit} "
        f"against the single-trial optimum's {best.single_aggregate(result.objective):.4g} "
        f"{unit} on the same cycles"
        + (f" (which it misses: {'; '.join(best.single_violations)})"
           if best.single_violations else "")
        + f"; full simulation, worst cycle "
        f"{spread['robust']['max']:.4g} against {spread['single']['max']:.4g} {unit}, "
        f"within every rating on {result.robust_cycles.cycles_within_limits} against "
        f"{result.single_cycles.cycles_within_limits} of {len(result.trials.labels)} cycles; "
        f"within the constrained limits on every cycle: "
        f"{'yes' if result.feasible else 'NO, violates ' + '; '.join(best.robust.violations)}")


def _per_cycle_csv(result: RobustOptimization) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    keys = list(CYCLE_KEYS)
    writer.writerow(["cycle", "label", *(f"robust_{k}" for k in keys),
                     *(f"single_{k}" for k in keys), "robust_limits_exceeded",
                     "single_limits_exceeded"])
    for j, label in enumerate(result.trials.labels):
        writer.writerow([j, label,
                         *(f"{result.robust_cycles.values[k][j]:.10g}" for k in keys),
                         *(f"{result.single_cycles.values[k][j]:.10g}" for k in keys),
                         "; ".join(result.robust_cycles.exceeded[j]),
                         "; ".join(result.single_cycles.exceeded[j])])
    return buffer.getvalue()


def _report(result: RobustOptimization, summary: dict[str, Any], out_dir: Path,
            command: str) -> str:
    s = result.settings
    unit = OBJECTIVES[result.objective].unit
    spread = summary["best"]["spread_full_simulation"]
    stats = [[name, *(f"{spread[side][k]:.4g}" for k in ("aggregate", "mean", "median", "min",
                                                          "max")),
              f"{int(spread[side]['cycles_within_limits'])} of {len(result.trials.labels)}"]
             for side, name in (("robust", "robust optimum"), ("single", "single-trial optimum"))]
    rows = []
    for j, label in enumerate(result.trials.labels):
        rows.append([label, *(f"{result.robust_cycles.values[k][j]:{fmt}}"
                              for k, (_, fmt) in SHOWN.items()),
                     *(f"{result.single_cycles.values[k][j]:{fmt}}"
                       for k, (_, fmt) in SHOWN.items()),
                     "; ".join(result.robust_cycles.exceeded[j]) or "none",
                     "; ".join(result.single_cycles.exceeded[j]) or "none"])
    errors = ("" if not result.trials.errors else "<p><b>Trials that could not be used:</b> "
              + html.esc("; ".join(result.trials.errors)) + "</p>")
    infeasible = ("" if result.feasible else "<p><b>The robust design violates on some cycle: "
                  + html.esc("; ".join(result.best.robust.violations)) + "</b></p>")
    sections = [
        "<h1>ankleopt: a robust design over a trial set</h1>",
        f"<p>ankleopt {html.esc(summary['ankleopt_version'])}; regenerate with "
        f"<code>{html.esc(command or 'ankleopt optimize --trials SOURCE --out DIR')}</code>. "
        f"{len(result.trials.labels)} cycles from {html.esc(result.trials.source)}; "
        f"objective {html.esc(OBJECTIVES[result.objective].description)} [{unit}], "
        f"{html.esc(s.described)}; every constrained limit on every cycle. The single-trial "
        f"optimum is the optimum on the first cycle alone ({html.esc(result.trials.labels[0])})"
        f", simulated on the same cycles.</p>",
        errors, infeasible,
        f"<div class='box'><p>Best ({html.esc(result.best.name)}): robust "
        f"{result.best.value:.4g} {unit} against the single-trial optimum's "
        f"{summary['best']['single_trial_value_on_set']:.4g} {unit} ({html.esc(s.aggregate)}"
        f" over the cycles).</p></div>",
        html.table([f"design: {OBJECTIVES[result.objective].description} [{unit}]",
                    "aggregate", "mean", "median", "min", "max",
                    "cycles within every rating"], stats),
        html.figure(out_dir / "spread.png", "Per-cycle spread: robust against single-trial"),
        html.table(["cycle", *(f"robust: {h}" for h, _ in SHOWN.values()),
                    *(f"single: {h}" for h, _ in SHOWN.values()), "robust: limits exceeded",
                    "single: limits exceeded"], rows),
        "<p>Files: <code>best_design.toml</code> (the robust optimum), "
        "<code>single_trial_design.toml</code>, <code>per_cycle.csv</code>, "
        "<code>robust.json</code>, <code>spread.png/.svg</code>.</p>",
    ]
    return html.page("ankleopt robust design", sections)


def write_robust(result: RobustOptimization, out_dir: str | Path, *,
                 command: str = "") -> list[Path]:
    """Write the robust run's files (module docstring); return the paths."""
    out_dir = Path(out_dir)
    paths = [write_design(result.best_design, out_dir / "best_design.toml"),
             write_design(result.single_design, out_dir / "single_trial_design.toml"),
             write_text(out_dir / "per_cycle.csv", _per_cycle_csv(result))]
    key = OBJECTIVES[result.objective].summary_key
    objective = OBJECTIVES[result.objective]
    panels = [(f"{objective.description} [{objective.unit}]",
               result.robust_cycles.values[key], result.single_cycles.values[key])]
    marks = [(float(result.settings.of(result.robust_cycles.values[key])),
              float(result.settings.of(result.single_cycles.values[key])))]
    for other in ("peak_electrical_power_W", "rms_motor_current_A"):
        if other != key:
            heading = SHOWN[other][0]
            panels.append((heading, result.robust_cycles.values[other],
                           result.single_cycles.values[other]))
            marks.append((float(result.settings.of(result.robust_cycles.values[other])),
                          float(result.settings.of(result.single_cycles.values[other]))))
    paths += save_figure(plot_spread(panels, marks=marks,
                                     mark_label=f"{result.settings.aggregate} over the cycles"),
                         out_dir, "spread")
    summary = robust_summary(result, command=command)
    paths.append(write_json(out_dir / "robust.json", summary))
    paths.append(write_text(out_dir / "report.html", _report(result, summary, out_dir, command)))
    return paths


def spread_arrays(result: RobustOptimization) -> dict[str, np.ndarray]:
    """The objective per cycle of both designs (for tests and notebooks)."""
    key = OBJECTIVES[result.objective].summary_key
    return {"robust": result.robust_cycles.values[key], "single": result.single_cycles.values[key]}


__all__ = ["robust_summary", "robust_text", "spread_arrays", "write_robust"]
