"""The study: report folder, embedded figures, summary recomputed, sweep order, the choice."""

import base64
import csv
import json
import re

import numpy as np
import pytest
from click.testing import CliRunner

from ankleopt.cli import main
from ankleopt.metrics import force_fluctuation, loading_response_window, push_off_window
from ankleopt.study import SEED_STIFFNESSES


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    result = CliRunner().invoke(main, ["study", "--quiet", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out, result.output


def test_report_folder_contents(report):
    out, output = report
    assert "seed rule picks" in output
    for mode in ("free-swing", "stance"):
        for name in ("fig7", "fig8", "fig9", "motor"):
            for ext in ("png", "svg"):
                assert (out / f"{name}_{mode}.{ext}").stat().st_size > 1000
    for name in ("fig6_link_angles.png", "fig6_link_angles.svg", "stiffness_scan.png",
                 "curves.csv", "stiffness_scan.csv", "summary.json", "report.html"):
        assert (out / name).stat().st_size > 0


def test_html_embeds_every_figure(report):
    out, _ = report
    text = (out / "report.html").read_text()
    embedded = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', text)
    pngs = sorted(out.glob("*.png"))
    assert len(embedded) == len(pngs)
    decoded = {base64.b64decode(e) for e in embedded}
    assert decoded == {p.read_bytes() for p in pngs}
    assert "src=\"http" not in text and "<script" not in text  # self-contained


def test_summary_is_recomputed_from_the_curves(report):
    out, _ = report
    summary = json.loads((out / "summary.json").read_text())
    with (out / "curves.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    pct = np.array([float(r["gait_cycle_pct"]) for r in rows])
    for mode, d in summary["modes"].items():
        key = mode.replace("-", "_")
        for case in d["stiffness_sweep"]:
            column = f"{key}_k{case['stiffness_N_per_m']:g}_3_4_actuator_force_N"
            force = np.array([float(r[column]) for r in rows])
            assert case["peak_abs_actuator_force_N"] == pytest.approx(np.max(np.abs(force)),
                                                                      rel=1e-8)
        # the share of the seed spring is the 1000 N/m curve minus the no-spring curve
        bare = np.array([float(r[f"{key}_no_spring_actuator_force_N"]) for r in rows])
        seed = np.array([float(r[f"{key}_k1000_3_4_actuator_force_N"]) for r in rows])
        share = d["seed_spring_share"]
        assert share["peak_abs_spring_share_of_actuator_force_N"] == pytest.approx(
            np.max(np.abs(seed - bare)), rel=1e-6)
        assert share["peak_abs_actuator_force_without_spring_N"] == pytest.approx(
            np.max(np.abs(bare)), rel=1e-8)
    assert pct[0] == 0.0


def test_sweep_order_and_labels(report):
    out, _ = report
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stiffnesses_N_per_m"] == list(SEED_STIFFNESSES)
    assert summary["pairs"] == ["1-2", "2-3", "3-4", "4-1"]
    for d in summary["modes"].values():
        assert [c["stiffness_N_per_m"] for c in d["stiffness_sweep"]] == list(SEED_STIFFNESSES)
        assert [c["pair"] for c in d["placement_sweep"]] == ["1-2", "2-3", "3-4", "4-1"]
    header = (out / "curves.csv").read_text().splitlines()[0]
    assert "free_swing_k500_3_4_actuator_force_N" in header
    assert "stance_k1000_2_3_electrical_power_W" in header


def test_free_swing_choice_follows_the_precise_criteria(report, tmp_path):
    """Recompute the seed's two criteria from the curves and apply its rule by hand."""
    from ankleopt.gait import load_gait

    out, _ = report
    summary = json.loads((out / "summary.json").read_text())
    gait = load_gait()
    with (out / "curves.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    loading = loading_response_window(gait.toe_off_fraction, gait.opposite_toe_off_fraction)
    push = push_off_window(gait.toe_off_fraction, gait.opposite_heel_strike_fraction)
    fraction = np.array([float(r["gait_cycle_pct"]) for r in rows]) / 100
    in_loading = (fraction >= loading.start - 1e-9) & (fraction <= loading.end + 1e-9)
    in_push = (fraction >= push.start - 1e-9) & (fraction <= push.end + 1e-9)
    fluct, push_force = [], []
    for k in SEED_STIFFNESSES:
        force = np.array([float(r[f"free_swing_k{k:g}_3_4_actuator_force_N"]) for r in rows])
        fluct.append(np.sum(np.abs(np.diff(force[in_loading]))))
        push_force.append(np.max(np.abs(force[in_push])))
        assert fluct[-1] == pytest.approx(
            force_fluctuation(fraction, force, loading).total_variation, rel=1e-9)
    two_smoothest = np.argsort(fluct, kind="stable")[:2]
    chosen = two_smoothest[np.argmax(np.asarray(push_force)[two_smoothest])]
    d = summary["modes"]["free-swing"]
    assert d["chosen_stiffness_N_per_m"] == SEED_STIFFNESSES[chosen]
    assert d["seed_stiffness_reproduced"] == (SEED_STIFFNESSES[chosen] == 1000.0)


def test_custom_sweep_lists(tmp_path):
    result = CliRunner().invoke(main, ["study", "--quiet", "--stiffness", "0,2000,50000",
                                       "--pairs", "3-4,2-3", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["stiffnesses_N_per_m"] == [0.0, 2000.0, 50000.0]
    assert [c["pair"] for c in summary["modes"]["stance"]["placement_sweep"]] == ["3-4", "2-3"]


@pytest.mark.parametrize(("args", "message"), [
    (["--stiffness", "0,abc"], "comma-separated list"),
    (["--stiffness", "-5,0"], "within [0, 1e8]"),
    (["--stiffness", "nan,1000"], "within [0, 1e8]"),
    (["--pairs", "3-4,9-1"], "spring pair '9-1'"),
    (["--pairs", "3-4"], "at least two"),
])
def test_bad_sweep_lists(tmp_path, args, message):
    result = CliRunner().invoke(main, ["study", "--quiet", *args, "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert message in result.output


def test_readme_headline_numbers_match_a_fresh_run(report):
    """The README's study table is what `ankleopt study` computes now (to its printed digits)."""
    from pathlib import Path

    out, _ = report
    summary = json.loads((out / "summary.json").read_text())
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = text.split("<!-- study-numbers")[1].split("\n\n")[0]
    rows = [line.split("|")[1:-1] for line in block.splitlines() if line.startswith("| ")]
    rows = {cells[0].strip(): [c.strip() for c in cells[1:]] for cells in rows[1:]}
    assert set(rows) == {"free-swing", "stance"}
    for mode, cells in rows.items():
        d = summary["modes"][mode]
        share = d["seed_spring_share"]
        scan = d["stiffness_scan"]
        assert cells[0] == f"{share['peak_abs_actuator_force_without_spring_N']:.1f}"
        assert cells[1] == f"{share['spring_share_of_peak_force_pct']:.2f}"
        assert cells[2] == (f"{share['energy_per_stride_without_spring_J']:.3f} → "
                            f"{share['energy_per_stride_with_seed_spring_J']:.3f}")
        assert cells[3] == f"{share['energy_change_pct']:.2f}"
        assert cells[4] == f"{d['chosen_stiffness_N_per_m']:g} N/m, links {d['chosen_pair']}"
        assert cells[5] == f"{scan['best_stiffness_N_per_m']:.3g}"
        assert cells[6] == f"{scan['best_energy_change_pct']:.1f}"


def test_readme_reference_point_sensitivity(report):
    from pathlib import Path

    out, _ = report
    rows = json.loads((out / "summary.json").read_text())["stance_reference_point_sensitivity"]
    assert [r["fraction_of_link3"] for r in rows] == [0.0, 0.5, 1.0]
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    sentence = " ".join(text.split("<!-- sensitivity-numbers -->")[1].split()[:16])
    forces = ", ".join(f"{r['peak_abs_actuator_force_N']:.1f}" for r in rows[:2])
    assert f"peak forces of {forces} and {rows[2]['peak_abs_actuator_force_N']:.1f} N" \
        in sentence
    energies = [f"{r['electrical_energy_per_stride_J']:.2f}" for r in rows]
    assert f"{energies[0]}, {energies[1]} and {energies[2]} J" in " ".join(
        text.split("<!-- sensitivity-numbers -->")[1].split()[:20])
    # the default (midpoint) is the headline's stance case
    summary = json.loads((out / "summary.json").read_text())
    assert rows[1]["peak_abs_actuator_force_N"] == pytest.approx(
        summary["modes"]["stance"]["no_spring"]["peak_abs_actuator_force_N"], rel=1e-12)


def test_study_of_a_design_with_springs_shows_them(tmp_path):
    """`study --design` of a design with a spring (e.g. an optimum) studies that spring too."""
    from ankleopt.design_file import write_design
    from ankleopt.simulation import Design
    from ankleopt.springs import Spring

    design = Design(springs=(Spring(pair="3-4", stiffness=50_000.0, free_length=0.045),))
    path = write_design(design, tmp_path / "best_design.toml")
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["study", "--quiet", "--design", str(path), "--stiffness",
                                       "0,1000", "--pairs", "3-4,2-3", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "the design's springs (3-4)" in result.output
    summary = json.loads((out / "summary.json").read_text())
    for mode in ("free-swing", "stance"):
        own = summary["modes"][mode]["design_springs"]
        assert own["springs"][0]["stiffness_N_per_m"] == 50_000.0
        assert own["electrical_energy_per_stride_J"] != summary["modes"][mode]["no_spring"][
            "electrical_energy_per_stride_J"]
    header = (out / "curves.csv").read_text().splitlines()[0]
    assert "stance_design_springs_actuator_force_N" in header
    assert "the design&#x27;s: 3-4" in (out / "report.html").read_text()


def test_default_study_has_no_design_spring_case(report):
    out, _ = report
    summary = json.loads((out / "summary.json").read_text())
    assert all(m["design_springs"] is None for m in summary["modes"].values())


def test_the_report_links_its_explorer_at_the_studys_design(report):
    out, _ = report
    assert "href='explorer.html'" in (out / "report.html").read_text()
    page = (out / "explorer.html").read_text()
    assert 1_000_000 < len(page) < 4_000_000 and "window.ankleoptExplorer" in page
    assert '["pair","none"]' in page  # the default design has no spring
