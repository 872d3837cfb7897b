"""Stroke profiles: inside the range, smooth, consistent derivatives, clipping reported."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ankleopt.errors import GaitDataError, StrokeRangeError
from ankleopt.gait import GaitCycle, load_gait
from ankleopt.geometry import LinkageGeometry
from ankleopt.io.csv import write_csv_table
from ankleopt.io.opensim import write_opensim_table
from ankleopt.kinematics import ankle_angle_from_stroke, ankle_angle_range, stroke_from_ankle_angle
from ankleopt.stroke import (
    seed_stroke_profile,
    stroke_profile_from_file,
    tracking_stroke_profile,
)
from ankleopt.stroke.tracking import _smooth_saturation

FIXTURE_OK = settings(suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def gait() -> GaitCycle:
    return load_gait()


@pytest.fixture(scope="module")
def fine_gait(gait) -> GaitCycle:
    return gait.resampled(8000)


@pytest.fixture(scope="module")
def geometry() -> LinkageGeometry:
    return LinkageGeometry()  # Table 1 of the seed paper


def periodic_derivative(values, period):
    """Periodic central difference on a uniform grid (error O(h^2))."""
    h = period / values.size
    return (np.roll(values, -1) - np.roll(values, 1)) / (2 * h)


def periodic_derivative4(values, period):
    """Periodic fourth-order central difference on a uniform grid (error O(h^4)): for the
    fast, smooth motions a tracking profile with harmonics asks for."""
    h = period / values.size
    return (8 * (np.roll(values, -1) - np.roll(values, 1))
            - (np.roll(values, -2) - np.roll(values, 2))) / (12 * h)


def assert_consistent(profile, velocity_tolerance, acceleration_tolerance):
    """Finite differences of the values agree with the derivatives. Use a fine grid: the
    seed profile is C2, not C3, so the difference quotient of its velocity is off by
    O(h * jump of the jerk) at the segment ends."""
    numeric = periodic_derivative(profile.stroke, profile.period)
    np.testing.assert_allclose(profile.stroke_velocity, numeric, rtol=0,
                               atol=velocity_tolerance * np.abs(numeric).max())
    numeric = periodic_derivative(profile.stroke_velocity, profile.period)
    np.testing.assert_allclose(profile.stroke_acceleration, numeric, rtol=0,
                               atol=acceleration_tolerance * np.abs(numeric).max())


def inside(profile, geometry):
    return (profile.stroke.min() >= geometry.stroke_min
            and profile.stroke.max() <= geometry.stroke_max)


# --------------------------------------------------------------------------------------------
# (a) seed profile
# --------------------------------------------------------------------------------------------


def test_seed_profile_follows_the_gait_events(gait, geometry):
    profile = seed_stroke_profile(gait, geometry)
    p = profile.parameters
    assert profile.kind == "seed"
    assert inside(profile, geometry)
    assert p["dwell_end_fraction"] == 0.05
    assert p["peak_fraction"] == pytest.approx(0.49, abs=0.01)  # peak dorsiflexion
    assert p["minimum_fraction"] == pytest.approx(gait.toe_off_fraction + 0.03)
    f = profile.gait_cycle
    assert profile.stroke.max() == pytest.approx(geometry.stroke_max, abs=1e-9)
    assert f[np.argmax(profile.stroke)] == pytest.approx(p["peak_fraction"], abs=1e-3)
    assert profile.stroke.min() == pytest.approx(geometry.stroke_min, abs=1e-8)
    assert f[np.argmin(profile.stroke)] == pytest.approx(p["minimum_fraction"], abs=1e-3)
    dwell = (f < p["dwell_end_fraction"]) | (f >= p["return_fraction"])
    np.testing.assert_array_equal(profile.stroke[dwell], p["heel_strike_stroke"])
    np.testing.assert_array_equal(profile.stroke_velocity[dwell], 0.0)
    # extended through mid-stance, shortening through push-off, back up in swing
    assert np.all(profile.stroke_velocity[(f > p["dwell_end_fraction"])
                                          & (f < p["peak_fraction"])] >= 0)
    assert np.all(profile.stroke_velocity[(f > p["peak_fraction"])
                                          & (f < p["minimum_fraction"])] <= 0)
    assert np.all(profile.stroke_velocity[(f > p["minimum_fraction"])
                                          & (f < p["return_fraction"])] >= 0)
    assert "no clipping" in profile.clipping_note and profile.clipped_fraction == 0.0
    np.testing.assert_allclose(profile.ankle_angle,
                               ankle_angle_from_stroke(geometry, profile.stroke))


def test_seed_profile_derivatives_are_exact(gait, fine_gait, geometry):
    assert_consistent(seed_stroke_profile(fine_gait, geometry), 1e-5, 2e-3)
    profile = seed_stroke_profile(gait, geometry)
    # analytic: with u the local phase of a segment, s' = (s1 - s0) S'(u) / duration
    p = profile.parameters
    duration = (p["peak_fraction"] - p["dwell_end_fraction"]) * gait.period
    peak_speed = (p["maximum_stroke"] - p["heel_strike_stroke"]) * 30 / 16 / duration
    rising = (profile.gait_cycle > p["dwell_end_fraction"]) & (profile.gait_cycle
                                                               < p["peak_fraction"])
    assert profile.stroke_velocity[rising].max() == pytest.approx(peak_speed, rel=1e-4)


@FIXTURE_OK
@given(level=st.floats(0.0, 1.0), dwell=st.floats(0.02, 0.2), peak=st.floats(0.3, 0.55),
       delay=st.floats(0.0, 0.1), back=st.floats(0.8, 0.98), margin=st.floats(0.0, 0.005))
def test_property_seed_profile_stays_in_range_and_is_c2_periodic(gait, geometry, level, dwell,
                                                                 peak, delay, back, margin):
    profile = seed_stroke_profile(gait, geometry, heel_strike_level=level,
                                  dwell_end_fraction=dwell, peak_fraction=peak,
                                  minimum_fraction=gait.toe_off_fraction + delay,
                                  return_fraction=back, margin=margin)
    assert profile.stroke.min() >= geometry.stroke_min + margin - 1e-15
    assert profile.stroke.max() <= geometry.stroke_max - margin + 1e-15
    # C2 and periodic: no jump in value, velocity or acceleration anywhere, including 100 %
    h = gait.period / gait.samples
    for values, scale in ((profile.stroke, np.abs(profile.stroke_velocity).max() * h),
                          (profile.stroke_velocity,
                           np.abs(profile.stroke_acceleration).max() * h)):
        jumps = np.abs(np.diff(np.append(values, values[0])))
        assert jumps.max() <= 1.01 * scale + 1e-15
    jerk_scale = np.abs(np.diff(np.append(profile.stroke_acceleration,
                                          profile.stroke_acceleration[0]))).max()
    assert jerk_scale <= 0.2 * np.abs(profile.stroke_acceleration).max()


def test_seed_profile_rejects_disordered_timings(gait, geometry):
    with pytest.raises(ValueError, match="timings must satisfy"):
        seed_stroke_profile(gait, geometry, peak_fraction=0.8)
    with pytest.raises(ValueError, match="heel_strike_level"):
        seed_stroke_profile(gait, geometry, heel_strike_level=1.5)
    with pytest.raises(ValueError, match="margin"):
        seed_stroke_profile(gait, geometry, margin=0.02)


# --------------------------------------------------------------------------------------------
# (b) tracking profile
# --------------------------------------------------------------------------------------------


def test_tracking_reports_the_clipping_of_the_bundled_ankle(gait, fine_gait, geometry):
    profile = tracking_stroke_profile(gait, geometry)
    low, high = ankle_angle_range(geometry)
    assert math.degrees(low) == pytest.approx(-9.6, abs=0.05)
    assert profile.kind == "tracking"
    assert inside(profile, geometry)
    # the data's dorsiflexion (up to +11.7 deg smooth) is far above the -0.05 deg limit
    expected = float(np.mean(gait.ankle_angle > high))
    assert profile.clipped_fraction == pytest.approx(expected)
    assert profile.clipped_fraction > 0.5
    assert profile.largest_clip == pytest.approx(gait.ankle_angle.max() - high)
    assert math.degrees(profile.largest_clip) == pytest.approx(11.7, abs=0.1)
    note = profile.clipping_note
    assert note.startswith("CLIPPED") and f"{100 * expected:.1f} %" in note
    assert f"{math.degrees(profile.largest_clip):.2f} deg" in note
    assert profile.ankle_angle.max() <= high + 1e-12
    assert_consistent(tracking_stroke_profile(fine_gait, geometry), 1e-4, 1e-3)


def test_tracking_follows_the_target_where_it_is_reachable(gait, fine_gait, geometry):
    offset = math.radians(-6.0)
    profile = tracking_stroke_profile(gait, geometry, ankle_offset=offset)
    low, high = ankle_angle_range(geometry)
    width = profile.parameters["saturation_width"]
    target = gait.ankle_angle + offset
    free = (target > low + width) & (target < high - width)
    assert free.mean() > 0.3
    np.testing.assert_allclose(profile.ankle_angle[free], target[free], atol=1e-10)
    # values agree with the kinematics' own inverse
    np.testing.assert_allclose(profile.stroke[free],
                               stroke_from_ankle_angle(geometry, target[free]), atol=1e-10)
    assert profile.clipped_fraction == pytest.approx(np.mean((target > high) | (target < low)))
    assert "above" in profile.clipping_note and "below" in profile.clipping_note
    assert inside(profile, geometry)
    assert_consistent(tracking_stroke_profile(fine_gait, geometry, ankle_offset=offset),
                      1e-4, 1e-3)


def test_tracking_without_clipping_is_exact(gait, geometry):
    w = 2 * np.pi / gait.period
    t = gait.time
    small = dataclasses.replace(  # a stiff ankle: -5 +- 2.5 deg, clear of the 2 deg bands
        gait, ankle_angle=np.radians(-5 + 2.5 * np.sin(w * t)),
        ankle_angle_velocity=np.radians(2.5 * w * np.cos(w * t)),
        ankle_angle_acceleration=np.radians(-2.5 * w ** 2 * np.sin(w * t)))
    profile = tracking_stroke_profile(small, geometry)
    assert profile.clipped_fraction == 0.0 and profile.largest_clip == 0.0
    assert profile.clipping_note.startswith("no clipping")
    np.testing.assert_allclose(profile.ankle_angle, small.ankle_angle, atol=1e-10)
    np.testing.assert_allclose(profile.target_ankle_angle, small.ankle_angle)
    assert_consistent(profile, 1e-4, 1e-3)


@given(x=st.lists(st.floats(-0.5, 0.5), min_size=1, max_size=40),
       width=st.floats(0.001, 0.05))
def test_property_smooth_saturation_is_bounded_monotone_and_identity_inside(x, width):
    low, high = -0.17, -0.001
    x = np.sort(np.array(x))
    g, g1, g2 = _smooth_saturation(x, low, high, width)
    assert np.all(g >= low - 1e-15) and np.all(g <= high + 1e-15)
    assert np.all(np.diff(g) >= -1e-15)
    assert np.all((g1 >= 0) & (g1 <= 1 + 1e-15))
    middle = (x >= low + width) & (x <= high - width)
    np.testing.assert_array_equal(g[middle], x[middle])
    # derivatives consistent (central differences)
    h = 1e-7
    up, up1, _ = _smooth_saturation(x + h, low, high, width)
    down, down1, _ = _smooth_saturation(x - h, low, high, width)
    np.testing.assert_allclose(g1, (up - down) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(g2, (up1 - down1) / (2 * h), atol=1e-5 / width)


# --------------------------------------------------------------------------------------------
# (c) profile from a file
# --------------------------------------------------------------------------------------------


def test_file_profile_reproduces_a_written_seed_profile(gait, geometry, tmp_path):
    seed = seed_stroke_profile(gait, geometry)
    path = write_csv_table(tmp_path / "stroke.csv",
                           {"gait_cycle": seed.gait_cycle, "stroke": seed.stroke},
                           units={"gait_cycle": "pct", "stroke": "mm"})
    profile = stroke_profile_from_file(path, gait, geometry)
    assert profile.kind == "file"
    assert inside(profile, geometry)
    np.testing.assert_allclose(profile.stroke, seed.stroke, atol=1e-9)
    np.testing.assert_allclose(profile.stroke_velocity, seed.stroke_velocity,
                               atol=1e-4 * np.abs(seed.stroke_velocity).max())
    np.testing.assert_allclose(profile.stroke_acceleration, seed.stroke_acceleration,
                               atol=1e-2 * np.abs(seed.stroke_acceleration).max())
    assert "no clipping" in profile.clipping_note
    assert profile.parameters["largest_overshoot"] < 1e-9


def test_file_profile_by_time_from_an_opensim_file_with_a_cutoff(gait, geometry, tmp_path):
    margin = 0.5e-3  # room for the 20 Hz smoothing near the limits
    reference = seed_stroke_profile(gait, geometry, margin=margin)
    timing = {k: reference.parameters[k] for k in ("dwell_end_fraction", "peak_fraction",
                                                   "minimum_fraction")}
    seed = seed_stroke_profile(gait.resampled(120), geometry, margin=margin, **timing)
    time = np.append(seed.time, gait.period)  # the cycle closed at 100 %
    path = write_opensim_table(tmp_path / "stroke.mot",
                               {"time": time, "stroke_mm": np.append(seed.stroke,
                                                                     seed.stroke[0]) * 1e3},
                               name="stroke", in_degrees=False)
    profile = stroke_profile_from_file(path, gait, geometry, cutoff_frequency=20.0)
    assert profile.parameters["n_harmonics"] == math.floor(20.0 * gait.period)
    assert profile.parameters["periodicity_mismatch"] == 0.0
    np.testing.assert_allclose(profile.stroke, reference.stroke, atol=2e-5)  # 11 um seen
    assert inside(profile, geometry)


def test_file_stroke_outside_the_range_names_file_line_and_value(gait, geometry, tmp_path):
    fraction = np.linspace(0, 0.99, 50)
    stroke = np.full(50, 0.115)
    stroke[7] = 0.130
    path = write_csv_table(tmp_path / "long.csv", {"gait_cycle": fraction, "stroke": stroke},
                           units={"gait_cycle": "pct", "stroke": "mm"})
    with pytest.raises(StrokeRangeError, match=r"long\.csv, line 9, column 'stroke_mm': "
                                               r"stroke 130\.0000 mm is outside the range "
                                               r"\[100\.5, 126\.5\] mm"):
        stroke_profile_from_file(path, gait, geometry)


def test_file_profile_errors(gait, geometry, tmp_path):
    fraction = np.linspace(0, 0.99, 50)
    path = write_csv_table(tmp_path / "angle.csv",
                           {"gait_cycle": fraction, "stroke": np.full(50, 0.1)},
                           units={"gait_cycle": "pct", "stroke": "deg"})
    with pytest.raises(GaitDataError, match="needs a length unit"):
        stroke_profile_from_file(path, gait, geometry)
    with pytest.raises(GaitDataError, match="no column 'length'"):
        stroke_profile_from_file(path, gait, geometry, column="length")
    late = write_csv_table(tmp_path / "late.csv",
                           {"time": np.linspace(0, 2 * gait.period, 50),
                            "stroke": np.full(50, 0.11)}, units={"time": "s", "stroke": "m"})
    with pytest.raises(GaitDataError, match=r"late\.csv, line 51: time .* is outside one "
                                            r"cycle"):
        stroke_profile_from_file(late, gait, geometry)
    # a sharp step at the limit: the smoothed profile would leave the range
    step = np.where(fraction < 0.5, geometry.stroke_min, geometry.stroke_max)
    sharp = write_csv_table(tmp_path / "sharp.csv", {"gait_cycle": fraction, "stroke": step},
                            units={"gait_cycle": "pct", "stroke": "m"})
    with pytest.raises(StrokeRangeError, match="leaves the stroke range"):
        stroke_profile_from_file(sharp, gait, geometry, cutoff_frequency=10.0)


# --------------------------------------------------------------------------------------------
# (d) the trajectory as design variables
# --------------------------------------------------------------------------------------------


def _same_profile(a, b):
    for name in ("stroke", "stroke_velocity", "stroke_acceleration", "ankle_angle"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_default_spec_builds_the_default_profiles_exactly(gait, geometry):
    from ankleopt.simulation import StrokeSpec
    from ankleopt.stroke import DEFAULT_MINIMUM_DELAY, DEFAULT_SATURATION_WIDTH

    spec = StrokeSpec()
    assert spec.minimum_delay_fraction == DEFAULT_MINIMUM_DELAY
    assert spec.saturation_width == DEFAULT_SATURATION_WIDTH
    _same_profile(spec.build(gait, geometry), seed_stroke_profile(gait, geometry))
    _same_profile(StrokeSpec(profile="track").build(gait, geometry),
                  tracking_stroke_profile(gait, geometry))
    for p in __import__("ankleopt.stroke", fromlist=["x"]).TRAJECTORY_PARAMETERS:
        assert getattr(spec, p.name) == p.default
        assert p.limits[0] <= p.bounds[0] <= p.default <= p.bounds[1] <= p.limits[1]


@pytest.mark.parametrize("profile", ["seed", "track"])
def test_spec_with_its_own_values_is_the_spec(gait, geometry, profile):
    from ankleopt.simulation import StrokeSpec
    from ankleopt.stroke import spec_with, trajectory_variables

    spec = StrokeSpec(profile=profile)
    variables = trajectory_variables(spec)
    assert variables and all(low <= value <= high for _, value, (low, high), _ in variables)
    again = spec_with(spec, [value for _, value, _, _ in variables])
    assert again == spec
    _same_profile(again.build(gait, geometry), spec.build(gait, geometry))
    names = [name for name, _, _, _ in variables]
    assert ("ankle_offset" in names) == (profile == "track")
    assert ("peak_delay_fraction" in names) == (profile == "seed")
    assert {"long_margin", "short_margin"} <= set(names)
    assert spec_with(spec, {"long_margin": 0.002}).long_margin == 0.002


def test_trajectory_variables_bounds_and_errors():
    from ankleopt.errors import DesignError
    from ankleopt.simulation import StrokeSpec
    from ankleopt.stroke import spec_with, trajectory_variables

    seed = {n: b for n, _, b, _ in trajectory_variables(StrokeSpec())}
    assert seed["long_margin"] == seed["short_margin"] == (0.0, 0.008)
    assert seed["dwell_end_fraction"] == (0.01, 0.12)
    track = {n: (b, u) for n, _, b, u in trajectory_variables(StrokeSpec(profile="track"))}
    assert track["long_margin"] == ((0.0, 0.006), "m")
    assert track["ankle_offset"][1] == "rad"
    assert trajectory_variables(StrokeSpec(profile="file", file="x.csv")) == []
    custom = trajectory_variables(StrokeSpec(), names=["long_margin"],
                                  bounds={"long_margin": (0.0, 0.004)})
    assert custom == [("long_margin", 0.0, (0.0, 0.004), "m")]
    with pytest.raises(DesignError, match="unknown"):
        trajectory_variables(StrokeSpec(), names=["stiffness"])
    with pytest.raises(DesignError, match="does not shape"):
        trajectory_variables(StrokeSpec(), names=["ankle_offset"])
    with pytest.raises(DesignError, match="bounds"):
        trajectory_variables(StrokeSpec(), bounds={"long_margin": (0.0, 0.1)})
    with pytest.raises(DesignError, match="values for"):
        spec_with(StrokeSpec(), [0.5])
    with pytest.raises(DesignError, match="long_margin"):
        StrokeSpec(long_margin=-0.001)
    with pytest.raises(DesignError, match="heel_strike_level"):
        StrokeSpec(heel_strike_level=1.2)


def test_margins_at_each_end(gait, geometry):
    profile = seed_stroke_profile(gait, geometry, long_margin=0.003, short_margin=0.001)
    assert profile.stroke.max() == pytest.approx(geometry.stroke_max - 0.003, abs=1e-12)
    # the minimum knot falls between grid samples: within 10 nm of the limit
    assert 0.0 <= profile.stroke.min() - (geometry.stroke_min + 0.001) < 1e-8
    assert profile.parameters["long_margin"] == 0.003
    # margin sets both ends unless one is given
    both = seed_stroke_profile(gait, geometry, margin=0.002, short_margin=0.0)
    assert 0.0 <= both.stroke.min() - geometry.stroke_min < 1e-8
    assert both.stroke.max() == pytest.approx(geometry.stroke_max - 0.002, abs=1e-12)
    tracked = tracking_stroke_profile(gait, geometry, long_margin=0.004, short_margin=0.002)
    assert tracked.stroke.max() <= geometry.stroke_max - 0.004 + 1e-12
    assert tracked.stroke.min() >= geometry.stroke_min + 0.002 - 1e-12
    assert tracked.stroke.max() == pytest.approx(geometry.stroke_max - 0.004, abs=1e-9)
    with pytest.raises(ValueError, match="margin"):
        seed_stroke_profile(gait, geometry, long_margin=0.015, short_margin=0.015)


def _random_values(data, variables):
    return [data.draw(st.floats(low, high), label=name)
            for name, _, (low, high), _ in variables]


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), profile=st.sampled_from(["seed", "track"]))
def test_property_random_trajectory_parameters_give_smooth_periodic_in_range_strokes(
        fine_gait, geometry, data, profile):
    from ankleopt.simulation import StrokeSpec
    from ankleopt.stroke import spec_with, trajectory_variables

    spec = StrokeSpec(profile=profile)
    variables = trajectory_variables(spec)  # the default variables, in their default bounds
    names = [name for name, _, _, _ in variables]
    spec = spec_with(spec, dict(zip(names, _random_values(data, variables), strict=True)))
    profile_ = spec.build(fine_gait, geometry)
    assert profile_.stroke.min() >= geometry.stroke_min + spec.short_margin - 1e-12
    assert profile_.stroke.max() <= geometry.stroke_max - spec.long_margin + 1e-12
    # periodic and C2: no jump in value, velocity or acceleration anywhere, including 100 %
    h = fine_gait.period / fine_gait.samples
    for values, rate in ((profile_.stroke, profile_.stroke_velocity),
                         (profile_.stroke_velocity, profile_.stroke_acceleration)):
        jumps = np.abs(np.diff(np.append(values, values[0])))
        assert jumps.max() <= 1.01 * np.abs(rate).max() * h + 1e-15
    # the derivatives are those of the values (relative to the motion, or to a walking-sized
    # one when the profile barely moves: a target held at a limit nearly all cycle)
    for values, rate, tolerance, floor in (
            (profile_.stroke, profile_.stroke_velocity, 1e-4, 0.05),
            (profile_.stroke_velocity, profile_.stroke_acceleration, 2e-2, 5.0)):
        numeric = periodic_derivative4(values, profile_.period)
        np.testing.assert_allclose(rate, numeric, rtol=0,
                                   atol=tolerance * max(np.abs(numeric).max(), floor))


def test_design_file_stroke_section_in_mm_deg_and_percent(tmp_path):
    from ankleopt.design_file import design_from_dict, design_to_dict, load_design, write_design

    data = {"schema_version": 1, "stroke": {
        "profile": "seed", "heel_strike_level": 0.8, "dwell_end_pct": 4.0,
        "peak_delay_pct": -2.5, "minimum_delay_pct": 1.0, "return_pct": 92.0,
        "long_margin_mm": 1.5, "short_margin_mm": 0.5, "saturation_width_deg": 1.5}}
    spec = design_from_dict(data).stroke
    assert spec.dwell_end_fraction == pytest.approx(0.04)
    assert spec.peak_delay_fraction == pytest.approx(-0.025)
    assert spec.return_fraction == pytest.approx(0.92)
    assert spec.long_margin == pytest.approx(0.0015) and spec.short_margin == pytest.approx(5e-4)
    assert spec.saturation_width == pytest.approx(math.radians(1.5))
    design = design_from_dict(data)
    assert load_design(write_design(design, tmp_path / "d.toml")).stroke == spec
    assert design_to_dict(design)["stroke"]["long_margin_m"] == spec.long_margin
    with pytest.raises(ValueError, match="long_margin"):
        design_from_dict({"schema_version": 1, "stroke": {"long_margin_mm": 60.0}})


@settings(max_examples=15, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), profile=st.sampled_from(["seed", "track"]))
def test_property_batched_strokes_equal_one_profile_at_a_time(gait, geometry, data, profile):
    """parametric_strokes (one vectorised call for a generation) against parametric_profile
    row by row: the same strokes and derivatives, for random parameters in their bounds."""
    from ankleopt.simulation import StrokeSpec
    from ankleopt.stroke import (
        parametric_profile,
        parametric_strokes,
        spec_with,
        trajectory_variables,
    )

    spec = StrokeSpec(profile=profile)
    variables = trajectory_variables(spec)
    names = [name for name, _, _, _ in variables]
    rows = np.array([_random_values(data, variables) for _ in range(3)])
    batch = parametric_strokes(spec, names, rows, gait, geometry)
    for i, row in enumerate(rows):
        one = parametric_profile(spec_with(spec, row, names), gait, geometry)
        for got, want in ((batch.stroke[i], one.stroke),
                          (batch.stroke_velocity[i], one.stroke_velocity),
                          (batch.stroke_acceleration[i], one.stroke_acceleration)):
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)


def test_tracking_harmonics_add_exactly_where_nothing_saturates(geometry):
    """A hand case: on a target well inside the reach, harmonic k adds exactly
    a cos(2 pi k u) + b sin(2 pi k u) to the ankle angle, with its exact rates."""
    import dataclasses

    from ankleopt.kinematics import ankle_angle_range

    base = load_gait()
    low, high = ankle_angle_range(geometry)
    middle = 0.5 * (low + high)
    flat = dataclasses.replace(base, ankle_angle=np.full(base.samples, middle),
                               ankle_angle_velocity=np.zeros(base.samples),
                               ankle_angle_acceleration=np.zeros(base.samples))
    a, b = math.radians(1.0), math.radians(-0.5)
    profile = tracking_stroke_profile(flat, geometry, harmonics=((0.0, 0.0), (a, b)))
    u = 2 * math.pi * 2 * flat.gait_cycle
    np.testing.assert_allclose(profile.ankle_angle, middle + a * np.cos(u) + b * np.sin(u),
                               rtol=0, atol=1e-12)
    rate = 2 * math.pi * 2 / flat.period * (b * np.cos(u) - a * np.sin(u))
    from ankleopt.kinematics import ankle_angle_rate

    np.testing.assert_allclose(profile.stroke_velocity * ankle_angle_rate(geometry,
                                                                          profile.stroke),
                               rate, rtol=0, atol=1e-10)
