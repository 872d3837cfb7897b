"""Kinematics: Eq. (1)-(2) check values, the two solvers, rates, ankle map, properties."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ankleopt import (
    AnkleAngleRangeError,
    AssemblyBranch,
    AssemblyError,
    LinkageGeometry,
    StrokeRangeError,
    ankle_angle_from_stroke,
    ankle_angle_range,
    solve_kinematics,
    stroke_from_ankle_angle,
)
from ankleopt.kinematics import linkage as kin
from strategies import geometries

ANGLES = ("theta2", "theta3", "theta4", "theta_ac")

# docs/model.md §2 check values: stroke [mm] -> angles [deg], B and P [mm] in frame M.
CHECK_VALUES = {
    100.5: ((269.79, 180.59, 97.58, 130.23), (0.27, 77.40), (-64.93, 76.76)),
    126.5: ((314.95, 190.15, 145.99, 159.99), (-54.69, 54.77), (-118.87, 43.27)),
}


@pytest.mark.parametrize("method", ["closed_form", "numerical"])
@pytest.mark.parametrize("stroke_mm", sorted(CHECK_VALUES))
def test_model_md_check_values(method, stroke_mm):
    angles, b, p = CHECK_VALUES[stroke_mm]
    k = solve_kinematics(LinkageGeometry(), stroke_mm / 1000, method=method)
    got = np.rad2deg([getattr(k, a)[0] for a in ANGLES])
    np.testing.assert_allclose(got, angles, atol=0.006)
    # Positions to 0.01 mm; these B and P were computed from the rounded angles (docs/model.md
    # prints the exact ones), so allow the angles' rounding (0.005 deg x 100 mm) plus printing.
    np.testing.assert_allclose(k.joint_b[0] * 1e3, b, atol=0.02)
    np.testing.assert_allclose(k.joint_p[0] * 1e3, p, atol=0.05)


def test_printed_eq2_for_theta1_180():
    """Our generalised closed form reduces to Eq. (2) exactly as printed for theta1 = 180 deg."""
    g = LinkageGeometry()
    length = np.linspace(g.stroke_min, g.stroke_max, 50)
    l1, l2, l3, l4 = g.link1_length, g.link2_length, g.link3_length, g.link4_length
    th_ac = np.arccos((l4**2 - l1**2 - length**2) / (2 * l1 * length))
    printed = {
        "theta2": np.arccos((l3**2 - l2**2 - length**2) / (2 * l2 * length)) + th_ac,
        "theta3": np.arccos((l3**2 - l2**2 + length**2) / (2 * l3 * length)) + th_ac,
        "theta4": np.arccos((l1**2 + l4**2 - length**2) / (2 * l1 * l4)),
        "theta_ac": th_ac,
    }
    k = solve_kinematics(g, length)
    for name in ANGLES:
        np.testing.assert_allclose(getattr(k, name), printed[name], atol=1e-13)


@pytest.mark.parametrize("method", ["closed_form", "numerical"])
def test_loop_closure_residual_over_whole_stroke(method):
    g = LinkageGeometry()
    k = solve_kinematics(g, np.linspace(g.stroke_min, g.stroke_max, 2001), method=method)
    assert np.max(k.loop_residual) <= 1e-12
    direct = kin.loop_residual(g, k.stroke, k.theta2, k.theta3, k.theta4, k.theta_ac)
    assert np.max(np.abs(direct)) <= 1e-12


def test_methods_agree():
    g = LinkageGeometry()
    stroke = np.linspace(g.stroke_min, g.stroke_max, 2001)
    a = solve_kinematics(g, stroke, method="closed_form")
    b = solve_kinematics(g, stroke, method="numerical")
    for name in ANGLES:
        assert np.max(np.abs(getattr(a, name) - getattr(b, name))) <= 1e-10
    assert b.numerical is not None and b.numerical.branch == g.branch
    assert b.numerical.max_residual <= 1e-12


def _trajectory(g, t):
    mid, amp, w = 0.5 * (g.stroke_min + g.stroke_max), 0.45 * g.stroke_range, 2 * math.pi * 1.3
    return (mid + amp * np.sin(w * t), amp * w * np.cos(w * t), -amp * w**2 * np.sin(w * t))


def test_rates_match_finite_differences():
    """Velocities against central differences of the angles, accelerations against central
    differences of the analytic velocities; both to 1e-6 relative."""
    g = LinkageGeometry()
    t = np.linspace(0.0, 1.0, 97)
    h = 1e-5
    k = solve_kinematics(g, *_trajectory(g, t))
    plus = solve_kinematics(g, *_trajectory(g, t + h))
    minus = solve_kinematics(g, *_trajectory(g, t - h))
    for name in ANGLES:
        fd_velocity = (getattr(plus, name) - getattr(minus, name)) / (2 * h)
        fd_acceleration = (getattr(plus, f"{name}_velocity")
                           - getattr(minus, f"{name}_velocity")) / (2 * h)
        velocity = getattr(k, f"{name}_velocity")
        acceleration = getattr(k, f"{name}_acceleration")
        assert np.max(np.abs(velocity - fd_velocity)) <= 1e-6 * np.max(np.abs(velocity))
        assert (np.max(np.abs(acceleration - fd_acceleration))
                <= 1e-6 * np.max(np.abs(acceleration)))


def test_rates_absent_without_stroke_derivatives():
    k = solve_kinematics(LinkageGeometry(), 0.11)
    assert k.theta2_velocity is None and k.theta2_acceleration is None
    k = solve_kinematics(LinkageGeometry(), 0.11, stroke_velocity=0.1)
    assert k.theta2_velocity is not None and k.theta2_acceleration is None
    with pytest.raises(ValueError, match="stroke_velocity"):
        solve_kinematics(LinkageGeometry(), 0.11, stroke_acceleration=1.0)


@pytest.mark.parametrize("stroke", [0.1004, 0.1266, math.nan])
def test_stroke_out_of_range(stroke):
    with pytest.raises(StrokeRangeError, match=r"outside the stroke range \[100\.5, 126\.5\] mm"):
        solve_kinematics(LinkageGeometry(), [0.11, stroke])


def test_stroke_out_of_range_names_sample():
    with pytest.raises(StrokeRangeError, match=r"stroke\[1\] = 130\.000 mm"):
        solve_kinematics(LinkageGeometry(), [0.11, 0.13], method="numerical")


def test_unknown_method():
    with pytest.raises(ValueError, match="method"):
        solve_kinematics(LinkageGeometry(), 0.11, method="simulink")  # type: ignore[arg-type]


def test_numerical_non_convergence_is_reported(monkeypatch):
    monkeypatch.setattr(kin, "LOOP_TOLERANCE", 0.0)
    with pytest.raises(AssemblyError, match="could not assemble"):
        solve_kinematics(LinkageGeometry(), [0.11], method="numerical")


def test_numerical_follows_requested_branch():
    """Each branch is found by the numerical solver and matches the closed form on it."""
    for oap in (True, False):
        for obp in (True, False):
            g = LinkageGeometry(branch=AssemblyBranch(oap_clockwise=oap, obp_clockwise=obp))
            stroke = np.linspace(g.stroke_min, g.stroke_max, 21)
            a = solve_kinematics(g, stroke)
            b = solve_kinematics(g, stroke, method="numerical")
            got_oap, got_obp = kin.branch_of(g, b.theta2, b.theta4, b.theta_ac)
            assert np.all(got_oap == oap) and np.all(got_obp == obp)
            for name in ANGLES:
                assert np.max(np.abs(getattr(a, name) - getattr(b, name))) <= 1e-10


def test_ankle_angle_ends_of_stroke():
    """The sole is flat at the longest stroke and plantarflexed ~9.6 deg at the shortest."""
    g = LinkageGeometry()
    low, high = np.rad2deg(ankle_angle_range(g))
    assert low == pytest.approx(-9.61, abs=0.01)
    assert high == pytest.approx(-0.05, abs=0.01)


def test_ankle_angle_inverse_round_trip():
    g = LinkageGeometry()
    angle = np.linspace(*ankle_angle_range(g), 101)
    stroke = stroke_from_ankle_angle(g, angle)
    assert np.all((stroke >= g.stroke_min) & (stroke <= g.stroke_max))
    np.testing.assert_allclose(ankle_angle_from_stroke(g, stroke), angle, atol=1e-12)


@pytest.mark.parametrize("degrees", [-12.0, 5.0])
def test_ankle_angle_outside_reachable_range(degrees):
    with pytest.raises(AnkleAngleRangeError, match="outside the reachable range"):
        stroke_from_ankle_angle(LinkageGeometry(), np.deg2rad(degrees))


def test_world_positions_rotate_with_the_shank():
    k = solve_kinematics(LinkageGeometry(), 0.1005)
    # Shank vertical (angle 0): M is turned by pi, so B (below O in M's +y) is below O.
    world = k.joints_world(origin=[0.0, 0.0], shank_angle=0.0)
    assert world["B"][0, 1] < -0.07 and abs(world["B"][0, 0]) < 1e-3
    assert world["A"][0, 0] == pytest.approx(0.0547)  # link 1 points forward


@given(geometry=geometries(), fraction=st.lists(st.floats(0, 1), min_size=1, max_size=20))
def test_property_closure_and_agreement(geometry, fraction):
    stroke = geometry.stroke_min + np.asarray(fraction) * geometry.stroke_range
    a = solve_kinematics(geometry, stroke)
    b = solve_kinematics(geometry, stroke, method="numerical")
    assert np.max(a.loop_residual) <= 1e-12
    assert np.max(b.loop_residual) <= 1e-12
    for name in ANGLES:
        assert np.max(np.abs(getattr(a, name) - getattr(b, name))) <= 1e-10


def _angle(v):
    return np.arctan2(v[..., 1], v[..., 0])


def _wrap(x):
    return np.angle(np.exp(1j * x))


@given(geometry=geometries(), fraction=st.floats(0, 1), shank_angle=st.floats(-3.0, 3.0),
       origin=st.tuples(st.floats(-1, 1), st.floats(-1, 1)))
def test_property_relative_angles_invariant_under_shank_rotation(geometry, fraction,
                                                                  shank_angle, origin):
    k = solve_kinematics(geometry, geometry.stroke_min + fraction * geometry.stroke_range)
    w0 = k.joints_world(origin=[0.0, 0.0], shank_angle=0.0)
    w1 = k.joints_world(origin=origin, shank_angle=shank_angle)
    for w in (w0, w1):
        link1 = _angle(w["A"] - w["O"])
        rel4 = _wrap(_angle(w["P"] - w["A"]) - link1)
        rel3 = _wrap(_angle(w["P"] - w["B"]) - link1)
        rel2 = _wrap(_angle(w["O"] - w["B"]) - link1)
        np.testing.assert_allclose(rel4, _wrap(k.theta4 - geometry.theta1), atol=1e-9)
        np.testing.assert_allclose(rel3, _wrap(k.theta3 - geometry.theta1), atol=1e-9)
        np.testing.assert_allclose(rel2, _wrap(k.theta2 - geometry.theta1), atol=1e-9)
        lengths = np.linalg.norm(w["P"] - w["O"], axis=-1)
        np.testing.assert_allclose(lengths, k.stroke, atol=1e-12)


def test_ankle_angle_rate_is_the_derivative_of_the_ankle_angle():
    g = LinkageGeometry()
    stroke = np.linspace(g.stroke_min + 1e-4, g.stroke_max - 1e-4, 41)
    h = 1e-7
    difference = (ankle_angle_from_stroke(g, stroke + h)
                  - ankle_angle_from_stroke(g, stroke - h)) / (2 * h)
    np.testing.assert_allclose(kin.ankle_angle_rate(g, stroke), difference, rtol=1e-6)


@settings(max_examples=25, deadline=None)
@given(geometry=geometries(), fractions=st.lists(st.floats(0.0, 1.0), min_size=1,
                                                        max_size=40))
def test_property_ankle_angle_inverse_newton_equals_a_bracketed_root_finder(geometry,
                                                                          fractions):
    """The inverse (table, then Newton with the analytic rate) against scipy's bracketed
    root finder on the closed-form map over the whole stroke range: the same stroke to
    round-off, on random valid geometries whose map is monotonic."""
    from scipy.optimize.elementwise import find_root

    from ankleopt.errors import AnkleAngleRangeError
    from ankleopt.kinematics import ankle_angle_range

    low, high = ankle_angle_range(geometry)
    angle = low + (high - low) * np.asarray(fractions)
    try:
        stroke = stroke_from_ankle_angle(geometry, angle)
    except AnkleAngleRangeError:  # not monotonic: no unique inverse (refused, by design)
        return
    reference = find_root(lambda s, t: ankle_angle_from_stroke(geometry, s) - t,
                          (np.full_like(angle, geometry.stroke_min),
                           np.full_like(angle, geometry.stroke_max)), args=(angle,),
                          tolerances={"xatol": 1e-15, "xrtol": 4 * np.finfo(float).eps}).x
    np.testing.assert_allclose(stroke, reference, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ankle_angle_from_stroke(geometry, stroke), angle, rtol=0,
                               atol=1e-12)
