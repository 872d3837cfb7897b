"""Spring design optimisation (ankleopt.optimize): variables, the exact fast path, constraints,
differential evolution, NSGA-II, checkpoints and resume, robust mode."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ankleopt.design_file import load_design, write_design
from ankleopt.errors import OptimizationError
from ankleopt.optimize import (
    VARIABLES,
    Limits,
    SpringProblem,
    SpringSlot,
    default_cycles,
    optimize_pareto,
    optimize_single,
)
from ankleopt.simulation import Design, simulate
from ankleopt.springs import Spring, SpringMode, spring_length

#: objective name -> the simulation summary key it must equal
SUMMARY_KEYS = {
    "energy": "electrical_energy_per_stride_J",
    "peak_force": "peak_abs_actuator_force_N",
    "peak_power": "peak_electrical_power_W",
    "rms_current": "rms_motor_current_A",
    "energy_no_regeneration": "electrical_energy_per_stride_no_regeneration_J",
    "drive_mass": "drive_mass_kg",
}


@pytest.fixture(scope="module")
def design() -> Design:
    return Design()


@pytest.fixture(scope="module")
def gait(design):
    return design.gait.load()


@pytest.fixture(scope="module")
def problem(design, gait) -> SpringProblem:
    return SpringProblem(design, [SpringSlot(pair="3-4")], cycles=[gait])


@pytest.fixture(scope="module")
def two_slots(design, gait) -> SpringProblem:
    return SpringProblem(design, [SpringSlot(pair="3-4"),
                                  SpringSlot(pair="2-3", mode=SpringMode.COMPRESSION_ONLY)],
                         cycles=[gait])


def _stroke(problem: SpringProblem) -> np.ndarray:
    return problem.cycles[0].stroke


def _active_free_length(problem: SpringProblem, spring: Spring) -> float:
    """A free length inside the spring's length range over the cycle, so a one-way spring
    acts over part of the cycle only."""
    length, _ = spring_length(problem.design.geometry, spring, _stroke(problem))
    return float(0.4 * length.min() + 0.6 * length.max())


def _random_designs(problem: SpringProblem, count: int, seed: int) -> np.ndarray:
    """Random designs within the bounds, attachment points well apart (simulate refuses
    coinciding points), free lengths inside each spring's length range."""
    rng = np.random.default_rng(seed)
    bounds = np.array(problem.bounds)
    rows = []
    while len(rows) < count:
        x = bounds[:, 0] + rng.random(problem.dimension) * (bounds[:, 1] - bounds[:, 0])
        springs = problem.springs_for(x)
        lengths = [spring_length(problem.design.geometry, s, _stroke(problem))[0]
                   for s in springs]
        if min(float(length.min()) for length in lengths) < 0.005:
            continue
        for i, spring in enumerate(springs):
            x[6 * i + 1] = _active_free_length(problem, spring)
        rows.append(x)
    return np.array(rows)


def _rel(a: float, b: float) -> float:
    return abs(a - b) / max(abs(b), 1e-300)


# -- variables <-> design -------------------------------------------------------------------


def test_variable_names_order_and_dimension(problem, two_slots):
    assert problem.variable_names() == [f"spring1_3-4_{v}" for v in VARIABLES]
    assert problem.dimension == len(problem.bounds) == 6
    assert VARIABLES == ("stiffness", "free_length", "a_x", "a_y", "b_x", "b_y")
    assert two_slots.dimension == len(two_slots.bounds) == 12
    assert two_slots.variable_names() == ([f"spring1_3-4_{v}" for v in VARIABLES]
                                          + [f"spring2_2-3_{v}" for v in VARIABLES])


def test_default_bounds_follow_the_links(problem, two_slots):
    g = problem.design.geometry
    k, l0, ax, ay, bx, by = problem.bounds
    assert k == (0.0, 2.0e5) and l0 == (0.005, 0.15)
    assert ax == pytest.approx((0.0, g.link3_length))
    assert bx == pytest.approx((0.0, g.link4_length))
    assert ay == by == pytest.approx((-0.008, 0.008))
    assert two_slots.bounds[8] == pytest.approx((0.0, g.link2_length))
    assert two_slots.bounds[10] == pytest.approx((0.0, g.link3_length))


@given(st.lists(st.floats(0.0, 1.0), min_size=12, max_size=12))
def test_springs_for_and_vector_for_are_inverses(two_slots, unit):
    bounds = np.array(two_slots.bounds)
    x = bounds[:, 0] + np.array(unit) * (bounds[:, 1] - bounds[:, 0])
    springs = two_slots.springs_for(x)
    assert np.array_equal(two_slots.vector_for(springs), x)
    assert two_slots.springs_for(two_slots.vector_for(springs)) == springs
    design = two_slots.design_for(x)
    assert design.springs == springs
    assert design.with_springs() == two_slots.design


def test_two_slot_mapping(two_slots):
    x = np.arange(1.0, 13.0) / 1000
    first, second = two_slots.springs_for(x)
    assert first.pair == ("link3", "link4") and second.pair == ("link2", "link3")
    assert first.mode is SpringMode.LINEAR and second.mode is SpringMode.COMPRESSION_ONLY
    assert (first.stiffness, first.free_length) == (1e-3, 2e-3)
    assert first.attachment_a == (3e-3, 4e-3) and first.attachment_b == (5e-3, 6e-3)
    assert (second.stiffness, second.free_length) == (7e-3, 8e-3)
    assert second.attachment_a == (9e-3, 10e-3) and second.attachment_b == (11e-3, 12e-3)


def test_vector_for_resolves_defaults(problem):
    g = problem.design.geometry
    spring = Spring(pair="3-4", stiffness=1000.0)
    x = problem.vector_for([spring])
    length, _ = spring_length(g, spring, [g.stroke_min])
    assert x == pytest.approx([1000.0, length[0], g.link3_length / 2, 0.0,
                               g.link4_length / 2, 0.0], rel=1e-15, abs=0)


def test_wrong_vectors_and_springs_are_refused(problem, two_slots):
    with pytest.raises(OptimizationError, match="6 entries"):
        problem.evaluate(np.zeros(5))
    with pytest.raises(OptimizationError, match="12 entries"):
        two_slots.evaluate(np.zeros((3, 6)))
    with pytest.raises(OptimizationError, match="1 springs for 2 slots"):
        two_slots.vector_for([Spring(pair="3-4", stiffness=1.0)])
    with pytest.raises(OptimizationError, match="does not fit slot"):
        problem.vector_for([Spring(pair="2-3", stiffness=1.0)])
    with pytest.raises(OptimizationError):
        SpringProblem(problem.design, [])
    with pytest.raises(OptimizationError):
        SpringSlot(pair="3-4", stiffness_bounds=(10.0, 1.0))


# -- the fast path is exact -----------------------------------------------------------------


@pytest.mark.parametrize("modes", [("linear",), ("compression-only",), ("tension-only",),
                                   ("linear", "compression-only")])
def test_fast_path_equals_full_simulation(design, gait, modes):
    pairs = ("3-4", "2-3")
    slots = [SpringSlot(pair=pair, mode=mode) for pair, mode in zip(pairs, modes, strict=False)]
    problem = SpringProblem(design, slots, cycles=[gait])
    x = _random_designs(problem, 3, seed=len(modes) * 10 + len(modes[0]))
    evaluation = problem.evaluate(x)
    force = problem.actuator_force(x)
    assert force.shape == (3, gait.time.size)
    for i, row in enumerate(x):
        result = simulate(problem.design_for(row))
        summary = result.summary()
        for name, key in SUMMARY_KEYS.items():
            assert _rel(evaluation.objectives[name][i], summary[key]) <= 1e-9, name
        reference = result.actuator_force
        assert np.max(np.abs(force[i] - reference)) <= 1e-9 * np.max(np.abs(reference))
        # the springs really act (and one-way springs only over part of the cycle)
        for spring in result.springs:
            acting = np.abs(spring.force) > 0
            assert acting.any()
            if spring.spring.mode is not SpringMode.LINEAR:
                assert not acting.all()
        assert _rel(evaluation.details["spring_force"][i],
                    max(float(np.max(np.abs(s.force))) for s in result.springs)) <= 1e-9
        assert _rel(evaluation.details["spring_length"][i],
                    min(float(s.length.min()) for s in result.springs)) <= 1e-9
        assert _rel(evaluation.details["motor_current"][i],
                    summary["peak_motor_current_A"]) <= 1e-9
        assert _rel(evaluation.details["motor_voltage"][i],
                    summary["peak_motor_voltage_V"]) <= 1e-9


def test_evaluation_is_independent_of_chunks_and_threads(design, gait):
    x = _random_designs(SpringProblem(design, [SpringSlot(pair="3-4")], cycles=[gait]), 7, 5)
    one = SpringProblem(design, [SpringSlot(pair="3-4")], cycles=[gait], threads=1,
                        chunk_designs=100).evaluate(x)
    many = SpringProblem(design, [SpringSlot(pair="3-4")], cycles=[gait], threads=2,
                         chunk_designs=2).evaluate(x)
    for name in one.objectives:
        assert np.allclose(one.objectives[name], many.objectives[name], rtol=1e-13, atol=0)
    for name in one.constraints:
        assert np.allclose(one.constraints[name], many.constraints[name], rtol=1e-13,
                           atol=1e-15)


def test_no_spring_is_the_baseline(problem, design):
    x = problem.vector_for([Spring(pair="3-4", stiffness=0.0)])
    evaluation = problem.evaluate(x)
    summary = simulate(design).summary()
    for name, key in SUMMARY_KEYS.items():
        assert _rel(evaluation.objectives[name][0], summary[key]) <= 1e-12
    assert np.array_equal(problem.actuator_force(x[None])[0], problem.cycles[0].baseline_force)


# -- constraints ----------------------------------------------------------------------------


def _midpoint_design(problem: SpringProblem, stiffness: float) -> np.ndarray:
    return problem.vector_for([Spring(pair="3-4", stiffness=stiffness)])


def _short_design(problem: SpringProblem) -> np.ndarray:
    """Link 3 at P and link 4 5 mm before P: a spring 5 mm long all cycle."""
    g = problem.design.geometry
    return np.array([1.0, 0.005, g.link3_length, 0.0, g.link4_length - 0.005, 0.0])


def test_huge_stiffness_violates_spring_force(problem):
    x = _midpoint_design(problem, 1e6)
    evaluation = problem.evaluate(x)
    spring = problem.springs_for(x)[0]
    length, _ = spring_length(problem.design.geometry, spring, _stroke(problem))
    peak = float(np.max(np.abs(1e6 * (length - spring.free_length))))
    assert peak > 3000.0
    assert _rel(evaluation.details["spring_force"][0], peak) <= 1e-9
    assert evaluation.constraints["spring_force"][0] == pytest.approx(peak / 3000.0 - 1)
    assert not evaluation.feasible[0]
    messages = evaluation.violations(0, problem.design_limits)
    force_messages = [m for m in messages if "max_spring_force" in m]
    assert len(force_messages) == 1
    assert f"{peak:.4g} N" in force_messages[0] and "3000 N" in force_messages[0]


def test_short_spring_violates_spring_length(problem):
    x = _short_design(problem)
    evaluation = problem.evaluate(x)
    assert evaluation.details["spring_length"][0] == pytest.approx(0.005, rel=1e-9)
    assert evaluation.constraints["spring_length"][0] == pytest.approx(0.5, rel=1e-6)
    assert not evaluation.feasible[0]
    messages = evaluation.violations(0, problem.design_limits)
    assert any("min_spring_length" in m and "0.005 m <" in m for m in messages)
    assert not any("max_spring_force" in m for m in messages)


def test_no_spring_violates_the_motor_current_limit(problem):
    """The bundled defaults need 31.4 A peak from a 30 A motor: reported as such."""
    evaluation = problem.evaluate(_midpoint_design(problem, 0.0))
    assert evaluation.details["motor_current"][0] > 30.0
    assert not evaluation.feasible[0]
    messages = evaluation.violations(0, problem.design_limits)
    assert messages and all("current_limit" in m for m in messages)


def test_a_limit_set_to_none_is_no_constraint(design, gait, problem):
    loose = SpringProblem(design, [SpringSlot(pair="3-4")], cycles=[gait],
                          limits=Limits(max_spring_force=None, min_spring_length=None,
                                        motor_current=False))
    x = np.stack([_midpoint_design(problem, 1e6), _short_design(problem)])
    strict = problem.evaluate(x)
    evaluation = loose.evaluate(x)
    assert {"spring_force", "spring_length", "motor_current"} <= set(strict.constraints)
    assert set(evaluation.constraints) == {"spring_deflection", "motor_voltage"}
    assert not strict.feasible.any()
    assert evaluation.feasible[1]  # only its length was wrong
    assert evaluation.violations(1, loose.design_limits) == []
    # the raw quantity is still reported
    assert evaluation.details["spring_length"][1] == pytest.approx(0.005, rel=1e-9)


def test_infeasible_designs_are_reported_not_dropped(problem):
    good = problem.vector_for([Spring(pair="3-4", stiffness=3.0e4)])
    x = np.stack([good, _midpoint_design(problem, 1e6), _short_design(problem), good])
    evaluation = problem.evaluate(x)
    for values in (*evaluation.objectives.values(), *evaluation.constraints.values(),
                   *evaluation.details.values()):
        assert values.shape == (4,)
    assert all(np.isfinite(v).all() for v in evaluation.objectives.values())
    assert evaluation.feasible.tolist() == [True, False, False, True]
    assert evaluation.violations(0, problem.design_limits) == []


# -- single objective (differential evolution) ----------------------------------------------


@pytest.fixture(scope="module")
def energy_result(problem):
    return optimize_single(problem, "energy", seed=0)


def test_single_objective_beats_no_spring_and_the_seed_spring(energy_result, design, tmp_path):
    result = energy_result
    assert result.feasible and result.violations == []
    assert result.objectives == ("energy",) and result.x.shape == (6,)
    bounds = np.array(result.problem.bounds)
    assert np.all((bounds[:, 0] <= result.x) & (result.x <= bounds[:, 1]))
    no_spring = simulate(design).summary()["electrical_energy_per_stride_J"]
    seed_spring = simulate(design.with_springs(Spring(pair="3-4", stiffness=1000.0))).summary()
    best = simulate(result.best_design).summary()
    assert result.values[0] < seed_spring["electrical_energy_per_stride_J"]
    assert result.values[0] < no_spring
    assert _rel(best["electrical_energy_per_stride_J"], result.values[0]) <= 1e-9
    assert best["peak_motor_current_A"] <= design.drive.motor.current_limit
    assert best["peak_motor_voltage_V"] <= design.drive.motor.voltage_limit
    assert result.history == sorted(result.history, reverse=True)  # best never worsens
    assert result.generations == len(result.history) <= 60
    assert result.evaluations == 72 * (result.generations + 1)  # popsize 12 x 6 variables
    path = write_design(result.best_design, tmp_path / "best.toml")
    loaded = load_design(path)
    assert loaded.springs == result.best_design.springs
    again = simulate(loaded).summary()["electrical_energy_per_stride_J"]
    assert _rel(again, result.values[0]) <= 1e-9


def test_single_objective_is_seeded(problem, energy_result):
    same = optimize_single(problem, "energy", seed=0)
    assert np.array_equal(same.x, energy_result.x)
    assert np.array_equal(same.values, energy_result.values)
    other = optimize_single(problem, "energy", seed=1)
    assert not np.array_equal(other.x, energy_result.x)


def test_single_objective_other_objective(problem):
    result = optimize_single(problem, "peak_force", seed=2, generations=15)
    no_spring = problem.evaluate(_midpoint_design(problem, 0.0)).objectives["peak_force"][0]
    assert result.objectives == ("peak_force",) and result.values[0] < no_spring
    with pytest.raises(OptimizationError, match="not one of"):
        optimize_single(problem, "comfort")


def test_single_objective_resumes_exactly(problem, tmp_path):
    kwargs = {"seed": 4, "generations": 12}
    whole = optimize_single(problem, "energy", checkpoint=tmp_path / "whole.npz", **kwargs)
    assert (tmp_path / "whole.npz").exists()
    part = optimize_single(problem, "energy", checkpoint=tmp_path / "part.npz", stop_after=5,
                           **kwargs)
    assert part.generations == 5 < whole.generations
    seen = []
    resumed = optimize_single(problem, "energy", checkpoint=tmp_path / "part.npz",
                              resume=True, progress=lambda g, v: seen.append(g), **kwargs)
    assert seen == list(range(6, whole.generations + 1))
    assert np.array_equal(resumed.x, whole.x)
    assert np.array_equal(resumed.values, whole.values)
    assert resumed.history == whole.history
    assert resumed.generations == whole.generations
    assert resumed.evaluations == whole.evaluations
    # resuming a finished run returns its result
    done = optimize_single(problem, "energy", checkpoint=tmp_path / "whole.npz", resume=True,
                           **kwargs)
    assert np.array_equal(done.x, whole.x)


def test_checkpoints_of_another_problem_are_refused(problem, design, gait, tmp_path):
    path = tmp_path / "ck.npz"
    optimize_single(problem, "energy", seed=0, generations=2, checkpoint=path)
    other_pair = SpringProblem(design, [SpringSlot(pair="2-3")], cycles=[gait])
    with pytest.raises(OptimizationError, match="another problem"):
        optimize_single(other_pair, "energy", seed=0, generations=4, checkpoint=path,
                        resume=True)
    with pytest.raises(OptimizationError, match="another problem"):
        optimize_single(problem, "peak_force", seed=0, generations=4, checkpoint=path,
                        resume=True)
    with pytest.raises(OptimizationError, match="another problem"):
        optimize_pareto(problem, ["energy", "peak_force"], seed=0, generations=4,
                        checkpoint=path, resume=True)
    with pytest.raises(OptimizationError, match="no checkpoint"):
        optimize_single(problem, "energy", checkpoint=tmp_path / "missing.npz", resume=True)
    with pytest.raises(OptimizationError, match="needs a checkpoint"):
        optimize_single(problem, "energy", resume=True)


# -- Pareto front (NSGA-II) -----------------------------------------------------------------

PARETO = {"seed": 3, "generations": 8, "population": 20}


def _dominates(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.all(a <= b) and np.any(a < b))


@pytest.fixture(scope="module")
def front(problem):
    return optimize_pareto(problem, ["energy", "peak_force"], **PARETO)


def test_pareto_front_is_non_dominated(front, problem):
    values = front.values
    assert front.objectives == ("energy", "peak_force")
    assert values.ndim == 2 and values.shape[1] == 2 and values.shape[0] >= 2
    assert front.x.shape == (values.shape[0], problem.dimension)
    assert np.all(front.feasible)
    for i in range(len(values)):
        for j in range(len(values)):
            assert i == j or not _dominates(values[i], values[j]), (i, j)
    assert np.all(np.diff(values[:, 0]) >= 0)  # sorted by the first objective
    evaluation = problem.evaluate(front.x)
    assert np.array_equal(values[:, 0], evaluation.objectives["energy"])
    assert np.array_equal(values[:, 1], evaluation.objectives["peak_force"])
    assert front.generations == PARETO["generations"]
    assert front.best_design.springs == problem.springs_for(front.x[0])


def test_pareto_is_seeded(front, problem):
    again = optimize_pareto(problem, ["energy", "peak_force"], **PARETO)
    assert np.array_equal(again.x, front.x) and np.array_equal(again.values, front.values)
    other = optimize_pareto(problem, ["energy", "peak_force"],
                            **{**PARETO, "seed": PARETO["seed"] + 1})
    assert other.x.shape != front.x.shape or not np.array_equal(other.x, front.x)


def test_pareto_resumes_exactly(front, problem, tmp_path):
    path = tmp_path / "front.npz"
    part = optimize_pareto(problem, ["energy", "peak_force"], checkpoint=path, stop_after=3,
                           **PARETO)
    assert part.generations == 3
    resumed = optimize_pareto(problem, ["energy", "peak_force"], checkpoint=path, resume=True,
                              **PARETO)
    assert resumed.generations == front.generations
    assert resumed.evaluations == front.evaluations
    assert np.array_equal(resumed.x, front.x)
    assert np.array_equal(resumed.values, front.values)
    with pytest.raises(OptimizationError, match="another problem"):
        optimize_pareto(problem, ["energy", "peak_power"], checkpoint=path, resume=True,
                        **PARETO)


def test_pareto_needs_two_known_objectives(problem):
    with pytest.raises(OptimizationError, match="two or more"):
        optimize_pareto(problem, ["energy"])
    with pytest.raises(OptimizationError, match="two or more"):
        optimize_pareto(problem, ["energy", "comfort"])


# -- robust mode ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def both_sides(design):
    return default_cycles(design, "both-sides")


def test_both_sides_gives_the_right_and_left_cycles(both_sides, gait):
    assert [c.side for c in both_sides] == ["right", "left"]
    assert both_sides[0].period == gait.period
    assert np.array_equal(both_sides[0].hip_flexion, gait.hip_flexion)
    assert both_sides[1].period != both_sides[0].period


@pytest.mark.parametrize("aggregate", ["worst", "mean"])
def test_robust_aggregates_over_cycles(design, both_sides, problem, aggregate):
    robust = SpringProblem(design, [SpringSlot(pair="3-4")], cycles=both_sides,
                           aggregate=aggregate)
    assert len(robust.cycles) == 2
    x = _random_designs(problem, 4, seed=11)
    evaluation = robust.evaluate(x)
    single = problem.evaluate(x)
    reduce = np.max if aggregate == "worst" else np.mean
    for name in SUMMARY_KEYS:
        per_cycle = evaluation.per_cycle[name]
        assert per_cycle.shape == (4, 2)
        assert np.array_equal(evaluation.objectives[name], reduce(per_cycle, axis=1))
        assert np.allclose(per_cycle[:, 0], single.objectives[name], rtol=1e-12, atol=0)
        if name != "drive_mass":  # the springs' stored energy follows the stroke, which the
            # seed profile sets by cycle fraction: much the same on both sides
            assert not np.allclose(per_cycle[:, 1], per_cycle[:, 0], rtol=1e-3, atol=0)
    left = simulate(robust.design_for(x[0]), both_sides[1]).summary()
    for name, key in SUMMARY_KEYS.items():
        assert _rel(evaluation.per_cycle[name][0, 1], left[key]) <= 1e-9
    # constraint quantities are the worst over the cycles
    assert evaluation.details["motor_current"][0] >= single.details["motor_current"][0]
    assert robust.fingerprint() != problem.fingerprint()


def test_cadence_gives_three_cycles(design, gait):
    cycles = default_cycles(design, "cadence")
    assert len(cycles) == 3
    assert [c.period for c in cycles] == pytest.approx([0.9 * gait.period, gait.period,
                                                        1.1 * gait.period], rel=1e-12)
    robust = SpringProblem(design, [SpringSlot(pair="3-4")], cycles=cycles, aggregate="worst")
    assert robust.evaluate(robust.vector_for([Spring(pair="3-4", stiffness=1e4)])
                           ).per_cycle["energy"].shape == (1, 3)


def test_unknown_robust_mode_and_aggregate_are_refused(design, gait):
    assert default_cycles(design, None) is None
    with pytest.raises(OptimizationError, match="robust mode"):
        default_cycles(design, "uphill")
    with pytest.raises(OptimizationError, match="aggregate"):
        SpringProblem(design, [SpringSlot(pair="3-4")], cycles=[gait], aggregate="median")


@pytest.mark.parametrize("modes", [("linear",), ("compression-only", "tension-only"),
                                   ("clutched",), ("nonlinear", "clutched-tension-only"),
                                   ("nonlinear-compression-only", "linear")])
def test_compiled_kernel_equals_numpy_engine(modes):
    """The default fused numba kernel and the numpy reference path agree to round-off."""
    pairs = ("3-4", "2-3")
    slots = [SpringSlot(pair=p, mode=m) for p, m in zip(pairs, modes, strict=False)]
    compiled = SpringProblem(Design(), slots)
    reference = SpringProblem(Design(), slots, engine="numpy")
    bounds = np.array(compiled.bounds)
    x = bounds[:, 0] + np.random.default_rng(7).random((300, bounds.shape[0])) * (
        bounds[:, 1] - bounds[:, 0])
    a, b = compiled.evaluate(x), reference.evaluate(x)
    for name in a.objectives:
        np.testing.assert_allclose(a.objectives[name], b.objectives[name], rtol=1e-11)
    for name in a.details:  # lengths: l^2 = W @ G cancels for very short springs -> absolute
        np.testing.assert_allclose(a.details[name], b.details[name], rtol=1e-10,
                                   atol=1e-12 if name == "spring_length" else 0.0)
    assert np.array_equal(a.feasible, b.feasible)


def test_unknown_engine_and_non_finite_designs_are_refused():
    with pytest.raises(OptimizationError, match="engine"):
        SpringProblem(Design(), [SpringSlot(pair="3-4")], engine="gpu")
    problem = SpringProblem(Design(), [SpringSlot(pair="3-4")])
    with pytest.raises(OptimizationError, match="finite"):
        problem.evaluate(np.full(6, np.nan))


def test_cli_bounds_options_are_respected(tmp_path):
    import json

    from click.testing import CliRunner

    from ankleopt.cli import main

    result = CliRunner().invoke(main, [
        "optimize", "--quiet", "--stiffness-max", "5e4", "--free-length-mm", "20,80",
        "--half-width-mm", "0", "--generations", "8", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    variables = json.loads((tmp_path / "optimization.json").read_text())["runs"][0]["variables"]
    assert 0.0 <= variables["spring1_3-4_stiffness"] <= 5e4
    assert 0.020 <= variables["spring1_3-4_free_length"] <= 0.080
    assert variables["spring1_3-4_a_y"] == 0.0 and variables["spring1_3-4_b_y"] == 0.0
    assert 0.0 <= variables["spring1_3-4_a_x"] <= 0.0652  # along link 3
    bad = CliRunner().invoke(main, ["optimize", "--free-length-mm", "80,20", "--out",
                                    str(tmp_path / "bad")])
    assert bad.exit_code == 2 and "--free-length-mm" in bad.output
