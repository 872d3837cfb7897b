"""Co-design with the geometry varying: every candidate exact on its own geometry, the optimum
re-simulated through ``ankleopt simulate --design``."""

from __future__ import annotations

import json
import math
import tomllib

import numpy as np
import pytest
from click.testing import CliRunner

from ankleopt import simulate
from ankleopt.cli import main
from ankleopt.errors import OptimizationError
from ankleopt.gait import load_gait
from ankleopt.optimize.codesign import CoDesignProblem, CoDesignSettings
from ankleopt.optimize.geometry_codesign import GeometryCoDesignProblem, geometry_violations
from ankleopt.optimize.geometry_space import GEOMETRY_VARIABLES, GeometrySettings
from ankleopt.optimize.problem import SpringSlot
from ankleopt.simulation import Design
from ankleopt.task import TaskLimits, task_constraints, transmission_angle
from resimulate import resimulated_summary

VARY = ("geometry", "spring", "trajectory", "drive")


@pytest.fixture(scope="module")
def gait():
    return load_gait()


@pytest.fixture(scope="module")
def problem(gait):
    design = Design()
    slot = SpringSlot.along_links(design.geometry, "3-4", 0.008)
    settings = CoDesignSettings(vary=VARY, slot=slot, task=TaskLimits(ankle_band=0.12))
    return GeometryCoDesignProblem(design, settings, gait=gait)


def _valid_rows(problem, count, seed=1):
    rng = np.random.default_rng(seed)
    low = np.array([b[0] for b in problem.bounds])
    high = np.array([b[1] for b in problem.bounds])
    rows = low + rng.random((400, problem.dimension)) * (high - low)
    evaluation = problem.evaluate(rows)
    ok = np.isfinite(evaluation.details["envelope_width"])  # assembles, trajectory built
    return rows[ok][:count], evaluation


def test_the_geometry_variables_follow_the_other_parts(problem):
    geometry = [n for n in problem.variable_names() if n.startswith("geometry_")]
    assert geometry == [f"geometry_{n}" for n in GEOMETRY_VARIABLES]
    design = problem.design_for(problem.reference_vector())
    assert design.geometry == problem.design.geometry  # the base is Table 1


def test_each_candidate_equals_a_full_simulation_of_its_design(problem):
    """Energy, peak force, peak power and the task constraints' values of random valid
    candidates from the batched chain equal simulate() of each design (same grid) to 1e-9."""
    rows, _ = _valid_rows(problem, 4)
    assert len(rows) == 4
    evaluation = problem.evaluate(rows)
    for i, row in enumerate(rows):
        design = problem.design_for(row)
        full = simulate(design, problem.gait)
        summary = full.summary()
        assert evaluation.objectives["energy"][i] == pytest.approx(
            summary["electrical_energy_per_stride_J"], rel=1e-9)
        assert evaluation.objectives["peak_force"][i] == pytest.approx(
            summary["peak_abs_actuator_force_N"], rel=1e-9)
        assert evaluation.objectives["peak_power"][i] == pytest.approx(
            summary["peak_electrical_power_W"], rel=1e-9)
        tasks = task_constraints(full, problem.settings.task)
        for name in ("ankle_band", "ankle_work", "transmission_angle", "singularity_distance"):
            assert evaluation.details[name][i] == pytest.approx(float(tasks[name].value),
                                                                rel=1e-9, abs=1e-12), name
        angle = float(np.min(transmission_angle(design.geometry, full.stroke.stroke)))
        limit = problem.design_limits["transmission_angle"]
        assert evaluation.constraints["transmission_angle"][i] == pytest.approx(
            1 - angle / limit, rel=1e-12)


def test_a_candidate_that_cannot_assemble_is_rejected_finitely(problem):
    """L1 at its lower bound, L4 too and the longest stroke: L1 + L4 < stroke_max."""
    x = problem.reference_vector()
    names = problem.variable_names()
    for name in ("geometry_link1_length", "geometry_link4_length"):
        x[names.index(name)] = problem.bounds[names.index(name)][0]
    x[names.index("geometry_stroke_max")] = problem.bounds[names.index("geometry_stroke_max")][1]
    evaluation = problem.evaluate(np.stack([x, problem.reference_vector()]))
    assert evaluation.constraints["assembly"][0] > 1.0
    assert all(np.isfinite(v).all() for v in evaluation.objectives.values())
    assert evaluation.objectives["energy"][0] == evaluation.objectives["energy"][1]
    for name, values in evaluation.constraints.items():
        if name not in ("assembly", "link_length", "actuator_length"):
            assert values[0] == 1.0, name


def test_the_plain_problem_refuses_geometry():
    with pytest.raises(OptimizationError, match="GeometryCoDesignProblem"):
        CoDesignProblem(Design(), CoDesignSettings(vary=("geometry", "drive")))
    with pytest.raises(OptimizationError, match="geometry variables"):
        GeometrySettings(variables=("link5_length",))
    with pytest.raises(OptimizationError, match="theta1"):
        GeometrySettings(bounds={"theta1": (1.0, 0.5)})


def test_the_command_resimulates_to_the_reported_numbers_and_carries_the_geometry(tmp_path,
                                                                                   gait):
    """A short run: best_design.toml holds the found geometry, ``simulate --design``
    reproduces the reported energy to 1e-9 and the reported violations are the full
    simulation's."""
    out = tmp_path / "geo"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary", ",".join(VARY),
                                       "--motors", "design", "--generations", "4",
                                       "--ankle-band-deg", "7", "--out", str(out)])
    assert result.exit_code in (0, 3), result.output
    summary = json.loads((out / "codesign.json").read_text())
    toml = tomllib.loads((out / "best_design.toml").read_text())
    variables = summary["motors"][0]["variables"]
    for name in GEOMETRY_VARIABLES:
        assert toml["geometry"][f"{name}_{'rad' if name.startswith('theta') else 'm'}"] == \
            pytest.approx(variables[f"geometry_{name}"], rel=1e-12)
    resimulated = resimulated_summary(out, tmp_path / "again")
    assert resimulated["electrical_energy_per_stride_J"] == pytest.approx(
        summary["best"]["value"], rel=1e-9)
    assert summary["best"]["feasible"] == (summary["best"]["violations"] == [])


def test_full_violations_name_build_limits(gait):
    """Table 1 in a 110 mm wide box: the full check names the envelope."""
    from ankleopt.buildability import BuildLimits

    settings = CoDesignSettings(vary=("geometry", "drive"), geometry=GeometrySettings(
        build=BuildLimits(envelope_width=0.110)), task=TaskLimits(ankle_band=math.radians(20)))
    problem = GeometryCoDesignProblem(Design(), settings, gait=gait)
    full = simulate(problem.design_for(problem.reference_vector()), gait)
    assert any(v.startswith("build: envelope_width 0.1191") for v in
               geometry_violations(full, problem))


@pytest.mark.parametrize(("option", "value", "message"), [
    ("--envelope-mm", "130", "--envelope-mm needs two numbers"),
    ("--envelope-mm", "0,105", "envelope_width must be a length"),
    ("--ankle-range-deg", "5,-5", "ankle_range must be (low, high)"),
])
def test_bad_build_options_are_one_line(tmp_path, option, value, message):
    result = CliRunner().invoke(main, ["optimize", "--vary", "geometry,drive", option, value,
                                       "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert message in result.output and "Traceback" not in result.output


def test_a_spring_attachment_past_its_shortened_link_is_violated(problem):
    """Link 3 shortened to 80 % with the spring's end on link 3 at its base length: past the
    link's end by 25 % of it; at 70 % of the base length it is on the link."""
    names = problem.variable_names()
    x = problem.reference_vector()
    x[names.index("geometry_link3_length")] = 0.8 * 0.0652
    x[names.index("spring1_3-4_a_x")] = 0.0652
    inside = x.copy()
    inside[names.index("spring1_3-4_a_x")] = 0.7 * 0.0652
    evaluation = problem.evaluate(np.stack([x, inside]))
    assert evaluation.constraints["spring_attachment"][0] == pytest.approx(0.25, rel=1e-12)
    assert evaluation.constraints["spring_attachment"][1] < 0


def test_the_geometry_search_starts_from_the_base_linkage_optimum():
    """With the linkage varied, the co-design on the base linkage runs first and its optimum
    (a candidate of the geometry search too) seeds the geometry search: the geometry optimum
    never ends worse on the search grid than the base linkage's, with and without spring."""
    from ankleopt import Design
    from ankleopt.optimize.codesign import CoDesignSettings
    from ankleopt.optimize.codesign_runner import codesign

    kwargs = {"generations": 2, "population": 4, "seed": 2}
    geometry = codesign(Design(), CoDesignSettings(vary=("geometry", "spring", "trajectory",
                                                         "drive"), samples=48), **kwargs)
    fixed = codesign(Design(), CoDesignSettings(vary=("spring", "trajectory", "drive"),
                                                samples=48), **kwargs)
    g, f = geometry.runs[0], fixed.runs[0]
    assert g.result.history[-1] <= f.result.history[-1] * (1 + 1e-12)
    assert g.warm_start is not None and f.warm_start is not None
    assert g.warm_start.history[-1] <= f.warm_start.history[-1] * (1 + 1e-12)


def test_geometry_codesign_over_a_trial_set():
    """--trials with --vary geometry: each cycle's problem varies the linkage, and the full
    check on every cycle includes the build constraints (design_violations)."""
    from ankleopt import Design
    from ankleopt.optimize.codesign import CoDesignSettings
    from ankleopt.optimize.geometry_codesign import GeometryCoDesignProblem
    from ankleopt.optimize.robust_runner import (
        RobustSettings,
        load_trial_cycles,
        robust_codesign,
    )

    trials = load_trial_cycles("subject01", Design())
    result = robust_codesign(Design(), CoDesignSettings(vary=("geometry", "drive"), samples=48),
                             trials, RobustSettings(scheduler="serial"), generations=2,
                             population=4)
    assert all(isinstance(p, GeometryCoDesignProblem) for p in result.best.problem.problems)
    assert len(result.robust_cycles.exceeded) == len(trials.gaits) == 2
