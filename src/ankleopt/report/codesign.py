"""The writer of ``ankleopt optimize --vary``: the co-designed prosthesis, motor by motor.

It consumes a :class:`~ankleopt.optimize.codesign_runner.CoDesign`; it computes nothing.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ankleopt._version import __version__
from ankleopt.design_file import design_to_dict, geometry_to_file_dict, write_design
from ankleopt.geometry import LinkageGeometry
from ankleopt.io.atomic import write_json, write_text
from ankleopt.optimize.codesign_runner import CoDesign, MotorRun
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.report import html
from ankleopt.report.explorer import explorer_link, write_explorer
from ankleopt.report.plots.common import save_figure
from ankleopt.report.plots.optimize import plot_comparison

#: The full simulation's numbers tabulated per motor: summary key -> (heading, format).
COLUMNS = {
    "electrical_energy_per_stride_J": ("energy per stride [J]", ".3f"),
    "electrical_energy_per_stride_no_regeneration_J": ("energy, no regeneration [J]", ".3f"),
    "peak_electrical_power_W": ("peak electrical power [W]", ".1f"),
    "peak_abs_actuator_force_N": ("peak |actuator force| [N]", ".0f"),
    "peak_motor_current_A": ("peak current [A]", ".1f"),
    "rms_motor_current_A": ("RMS current [A]", ".2f"),
    "peak_motor_voltage_V": ("peak voltage [V]", ".1f"),
}


def _no_spring(run: MotorRun) -> dict[str, Any] | None:
    """The fair baseline of one motor: the same search without the spring, simulated."""
    if run.no_spring is None or run.warm_start is None:
        return None
    summary = run.no_spring.summary()
    drive = run.no_spring.design.drive
    return {"feasible": run.no_spring_feasible, "violations": list(run.no_spring_violations),
            "screw_lead_m": drive.screw.lead, "reduction_ratio": drive.reduction.ratio,
            "screw": drive.screw.name,
            "search_value": float(run.warm_start.values[0]),
            **{key: summary[key] for key in COLUMNS}}


def spring_benefit(result: CoDesign) -> dict[str, Any] | None:
    """What the spring buys: the best design with it against the best without it found by the
    same search (the fair baseline), both simulated in full and within every rating; ``None``
    when no spring was co-designed or either has no feasible design."""
    base = result.best_without_spring
    best = result.best
    if base is None or base.no_spring is None or not best.feasible:
        return None
    with_spring, without = best.simulation.summary(), base.no_spring.summary()
    return {"with_spring_motor": best.motor.name, "without_spring_motor": base.motor.name,
            **{f"{name}_reduction_pct": 100.0 * (1.0 - with_spring[key] / without[key])
               for name, key in (("energy", "electrical_energy_per_stride_J"),
                                 ("energy_no_regeneration",
                                  "electrical_energy_per_stride_no_regeneration_J"),
                                 ("peak_power", "peak_electrical_power_W"),
                                 ("peak_force", "peak_abs_actuator_force_N"))},
            "without_spring": {key: without[key] for key in COLUMNS},
            "means": "the best design with the spring against the best found without it by "
                     "the same search (same trajectory and drive variables, seed and "
                     "generations), each simulated in full"}


def _row(run: MotorRun) -> dict[str, Any]:
    summary = run.simulation.summary()
    design = run.simulation.design
    return {"motor": run.motor.name, "feasible": run.feasible,
            "violations": list(run.violations),
            "screw_lead_m": design.drive.screw.lead,
            "reduction_ratio": design.drive.reduction.ratio,
            "screw": design.drive.screw.name,
            "geometry": geometry_to_file_dict(design.geometry),
            "variables": dict(zip(run.problem.variable_names(), map(float, run.result.x),
                                  strict=True)),
            "search_value": float(run.result.values[0]),
            "at_bounds": run.at_bounds,
            **{key: summary[key] for key in COLUMNS},
            "motor_limits_exceeded": summary["motor_limits_exceeded"],
            "warnings": summary["warnings"], "no_spring": _no_spring(run)}


def codesign_summary(result: CoDesign, *, command: str = "") -> dict[str, Any]:
    """Every number of the co-design (``codesign.json``), SI, units in the keys."""
    best = result.best
    reference = result.reference.summary()
    key = OBJECTIVES[result.objective].summary_key
    return {
        "ankleopt_version": __version__, "command": command, "objective": result.objective,
        "objective_unit": OBJECTIVES[result.objective].unit,
        "vary": list(result.settings.vary), "settings": repr(result.settings),
        "motors": [_row(run) for run in result.runs],
        "best": {"motor": best.motor.name, "feasible": best.feasible,
                 "violations": list(best.violations), "value": best.value(result.objective),
                 "value_means": "full simulation of the design in best_design.toml",
                 "reference_value": reference[key],
                 "improvement_over_reference_pct":
                     100.0 * (1.0 - best.value(result.objective) / reference[key])},
        "spring_benefit": spring_benefit(result),
        "reference": {key: reference[key] for key in COLUMNS} | {
            "motor_limits_exceeded": reference["motor_limits_exceeded"]},
        "inputs": design_to_dict(result.design),
    }


def geometry_text(geometry: LinkageGeometry) -> str:
    """One line of a geometry in Table 1's units (mm, deg)."""
    g = geometry
    lengths = "/".join(f"{1e3 * g.link_length(k):.1f}" for k in range(1, 5))
    return (f"L1-L4 {lengths} mm, theta1 {math.degrees(g.theta1):.1f} deg, theta3-foot "
            f"{math.degrees(g.theta3_foot):.1f} deg, H_MS {1e3 * g.mechanism_offset:.1f} mm, "
            f"stroke {1e3 * g.stroke_min:.1f}-{1e3 * g.stroke_max:.1f} mm")


def codesign_text(result: CoDesign) -> str:
    """The console summary: the best motor and design, and whether it is within every rating."""
    best = result.best
    objective = OBJECTIVES[result.objective]
    value = best.value(result.objective)
    reference = float(result.reference.summary()[objective.summary_key])
    lines = [f"co-design ({', '.join(result.settings.vary)}; {result.objective}) over "
             f"{len(result.runs)} motor(s): best {best.motor.name}: {value:.4g} "
             f"{objective.unit} ({100 * (1 - value / reference):.1f} % below the base design's "
             f"{reference:.4g} {objective.unit}); within every rating: "
             + ("yes" if best.feasible else "NO, exceeds " + "; ".join(best.violations))]
    if best.at_bounds:
        lines.append("note: the best design is on a bound of its variables (widen the bound to "
                     "search on): " + "; ".join(best.at_bounds))
    benefit = spring_benefit(result)
    if benefit is not None:
        lines.append(f"the spring buys {benefit['energy_reduction_pct']:.1f} % of the energy "
                     f"and {benefit['peak_power_reduction_pct']:.1f} % of the peak electrical "
                     f"power against the best design without a spring the same search found "
                     f"({benefit['without_spring_motor']}: "
                     f"{benefit['without_spring']['electrical_energy_per_stride_J']:.4g} J, "
                     f"{benefit['without_spring']['peak_electrical_power_W']:.4g} W)")
    if "geometry" in result.settings.vary:
        lines.append("  its linkage: " + geometry_text(best.simulation.design.geometry))
    screw = best.simulation.design.drive.screw
    if screw.name is not None:  # a row of the user's screw table, with its own values
        lines.append(f"  its screw: {screw.name} (lead {1e3 * screw.lead:.4g} mm, efficiency "
                     f"{screw.efficiency_driving:.4g} driving, {screw.efficiency_backdriven:.4g}"
                     f" back-driven, inertia {screw.inertia:.4g} kg m^2; from the table)")
    for run in result.runs:
        line = (f"  {run.motor.name}: {run.value(result.objective):.4g} {objective.unit}"
                + ("" if run.feasible else f" (exceeds {'; '.join(run.violations)})"))
        if run.no_spring is not None:
            line += (f"; without the spring {run.no_spring_value(result.objective):.4g} "
                     f"{objective.unit}" + ("" if run.no_spring_feasible else " (exceeds "
                                            + "; ".join(run.no_spring_violations) + ")"))
        lines.append(line)
    return "\n".join(lines)


def _lead_cell(row: dict[str, Any]) -> str:
    """The screw lead [mm] of a table row, with the screw's name when it is a table's."""
    lead = f"{1e3 * row['screw_lead_m']:.2f}"
    return lead if row["screw"] is None else f"{lead} ({row['screw']})"


def _fair_baseline_sections(result: CoDesign, summary: dict[str, Any]) -> list[str]:
    """The fair baseline (the same search without the spring), per motor, and the benefit."""
    rows = [[r["motor"], "yes" if r["no_spring"]["feasible"] else
             "no: " + "; ".join(r["no_spring"]["violations"]),
             _lead_cell(r['no_spring']),
             f"{r['no_spring']['reduction_ratio']:.2f}",
             *(format(r["no_spring"][k], fmt) for k, (_, fmt) in COLUMNS.items())]
            for r in summary["motors"] if r["no_spring"] is not None]
    if not rows:
        return []
    benefit = summary["spring_benefit"]
    words = ("No design with and without the spring is within every rating, so no benefit is "
             "stated." if benefit is None else
             f"The spring buys {benefit['energy_reduction_pct']:.1f} % of the energy per stride "
             f"and {benefit['peak_power_reduction_pct']:.1f} % of the peak electrical power "
             f"against the best design without it ({html.esc(benefit['without_spring_motor'])})"
             f".")
    return ["<h2>The fair baseline: the same search without the spring</h2>",
            f"<p>Each motor's trajectory and drive optimised with no spring, by the same search "
            f"(seed, generations); its optimum, with a spring of zero stiffness, started the "
            f"search with the spring. {words}</p>",
            html.table(["motor", "within every rating", "screw lead [mm]",
                        "reduction ratio [-]", *(h for h, _ in COLUMNS.values())], rows)]


def write_codesign(result: CoDesign, out_dir: str | Path, *, command: str = "") -> list[Path]:
    """Write ``best_design.toml``, ``codesign.json``, ``comparison.png/.svg`` (with the
    geometry varied also ``linkage.png/.svg``, both linkages to scale), ``explorer.html`` (at
    the best design) and ``report.html``; return the paths."""
    out_dir = Path(out_dir)
    best = result.best
    paths = [write_design(best.simulation.design, out_dir / "best_design.toml")]
    summary = codesign_summary(result, command=command)
    paths.append(write_json(out_dir / "codesign.json", summary))
    cases = [("base design", result.reference), (f"co-designed ({best.motor.name})",
                                                 best.simulation)]
    paths += save_figure(plot_comparison(cases, title="Co-designed prosthesis against the base "
                                                      "design"), out_dir, "comparison")
    varied = "geometry" in result.settings.vary
    if varied:  # the two linkages to the same scale, at the base design's peak load
        from ankleopt.report.plots.mechanism import plot_mechanism_comparison

        paths += save_figure(plot_mechanism_comparison(
            [result.reference, best.simulation], ["base design", "co-designed"]),
            out_dir, "linkage")
    rows = [[r["motor"], "yes" if r["feasible"] else "no: " + "; ".join(r["violations"]),
             _lead_cell(r), f"{r['reduction_ratio']:.2f}",
             *(format(r[k], fmt) for k, (_, fmt) in COLUMNS.items())]
            for r in summary["motors"]]
    headings = ["motor", "within every rating", "screw lead [mm]", "reduction ratio [-]",
                *(heading for heading, _ in COLUMNS.values())]
    objective = OBJECTIVES[result.objective]
    explorer = write_explorer(out_dir, best.simulation.design, result=best.simulation,
                              title="ankleopt explorer: the co-designed prosthesis")
    paths.append(explorer)
    sections = [
        "<h1>ankleopt co-design: spring, trajectory and drive together</h1>",
        f"<p>ankleopt {html.esc(__version__)}; regenerate with <code>"
        f"{html.esc(command or 'ankleopt optimize --vary ... --out DIR')}</code>. Varied: "
        f"{html.esc(', '.join(result.settings.vary))}; objective: "
        f"{html.esc(objective.description)} [{objective.unit}]. Every number below is from the "
        f"full simulation of the design (the search runs on a coarser grid when the trajectory "
        f"varies).</p>",
        f"<div class='box'><p>Best: {html.esc(best.motor.name)}, "
        f"{best.value(result.objective):.4g} {objective.unit}, "
        f"{summary['best']['improvement_over_reference_pct']:.1f} % below the base design. "
        + ("Within every rating." if best.feasible else
           "<b>Exceeds: " + html.esc("; ".join(best.violations)) + "</b>")
        + ("" if not best.at_bounds else " <b>On a bound</b> (the bound, not the physics, may "
           "limit it; widen it to search on): " + html.esc("; ".join(best.at_bounds)) + ".")
        + "</p></div>",
        explorer_link(explorer, "the co-designed prosthesis (its trajectory fixed)"),
        *([f"<p>The best design's linkage (the geometry varied; base: "
           f"{html.esc(geometry_text(result.design.geometry))}): "
           f"{html.esc(geometry_text(best.simulation.design.geometry))}.</p>"]
          if "geometry" in result.settings.vary else []),
        html.table(headings, rows),
        *_fair_baseline_sections(result, summary),
        html.figure(out_dir / "comparison.png", "The co-designed prosthesis against the base "
                                                "design over the cycle"),
        *([html.figure(out_dir / "linkage.png", "The base design's linkage and the "
                                                "co-designed one, to the same scale")]
          if varied else []),
        "<p>Files: <code>best_design.toml</code> (the whole design, motor included: "
        "<code>ankleopt simulate --design</code> reproduces these numbers), "
        "<code>codesign.json</code>, figures as PNG and SVG.</p>",
    ]
    paths.append(write_text(out_dir / "report.html", html.page("ankleopt co-design", sections)))
    return paths


__all__ = ["codesign_summary", "codesign_text", "spring_benefit", "write_codesign"]
