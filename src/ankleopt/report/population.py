"""The writer of ``ankleopt population``: the per-cycle table, the distributions, the summary
and the report.

It consumes a :class:`~ankleopt.population.PopulationResult`; it computes nothing.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

from ankleopt.io.atomic import write_json, write_text
from ankleopt.population import (
    KEYS,
    METRICS,
    WORST_BY,
    PopulationResult,
    population_summary,
)
from ankleopt.report import html
from ankleopt.report.plots import population as plots
from ankleopt.report.plots.common import save_figure

#: The per-cycle table's columns, in order.
COLUMNS = (*KEYS, *METRICS, "feasible", "limits_exceeded", "warnings", "error")


def _cell(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.10g}"
    return str(value)


def table_csv(result: PopulationResult) -> str:
    """The per-cycle table: one row per cycle and case, units in the column names."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS)
    for row in result.rows:
        writer.writerow([_cell(row[c]) for c in COLUMNS])
    return out.getvalue()


def _number(value: Any, digits: int = 1) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def write_population(result: PopulationResult, out_dir: str | Path, *, command: str = ""
                     ) -> tuple[list[Path], dict[str, Any]]:
    """Write ``population.csv``, ``population_distributions``, ``population_margins`` and
    (when the speeds are known) ``population_speed`` as PNG and SVG, ``summary.json`` and
    ``report.html``; return the paths and the summary."""
    out_dir = Path(out_dir)
    summary = population_summary(result, command=command)
    paths = [write_text(out_dir / "population.csv", table_csv(result))]
    figures = {"population_distributions": plots.plot_distributions(result),
               "population_margins": plots.plot_margins(result)}
    speed = plots.plot_speed(result)
    if speed is not None:
        figures["population_speed"] = speed
    pngs = {}
    for stem, fig in figures.items():
        saved = save_figure(fig, out_dir, stem)
        pngs[stem] = saved[0]
        paths += saved
    paths.append(write_json(out_dir / "summary.json", summary))
    paths.append(write_text(out_dir / "report.html", _report(result, summary, pngs)))
    return paths, summary


#: The report lists every cycle when there are at most this many (else: population.csv).
PER_CYCLE_ROWS = 100


def _cycle_table(result: PopulationResult) -> str:
    """Energy per stride and the smallest rating margin of every cycle, one column per case."""
    by_cycle: dict[str, dict[str, dict[str, Any]]] = {}
    for row in result.rows:
        by_cycle.setdefault(row["cycle"], {})[row["case"]] = row
    header = ["cycle", "speed [m/s]"]
    header += [f"{c}: energy per stride [J]" for c in result.cases]
    header += [f"{c}: smallest rating margin [%]" for c in result.cases]
    rows = []
    for cycle, cases in by_cycle.items():
        first = next(iter(cases.values()))
        cells: list[object] = [cycle, _number(first["speed_m_s"], 2)]
        cells += [_number(cases[c]["electrical_energy_per_stride_J"], 2) for c in result.cases]
        cells += [_number(cases[c]["min_rating_margin_pct"], 1) for c in result.cases]
        rows.append(cells)
    return "<h2>Every cycle</h2>" + html.table(header, rows)


def _report(result: PopulationResult, summary: dict[str, Any], pngs: dict[str, Path]) -> str:
    s = summary
    sections = [f"<h1>Population: {html.esc(s['trial_set'])}</h1>",
                f"<p>{html.esc(s['description'])}</p>" if s["description"] else "",
                f"<p>{len(s['cycles'])} cycle(s), {s['load_mode']} mode, cases: "
                f"{html.esc(', '.join(result.cases))} (springs: "
                f"{html.esc(s['case_springs'])}). Command: <code>{html.esc(s['command'])}"
                f"</code></p>"]
    if s["load_errors"] or s["simulation_errors"]:
        items = [f"<li>trial {html.esc(e['trial'])}"
                 f"{'/' + html.esc(e['side']) if e['side'] else ''}: "
                 f"{html.esc(e['message'])}</li>" for e in s["load_errors"]]
        items += [f"<li>cycle {html.esc(e['cycle'])} ({html.esc(e['case'])}): "
                  f"{html.esc(e['message'])}</li>" for e in s["simulation_errors"]]
        sections.append("<div class='box'><b>Not in the results:</b><ul>" + "".join(items)
                        + "</ul></div>")
    rows = []
    for case, c in s["cases"].items():
        st = c["statistics"]
        rows.append([case, c["cycles"], c["feasible_cycles"],
                     *(f"{_number(st[m].get('median'), d)} ({_number(st[m].get('min'), d)}"
                       f"-{_number(st[m].get('max'), d)})"
                       for m, d in (("electrical_energy_per_stride_J", 2),
                                    ("peak_abs_actuator_force_N", 1),
                                    ("peak_electrical_power_W", 1),
                                    ("min_rating_margin_pct", 1)))])
    sections.append("<h2>Distributions over the cycles</h2>" + html.table(
        ["case", "cycles", "within every rating", "energy per stride [J] median (min-max)",
         "peak |force| [N]", "peak electrical power [W]", "smallest rating margin [%]"], rows))
    worst_rows = []
    for case, c in s["cases"].items():
        for key, (metric, _) in WORST_BY.items():
            w = c["worst"][key]
            if w is not None:
                worst_rows.append([case, key.replace("_", " "), w["cycle"], metric,
                                   _number(w[metric], 2)])
    sections.append("<h2>Worst cycles</h2>" + html.table(
        ["case", "worst by", "cycle", "metric", "value"], worst_rows))
    if len(s["cycles"]) <= PER_CYCLE_ROWS:
        sections.append(_cycle_table(result))
    captions = {"population_distributions": "Energy per stride (with and without "
                "regeneration), peak actuator force and power, peak electrical power and the "
                "smallest rating margin: one dot per cycle, box = quartiles",
                "population_margins": "Every rating's margin per case (below 0: exceeded)",
                "population_speed": "Against the walking speed given in the manifest"}
    sections += [html.figure(png, captions[stem]) for stem, png in pngs.items()]
    sections.append("<p>Every cycle and case: <code>population.csv</code>; every number: "
                    "<code>summary.json</code>.</p>")
    return html.page(f"ankleopt population: {s['trial_set']}", sections)


def population_text(result: PopulationResult, summary: dict[str, Any]) -> str:
    """The console summary: per case the median energy and the worst cycle; every error."""
    lines = [f"population: {len(result.trial_set.cycles)} cycle(s) of {summary['trial_set']}, "
             f"{len(result.cases)} case(s)"]
    for case, c in summary["cases"].items():
        energy = c["statistics"]["electrical_energy_per_stride_J"]
        worst = c["worst"]["energy"]
        margin = c["worst"]["rating_margin"]
        lines.append(f"  {case}: energy per stride median {_number(energy.get('median'), 2)} J "
                     f"({_number(energy.get('min'), 2)}-{_number(energy.get('max'), 2)} J); "
                     f"worst cycle {worst['cycle'] if worst else 'n/a'}; smallest rating "
                     f"margin {_number(margin['min_rating_margin_pct'] if margin else None)} "
                     f"% ({margin['cycle'] if margin else 'n/a'}); {c['feasible_cycles']}/"
                     f"{c['cycles']} within every rating")
    for e in summary["load_errors"]:
        side = f"/{e['side']}" if e["side"] else ""
        lines.append(f"ERROR (trial not loaded) {e['trial']}{side}: {e['message']}")
    for e in summary["simulation_errors"]:
        lines.append(f"ERROR (cycle not simulated) {e['cycle']} ({e['case']}): {e['message']}")
    return "\n".join(lines)


__all__ = ["COLUMNS", "population_text", "table_csv", "write_population"]
