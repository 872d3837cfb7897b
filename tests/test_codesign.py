"""Co-design: the batched full chain, the problem's vector <-> design, and the re-simulation."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from ankleopt import Design, simulate
from ankleopt.cli import main
from ankleopt.gait import load_gait
from ankleopt.optimize.chain import baseline_forces
from ankleopt.optimize.codesign import CoDesignProblem, CoDesignSettings
from ankleopt.optimize.objectives import OBJECTIVES
from ankleopt.stroke import seed_stroke_profile
from resimulate import resimulated_summary


@pytest.fixture(scope="module")
def gait():
    return load_gait()


@pytest.mark.parametrize("mode", ["stance", "free-swing"])
def test_batched_chain_equals_simulate_row_by_row(gait, mode):
    design = Design(load_mode=mode)
    margins = [0.0, 0.001, 0.0035, 0.006]
    profiles = [seed_stroke_profile(gait, design.geometry, margin=m, heel_strike_level=h)
                for m, h in zip(margins, [0.9, 0.5, 0.2, 1.0], strict=True)]
    batched = baseline_forces(design, gait, profiles)
    for row in range(len(margins)):
        if row == 0:  # the default profile: simulate itself
            reference = simulate(design, gait).actuator_force
        else:
            from ankleopt.dynamics import ExternalLoads, chain_motion, ground_wrench, newton_euler
            from ankleopt.kinematics import solve_kinematics
            from ankleopt.simulation import resolve_subject

            p = profiles[row]
            g, _, _, inertia, segments = resolve_subject(design, gait)
            k = solve_kinematics(design.geometry, p.stroke, p.stroke_velocity,
                                 p.stroke_acceleration)
            motion = chain_motion(design.geometry, segments, g.thigh_angle(0), g.thigh_angle(1),
                                  g.thigh_angle(2), g.knee_flexion, g.knee_flexion_velocity,
                                  g.knee_flexion_acceleration, k.stroke, p.stroke_velocity,
                                  p.stroke_acceleration, kinematics=k)
            loads = ExternalLoads()
            if mode == "stance":
                s = g.stance.astype(float)
                loads = ground_wrench(g.ground_reaction_force * s[:, None], -g.ankle_moment * s,
                                      design.reference_point())
            reference = newton_euler(motion, inertia, loads=loads)["actuator_force"]
        scale = np.max(np.abs(reference))
        np.testing.assert_allclose(batched.force[row], reference, rtol=0, atol=1e-9 * scale)
    # the margin's effect is the issue's: 3715 N at 0 mm, less with a margin
    peaks = np.max(np.abs(batched.force), axis=1)
    if mode == "stance":
        assert peaks[0] == pytest.approx(3715.5, abs=0.5)
        assert np.all(np.diff(peaks[:3]) < 0)


def test_vector_and_design_round_trip(gait):
    problem = CoDesignProblem(Design(), CoDesignSettings(vary=("spring", "drive")), gait=gait)
    x = np.array([b[0] + 0.37 * (b[1] - b[0]) for b in problem.bounds])
    design = problem.design_for(x)
    assert design.drive.screw.lead == pytest.approx(x[0])
    assert design.drive.reduction.ratio == pytest.approx(x[1])
    assert design.springs[0].stiffness == pytest.approx(x[2])
    evaluation = problem.evaluate(x)
    full = simulate(design, gait).summary()
    assert evaluation.objectives["energy"][0] == pytest.approx(
        full["electrical_energy_per_stride_J"], rel=1e-9)
    assert evaluation.objectives["peak_force"][0] == pytest.approx(
        full["peak_abs_actuator_force_N"], rel=1e-9)


def test_standard_leads_snap(gait):
    settings = CoDesignSettings(vary=("drive",), leads=(0.002, 0.005, 0.010))
    problem = CoDesignProblem(Design(), settings, gait=gait)
    assert problem.drive_for(np.array([0.0041, 2.0])).screw.lead == 0.005


@pytest.mark.slow
def test_codesign_command_resimulates_to_the_reported_numbers(tmp_path):
    out = tmp_path / "cd"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary", "spring,drive",
                                       "--generations", "30", "--out", str(out)])
    assert result.exit_code in (0, 3), result.output
    summary = json.loads((out / "codesign.json").read_text())
    resimulated = resimulated_summary(out, tmp_path / "again")
    assert resimulated["electrical_energy_per_stride_J"] == pytest.approx(
        summary["best"]["value"], rel=1e-9)
    assert (resimulated["motor_limits_exceeded"] == []) == summary["best"]["feasible"]


def test_bad_vary_is_one_line(tmp_path):
    result = CliRunner().invoke(main, ["optimize", "--vary", "spring,wings", "--out",
                                       str(tmp_path / "o")])
    assert result.exit_code == 2 and "spring, trajectory, drive" in result.output


@pytest.mark.parametrize("mode", ["linear", "compression-only", "clutched", "nonlinear"])
def test_every_spring_kind_is_exact_in_the_codesign(gait, mode):
    """The co-design's evaluation equals the full simulation of the design it stands for."""
    from ankleopt.optimize.problem import SpringSlot
    from ankleopt.springs import SpringMode

    slot = SpringSlot(pair="3-4", mode=SpringMode(mode))
    problem = CoDesignProblem(Design(), CoDesignSettings(vary=("spring", "drive"), slot=slot),
                              gait=gait)
    stored = []
    for fraction in (0.23, 0.61):
        x = np.array([low + fraction * (high - low) for low, high in problem.bounds])
        evaluation = problem.evaluate(x)
        full = simulate(problem.design_for(x), gait).summary()
        for name, objective in OBJECTIVES.items():  # the drive's mass included
            assert evaluation.objectives[name][0] == pytest.approx(
                full[objective.summary_key], rel=1e-9), name
        stored.append(full["spring_mass_estimate_kg"])
    assert max(stored) > 1e-3  # the spring's mass is in the drive's, not zero throughout


def test_trajectory_candidates_meet_the_task_constraints_by_hand(gait):
    """With the trajectory varied, the search sees the task constraints of ankleopt.task."""
    from ankleopt.simulation import simulate as run
    from ankleopt.task import task_constraints

    problem = CoDesignProblem(Design(), CoDesignSettings(vary=("trajectory",), search_margin=0.0))
    x = problem.reference_vector()
    evaluation = problem.evaluate(x)
    full = task_constraints(run(problem.design_for(x), problem.gait))
    for name in ("ankle_band", "ankle_work", "transmission_angle", "singularity_distance"):
        assert evaluation.constraints[name][0] == pytest.approx(float(full[name].violation),
                                                                 rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("mode", ["linear", "clutched"])
def test_the_search_counts_the_springs_work_as_the_full_simulation_does(mode):
    """The delivered ankle work includes the spring's power on the linkage (a clutched
    spring's loss at release lowers it): the search's task constraints are the full
    simulation's, with a spring that stores and, clutched, dissipates energy."""
    from ankleopt.optimize.problem import SpringSlot
    from ankleopt.springs import SpringMode
    from ankleopt.task import task_constraints

    slot = SpringSlot(pair="3-4", mode=SpringMode(mode))
    problem = CoDesignProblem(Design(), CoDesignSettings(vary=("spring", "trajectory"),
                                                         slot=slot, search_margin=0.0))
    x = problem.reference_vector()
    names = problem.names
    x[names.index("spring1_3-4_stiffness")] = 4000.0
    if mode == "clutched":  # held through stance, released in swing: it loses energy
        x[names.index("spring1_3-4_engage")] = 0.05
        x[names.index("spring1_3-4_release")] = 0.55
    else:
        x[names.index("spring1_3-4_free_length")] = 0.05
    evaluation = problem.evaluate(x)
    result = simulate(problem.design_for(x), problem.gait)
    full = task_constraints(result)
    if mode == "clutched":
        assert result.springs[0].spring.dissipated_energy(result.springs[0].length,
                                                          problem.gait.gait_cycle) > 1e-3
    for name in ("ankle_band", "ankle_work", "transmission_angle", "singularity_distance"):
        assert evaluation.details[name][0] == pytest.approx(float(full[name].value),
                                                            rel=1e-9, abs=1e-12), name


def test_the_spring_search_starts_from_the_fair_baseline(gait):
    """With the spring and other parts varied, the same search without the spring runs first:
    it is exactly the search of --vary without spring (the fair baseline), and its optimum
    (a spring of zero stiffness) seeds the spring's search, which then never ends worse."""
    from ankleopt.optimize.codesign_runner import codesign

    settings = CoDesignSettings(vary=("spring", "trajectory", "drive"), samples=64)
    kwargs = {"generations": 4, "population": 5, "seed": 3}
    staged = codesign(Design(), settings, **kwargs).runs[0]
    plain = codesign(Design(), CoDesignSettings(vary=("trajectory", "drive"), samples=64),
                     **kwargs).runs[0]
    assert staged.warm_start is not None and staged.no_spring is not None
    np.testing.assert_array_equal(staged.warm_start.x, plain.result.x)
    assert staged.no_spring.summary()["electrical_energy_per_stride_J"] == \
        plain.simulation.summary()["electrical_energy_per_stride_J"]
    # the penalised best value of the spring search never exceeds the baseline's
    assert staged.result.history[-1] <= staged.warm_start.history[-1]
    assert staged.result.history[0] <= staged.warm_start.history[-1]


def test_codesigned_trajectory_resimulates_through_the_design_file(tmp_path):
    """The whole co-design, trajectory (tracking with harmonics) included: best_design.toml
    re-simulates through `ankleopt simulate --design` to the reported energy to 1e-9."""
    out = tmp_path / "cd"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--vary",
                                       "spring,trajectory,drive", "--motors", "design",
                                       "--generations", "3", "--out", str(out)])
    assert result.exit_code in (0, 3), result.output
    assert "without the spring" in result.output
    summary = json.loads((out / "codesign.json").read_text())
    text = (out / "best_design.toml").read_text()
    assert 'profile = "track"' in text and "ankle_sin3_rad" in text
    resimulated = resimulated_summary(out, tmp_path / "again")
    assert resimulated["electrical_energy_per_stride_J"] == pytest.approx(
        summary["best"]["value"], rel=1e-9)
    assert summary["motors"][0]["no_spring"] is not None


def test_codesign_on_a_local_cluster_equals_the_serial_run():
    """Each motor one task on a real Dask LocalCluster of 2 worker processes: the same
    designs and numbers as the serial run, bit for bit."""
    from ankleopt.optimize.codesign import catalogue_motors
    from ankleopt.optimize.codesign_runner import codesign

    motors = catalogue_motors()[:3]
    settings = CoDesignSettings(vary=("spring", "trajectory", "drive"), samples=48)
    kwargs = {"motors": motors, "generations": 2, "population": 4, "seed": 1}
    serial = codesign(Design(), settings, scheduler="serial", **kwargs)
    cluster = codesign(Design(), settings, scheduler="local", workers=2, **kwargs)
    for a, b in zip(serial.runs, cluster.runs, strict=True):
        assert a.motor == b.motor
        np.testing.assert_array_equal(a.result.x, b.result.x)
        np.testing.assert_array_equal(a.warm_start.x, b.warm_start.x)
        assert a.simulation.summary()["electrical_energy_per_stride_J"] == \
            b.simulation.summary()["electrical_energy_per_stride_J"]
