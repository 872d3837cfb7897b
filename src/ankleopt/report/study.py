"""The writer of ``ankleopt study``: the seed's figures, curves, scan, summary and report.

It consumes a :class:`~ankleopt.study.StudyResult`; it computes nothing.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ankleopt.io.atomic import write_columns_csv, write_json, write_text
from ankleopt.report import html
from ankleopt.report.explorer import explorer_link, write_explorer
from ankleopt.report.plots import study as plots
from ankleopt.report.plots.common import save_figure
from ankleopt.study import SEED_PAIR, SEED_STIFFNESS, StudyResult, study_summary


def _fmt(value: float, digits: int = 1) -> str:
    return f"{value:.{digits}f}"


def write_study(study: StudyResult, out_dir: str | Path, *, command: str = ""
                ) -> tuple[list[Path], dict[str, Any]]:
    """Write the study's folder: ``report.html``, every figure as PNG and SVG,
    ``curves.csv``, ``stiffness_scan.csv``, ``summary.json`` and ``explorer.html`` (the
    explorer at the study's design, linked from the report); return the paths and the
    summary."""

    out_dir = Path(out_dir)
    s = study
    summary = study_summary(s, command=command)
    paths: list[Path] = []
    figures: dict[str, list[Path]] = {}
    first = s.modes[0]
    figures["fig6_link_angles"] = save_figure(plots.plot_fig6_link_angles(first.baseline,
                                                                         s.numerical_kinematics),
                                              out_dir, "fig6_link_angles")
    for m in s.modes:
        mode = m.mode.value
        for name, func in (("fig7", plots.plot_fig7), ("fig8", plots.plot_fig8),
                           ("fig9", plots.plot_fig9)):
            figures[f"{name}_{mode}"] = save_figure(func(m), out_dir,
                                                    f"{name}_{mode}")
        figures[f"motor_{mode}"] = save_figure(plots.plot_motor(m), out_dir, f"motor_{mode}")
    figures["stiffness_scan"] = save_figure(plots.plot_stiffness_scan(s), out_dir,
                                            "stiffness_scan")
    for group in figures.values():
        paths += group
    # every curve as CSV
    columns: dict[str, Any] = {"gait_cycle_pct": 100.0 * first.baseline.gait.gait_cycle,
                                  "stroke_m": first.baseline.motion.kinematics.stroke}
    for m in s.modes:
        mode = m.mode.value.replace("-", "_")
        cases = [("no_spring", m.baseline)]
        cases += [(f"k{k:g}_3_4", r) for k, r in m.stiffness_cases]
        cases += [(f"k{SEED_STIFFNESS:g}_{p.replace('-', '_')}", r) for p, r in
                  m.placement_cases]
        if m.design_case is not None:
            cases.append(("design_springs", m.design_case))
        for label, r in cases:
            columns[f"{mode}_{label}_actuator_force_N"] = r.actuator_force
            columns[f"{mode}_{label}_electrical_power_W"] = r.drive.electrical_power
    paths.append(write_columns_csv(out_dir / "curves.csv", columns))
    scan_columns: dict[str, Any] = {"stiffness_N_per_m": first.scan.stiffness}
    for m in s.modes:
        mode = m.mode.value.replace("-", "_")
        scan_columns[f"{mode}_energy_per_stride_J"] = m.scan.energy_per_stride
        scan_columns[f"{mode}_peak_electrical_power_W"] = m.scan.peak_electrical_power
        scan_columns[f"{mode}_peak_abs_actuator_force_N"] = m.scan.peak_abs_force
    paths.append(write_columns_csv(out_dir / "stiffness_scan.csv", scan_columns))
    paths.append(write_json(out_dir / "summary.json", summary))
    # the report
    sections = ["<h1>ankleopt study: the seed's spring, on real gait data</h1>",
                f"<p>ankleopt {html.esc(summary['ankleopt_version'])}; regenerate with "
                f"<code>{html.esc(command or 'ankleopt study --out DIR')}</code>. "
                f"Gait: {html.esc(summary['gait_source'])}. Inputs (design) are in "
                f"<code>summary.json</code> under <code>inputs</code>.</p>"]
    explorer = write_explorer(out_dir, s.design, title="ankleopt explorer: the study's design")
    paths.append(explorer)
    sections.append(explorer_link(explorer, f"the study's design "
                                            f"({html.esc(s.design.load_mode.value)} mode)"))
    headline = []
    for m in s.modes:
        d = summary["modes"][m.mode.value]
        share = d["seed_spring_share"]
        scan = d["stiffness_scan"]
        headline.append([m.mode.value, _fmt(share["peak_abs_actuator_force_without_spring_N"]),
                         _fmt(share["peak_abs_spring_share_of_actuator_force_N"], 2),
                         _fmt(share["spring_share_of_peak_force_pct"], 2),
                         _fmt(share["energy_per_stride_without_spring_J"], 3),
                         _fmt(share["energy_change_pct"], 3),
                         f"{d['chosen_stiffness_N_per_m']:g} N/m, {d['chosen_pair']}",
                         f"{scan['best_stiffness_N_per_m']:.3g}",
                         _fmt(scan["best_energy_change_pct"], 2)])
    sections.append("<h2>Headline: how much the seed's spring matters</h2>")
    sections.append("<div class='box'><p>The seed's spring (k = 1000 N/m between the midpoints "
                    "of links 3 and 4, free length = its length at the shortest stroke) in "
                    "both load modes. Free-swing is the seed's own setting (no ground force); "
                    "stance adds the measured ground reaction force and ankle moment.</p>"
                    + html.table(["mode", "peak |actuator force| without spring [N]",
                                  "peak |spring share| [N]", "spring share of peak [%]",
                                  "energy per stride without spring [J]",
                                  "energy change with seed spring [%]",
                                  "seed rule picks", "lowest-energy k, links 3-4 [N/m]",
                                  "energy change at that k [%]"], headline) + "</div>")
    sections.append(html.figure(figures["stiffness_scan"][0],
                                "Energy per stride against the stiffness of the 3-4 spring"))
    sections.append("<h2>Seed Fig. 6: kinematics over the cycle</h2>")
    sections.append(html.figure(figures["fig6_link_angles"][0],
                                "Link angles over the gait cycle from the closed form and the "
                                "numerical solver, and their difference"))
    for m in s.modes:
        mode = m.mode.value
        d = summary["modes"][mode]
        sections.append(f"<h2>{html.esc(plots.MODE_TITLE[mode])}</h2>")
        sections.append(
            f"<p>The seed's criteria made precise: <b>fluctuation</b> = total variation of the "
            f"actuator force over the loading response "
            f"({d['loading_response_window_pct'][0]:.1f}-"
            f"{d['loading_response_window_pct'][1]:.1f} % of the cycle, first double "
            f"support); <b>push-off force</b> = the force of largest magnitude over pre-swing "
            f"({d['push_off_window_pct'][0]:.1f}-{d['push_off_window_pct'][1]:.1f} %). "
            f"Rule (seed §3.2-3.3): stiffness: the two smallest fluctuations, then the larger "
            f"push-off force; placement: the two largest push-off forces, then the smaller "
            f"fluctuation.</p>")
        ties = ""
        if d["chosen_pair_ties"]:
            ties = (f" Links {html.esc(d['chosen_pair'])} give exactly the same actuator force "
                    f"as links {html.esc(', '.join(d['chosen_pair_ties']))}: with springs at "
                    f"the links' midpoints, adjacent pairs tie (Varignon: the midpoints of two "
                    f"adjacent sides of a quadrilateral are half a diagonal apart, so 1-2 and "
                    f"3-4 both measure |AB|/2 and 2-3 and 4-1 both stroke/2). The rule can only "
                    f"break such a tie by the order of the list.")
        sections.append(f"<p><b>Stiffness</b>: {html.esc(d['stiffness_choice_explanation'])}"
                        f" &mdash; the seed's k = {SEED_STIFFNESS:g} N/m "
                        f"{'is' if d['seed_stiffness_reproduced'] else 'is <b>not</b>'} "
                        f"reproduced.<br><b>Placement</b>: "
                        f"{html.esc(d['placement_choice_explanation'])} &mdash; the seed's "
                        f"links {SEED_PAIR} "
                        f"{'are' if d['seed_pair_reproduced'] else 'are <b>not</b>'} "
                        f"reproduced.{ties}</p>")
        rows = [["no spring", "-", *_case_row(d["no_spring"])]]
        if d["design_springs"] is not None:
            springs = d["design_springs"]["springs"]
            rows.append(["the design's: " + ", ".join(sp["pair"] for sp in springs),
                         ", ".join(f"{sp['stiffness_N_per_m']:g}" for sp in springs),
                         *_case_row(d["design_springs"])])
        rows += [["3-4", f"{c['stiffness_N_per_m']:g}", *_case_row(c)]
                 for c in d["stiffness_sweep"]]
        rows += [[c["pair"], f"{c['stiffness_N_per_m']:g}", *_case_row(c)]
                 for c in d["placement_sweep"]]
        sections.append(html.table(["pair", "k [N/m]", "fluctuation [N]", "push-off force [N]",
                                    "peak |force| [N]", "peak power [W]",
                                    "energy per stride [J]", "RMS current [A]",
                                    "limits exceeded"], rows))
        for name, caption in (("fig7", "Seed Fig. 7: with and without the spring"),
                              ("fig8", "Seed Fig. 8: stiffness sweep, links 3-4"),
                              ("fig9", "Seed Fig. 9: placement sweep, k = 1000 N/m"),
                              ("motor", "The motor's view: electrical power and energy per "
                                        "stride")):
            sections.append(html.figure(figures[f"{name}_{mode}"][0], f"{caption} ({mode})"))
    if summary["stance_reference_point_sensitivity"]:
        sections.append("<h2>Sensitivity: where the ground load acts</h2><p>In stance mode the "
                        "ground reaction and ankle moment act as a wrench about the prosthetic "
                        "ankle reference point on link 3, an assumption (<code>[load] "
                        "ankle_reference_*</code>). No spring:</p>")
        sections.append(html.table(
            ["reference point along link 3 (from B)", "x [mm]", "peak |actuator force| [N]",
             "energy per stride [J]"],
            [[f"{r['fraction_of_link3']:.0%}", f"{r['reference_x_m'] * 1e3:.1f}",
              f"{r['peak_abs_actuator_force_N']:.1f}",
              f"{r['electrical_energy_per_stride_J']:.2f}"]
             for r in summary["stance_reference_point_sensitivity"]]))
    if summary.get("stance_stroke_margin_sensitivity"):
        sections.append(
            "<h2>Sensitivity: how close the stroke comes to its long end</h2><p>The stroke "
            "profile drives the screw to its longest stroke when the ankle moment peaks, near "
            "the singular stroke L1 + L4 where the linkage multiplies the load most. Keeping "
            "a margin from the long end (<code>[stroke] long_margin_mm</code>) moves the "
            "operating point away from it. Stance mode, no spring:</p>")
        sections.append(html.table(
            ["margin from the long end [mm]", "stroke at peak load [mm]",
             "d(ankle)/d(stroke) at peak load [rad/m]", "peak |actuator force| [N]",
             "energy per stride [J]", "peak motor current [A]"],
            [[f"{r['long_margin_m'] * 1e3:g}", f"{r['stroke_at_peak_load_m'] * 1e3:.1f}",
              f"{r['transmission_ratio_at_peak_load_rad_per_m']:.2f}",
              f"{r['peak_abs_actuator_force_N']:.1f}",
              f"{r['electrical_energy_per_stride_J']:.2f}",
              f"{r['peak_motor_current_A']:.2f}"]
             for r in summary["stance_stroke_margin_sensitivity"]]))
    sections.append("<h2>Files</h2><p><code>summary.json</code> (every number above), "
                    "<code>curves.csv</code> (every curve), <code>stiffness_scan.csv</code>, "
                    "every figure as PNG and SVG.</p>")
    paths.append(write_text(out_dir / "report.html", html.page("ankleopt study", sections)))
    return paths, summary


def _case_row(case: dict[str, Any]) -> list[str]:
    return [_fmt(case["loading_response_fluctuation_N"], 2), _fmt(case["push_off_force_N"], 2),
            _fmt(case["peak_abs_actuator_force_N"], 1), _fmt(case["peak_actuator_power_W"], 1),
            _fmt(case["electrical_energy_per_stride_J"], 3),
            _fmt(case["rms_motor_current_A"], 2),
            "; ".join(case["motor_limits_exceeded"]) or "none"]


def study_text(summary: dict[str, Any]) -> str:
    """The console summary of a study: per mode, the seed rule's picks and the spring's share."""
    lines = [f"note (gait data): {note}" for note in summary["notes"]]
    for mode, d in summary["modes"].items():
        share = d["seed_spring_share"]
        lines.append(
            f"{mode}: seed rule picks k = {d['chosen_stiffness_N_per_m']:g} N/m "
            f"({'=' if d['seed_stiffness_reproduced'] else '!='} seed) and links "
            f"{d['chosen_pair']}"
            + (f" (tied with {', '.join(d['chosen_pair_ties'])})" if d["chosen_pair_ties"] else "")
            + f" ({'=' if d['seed_pair_reproduced'] else '!='} seed); seed "
            f"spring share of peak force {share['spring_share_of_peak_force_pct']:.2f} %, "
            f"energy per stride {share['energy_per_stride_without_spring_J']:.3f} J -> "
            f"{share['energy_per_stride_with_seed_spring_J']:.3f} J "
            f"({share['energy_change_pct']:+.3f} %); lowest-energy k for links 3-4: "
            f"{d['stiffness_scan']['best_stiffness_N_per_m']:.3g} N/m "
            f"({d['stiffness_scan']['best_energy_change_pct']:+.2f} %)")
        own = d["design_springs"]
        if own is not None:
            base = d["no_spring"]["electrical_energy_per_stride_J"]
            energy = own["electrical_energy_per_stride_J"]
            lines.append(f"{mode}: the design's springs "
                         f"({', '.join(sp['pair'] for sp in own['springs'])}): energy per "
                         f"stride {energy:.3f} J ({100 * (energy / base - 1):+.2f} % against no "
                         f"spring), peak |force| {own['peak_abs_actuator_force_N']:.1f} N")
    return "\n".join(lines)


__all__ = ["study_text", "write_study"]
