"""ankleopt population: every cycle of a trial set under a design, no spring and the seed's
spring; rows checked against direct simulations; mapper invariance; the command's files and
exit codes."""

from __future__ import annotations

import csv
import json
import math
import pickle
import shutil
from dataclasses import replace
from pathlib import Path

import pytest
from click.testing import CliRunner

from ankleopt.cli import main
from ankleopt.errors import AssemblyError
from ankleopt.gait import BUNDLED_DATA_DIRECTORY
from ankleopt.population import (
    METRICS,
    evaluate_cycle,
    population_summary,
    run_population,
)
from ankleopt.simulation import Design, simulate
from ankleopt.springs import Spring
from ankleopt.trials import BUNDLED_SETS, load_trial_set

SCHWARTZ = Path(BUNDLED_SETS["schwartz2008"] or "").parent


@pytest.fixture(scope="module")
def subject01():
    return load_trial_set("subject01")


def test_rows_are_direct_simulations(subject01) -> None:
    result = run_population(subject01)
    assert result.cases == ("no_spring", "seed")  # the default design has no spring
    assert [(r["cycle"], r["case"]) for r in result.rows] == [
        ("subject01/right/cycle0", "no_spring"), ("subject01/right/cycle0", "seed"),
        ("subject01/left/cycle0", "no_spring"), ("subject01/left/cycle0", "seed")]
    seed = Spring(pair="3-4", stiffness=1000.0)
    for row in result.rows:
        gait = subject01.cycle(row["cycle"]).gait
        springs = (seed,) if row["case"] == "seed" else ()
        s = simulate(Design(springs=springs), gait).summary()
        assert row["electrical_energy_per_stride_J"] == s["electrical_energy_per_stride_J"]
        assert row["peak_abs_actuator_force_N"] == s["peak_abs_actuator_force_N"]
        assert row["peak_electrical_power_W"] == s["peak_electrical_power_W"]
        margins = {r["name"]: r["margin_pct"] for r in s["ratings"]}
        assert row["peak_current_margin_pct"] == margins["peak_current"]
        assert row["min_rating_margin_pct"] == min(
            r["margin_pct"] for r in s["ratings"] if r["decides"])
        assert row["feasible"] is not any(r["exceeded"] for r in s["ratings"] if r["decides"])
        assert math.isnan(row["electrical_energy_per_metre_J_per_m"])  # no speed given
        assert row["error"] == ""


def test_the_right_cycle_reproduces_the_study_headline(subject01) -> None:
    # README headline (ankleopt study, stance): 60.814 J without, 60.093 J with the seed spring
    result = run_population(subject01)
    right = {r["case"]: r for r in result.rows if r["side"] == "right"}
    assert right["no_spring"]["electrical_energy_per_stride_J"] == pytest.approx(60.814,
                                                                                 abs=5e-4)
    assert right["seed"]["electrical_energy_per_stride_J"] == pytest.approx(60.093, abs=5e-4)
    assert right["no_spring"]["peak_abs_actuator_force_N"] == pytest.approx(3715.5, abs=0.05)


def test_a_design_with_springs_is_a_case_of_its_own(subject01) -> None:
    design = Design(springs=(Spring(pair="3-4", stiffness=70_800.0),))
    result = run_population(subject01, design)
    assert result.cases == ("design", "no_spring", "seed")
    energy = {r["case"]: r["electrical_energy_per_stride_J"] for r in result.rows
              if r["side"] == "right"}
    assert energy["design"] < energy["seed"] < energy["no_spring"]  # README: -36.8 % at 70.8 kN/m
    assert energy["design"] / energy["no_spring"] - 1 == pytest.approx(-0.368, abs=0.002)


def test_any_mapper_gives_the_same_rows(subject01) -> None:
    serial = run_population(subject01)

    def reversed_map(function, items):  # another order, then put back
        done = [function(item) for item in reversed(items)]
        return done[::-1]

    def pickling_map(function, items):  # as a worker process would see the tasks
        return [pickle.loads(pickle.dumps(function(pickle.loads(pickle.dumps(item)))))
                for item in items]

    for mapper in (reversed_map, pickling_map):
        other = run_population(subject01, mapper=mapper)
        assert len(other.rows) == len(serial.rows)
        for a, b in zip(serial.rows, other.rows, strict=True):
            assert a.keys() == b.keys()
            for key in a:
                assert a[key] == b[key] or (isinstance(a[key], float) and math.isnan(a[key])
                                            and math.isnan(b[key])), key


def test_speed_gives_energy_per_metre_and_worst_cycles() -> None:
    ts = load_trial_set("schwartz2008", samples=400)
    result = run_population(ts)
    for row in result.rows:
        assert row["electrical_energy_per_metre_J_per_m"] == pytest.approx(
            row["electrical_energy_per_stride_J"] / (row["speed_m_s"] * row["period_s"]))
    rows = result.case_rows("no_spring")
    worst = result.worst("no_spring")
    assert worst is not None
    assert worst["electrical_energy_per_stride_J"] == max(
        r["electrical_energy_per_stride_J"] for r in rows)
    summary = population_summary(result)
    stats = summary["cases"]["no_spring"]["statistics"]["peak_abs_actuator_force_N"]
    forces = sorted(r["peak_abs_actuator_force_N"] for r in rows)
    assert stats["count"] == 5 and stats["median"] == forces[2]
    assert stats["min"] == forces[0] and stats["max"] == forces[-1]
    margin = summary["cases"]["no_spring"]["worst"]["rating_margin"]
    assert margin["min_rating_margin_pct"] == min(r["min_rating_margin_pct"] for r in rows)


def test_a_cycle_that_cannot_be_simulated_is_a_named_row(subject01, monkeypatch) -> None:
    import ankleopt.population as population

    real = population.simulate

    def fails_on_left(design, gait):
        if gait.side == "left":
            raise AssemblyError("the linkage does not assemble at sample 3")
        return real(design, gait)

    monkeypatch.setattr(population, "simulate", fails_on_left)
    result = run_population(subject01)
    assert [r["cycle"] for r in result.failures] == ["subject01/left/cycle0"] * 2
    assert all(math.isnan(r[m]) for r in result.failures for m in METRICS)
    assert len(result.case_rows("seed")) == 1
    summary = population_summary(result)
    assert summary["simulation_errors"][0]["message"] == "the linkage does not assemble at " \
                                                          "sample 3"


def test_evaluate_cycle_keeps_each_cycles_own_mass(subject01) -> None:
    cycle = subject01.cycles[0]
    heavy = replace(Design(), body_mass=100.0)
    row = evaluate_cycle(heavy, cycle)
    assert row["body_mass_kg"] == 72.6
    assert row["electrical_energy_per_stride_J"] == evaluate_cycle(Design(), cycle)[
        "electrical_energy_per_stride_J"]


# --- the command ------------------------------------------------------------------------------


def _manifest(folder: Path, *, bad: bool) -> Path:
    for name in ("free.csv", "slow.csv"):
        shutil.copy(SCHWARTZ / name, folder / name)
    text = ('schema_version = 1\n[defaults]\nsamples = 300\n'
            '[[trials]]\nlabel = "free"\nfile = "free.csv"\nspeed_m_s = 1.31\n'
            '[[trials]]\nlabel = "slow"\nfile = "slow.csv"\nspeed_m_s = 0.89\n')
    if bad:
        (folder / "bad.csv").write_text("time_s,hip_flexion_deg\n0,1\n")
        text += '[[trials]]\nlabel = "bad"\nfile = "bad.csv"\n'
    path = folder / "manifest.toml"
    path.write_text(text)
    return path


def test_command_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "out"
    done = CliRunner().invoke(main, ["population", "--trials",
                                     str(_manifest(tmp_path, bad=False)), "--out", str(out)])
    assert done.exit_code == 0, done.output
    assert "worst cycle" in done.output
    for name in ("population.csv", "population_distributions.png",
                 "population_distributions.svg", "population_margins.png",
                 "population_speed.svg", "summary.json", "report.html"):
        assert (out / name).is_file(), name
    rows = list(csv.DictReader((out / "population.csv").read_text().splitlines()))
    assert [(r["cycle"], r["case"]) for r in rows] == [
        ("free/right/cycle0", "no_spring"), ("free/right/cycle0", "seed"),
        ("slow/right/cycle0", "no_spring"), ("slow/right/cycle0", "seed")]
    assert "electrical_energy_per_stride_J" in rows[0] and "peak_current_margin_pct" in rows[0]
    summary = json.loads((out / "summary.json").read_text())
    worst = summary["cases"]["no_spring"]["worst"]["energy"]
    energies = {r["cycle"]: float(r["electrical_energy_per_stride_J"]) for r in rows
                if r["case"] == "no_spring"}
    assert worst["cycle"] == max(energies, key=energies.__getitem__)
    assert summary["load_errors"] == [] and summary["simulation_errors"] == []
    assert worst["cycle"] in (out / "report.html").read_text()
    # the report links its explorer, opened at the design
    assert (out / "explorer.html").stat().st_size > 100_000
    assert "href='explorer.html'" in (out / "report.html").read_text()


def test_command_with_one_bad_trial_exits_4_and_names_it(tmp_path: Path) -> None:
    out = tmp_path / "out"
    done = CliRunner().invoke(main, ["population", "--trials",
                                     str(_manifest(tmp_path, bad=True)), "--out", str(out)])
    assert done.exit_code == 4, done.output
    assert "ERROR (trial not loaded) bad: " in done.output
    summary = json.loads((out / "summary.json").read_text())
    assert [e["trial"] for e in summary["load_errors"]] == ["bad"]
    assert "bad.csv" in summary["load_errors"][0]["message"]
    assert summary["cycles"] == ["free/right/cycle0", "slow/right/cycle0"]
    assert "bad.csv" in (out / "report.html").read_text()


def test_command_when_nothing_loads_exits_2_in_one_line(tmp_path: Path) -> None:
    (tmp_path / "m.csv").write_text("label,file\na,missing.csv\n")
    out = tmp_path / "out"
    done = CliRunner().invoke(main, ["population", "--trials", str(tmp_path / "m.csv"),
                                     "--out", str(out)])
    assert done.exit_code == 2
    assert done.output.count("\n") == 1 and "no trial could be loaded" in done.output
    assert not out.exists()
    done = CliRunner().invoke(main, ["population", "--trials", str(tmp_path / "nothing.toml"),
                                     "--out", str(out)])
    assert done.exit_code == 2 and "nothing.toml" in done.output


def test_command_on_an_opensim_folder_needs_a_body_mass(tmp_path: Path) -> None:
    data = tmp_path / "data"
    data.mkdir()
    for name in ("subject01_walk_IK.mot", "subject01_walk_grf.mot", "subject01_walk_ID.sto"):
        shutil.copy(BUNDLED_DATA_DIRECTORY / name, data / name)
    done = CliRunner().invoke(main, ["population", "--trials", str(data), "--samples", "300",
                                     "--out", str(tmp_path / "a")])
    assert done.exit_code == 2 and "body_mass" in done.output
    done = CliRunner().invoke(main, ["population", "--trials", str(data), "--samples", "300",
                                     "--body-mass", "72.6", "--out", str(tmp_path / "b")])
    # the files state no height: every cycle fails to simulate, each named; the table written
    assert done.exit_code == 4, done.output
    assert "ERROR (cycle not simulated) subject01_walk/left/cycle0 (seed): " in done.output
    assert "height" in done.output
    done = CliRunner().invoke(main, ["population", "--trials", str(data), "--samples", "300",
                                     "--body-mass", "72.6", "--height", "1.8034", "--out",
                                     str(tmp_path / "c")])
    assert done.exit_code == 0, done.output
    rows = list(csv.DictReader((tmp_path / "c" / "population.csv").read_text().splitlines()))
    bundled = run_population(load_trial_set("subject01", samples=300))
    for row, expected in zip(rows, bundled.rows, strict=True):
        assert float(row["electrical_energy_per_stride_J"]) == pytest.approx(
            expected["electrical_energy_per_stride_J"], rel=1e-9)


def test_readme_population_numbers() -> None:
    """The README's population table is what run_population gives on schwartz2008 with
    docs/population_design.toml (the command named next to it)."""

    from ankleopt.design_file import load_design

    root = Path(__file__).resolve().parent.parent
    text = (root / "README.md").read_text(encoding="utf-8")
    block = text.split("<!-- population-numbers")[1].split("\n\n")[0]
    rows = [line for line in block.splitlines()[3:] if line.startswith("| ")]
    result = run_population(load_trial_set("schwartz2008"),
                            load_design(root / "docs" / "population_design.toml"))
    summary = population_summary(result)
    assert len(rows) == 3
    for line, case in zip(rows, ("design", "no_spring", "seed"), strict=True):
        cells = [c.strip() for c in line.strip("|").split("|")]
        c = summary["cases"][case]
        for cell, metric, digits in ((cells[1], "electrical_energy_per_stride_J", 2),
                                     (cells[2], "peak_abs_actuator_force_N", 1),
                                     (cells[3], "peak_electrical_power_W", 1)):
            st = c["statistics"][metric]
            assert cell == (f"{st['median']:.{digits}f} ({st['min']:.{digits}f}-"
                            f"{st['max']:.{digits}f})"), (case, metric)
        assert cells[4] == f"{c['feasible_cycles']} of {c['cycles']}"
        assert cells[5] == c["worst"]["energy"]["cycle"].split("/")[0]
    margin = summary["cases"]["design"]["worst"]["rating_margin"]
    assert f"the smallest margin, {margin['min_rating_margin_pct']:.1f} %, at the " \
           f"{margin['cycle'].split('/')[0]} speed" in " ".join(text.split())


def test_population_on_a_local_cluster_equals_the_serial_run() -> None:
    """Each cycle one task on a real Dask LocalCluster of 2 worker processes (the cases sent
    to each worker once): the same rows, bit for bit, in the set's order."""
    trial_set = load_trial_set("schwartz2008", samples=200)
    serial = run_population(trial_set)
    cluster = run_population(trial_set, scheduler="local", workers=2)
    assert [r["cycle"] for r in cluster.rows] == [r["cycle"] for r in serial.rows]
    for a, b in zip(serial.rows, cluster.rows, strict=True):
        assert a.keys() == b.keys()
        for key, value in a.items():
            assert value == b[key] or (value != value and b[key] != b[key]), key  # nan == nan
