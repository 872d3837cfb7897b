"""Task constraints: hand cases, the delivered ankle work two ways, the summary, the README."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from ankleopt import LinkageGeometry
from ankleopt.cli import main
from ankleopt.dynamics import chain_motion, ground_wrench, newton_euler
from ankleopt.errors import DesignError
from ankleopt.inertia import LegSegments
from ankleopt.kinematics import angular_rates, ankle_angle_range, closed_form_angles
from ankleopt.simulation import Design, StrokeSpec, simulate
from ankleopt.springs import Spring
from ankleopt.study import run_study, stroke_margin_sensitivity, study_summary
from ankleopt.task import (
    TaskLimits,
    ankle_band_constraint,
    ankle_target,
    ankle_work_constraint,
    data_ankle_work,
    delivered_ankle_work,
    ground_wrench_ankle_power,
    minimum_constraint,
    singularity_distance,
    stroke_average_transmission_ratio,
    task_constraints,
    transmission_angle,
)
from motions import default_inertia, harmonic

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()
TABLE1 = LinkageGeometry()


@pytest.fixture(scope="module")
def gait():
    return Design().gait.load()


@pytest.fixture(scope="module")
def stance(gait):
    return simulate(Design(), gait)


# --------------------------------------------------------------------------------------------
# hand cases
# --------------------------------------------------------------------------------------------


def test_ankle_target_clips_to_the_reach_and_the_band_is_the_worst_deviation():
    low, high = ankle_angle_range(TABLE1)
    data = np.array([low - 0.1, high + 0.05, 0.5 * (low + high), low + 0.01])
    target, clipped, largest = ankle_target(data, TABLE1)
    np.testing.assert_array_equal(target, [low, high, 0.5 * (low + high), low + 0.01])
    assert clipped == 0.5 and largest == pytest.approx(0.1)
    # two designs at once: deviations (0.02, -0.10, 0, 0) and (0.01, 0.01, -0.03, 0)
    ankle = target + np.array([[0.02, -0.10, 0.0, 0.0], [0.01, 0.01, -0.03, 0.0]])
    c = ankle_band_constraint(ankle, target, band=0.05)
    np.testing.assert_allclose(c.value, [0.10, 0.03], rtol=1e-12)
    np.testing.assert_allclose(c.violation, [1.0, -0.4], rtol=1e-12)
    np.testing.assert_allclose(c.excess, [0.05, 0.0], rtol=1e-12, atol=1e-15)
    assert list(c.feasible) == [False, True] and c.unit == "rad"
    with pytest.raises(DesignError, match="band"):
        ankle_band_constraint(ankle, target, band=0.0)


def test_net_work_of_harmonic_moment_and_velocity_is_known():
    period, n = 1.2, 600
    t = np.arange(n) * period / n
    w = 2 * np.pi / period
    # in phase: M0 A T / 2; in quadrature: 0 (an elastic ankle)
    assert float(data_ankle_work(40.0 * np.sin(w * t), 2.0 * np.sin(w * t), period)) \
        == pytest.approx(40.0 * 2.0 * period / 2, rel=1e-12)
    assert float(data_ankle_work(40.0 * np.cos(w * t), 2.0 * np.sin(w * t), period)) \
        == pytest.approx(0.0, abs=1e-12)
    force, velocity = 1000.0 * np.cos(w * t), 0.05 * np.cos(w * t)
    spring = 3.0 * np.ones(n)  # a spring giving a steady 3 W (not elastic: for the sum)
    assert float(delivered_ankle_work(force, velocity, period)) == pytest.approx(30.0)
    assert float(delivered_ankle_work(force, velocity, period, spring)) \
        == pytest.approx(30.0 + 3.0 * period)
    c = ankle_work_constraint([5.0, 12.0], data_work=10.0, fraction=1.0)
    np.testing.assert_allclose(c.violation, [0.5, -0.2])
    assert ankle_work_constraint(5.0, 10.0, fraction=0.5).violation == pytest.approx(0.0)
    assert ankle_work_constraint(0.2, 0.0).violation == pytest.approx(-0.2)  # 1 J floor


def _geometry(l1, l4, stroke_min, stroke_max):
    return LinkageGeometry(link1_length=l1, link2_length=0.05, link3_length=0.05,
                           link4_length=l4, stroke_min=stroke_min, stroke_max=stroke_max)


def test_transmission_angle_by_hand():
    # 3-4-5: OA = 50 mm, AP = 30 mm, OP = 40 mm is right-angled at P
    right = _geometry(0.05, 0.03, 0.03, 0.07)
    assert float(transmission_angle(right, 0.04)) == pytest.approx(math.pi / 2, abs=1e-12)
    # equilateral: 60 deg; flat at L1 + L4 and |L1 - L4|: 0
    equal = _geometry(0.05, 0.05, 0.03, 0.07)
    assert float(transmission_angle(equal, 0.05)) == pytest.approx(math.pi / 3, rel=1e-12)
    assert float(transmission_angle(equal, 0.1)) == pytest.approx(0.0, abs=1e-7)
    assert float(transmission_angle(right, 0.02)) == pytest.approx(0.0, abs=1e-7)
    # the acute angle: an obtuse interior angle at P (L1 > L4 + ...) folds to pi - mu
    obtuse = _geometry(0.06, 0.03, 0.035, 0.07)
    s = 0.04
    mu = math.acos((s * s + 0.03**2 - 0.06**2) / (2 * s * 0.03))
    assert mu > math.pi / 2
    assert float(transmission_angle(obtuse, s)) == pytest.approx(math.pi - mu, rel=1e-12)


def test_transmission_angle_is_what_turns_link4():
    """ds/dt = L4 sin(mu) d(theta4)/dt, against the loop-equation rates of the kinematics."""
    s = np.linspace(TABLE1.stroke_min, TABLE1.stroke_max, 101)
    rates = angular_rates(TABLE1, s, closed_form_angles(TABLE1, s), np.ones_like(s))
    np.testing.assert_allclose(np.abs(rates["theta4_velocity"]) * TABLE1.link4_length
                               * np.sin(transmission_angle(TABLE1, s)), 1.0, rtol=1e-10)
    # Table 1: 32.7 deg at the shortest stroke, 14.0 deg at the longest
    ends = np.degrees(transmission_angle(TABLE1, [TABLE1.stroke_min, TABLE1.stroke_max]))
    np.testing.assert_allclose(ends, [32.65, 14.00], atol=0.01)


def test_singularity_distance_is_the_distance_to_l1_plus_l4_for_table1():
    s = np.array([[0.1005, 0.12], [0.1265, 0.11]])  # two designs x two samples
    l14 = TABLE1.link1_length + TABLE1.link4_length
    np.testing.assert_allclose(singularity_distance(TABLE1, s), l14 - s, rtol=1e-12)
    c = minimum_constraint("singularity_distance", singularity_distance(TABLE1, s), 0.006, "m")
    np.testing.assert_allclose(c.value, [l14 - 0.12, l14 - 0.1265])
    np.testing.assert_allclose(c.violation, 1 - c.value / 0.006)
    assert l14 == pytest.approx(0.1321)


def test_stroke_average_ratio():
    low, high = ankle_angle_range(TABLE1)
    assert stroke_average_transmission_ratio(TABLE1) == pytest.approx(
        (high - low) / (TABLE1.stroke_max - TABLE1.stroke_min), rel=1e-9)


def test_limits_are_checked():
    with pytest.raises(DesignError, match="min_transmission_angle"):
        TaskLimits(min_transmission_angle=2.0)
    with pytest.raises(DesignError, match="ankle_band"):
        TaskLimits(ankle_band=0.0)
    assert TaskLimits(work_fraction=0.0).work_fraction == 0.0


# --------------------------------------------------------------------------------------------
# the delivered ankle work, two independent ways
# --------------------------------------------------------------------------------------------


def test_ground_wrench_power_by_hand():
    """A pure couple: -M d(theta3)/dt. A force at B: minus its power on B's motion in M."""
    n, period = 400, 1.0
    t = np.arange(n) * period / n
    stroke = harmonic(t, 0.113, [(0.008, 2 * np.pi, 0.0)])
    from ankleopt.kinematics import solve_kinematics

    k = solve_kinematics(TABLE1, stroke.value, stroke.velocity, stroke.acceleration)
    moment = 50.0 * np.sin(2 * np.pi * t)
    zero = np.zeros((n, 2))
    np.testing.assert_allclose(ground_wrench_ankle_power(k, np.zeros(n), zero, moment,
                                                         (0.0, 0.0)),
                               -moment * k.theta3_velocity, rtol=1e-12)
    # shank angle -pi: M is the world frame; a unit force along x at a point of link 3
    point = (0.02, 0.005)
    unit = np.tile([1.0, 0.0], (n, 1))
    power = ground_wrench_ankle_power(k, np.full(n, -np.pi), unit, np.zeros(n), point)
    b = k.joint_b
    e3 = np.stack([np.cos(k.theta3), np.sin(k.theta3)], axis=1)
    e3p = np.stack([-np.sin(k.theta3), np.cos(k.theta3)], axis=1)
    x = (b + point[0] * e3 + point[1] * e3p)[:, 0]
    h = period / n
    numeric = (np.roll(x, -1) - np.roll(x, 1)) / (2 * h)
    np.testing.assert_allclose(power, -numeric, atol=2e-3 * np.abs(numeric).max())


def test_actuator_work_equals_ground_wrench_work_with_a_still_shank():
    """Energy balance over a stride with the shank still: the links' kinetic and potential
    energies are periodic and the still pins do no work, so the actuator's net work equals the
    work the prosthesis delivers against the ground wrench (with gravity and inertia on)."""
    n, period = 2000, 1.1
    t = np.arange(n) * period / n
    w = 2 * np.pi / period
    stroke = harmonic(t, 0.113, [(0.009, w, 0.2), (0.002, 2 * w, 1.0)])
    still = np.zeros(n)
    hip, knee = np.full(n, 0.2), np.full(n, 0.1)
    motion = chain_motion(TABLE1, LegSegments.anthropometric(1.8034), hip, still, still, knee,
                          still, still, stroke.value, stroke.velocity, stroke.acceleration)
    force = np.stack([80.0 * np.sin(w * t + 0.3), 600.0 + 200.0 * np.cos(w * t)], axis=1)
    moment = -90.0 * np.sin(w * t - 0.4)
    point = (0.03, 0.004)
    ne = newton_euler(motion, default_inertia(), loads=ground_wrench(force, moment, point))
    by_actuator = float(delivered_ankle_work(ne["actuator_force"], stroke.velocity, period))
    power = ground_wrench_ankle_power(motion.kinematics, motion["shank"].angle, force, moment,
                                      point)
    by_ground = float(np.mean(power) * period)
    assert abs(by_actuator) > 1.0  # a real amount of work, not two zeros
    assert by_actuator == pytest.approx(by_ground, rel=1e-9)


def test_delivered_work_on_the_bundled_gait_two_ways(stance, gait):
    """With the real (moving) shank the two differ by the energy the shank exchanges with the
    links' inertia and weight: 1.2 % for the defaults."""
    s = stance.summary()
    assert s["net_ankle_work_J"] == s["net_actuator_work_J"]  # no spring
    assert s["net_ankle_work_J"] == pytest.approx(s["net_ankle_work_from_ground_wrench_J"],
                                                  rel=0.02)
    assert s["data_net_ankle_work_J"] == pytest.approx(
        float(np.mean(gait.ankle_moment * gait.ankle_angle_velocity) * gait.period))
    # an elastic spring adds no net work over a stride: actuator + spring = without spring
    sprung = simulate(Design(springs=(Spring(pair="3-4", stiffness=5e4),)), gait).summary()
    assert sprung["net_ankle_work_J"] == pytest.approx(s["net_ankle_work_J"], rel=1e-6)
    assert sprung["net_actuator_work_J"] == pytest.approx(s["net_actuator_work_J"], rel=1e-6)
    free = simulate(Design(load_mode="free-swing"), gait).summary()
    assert free["net_ankle_work_from_ground_wrench_J"] == 0.0


# --------------------------------------------------------------------------------------------
# on a simulation: the summary keys, the constraints
# --------------------------------------------------------------------------------------------


def test_summary_reports_the_operating_point(stance):
    s = stance.summary()
    k = stance.motion.kinematics
    peak = int(np.argmax(np.abs(stance.actuator_force)))
    assert s["stroke_at_peak_load_m"] == k.stroke[peak]
    assert s["stroke_at_peak_load_m"] == pytest.approx(TABLE1.stroke_max, abs=1e-4)
    assert s["transmission_ratio_at_peak_load_rad_per_m"] == pytest.approx(14.78, abs=0.01)
    assert s["transmission_ratio_stroke_average_rad_per_m"] == pytest.approx(6.41, abs=0.01)
    assert math.degrees(s["min_transmission_angle_rad"]) == pytest.approx(14.0, abs=0.01)
    assert s["min_singularity_distance_m"] == pytest.approx(0.0056, abs=1e-9)
    band = s["ankle_band_worst_deviation_rad"]
    assert s["ankle_band_excursion_rad"] == pytest.approx(band - s["ankle_band_rad"])
    target, _, _ = ankle_target(stance.gait.ankle_angle, TABLE1)
    assert band == np.max(np.abs(k.ankle_angle - target))
    assert set(s["task_violations"]) == {"ankle_band", "ankle_work", "transmission_angle",
                                         "singularity_distance"}
    json.dumps(s)  # JSON-ready


def test_a_long_margin_clears_the_singularity_constraints(gait):
    near = task_constraints(simulate(Design(), gait))
    away = task_constraints(simulate(Design(stroke=StrokeSpec(long_margin=0.001)), gait))
    assert near["transmission_angle"].violation > 0 and near["singularity_distance"].violation > 0
    assert away["transmission_angle"].violation < 0 and away["singularity_distance"].violation < 0
    loose = task_constraints(simulate(Design(), gait), TaskLimits(
        min_transmission_angle=math.radians(10), min_singularity_distance=0.005))
    assert loose["transmission_angle"].feasible and loose["singularity_distance"].feasible


# --------------------------------------------------------------------------------------------
# the margin sensitivity and the README's numbers
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def margins(gait):
    return stroke_margin_sensitivity(Design(), gait)


def test_margin_sensitivity_reproduces_the_issue(margins, gait):
    assert [r["long_margin_m"] for r in margins] == [0.0, 0.001, 0.002, 0.004]
    force = [r["peak_abs_actuator_force_N"] for r in margins]
    energy = [r["electrical_energy_per_stride_J"] for r in margins]
    assert force[0] == pytest.approx(3715, abs=1)
    assert all(np.diff(force) < 0) and all(np.diff(energy) < 0)
    assert all(np.diff([r["transmission_ratio_at_peak_load_rad_per_m"] for r in margins]) < 0)
    # the issue measured seed_stroke_profile(margin=...), both ends: the same numbers
    both = simulate(Design(stroke=StrokeSpec(long_margin=0.004, short_margin=0.004)),
                    gait).summary()
    assert both["peak_abs_actuator_force_N"] == pytest.approx(2284, abs=1)
    assert both["electrical_energy_per_stride_J"] == pytest.approx(28.7, abs=0.05)
    assert both["peak_motor_current_A"] == pytest.approx(21.7, abs=0.05)


def test_study_reports_the_margin_sensitivity(margins, tmp_path):
    from ankleopt.report.study import write_study

    study = run_study(Design(), stiffnesses=(0.0, 1000.0), pairs=("3-4", "1-2"),
                      modes=("stance",))
    assert study_summary(study)["stance_stroke_margin_sensitivity"] == margins
    _, summary = write_study(study, tmp_path)
    assert summary["stance_stroke_margin_sensitivity"] == margins
    html = (tmp_path / "report.html").read_text()
    assert "how close the stroke comes to its long end" in html
    assert f"{margins[-1]['peak_abs_actuator_force_N']:.1f}" in html


def test_readme_ratio_numbers_match_a_fresh_run(tmp_path):
    result = CliRunner().invoke(main, ["simulate", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    s = json.loads((tmp_path / "summary.json").read_text())
    words = " ".join(README.split("<!-- ratio-numbers -->")[1].split()[:14])
    assert words.startswith(
        f"{s['transmission_ratio_at_peak_load_rad_per_m']:.2f} rad/m against "
        f"{s['transmission_ratio_stroke_average_rad_per_m']:.2f} rad/m on average (stroke "
        f"{s['stroke_at_peak_load_m'] * 1e3:.1f} mm at {s['gait_cycle_at_peak_load_pct']:.1f} %"
    ), words


def test_readme_margin_numbers_match_a_fresh_run(margins):
    words = " ".join(README.split("<!-- margin-numbers -->")[1].split()[:40])

    def listed(key, digits):
        values = [f"{r[key]:.{digits}f}" for r in margins]
        return f"{', '.join(values[:-1])} and {values[-1]}"

    assert f"peak forces of {listed('peak_abs_actuator_force_N', 1)} N," in words
    assert f"{listed('electrical_energy_per_stride_J', 2)} J per stride" in words
    assert f"peak currents of {listed('peak_motor_current_A', 2)} A" in words


@settings(max_examples=12, deadline=None)
@given(offset=st.floats(-0.08, 0.08), harmonics=st.lists(st.floats(-0.15, 0.15), min_size=6,
                                                        max_size=6))
def test_property_no_trajectory_within_the_band_beats_the_work_bound(offset, harmonics):
    """ankle_work_bound against real trajectories: any tracking trajectory (random offset and
    harmonics) whose ankle stays within the band delivers at most the bound against the ground
    wrench (the simulation's own net_ankle_work_from_ground_wrench_J); the bound grows with
    the band."""
    import math

    from ankleopt.simulation import Design, StrokeSpec, simulate
    from ankleopt.task import ankle_work_bound

    a = harmonics
    spec = StrokeSpec(profile="track", ankle_offset=offset, ankle_cos1=a[0], ankle_sin1=a[1],
                      ankle_cos2=a[2], ankle_sin2=a[3], ankle_cos3=a[4], ankle_sin3=a[5])
    result = simulate(Design(stroke=spec))
    summary = result.summary()
    band = summary["ankle_band_worst_deviation_rad"]  # the smallest band it meets
    bound = ankle_work_bound(result, band * (1 + 1e-9))
    assert summary["net_ankle_work_from_ground_wrench_J"] <= bound + 1e-2
    assert ankle_work_bound(result, band + math.radians(2.0)) >= bound


def test_work_bound_of_the_bundled_task():
    """The default task (5 deg band, 6 mm from the singular end: 1.2 mm less stroke than
    Table 1's) can deliver far more than the data's net ankle work, so a trajectory family that
    cannot is the family's limit (docs/model.md); a band no stroke can meet is -inf."""
    import math

    from ankleopt.simulation import Design, simulate
    from ankleopt.task import ankle_work_bound

    result = simulate(Design())
    bound = ankle_work_bound(result, math.radians(5.0), long_margin=0.0012)
    data = result.summary()["data_net_ankle_work_J"]
    assert bound > 10 * data > 0
    assert round(bound, 1) == 18.3  # the number docs/model.md quotes
    assert ankle_work_bound(result, 1e-6) == -math.inf
