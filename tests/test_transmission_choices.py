"""The co-design's transmission choices: the CLI's lead and ratio ranges and standard leads,
and a user's table of real screws (``--screws``) whose rows keep their own efficiencies (by
power direction) and inertia."""

from __future__ import annotations

import json
import re
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given
from hypothesis import strategies as st

from ankleopt import Design
from ankleopt.cli import main
from ankleopt.drive import BallScrew, Drive, Reduction, drive_response, drive_summary
from ankleopt.drive.screws import SCREW_COLUMNS, load_screws, read_screws
from ankleopt.errors import DesignError, OptimizationError
from ankleopt.gait import load_gait
from ankleopt.optimize.codesign import CoDesignProblem, CoDesignSettings
from resimulate import resimulated_summary

EXAMPLE = Path(__file__).resolve().parents[1] / "docs" / "example_screws.csv"
HEADER = ",".join(SCREW_COLUMNS)
FAST = ["optimize", "--quiet", "--motors", "design", "--scheduler", "serial",
        "--generations", "1"]


@pytest.fixture(scope="module")
def gait():
    return load_gait()


def _run(args: list[str]):
    return CliRunner().invoke(main, [*FAST, *args])


def _settings(out: Path) -> str:
    return json.loads((out / "codesign.json").read_text())["settings"]


# -- the CLI's options reach the settings ------------------------------------------------------
def test_lead_and_ratio_ranges_reach_the_search(tmp_path):
    out = tmp_path / "o"
    result = _run(["--vary", "drive", "--lead-range", "2,6", "--ratio-range", "1.5,3",
                   "--out", str(out)])
    assert result.exit_code in (0, 3), result.output
    settings = _settings(out)
    assert "lead_bounds=(0.002, 0.006)" in settings
    assert "ratio_bounds=(1.5, 3.0)" in settings
    drive = json.loads((out / "codesign.json").read_text())["motors"][0]
    assert 0.002 <= drive["screw_lead_m"] <= 0.006
    assert 1.5 <= drive["reduction_ratio"] <= 3.0
    assert drive["screw"] is None  # the lead-angle law's screw, not a table's


def test_standard_leads_snap_from_the_cli(tmp_path):
    out = tmp_path / "o"
    result = _run(["--vary", "drive", "--leads", "5,2,4", "--out", str(out)])
    assert result.exit_code in (0, 3), result.output
    settings = _settings(out)
    assert "leads=(0.002, 0.004, 0.005)" in settings
    assert "lead_bounds=(0.002, 0.005)" in settings  # the list's range: every lead reachable
    lead = json.loads((out / "codesign.json").read_text())["motors"][0]["screw_lead_m"]
    assert lead in (0.002, 0.004, 0.005)


@pytest.mark.parametrize(("args", "words"), [
    (["--vary", "spring", "--lead-range", "1,5"], ["--lead-range", "--vary ...,drive"]),
    (["--lead-range", "1,5"], ["--lead-range", "--vary ...,drive"]),
    (["--vary", "spring", "--screws", str(EXAMPLE)], ["--screws", "--vary ...,drive"]),
    (["--vary", "drive", "--lead-range", "5,1"], ["--lead-range", "'5,1'", "0 < MIN < MAX"]),
    (["--vary", "drive", "--lead-range", "0,5"], ["--lead-range", "'0,5'", "100 mm"]),
    (["--vary", "drive", "--lead-range", "-1,5"], ["--lead-range", "'-1,5'", "0 < MIN"]),
    (["--vary", "drive", "--lead-range", "1,5,7"], ["--lead-range", "two numbers"]),
    (["--vary", "drive", "--lead-range", "a,b"], ["--lead-range", "'a,b'", "MIN < MAX"]),
    (["--vary", "drive", "--ratio-range", "0.5,3"], ["--ratio-range", "'0.5,3'", "1 <= MIN"]),
    (["--vary", "drive", "--ratio-range", "3,3"], ["--ratio-range", "'3,3'", "MIN < MAX"]),
    (["--vary", "drive", "--ratio-range", "1,nan"], ["--ratio-range", "finite"]),
    (["--vary", "drive", "--leads", "1,2,0"], ["--leads", "'1,2,0'", "(0, 100] mm"]),
    (["--vary", "drive", "--leads", "2,2"], ["--leads", "repeats"]),
    (["--vary", "drive", "--leads", "2,4", "--lead-range", "3,5"],
     ["--leads", "2 mm", "3-5 mm"]),
    (["--vary", "drive", "--leads", "20"], ["--leads", "20 mm", "1-10 mm"]),
    (["--vary", "drive", "--screws", str(EXAMPLE), "--leads", "2"], ["--screws", "--leads"]),
    (["--vary", "drive", "--lead-range", "0.1,5"], ["finest lead 0.1 mm", "back-drive"]),
])
def test_bad_transmission_options_are_one_line_exit_2(tmp_path, args, words):
    result = _run([*args, "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    for word in words:
        assert word in lines[0], lines[0]
    assert not (tmp_path / "o").exists()


def test_transmission_options_reach_the_robust_codesign(tmp_path):
    """With --trials the robust co-design searches the same transmission ranges."""
    import tomllib

    out = tmp_path / "o"
    result = _run(["--vary", "drive", "--trials", "bundled", "--ratio-range", "1,1.5",
                   "--lead-range", "3,4", "--out", str(out)])
    assert result.exit_code in (0, 3), result.output
    design = tomllib.loads((out / "best_design.toml").read_text())
    assert 1.0 <= design["reduction"]["ratio"] <= 1.5
    assert 0.003 <= design["screw"]["lead_m"] <= 0.004


# -- the screw table in the search ------------------------------------------------------------
def test_codesign_with_screws_chooses_a_row_and_resimulates(tmp_path):
    table = tmp_path / "screws.csv"
    shutil.copy(EXAMPLE, table)
    rows = load_screws(table)
    out = tmp_path / "o"
    result = _run(["--vary", "drive", "--screws", str(table), "--generations", "2",
                   "--out", str(out)])
    assert result.exit_code in (0, 3), result.output
    summary = json.loads((out / "codesign.json").read_text())
    name = summary["motors"][0]["screw"]
    assert f"its screw: {name} " in result.output
    from ankleopt.design_file import load_design

    chosen = load_design(out / "best_design.toml").drive.screw
    assert chosen in rows  # exactly one row: lead, diameter, efficiencies, inertia, name
    assert chosen.name == name and [r.name for r in rows].count(name) == 1
    resimulated = resimulated_summary(out, tmp_path / "again")
    assert resimulated["electrical_energy_per_stride_J"] == pytest.approx(
        summary["best"]["value"], rel=1e-9)


def _screw_problem(gait, screws):
    settings = CoDesignSettings(vary=("drive",), screws=tuple(screws))
    return CoDesignProblem(Design(), settings, gait=gait)


def test_each_index_is_its_row_sorted_by_lead(gait):
    rows = load_screws(EXAMPLE)
    shuffled = (rows[3], rows[0], rows[5], rows[1], rows[4], rows[2])
    problem = _screw_problem(gait, shuffled)
    assert problem.names == ["drive_screw", "drive_ratio"]
    assert problem.bounds[0] == (-0.5, len(rows) - 0.5)
    leads = [s.lead for s in rows]
    assert leads == sorted(leads)
    for i, row in enumerate(rows):
        for offset in (-0.49, 0.0, 0.49):
            drive = problem.drive_for(np.array([i + offset, 2.5]))
            assert drive.screw is row  # the row itself, not the lead-angle law
            assert drive.reduction.ratio == 2.5
    assert problem.drive_for(np.array([-0.5, 2.0])).screw is rows[0]
    assert problem.drive_for(np.array([len(rows) - 0.5, 2.0])).screw is rows[-1]
    # the reference vector is the row nearest the base design's 2 mm lead
    assert problem.reference_vector()[0] == 1.0


def test_a_rows_efficiencies_are_used_by_power_direction(gait):
    """Two screws that differ only in their back-driven efficiency: the search's energy of each
    equals the drive law on a Drive built by hand with that row, and the motor torque differs
    exactly on the back-driven samples (F v < 0), by the law's gain there."""
    good = BallScrew(name="good", source="test", lead=0.004, diameter=0.008,
                     efficiency_driving=0.93, efficiency_backdriven=0.91, inertia=3e-7)
    poor = replace(good, name="poor", efficiency_backdriven=0.55)
    assert poor.efficiency_backdriven != good.with_lead(0.0041).efficiency_backdriven
    problem = _screw_problem(gait, [good, poor])
    index = {s.name: i for i, s in enumerate(problem.screws)}
    chain = problem._fixed
    force, velocity = chain.force[0], chain.stroke_velocity[0]
    acceleration = chain.stroke_acceleration[0]
    backdriven = force * velocity < 0.0
    assert backdriven.any() and (~backdriven).any()
    ratio = 2.7
    base = Design().drive
    torques, energies = {}, {}
    for screw in (good, poor):
        by_hand = Drive(screw=BallScrew(lead=0.004, diameter=0.008, efficiency_driving=0.93,
                                        efficiency_backdriven=screw.efficiency_backdriven,
                                        inertia=3e-7),
                        reduction=Reduction(ratio=ratio, efficiency=base.reduction.efficiency),
                        motor=base.motor)
        evaluation = problem.evaluate(np.array([index[screw.name], ratio]))
        summary = drive_summary(by_hand, force, velocity, acceleration, period=gait.period)
        assert evaluation.objectives["energy"][0] == pytest.approx(
            float(summary.energy_with_regeneration), rel=1e-12)
        response = drive_response(by_hand, force, velocity, acceleration)
        by_samples = response.summary(gait.period).energy_with_regeneration
        assert float(summary.energy_with_regeneration) == pytest.approx(
            float(by_samples), rel=1e-9)
        torques[screw.name] = response.motor_torque
        energies[screw.name] = float(summary.energy_with_regeneration)
    np.testing.assert_array_equal(torques["good"][~backdriven], torques["poor"][~backdriven])
    gain = (0.004 / (2 * np.pi)) * base.reduction.efficiency / ratio  # [N m/N] per eta_b
    np.testing.assert_allclose(torques["good"][backdriven] - torques["poor"][backdriven],
                               gain * (0.91 - 0.55) * force[backdriven], rtol=1e-9, atol=1e-12)
    assert energies["good"] != energies["poor"]


def test_screw_settings_are_validated():
    row = BallScrew(name="a", source="test")
    with pytest.raises(OptimizationError, match="give one"):
        CoDesignSettings(screws=(row,), leads=(0.002,))
    with pytest.raises(OptimizationError, match="with a name"):
        CoDesignSettings(screws=(BallScrew(),))
    with pytest.raises(OptimizationError, match="repeats"):
        CoDesignSettings(screws=(row, replace(row, lead=0.004)))
    with pytest.raises(OptimizationError, match="non-empty"):
        CoDesignSettings(screws=())
    with pytest.raises(OptimizationError, match="outside lead_bounds"):
        CoDesignSettings(leads=(0.002, 0.012))
    with pytest.raises(OptimizationError, match=">= 1"):
        CoDesignSettings(ratio_bounds=(0.5, 3.0))


def test_a_named_screw_at_another_lead_is_no_longer_that_screw():
    row = BallScrew(name="a", source="test")
    assert row.with_lead(row.lead) is row
    other = row.with_lead(0.004)
    assert other.name is None and other.source is None


# -- the reader -------------------------------------------------------------------------------
def test_the_example_table_is_the_lead_angle_law_at_8_mm():
    """docs/example_screws.csv is illustrative: the assumed screw at other leads, its values
    BallScrew.with_lead's to the 4 digits it gives."""
    rows = load_screws(EXAMPLE)
    assert len(rows) == 6 and all(r.name and r.source for r in rows)
    for row in rows:
        assert row.diameter == 0.008
        law = BallScrew().with_lead(row.lead)
        assert row.efficiency_driving == pytest.approx(law.efficiency_driving, abs=5e-5)
        assert row.efficiency_backdriven == pytest.approx(law.efficiency_backdriven, abs=5e-5)
        assert row.inertia == law.inertia
    assert "ILLUSTRATIVE" in EXAMPLE.read_text()


@given(st.lists(st.tuples(st.floats(0.01, 100.0), st.floats(0.01, 100.0),
                          st.floats(0.001, 1.0), st.floats(0.001, 1.0),
                          st.floats(0.0, 1.0)), min_size=1, max_size=5))
def test_rows_read_back_in_si(rows):
    text = HEADER + "\n" + "\n".join(
        f"s{i},{lead!r},{diameter!r},{d!r},{b!r},{inertia!r},datasheet {i}"
        for i, (lead, diameter, d, b, inertia) in enumerate(rows))
    screws = read_screws(text, "t.csv")
    assert [s.name for s in screws] == [f"s{i}" for i in range(len(rows))]
    for screw, (lead, diameter, d, b, inertia) in zip(screws, rows, strict=True):
        assert screw.lead == lead * 1e-3 and screw.diameter == diameter * 1e-3
        assert (screw.efficiency_driving, screw.efficiency_backdriven) == (d, b)
        assert screw.inertia == inertia and screw.source.startswith("datasheet")


GOOD = "a,2,8,0.9,0.8,1e-7,datasheet"


@pytest.mark.parametrize(("text", "words"), [
    ("", ["empty screw table", "no header"]),
    ("# only a comment\n", ["empty screw table", "no header"]),
    (HEADER + "\n", ["empty screw table", "no rows"]),
    ("name,lead_mm,diameter_mm,efficiency_driving,inertia_kg_m2,source\n"
     "a,2,8,0.9,1e-7,x\n", ["line 1", "missing column efficiency_backdriven"]),
    (HEADER + ",colour\n" + GOOD + ",red\n", ["line 1", "unknown column colour"]),
    (HEADER + "\n" + GOOD + "\nb,two,8,0.9,0.8,1e-7,x\n",
     ["line 3", "column lead_mm", "'two'", "not a number", "(0, 100] mm"]),
    (HEADER + "\nb,2,8,0,0.8,1e-7,x\n",
     ["line 2", "column efficiency_driving", "'0'", "(0, 1]"]),
    (HEADER + "\nb,2,8,0.9,1.2,1e-7,x\n",
     ["line 2", "column efficiency_backdriven", "'1.2'", "(0, 1]"]),
    (HEADER + "\nb,2,8,0.9,0.8,-1e-7,x\n",
     ["line 2", "column inertia_kg_m2", "'-1e-7'", "[0, 1] kg m^2"]),
    (HEADER + "\nb,2,8,0.9,0.8,inf,x\n", ["column inertia_kg_m2", "'inf'"]),
    (HEADER + "\nb,-2,8,0.9,0.8,1e-7,x\n", ["column lead_mm", "'-2'", "(0, 100] mm"]),
    (HEADER + "\nb,2,0,0.9,0.8,1e-7,x\n", ["column diameter_mm", "'0'"]),
    (HEADER + "\nb,2,8,0.9,0.8,1e-7,\n", ["line 2", "column source is empty"]),
    (HEADER + "\n,2,8,0.9,0.8,1e-7,x\n", ["line 2", "column name is empty"]),
    (HEADER + "\nb,2,8,0.9,0.8,1e-7\n", ["line 2", "6 fields, expected 7"]),
    (HEADER + "\n" + GOOD + "\n" + GOOD + "\n", ["line 3", "'a'", "unique"]),
])
def test_bad_tables_name_file_line_column_value_and_range(tmp_path, text, words):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(DesignError) as error:
        load_screws(path)
    message = str(error.value)
    assert message.startswith(str(path)) and "\n" not in message
    for word in words:
        assert word in message, message


def test_a_bad_table_from_the_cli_is_one_line(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text(HEADER + "\nb,2,8,0.9,0.8,-1,x\n")
    result = _run(["--vary", "drive", "--screws", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert re.fullmatch(r"error: .*bad\.csv: line 2: column inertia_kg_m2 = '-1' .*\n",
                        result.output), result.output
    missing = _run(["--vary", "drive", "--screws", str(tmp_path / "none.csv"),
                    "--out", str(tmp_path / "o")])
    assert missing.exit_code == 2 and "no such screw table file" in missing.output


def test_the_first_or_last_screw_of_the_table_is_flagged_as_a_bound(gait):
    """An optimum on the table's finest or coarsest screw is limited by the table: flagged by
    its row, whatever the index variable's value within that row."""
    from types import SimpleNamespace

    from ankleopt.optimize.codesign_runner import MotorRun

    rows = load_screws(EXAMPLE)
    problem = _screw_problem(gait, rows)

    def flags(index: float) -> list[str]:
        run = MotorRun(motor=problem.design.drive.motor, problem=problem,
                       result=SimpleNamespace(x=np.array([index, 2.5])),  # type: ignore[arg-type]
                       simulation=None, violations=())  # type: ignore[arg-type]
        return [f for f in run.at_bounds if f.startswith("drive_screw")]

    assert flags(0.3) == [f"drive_screw at the finest screw of the table ({rows[0].name}, "
                          f"lead {1e3 * rows[0].lead:.4g} mm)"]
    assert flags(len(rows) - 0.5)[0].startswith("drive_screw at the coarsest screw")
    assert flags(-0.5)[0].startswith("drive_screw at the finest screw")
    assert flags(2.0) == []  # a row inside the table, even near an index bound of its own
