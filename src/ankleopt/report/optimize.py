"""The writer of ``ankleopt optimize``: best design, Pareto front, figures, JSON and report.

It consumes a :class:`~ankleopt.optimize.runner.SpringOptimization`; it computes nothing.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ankleopt._version import __version__
from ankleopt.design_file import design_to_dict, write_design
from ankleopt.io.atomic import write_columns_csv, write_json, write_text
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.optimize.runner import SpringOptimization
from ankleopt.report import html
from ankleopt.report.explorer import explorer_link, write_explorer
from ankleopt.report.plots.common import save_figure
from ankleopt.report.plots.optimize import plot_comparison, plot_pareto


def _relative(percent: float) -> str:
    """``"44.9 % below"`` or, for an optimum above its reference (e.g. a spring's mass on
    ``drive_mass``), ``"7.3 % above"``."""
    return f"{abs(percent):.1f} % {'below' if percent >= 0 else 'above'}"


def optimization_summary(opt: SpringOptimization, *, command: str = "") -> dict[str, Any]:
    """Every number of the optimisation, SI, units in the keys (``optimization.json``)."""
    s = opt.settings
    objective = s.objective
    rows = []
    for label, r in opt.cases:
        summary = r.summary()
        rows.append({"case": label,
                     **{name: summary[o.summary_key] for name, o in OBJECTIVES.items()},
                     "motor_limits_exceeded": summary["motor_limits_exceeded"]})
    best = opt.best.result
    return {
        "ankleopt_version": __version__,
        "command": command, "objective": objective,
        "objective_unit": OBJECTIVES[objective].unit, "seed": s.seed,
        "generations": s.generations, "population": s.population, "robust": s.robust,
        "aggregate": s.aggregate, "load_mode": opt.design.load_mode.value,
        "runs": [{"springs": run.name, "best_value": float(run.result.values[0]),
                  "feasible": run.result.feasible,
                  "violated_limits": run.result.violations,
                  "generations": run.result.generations,
                  "evaluations": run.result.evaluations,
                  "variables": dict(zip(run.problem.variable_names(),
                                        map(float, run.result.x), strict=True))}
                 for run in opt.runs],
        "constrained_limits": s.constrained_limits,
        "best": {"springs": opt.best.name, "value": float(best.values[0]),
                 "value_means": (f"{s.aggregate} over {opt.cycles} cycles" if s.robust
                                 else "on the design's gait cycle"),
                 "feasible": best.feasible, "violated_limits": best.violations,
                 "limits_exceeded_not_constrained": opt.limits_exceeded_not_constrained,
                 "at_bounds": opt.at_bounds,
                 "warnings": [{"name": w.name, "message": w.message}
                              for w in opt.optimum.warnings()],
                 "at_bounds_means": "variables within 1 % of their range of a bound: the "
                                    "optimum is limited by that bound; widen it to search on",
                 "resimulated_value": opt.resimulated(),
                 "resimulated_value_means": "the first cycle, full simulation",
                 "improvement_over_no_spring_pct": opt.improvement_pct(opt.no_spring),
                 "improvement_over_seed_spring_pct": opt.improvement_pct(opt.seed_spring)},
        "comparison": rows,
        "pareto_objectives": list(s.pareto), "pareto_size": int(opt.pareto.x.shape[0]),
        "inputs": design_to_dict(opt.design),
        "notes": list(opt.no_spring.gait.notes),
    }


def optimization_text(opt: SpringOptimization) -> str:
    """The console summary of an optimisation."""
    s = opt.settings
    unit = OBJECTIVES[s.objective].unit
    best = opt.best.result
    value = opt.resimulated()
    unconstrained = opt.limits_exceeded_not_constrained
    notes = "".join(f"note (gait data): {n}\n" for n in opt.no_spring.gait.notes)
    return notes + (
            f"optimize ({opt.design.load_mode.value}, {s.objective}): best {opt.best.name} "
            + (f"{float(best.values[0]):.4g} {unit} ({s.aggregate} over {opt.cycles} cycles); "
               f"on the first cycle " if s.robust else "")
            + f"{value:.4g} {unit} ({_relative(opt.improvement_pct(opt.no_spring))} no "
            f"spring, {_relative(opt.improvement_pct(opt.seed_spring))} the seed's spring); "
            f"within the constrained limits ({s.constrained_limits}): "
            f"{'yes' if best.feasible else 'NO, violates ' + '; '.join(best.violations)}"
            + (f"\nnote: also exceeds (not constrained; --rms-limit constrains the RMS "
               f"current): {'; '.join(unconstrained)}" if unconstrained and best.feasible
               else "")
            + (f"\nnote: the optimum is on a bound of its variables (widen the bound to "
               f"search on): {'; '.join(opt.at_bounds)}" if opt.at_bounds else ""))


def _unit(variable: str) -> str:
    """The SI unit of a design variable, from its name (exponent, engage and release: 1)."""
    if variable.endswith(("_exponent", "_engage", "_release")):
        return "1"
    return "N/m" if variable.endswith("stiffness") else "m"


def _report(opt: SpringOptimization, summary: dict[str, Any], out_dir: Path,
            command: str, explorer: Path) -> str:
    s = opt.settings
    objective = s.objective
    unit = OBJECTIVES[objective].unit
    best = opt.best.result
    table = []
    for row in summary["comparison"]:
        table.append([row["case"], f"{row['energy']:.3f}", f"{row['peak_power']:.1f}",
                      f"{row['peak_force']:.1f}", f"{row['rms_current']:.2f}",
                      "; ".join(row["motor_limits_exceeded"]) or "none"])
    infeasible = "" if best.feasible else (" <b>The best design found violates: "
                                           + html.esc("; ".join(best.violations)) + "</b>")
    variables = next(r for r in summary["runs"] if r["springs"] == opt.best.name)["variables"]
    bounds = dict(zip(opt.best.problem.variable_names(), opt.best.problem.bounds, strict=True))
    flagged = {flag.split(" at its ")[0] for flag in opt.at_bounds}
    on_bound = ("" if not opt.at_bounds else
                "<p><b>On a bound:</b> " + html.esc("; ".join(opt.at_bounds))
                + ". The optimum is limited by that bound, not by the physics: widen it "
                  "(e.g. <code>--stiffness-max</code>) to search on.</p>")
    robust = (f"robust over {html.esc(s.robust)} ({s.aggregate})" if s.robust else "one cycle")
    sections = [
        "<h1>ankleopt optimisation: a spring for the motor</h1>",
        f"<p>ankleopt {html.esc(summary['ankleopt_version'])}; regenerate with "
        f"<code>{html.esc(command or 'ankleopt optimize --out DIR')}</code> (seed {s.seed}). "
        f"Load mode: {html.esc(opt.design.load_mode.value)}. Objective: "
        f"{html.esc(OBJECTIVES[objective].description)} [{unit}], {robust}.</p>",
        f"<div class='box'><p>The optimum ({html.esc(opt.best.name)}) has "
        f"{html.esc(objective)} = {opt.resimulated():.4g} {unit}: "
        f"{_relative(opt.improvement_pct(opt.no_spring))} no spring and "
        f"{_relative(opt.improvement_pct(opt.seed_spring))} the seed's spring (k = 1000 N/m, "
        f"links 3-4).{infeasible}</p></div>",
        explorer_link(explorer, "the optimum"),
        html.table(["case", "energy per stride [J]", "peak electrical power [W]",
                    "peak |actuator force| [N]", "RMS current [A]", "limits exceeded"], table),
        html.table(["variable", "value", "unit", "lower bound", "upper bound", "on a bound"],
                   [[k, f"{v:.6g}", _unit(k), f"{bounds[k][0]:.6g}", f"{bounds[k][1]:.6g}",
                     "yes" if k in flagged else ""] for k, v in variables.items()]),
        on_bound,
        html.figure(out_dir / "comparison.png", "Force, power and energy over the cycle"),
        html.figure(out_dir / "pareto.png", f"Pareto front: {s.pareto[0]} vs {s.pareto[1]}"),
        "<p>Files: <code>best_design.toml</code> (accepted by <code>ankleopt simulate --design"
        "</code> and <code>ankleopt study --design</code>), <code>pareto.csv</code>, "
        "<code>optimization.json</code>, figures as PNG and SVG; checkpoints in "
        "<code>checkpoints/</code> (<code>--resume</code> continues an interrupted run).</p>",
    ]
    return html.page("ankleopt optimisation", sections)


def write_optimization(opt: SpringOptimization, out_dir: str | Path, *,
                       command: str = "") -> list[Path]:
    """Write ``best_design.toml``, ``pareto.csv``/``.png``/``.svg``, ``comparison.png/.svg``,
    ``optimization.json``, ``explorer.html`` (at the optimum) and ``report.html``; return the
    paths."""
    out_dir = Path(out_dir)
    s = opt.settings
    paths = [write_design(opt.best_design, out_dir / "best_design.toml")]
    front = opt.pareto
    columns: dict[str, Any] = {}
    for i, name in enumerate(s.pareto):
        columns[f"{name}_{OBJECTIVES[name].unit}"] = front.values[:, i]
    for j, var in enumerate(opt.best.problem.variable_names()):
        columns[f"{var}_{_unit(var).replace('/', '_per_')}"] = front.x[:, j]
    columns["feasible"] = np.asarray(front.feasible, dtype=float)
    paths.append(write_columns_csv(out_dir / "pareto.csv", columns))
    first, second = (OBJECTIVES[p] for p in s.pareto[:2])
    marks = []
    for label, r in opt.cases:
        summary = r.summary()
        marks.append((label, np.array([summary[first.summary_key],
                                       summary[second.summary_key]])))
    paths += save_figure(plot_pareto(front.values[:, :2], [first.description,
                                                           second.description],
                                     [first.unit, second.unit], marks),
                         out_dir, "pareto")
    paths += save_figure(plot_comparison(list(opt.cases)), out_dir, "comparison")
    summary = optimization_summary(opt, command=command)
    paths.append(write_json(out_dir / "optimization.json", summary))
    explorer = write_explorer(out_dir, opt.best_design, title="ankleopt explorer: the optimum")
    paths.append(explorer)
    paths.append(write_text(out_dir / "report.html",
                            _report(opt, summary, out_dir, command, explorer)))
    return paths


__all__ = ["optimization_summary", "optimization_text", "write_optimization"]
