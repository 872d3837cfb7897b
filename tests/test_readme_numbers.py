"""The README's worked example and optimisation numbers are what the commands compute now."""

import json
import math
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from ankleopt.cli import main
from resimulate import resimulated_summary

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


_CODESIGN_RUNS: dict[str, dict] = {}


def _codesign_summary(tmp_path_factory, mode: str, generations: int) -> dict:
    """``ankleopt optimize --vary spring,trajectory,drive --mode MODE`` once per module."""
    key = f"{mode}-{generations}"
    if key not in _CODESIGN_RUNS:
        out = tmp_path_factory.mktemp(f"cd-{key}")
        result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary",
                                           "spring,trajectory,drive", "--mode", mode,
                                           "--generations", str(generations), "--out",
                                           str(out / "run")])
        assert result.exit_code == 0, result.output
        _CODESIGN_RUNS[key] = json.loads((out / "run" / "codesign.json").read_text())
    return _CODESIGN_RUNS[key]


def _check_codesign_row(summary: dict, row: list[str], *, fair_baseline: bool) -> None:
    _, motor, lead, ratio, energy, power, force, rms, feasible = row
    motors = summary["motors"]
    if fair_baseline:  # the same search without the spring, which the spring run prints
        benefit = summary["spring_benefit"]
        entry = next(m for m in motors if m["motor"] == benefit["without_spring_motor"])
        best, value = entry["no_spring"], entry["no_spring"]["electrical_energy_per_stride_J"]
        within = sum(1 for m in motors if m["no_spring"] and m["no_spring"]["feasible"])
        assert entry["motor"] == motor
    else:
        best = next(m for m in motors if m["motor"] == summary["best"]["motor"])
        value = summary["best"]["value"]
        within = sum(m["feasible"] for m in motors)
        assert best["motor"] == motor
    assert f"{1e3 * best['screw_lead_m']:.2f}" == lead
    assert f"{best['reduction_ratio']:.2f}" == ratio
    assert f"{value:.2f}" == energy
    assert f"{best['peak_electrical_power_W']:.1f}" == power
    assert f"{best['peak_abs_actuator_force_N']:.0f}" == force
    assert f"{best['rms_motor_current_A']:.2f}" == rms
    assert f"{within} of {len(motors)}" == feasible


@pytest.mark.slow
@pytest.mark.long
@pytest.mark.parametrize("row", _codesign_rows(), ids=lambda r: r[0])
def test_codesign_table(tmp_path_factory, row):
    """Each co-design row is what its command prints now (200 generations, minutes each: run
    with ``python -m pytest -m long``); the none row is the linear run's fair baseline."""
    mode = "linear" if row[0] == "none" else row[0]
    summary = _codesign_summary(tmp_path_factory, mode, 200)
    _check_codesign_row(summary, row, fair_baseline=row[0] == "none")
    benefit = summary["spring_benefit"]
    said = (f"{benefit['energy_reduction_pct']:.1f} % and "
            f"{benefit['peak_power_reduction_pct']:.1f} %")
    text = " ".join(README.split())
    if row[0] == "linear":
        assert (f"the spring buys {benefit['energy_reduction_pct']:.1f} % of the energy and "
                f"{benefit['peak_power_reduction_pct']:.1f} % of the peak power") in text
    elif row[0] != "none":
        assert f"{row[0]} {said}" in text


@pytest.mark.slow
def test_codesign_on_the_defaults_is_within_every_rating(tmp_path_factory, tmp_path):
    """The acceptance of the co-design: on the bundled defaults (60 generations, 9 motors)
    `optimize --vary spring,trajectory,drive` finds a design within every rating, thermal
    included, and `simulate --design best_design.toml` reports no exceeded limit and the same
    energy to 1e-9; the README's sentence on it is this run's."""
    out = tmp_path_factory.mktemp("cd-defaults") / "run"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary",
                                       "spring,trajectory,drive", "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "codesign.json").read_text())
    assert summary["best"]["feasible"] and summary["best"]["violations"] == []
    resimulated = resimulated_summary(out, tmp_path / "again")
    assert resimulated["motor_limits_exceeded"] == []
    assert resimulated["electrical_energy_per_stride_J"] == pytest.approx(
        summary["best"]["value"], rel=1e-9)
    best = next(m for m in summary["motors"] if m["motor"] == summary["best"]["motor"])
    benefit = summary["spring_benefit"]
    sentence = (f"best {best['motor']}, {summary['best']['value']:.2f} J per stride and "
                f"{best['peak_electrical_power_W']:.1f} W peak, within every rating; "
                f"{sum(m['feasible'] for m in summary['motors'])} of "
                f"{len(summary['motors'])} motors are; the spring buys "
                f"{benefit['energy_reduction_pct']:.1f} % of the energy and "
                f"{benefit['peak_power_reduction_pct']:.1f} % of the peak power against the "
                f"same search without it")
    assert sentence in " ".join(README.split())


def test_codesign_headline_sentence_matches_the_table():
    """The sentence's percentages are those of the table's rows (within the rows' rounding to
    0.01 J and 0.1 W; the long test holds them to the run's own, exactly)."""
    rows = {r[0]: r for r in _codesign_rows()}
    none, linear = rows["none"], rows["linear"]
    text = " ".join(README.split())
    match = re.search(r"the spring buys ([0-9.]+) % of the energy and ([0-9.]+) % of the peak "
                      r"power against that baseline", text)
    assert match, "the README's co-design headline changed; update this test"
    for said, column, half in ((float(match.group(1)), 4, 0.005),
                               (float(match.group(2)), 5, 0.05)):
        a, b = float(linear[column]), float(none[column])
        low = 100 * (1 - (a + half) / (b - half))
        high = 100 * (1 - (a - half) / (b + half))
        assert low - 0.05 <= said <= high + 0.05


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
@pytest.mark.long
@pytest.mark.parametrize("row", _geometry_rows(), ids=lambda r: r[0].split("`")[1])
def test_geometry_codesign_table(tmp_path, row):
    """The geometry co-design's rows (Table 1's linkage, the linkage optimised) are what the
    commands print now; the optimised row's linkage is the README's sentence below the table."""
    linkage = row[0]
    vary = ("geometry," if linkage.startswith("optimised") else "") + "spring,trajectory,drive"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary", vary, "--out",
                                       str(tmp_path)])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "codesign.json").read_text())
    _check_codesign_row(summary, row, fair_baseline=False)  # the columns of the co-design's
    best = next(m for m in summary["motors"] if m["motor"] == summary["best"]["motor"])
    if linkage.startswith("optimised (`cd-geometry`)"):
        g = best["geometry"]
        lengths = "/".join(f"{1e3 * g[f'link{k}_length_m']:.1f}" for k in range(1, 5))
        assert (f"L1–L4 {lengths} mm, θ1 {math.degrees(g['theta1_rad']):.1f}°, θ3-foot "
                f"{math.degrees(g['theta3_foot_rad']):.1f}°, H_MS "
                f"{1e3 * g['mechanism_offset_m']:.1f} mm, stroke "
                f"{1e3 * g['stroke_min_m']:.1f}–{1e3 * g['stroke_max_m']:.1f} mm") \
            in " ".join(README.split())
