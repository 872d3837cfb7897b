"""The README's worked example and optimisation numbers are what the commands compute now."""

import json
import math
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from ankleopt.cli import main

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def _worked_example_rows():
    block = README.split("One worked example, the seed's spring in both modes")[1]
    block = block.split("\n\n")[1]
    rows = [[c.strip() for c in line.split("|")[1:-1]] for line in block.splitlines()
            if line.startswith("| ") and not line.startswith("| mode")]
    return rows


@pytest.mark.parametrize("row", _worked_example_rows(), ids=lambda r: f"{r[0]}-{r[1]}")
def test_worked_example_table(tmp_path, row):
    mode, spring, force, power, energy = row
    args = ["simulate", "--load-mode", mode, "--out", str(tmp_path)]
    if spring != "none":
        args += ["--spring", spring.split(",")[0], "--stiffness", "1000"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert f"{summary['peak_abs_actuator_force_N']:.1f}" == force
    assert f"{summary['peak_actuator_power_W']:.1f}" == power
    assert f"{summary['electrical_energy_per_stride_J']:.2f}" == energy


def test_optimize_headline(tmp_path):
    match = re.search(r"finds a spring with ([0-9.]+) J per stride: ([0-9.]+) % below no spring\s+"
                      r"and ([0-9.]+) % below the seed's spring", README)
    assert match, "the README's optimisation sentence changed; update this test"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    best = json.loads((tmp_path / "optimization.json").read_text())["best"]
    assert f"{best['resimulated_value']:.1f}" == match.group(1)
    assert f"{best['improvement_over_no_spring_pct']:.1f}" == match.group(2)
    assert f"{best['improvement_over_seed_spring_pct']:.1f}" == match.group(3)
    assert best["value"] == pytest.approx(best["resimulated_value"], rel=1e-9)


def _codesign_rows():
    block = README.split("<!-- codesign-numbers:")[1].split("\n\n")[0]
    return [[c.strip() for c in line.split("|")[1:-1]] for line in block.splitlines()
            if line.startswith("| ") and not line.startswith("| spring")]


@pytest.mark.slow
@pytest.mark.parametrize("row", [r for r in _codesign_rows() if r[0] in ("none", "linear")],
                         ids=lambda r: r[0])
def test_codesign_table(tmp_path, row):
    """The co-design rows without and with a linear spring are what the commands print now
    (the clutched and nonlinear rows take a minute each: run their commands by hand)."""
    spring, motor, lead, ratio, energy, power, rms, feasible = row
    vary = "trajectory,drive" if spring == "none" else "spring,trajectory,drive"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary", vary, "--mode",
                                       "linear", "--ankle-band-deg", "7", "--out",
                                       str(tmp_path)])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "codesign.json").read_text())
    best = next(m for m in summary["motors"] if m["motor"] == summary["best"]["motor"])
    assert best["motor"] == motor
    assert f"{1e3 * best['screw_lead_m']:.2f}" == lead
    assert f"{best['reduction_ratio']:.2f}" == ratio
    assert f"{summary['best']['value']:.2f}" == energy
    assert f"{best['peak_electrical_power_W']:.1f}" == power
    assert f"{best['rms_motor_current_A']:.2f}" == rms
    assert f"{sum(m['feasible'] for m in summary['motors'])} of {len(summary['motors'])}" \
        == feasible


def test_codesign_headline_sentence_matches_the_table():
    rows = {r[0]: r for r in _codesign_rows()}
    none, linear = rows["none"], rows["linear"]
    energy = 100 * (1 - float(linear[4]) / float(none[4]))
    power = 100 * (1 - float(linear[5]) / float(none[5]))
    assert f"the spring buys {energy:.1f} % of the energy and {power:.1f} % of the peak power" \
        in " ".join(README.split())


def test_codesign_against_the_seed_design_sentence():
    """The seed design's numbers quoted beside the co-design are what simulate prints."""
    from ankleopt import simulate

    summary = simulate().summary()
    rows = {r[0]: r for r in _codesign_rows()}
    energy = summary["electrical_energy_per_stride_J"]
    power = summary["peak_electrical_power_W"]
    text = " ".join(README.split())
    assert (f"({100 * (1 - float(rows['linear'][4]) / energy):.1f} % and "
            f"{100 * (1 - float(rows['linear'][5]) / power):.1f} % against the seed's design: "
            f"{energy:.2f} J, {power:.1f} W)") in text


def _geometry_rows():
    block = README.split("<!-- geometry-numbers:")[1].split("\n\n")[0]
    return [[c.strip() for c in line.split("|")[1:-1]] for line in block.splitlines()
            if line.startswith("| ") and not line.startswith("| linkage")]


@pytest.mark.slow
@pytest.mark.parametrize("row", _geometry_rows(), ids=lambda r: r[0].split("`")[1])
def test_geometry_codesign_table(tmp_path, row):
    """The geometry co-design's rows (Table 1's linkage, the linkage optimised) are what the
    commands print now; the optimised row's linkage is the README's sentence below the table."""
    linkage, motor, lead, ratio, energy, power, force, rms, feasible = row
    vary = ("geometry," if linkage.startswith("optimised") else "") + "spring,trajectory,drive"
    band = "5" if "±5°" in linkage else "7"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary", vary,
                                       "--ankle-band-deg", band, "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "codesign.json").read_text())
    best = next(m for m in summary["motors"] if m["motor"] == summary["best"]["motor"])
    assert best["motor"] == motor
    assert f"{1e3 * best['screw_lead_m']:.2f}" == lead
    assert f"{best['reduction_ratio']:.2f}" == ratio
    assert f"{summary['best']['value']:.2f}" == energy
    assert f"{best['peak_electrical_power_W']:.1f}" == power
    assert f"{best['peak_abs_actuator_force_N']:.0f}" == force
    assert f"{best['rms_motor_current_A']:.2f}" == rms
    assert f"{sum(m['feasible'] for m in summary['motors'])} of {len(summary['motors'])}" \
        == feasible
    if linkage.startswith("optimised (`cd-geometry`)"):
        g = best["geometry"]
        lengths = "/".join(f"{1e3 * g[f'link{k}_length_m']:.1f}" for k in range(1, 5))
        assert (f"L1–L4 {lengths} mm, θ1 {math.degrees(g['theta1_rad']):.1f}°, θ3-foot "
                f"{math.degrees(g['theta3_foot_rad']):.1f}°, H_MS "
                f"{1e3 * g['mechanism_offset_m']:.1f} mm, stroke "
                f"{1e3 * g['stroke_min_m']:.1f}–{1e3 * g['stroke_max_m']:.1f} mm") \
            in " ".join(README.split())
