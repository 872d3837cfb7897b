"""What the optimize command reports: a front the optimum does not dominate, bounds flagged,
units in every table."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from ankleopt.cli import main
from ankleopt.optimize.problem import SpringProblem, SpringSlot
from ankleopt.optimize.runner import at_bounds, dominated_by
from ankleopt.simulation import Design


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("opt")
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out, result.output


def test_dominated_by_by_hand():
    values = np.array([[1.0, 5.0], [2.0, 2.0], [3.0, 3.0], [2.0, 2.0]])
    assert dominated_by(values, np.array([2.0, 2.0])).tolist() == [False, False, True, False]


def test_no_front_member_is_dominated_by_the_optimum(run):
    out, _ = run
    summary = json.loads((out / "optimization.json").read_text())
    best = summary["runs"][0]["variables"]
    rows = np.genfromtxt(out / "pareto.csv", delimiter=",", names=True)
    names = rows.dtype.names
    variables = np.column_stack([rows[n] for n in names if n.startswith("spring1")])
    objectives = np.column_stack([rows["energy_J"], rows["peak_force_N"]])
    feasible = rows["feasible"] == 1.0
    x = np.array(list(best.values()))
    here = np.flatnonzero(np.all(np.isclose(variables, x, rtol=1e-9, atol=1e-12), axis=1))
    assert here.size == 1, "the optimum is a member of the front"
    point = objectives[here[0]]
    assert not np.any(dominated_by(objectives[feasible], point))


def test_an_optimum_on_a_bound_is_flagged(tmp_path, run):
    out = tmp_path / "soft"
    # the optimum wants ~1.6e5 N/m; capped at 2e4 N/m it sits on the cap
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--stiffness-max", "20000",
                                       "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "optimization.json").read_text())
    flags = summary["best"]["at_bounds"]
    assert any(f.startswith("spring1_3-4_stiffness at its upper bound 2e+04") for f in flags)
    assert "on a bound of its variables" in result.output
    assert "On a bound:" in (out / "report.html").read_text()
    default, console = run
    unflagged = json.loads((default / "optimization.json").read_text())["best"]["at_bounds"]
    assert not any("stiffness" in f for f in unflagged)
    assert ("on a bound" in console) == bool(unflagged)


def test_at_bounds_by_hand():
    problem = SpringProblem(Design(), [SpringSlot(pair="3-4", stiffness_bounds=(0.0, 1000.0),
                                                  free_length_bounds=(0.01, 0.1))])
    low, high = np.array(problem.bounds).T
    middle = (low + high) / 2
    assert at_bounds(problem, middle) == []
    x = middle.copy()
    x[0], x[1] = 1000.0, 0.01
    assert at_bounds(problem, x) == ["spring1_3-4_stiffness at its upper bound 1000",
                                     "spring1_3-4_free_length at its lower bound 0.01"]


def test_every_table_of_the_report_has_units(run):
    out, _ = run
    text = (out / "report.html").read_text()
    for header in ("energy per stride [J]", "peak electrical power [W]",
                   "peak |actuator force| [N]", "RMS current [A]", "<th>unit</th>"):
        assert header in text
    assert "<td>N/m</td>" in text and "<td>m</td>" in text


def test_the_report_links_its_explorer_at_the_optimum(run):
    out, _ = run
    assert "href='explorer.html'" in (out / "report.html").read_text()
    page = (out / "explorer.html").read_text()
    from ankleopt.design_file import load_design

    stiffness = load_design(out / "best_design.toml").springs[0].stiffness
    assert f'["stiffness",{stiffness!r}]' in page  # opened at the optimum


def test_a_clutch_window_on_the_whole_cycle_has_no_bound():
    """Engage and release over [0, 1] wrap around the cycle (0 is 1): never flagged; on a
    user's narrower range they are bounds like any other."""
    from ankleopt.springs import SpringMode

    whole = SpringProblem(Design(), [SpringSlot(pair="3-4", mode=SpringMode.CLUTCHED)])
    names = whole.variable_names()
    low, high = np.array(whole.bounds).T
    x = (low + high) / 2
    x[names.index("spring1_3-4_engage")] = 0.0
    x[names.index("spring1_3-4_release")] = 1.0
    assert at_bounds(whole, x) == []
    narrow = SpringProblem(Design(), [SpringSlot(pair="3-4", mode=SpringMode.CLUTCHED,
                                                 engage_bounds=(0.1, 0.3))])
    low, high = np.array(narrow.bounds).T
    y = (low + high) / 2
    y[names.index("spring1_3-4_engage")] = 0.1
    assert at_bounds(narrow, y) == ["spring1_3-4_engage at its lower bound 0.1"]
