"""Tests of ankleopt.drive: ball screw + reduction + DC motor."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ankleopt.drive import (
    BallScrew,
    Drive,
    Motor,
    Reduction,
    drive_response,
    drive_summary,
    stride_energy,
)
from ankleopt.errors import DesignError

# No example database: the tree is shared and the tests must leave no files behind.
PROPERTY = settings(max_examples=60, deadline=None, database=None)

SUMMARY_FIELDS = (
    "energy_no_regeneration", "energy_with_regeneration", "energy_full_regeneration",
    "copper_loss_energy", "peak_electrical_power", "peak_actuator_power", "rms_current",
    "peak_current", "peak_voltage", "current_limit_exceeded", "voltage_limit_exceeded",
    "continuous_current_limit_exceeded",
)


def motor(**changes: object) -> Motor:
    values = dict(
        name="test motor", torque_constant=0.02, resistance=0.2, rotor_inertia=3e-6,
        voltage_limit=36.0, current_limit=30.0, continuous_current_limit=6.0, mass=0.3,
        source="test values",
    )
    values.update(changes)
    return Motor(**values)  # type: ignore[arg-type]


def inertialess(drive: Drive) -> Drive:
    """The same drive with no rotor or screw inertia."""
    return Drive(
        screw=BallScrew(lead=drive.screw.lead,
                        efficiency_driving=drive.screw.efficiency_driving,
                        efficiency_backdriven=drive.screw.efficiency_backdriven, inertia=0.0),
        reduction=drive.reduction,
        motor=motor(torque_constant=drive.motor.torque_constant,
                    resistance=drive.motor.resistance, rotor_inertia=0.0),
        regeneration_efficiency=drive.regeneration_efficiency,
    )


def stride(n: int = 200) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A smooth periodic force, stroke velocity and acceleration over one 1.1 s stride."""
    period = 1.1
    phase = 2.0 * np.pi * np.arange(n) / n
    omega = 2.0 * np.pi / period
    stroke_amplitude = 0.013
    velocity = stroke_amplitude * omega * np.cos(phase)
    acceleration = -stroke_amplitude * omega**2 * np.sin(phase)
    force = 900.0 * np.sin(phase + 0.4) + 300.0 * np.sin(3.0 * phase)
    return force, velocity, acceleration, np.array(period)


drives = st.builds(
    Drive,
    screw=st.builds(
        BallScrew,
        lead=st.floats(5e-4, 1e-2),
        efficiency_driving=st.floats(0.3, 1.0),
        efficiency_backdriven=st.floats(0.3, 1.0),
        inertia=st.floats(0.0, 1e-5),
    ),
    reduction=st.builds(Reduction, ratio=st.floats(1.0, 10.0), efficiency=st.floats(0.3, 1.0)),
    motor=st.builds(
        motor,
        torque_constant=st.floats(1e-3, 0.5),
        resistance=st.floats(0.01, 5.0),
        rotor_inertia=st.floats(0.0, 1e-4),
    ),
    regeneration_efficiency=st.floats(0.0, 1.0),
)
samples = st.integers(1, 40)


def signals(n: int, scale: float) -> st.SearchStrategy[np.ndarray]:
    return arrays(np.float64, n, elements=st.floats(-scale, scale))


# ------------------------------------------------------------------------------- defaults


def test_default_drive_carries_design_load_within_limits() -> None:
    """The brief's sizing case: 1.2 kN at 0.15 m/s with the default drive."""
    response = drive_response(Drive(), [1200.0], [0.15])
    assert abs(response.voltage[0]) < Drive().motor.voltage_limit
    assert abs(response.current[0]) < Drive().motor.current_limit
    assert not response.current_limit_exceeded
    assert not response.voltage_limit_exceeded


def test_default_motor_values_and_sources() -> None:
    default = Drive().motor
    assert default.torque_constant == pytest.approx(20.6e-3)
    assert default.resistance == pytest.approx(0.21)
    assert default.mass == pytest.approx(0.300)
    assert default.rotor_inertia == pytest.approx(33.3e-7)
    assert "verify against the datasheet" in default.source
    assert "assumption" in default.source
    for doc in (BallScrew.__doc__, Reduction.__doc__, Drive.__doc__):
        assert doc is not None and "assumption" in doc


# ------------------------------------------------------------------------------- analytic


def test_constant_force_and_speed_by_hand() -> None:
    """1200 N at 0.15 m/s through a 2 mm, 0.9-efficient screw and a 2:1, 0.95 belt."""
    drive = Drive()
    response = drive_response(drive, np.full(4, 1200.0), np.full(4, 0.15), np.zeros(4))
    # screw: 2 pi 0.15 / 0.002 = 471.239 rad/s; motor 2x = 942.478 rad/s
    assert response.motor_speed == pytest.approx(942.4778, rel=1e-6)
    # screw torque 1200 * 0.002 / (2 pi 0.9) = 0.424413 N m; motor 0.424413 / (2 * 0.95)
    assert response.motor_torque == pytest.approx(0.2233752, rel=1e-6)
    assert response.current == pytest.approx(0.2233752 / 0.0206, rel=1e-6)  # 10.8434 A
    # V = 0.21 * 10.8435 + 0.0206 * 942.478 = 2.27713 + 19.41504
    assert response.voltage == pytest.approx(21.69217, rel=1e-6)
    assert response.electrical_power == pytest.approx(21.69217 * 10.843464, rel=1e-6)
    assert response.actuator_power == pytest.approx(180.0)
    assert response.copper_loss == pytest.approx(0.21 * 10.843464**2, rel=1e-6)
    summary = response.summary(period=2.0)
    assert summary.energy_no_regeneration == pytest.approx(2.0 * 235.21827, rel=1e-6)
    assert summary.rms_current == pytest.approx(10.843464, rel=1e-6)


def test_back_driven_by_hand_with_regeneration() -> None:
    """-1000 N at 0.1 m/s (the load pushes the screw), direct drive, half regeneration."""
    drive = Drive(
        screw=BallScrew(lead=0.004, efficiency_driving=0.9, efficiency_backdriven=0.8,
                        inertia=0.0),
        reduction=Reduction.direct_drive(),
        motor=motor(torque_constant=0.05, resistance=0.5, rotor_inertia=0.0),
        regeneration_efficiency=0.5,
    )
    response = drive_response(drive, [-1000.0], [0.1])
    speed = 2.0 * math.pi * 0.1 / 0.004  # 157.08 rad/s
    torque = -1000.0 * 0.004 / (2.0 * math.pi) * 0.8  # -0.509296 N m
    current = torque / 0.05  # -10.186 A
    voltage = 0.5 * current + 0.05 * speed  # -5.093 + 7.854 = 2.761 V
    power = voltage * current  # -28.12 W: the motor generates
    assert response.motor_speed[0] == pytest.approx(speed)
    assert response.motor_torque[0] == pytest.approx(torque)
    assert response.voltage[0] == pytest.approx(voltage)
    assert power < 0.0
    assert response.electrical_power[0] == pytest.approx(power)
    assert response.battery_power[0] == pytest.approx(0.5 * power)
    summary = drive_summary(drive, [-1000.0], [0.1], period=1.0)
    assert summary.energy_no_regeneration == pytest.approx(0.0)
    assert summary.energy_with_regeneration == pytest.approx(0.5 * power)
    assert summary.energy_full_regeneration == pytest.approx(power)


def test_inertia_torque_by_hand() -> None:
    """Zero force, constant acceleration: torque = (J_r + J_s / N^2) N a / c."""
    drive = Drive(screw=BallScrew(lead=0.002, inertia=2e-6),
                  reduction=Reduction(ratio=3.0, efficiency=0.9),
                  motor=motor(rotor_inertia=4e-6))
    response = drive_response(drive, [0.0], [0.0], [5.0])
    motor_acceleration = 3.0 * 2.0 * math.pi * 5.0 / 0.002
    assert response.motor_torque[0] == pytest.approx((4e-6 + 2e-6 / 9.0) * motor_acceleration)
    assert drive_response(drive, [0.0], [0.0]).motor_torque[0] == 0.0


# ------------------------------------------------------------------------------- power balance


@PROPERTY
@given(drive=drives, data=st.data(), n=samples)
def test_power_balance_electrical_is_shaft_plus_copper(drive: Drive, data: st.DataObject,
                                                       n: int) -> None:
    force = data.draw(signals(n, 3000.0))
    velocity = data.draw(signals(n, 0.5))
    acceleration = data.draw(signals(n, 20.0))
    response = drive_response(drive, force, velocity, acceleration)
    balance = response.shaft_power + response.copper_loss
    scale = np.abs(response.shaft_power) + response.copper_loss + 1e-300
    assert np.all(np.abs(response.electrical_power - balance) <= 1e-12 * scale)
    assert np.all(response.copper_loss >= 0.0)
    assert response.motor_speed.shape == (n,)


@PROPERTY
@given(drive=drives, data=st.data(), n=samples)
def test_efficiencies_without_inertia(drive: Drive, data: st.DataObject, n: int) -> None:
    """Driving: shaft power * eta = load power; back-driven: load power * eta = shaft power."""
    drive = inertialess(drive)
    force = data.draw(signals(n, 3000.0))
    velocity = data.draw(signals(n, 0.5))
    response = drive_response(drive, force, velocity, data.draw(signals(n, 20.0)))
    load = force * velocity
    eta_driving = drive.screw.efficiency_driving * drive.reduction.efficiency
    eta_back = drive.screw.efficiency_backdriven * drive.reduction.efficiency
    driving = load >= 0.0
    expected_shaft = np.where(driving, load / eta_driving, load * eta_back)
    assert np.allclose(response.shaft_power, expected_shaft, rtol=1e-12, atol=1e-9)
    assert np.allclose(response.shaft_power[driving] * eta_driving, load[driving],
                       rtol=1e-12, atol=1e-9)
    assert np.array_equal(response.actuator_power, load)


@PROPERTY
@given(drive=drives, data=st.data(), n=samples)
def test_summary_paths_agree_and_order(drive: Drive, data: st.DataObject, n: int) -> None:
    """Streaming summary == full response summary; regeneration orders the energies."""
    rows = data.draw(st.integers(1, 5))
    force = data.draw(arrays(np.float64, (rows, n), elements=st.floats(-3000.0, 3000.0)))
    velocity = data.draw(signals(n, 0.5))
    acceleration = data.draw(signals(n, 20.0))
    period = data.draw(st.floats(0.5, 2.0))
    full = drive_response(drive, force, velocity, acceleration).summary(period)
    fast = drive_summary(drive, force, velocity, acceleration, period=period)
    for name in SUMMARY_FIELDS:
        a, b = getattr(full, name), getattr(fast, name)
        assert a.shape == b.shape == (rows,), name
        if a.dtype == bool:
            continue  # may differ only when a value sits on a limit to round-off
        assert np.allclose(a, b, rtol=1e-10, atol=1e-9), name
    tolerance = 1e-9 * (1.0 + np.abs(full.energy_no_regeneration))
    assert np.all(full.energy_full_regeneration <= full.energy_with_regeneration + tolerance)
    assert np.all(full.energy_with_regeneration <= full.energy_no_regeneration + tolerance)
    assert np.all(full.energy_no_regeneration >= 0.0)
    assert np.all(full.copper_loss_energy >= 0.0)


# ------------------------------------------------------------------------------- broadcasting


def test_broadcast_equals_stacked_rows() -> None:
    force, velocity, acceleration, period = stride()
    forces = np.stack([force, 0.5 * force, -force + 100.0])
    drive = Drive(regeneration_efficiency=0.6)
    batch = drive_response(drive, forces, velocity, acceleration)
    batch_summary = drive_summary(drive, forces, velocity, acceleration, period=float(period))
    for row in range(3):
        single = drive_response(drive, forces[row:row + 1], velocity, acceleration)
        assert np.array_equal(batch.current[row], single.current[0])
        assert np.array_equal(batch.electrical_power[row], single.electrical_power[0])
        assert batch.current_limit_exceeded[row] == single.current_limit_exceeded[0]
        one = drive_summary(drive, forces[row], velocity, acceleration, period=float(period))
        assert one.rms_current.shape == ()
        for name in SUMMARY_FIELDS:
            assert getattr(batch_summary, name)[row] == pytest.approx(getattr(one, name)), name


def test_leading_shape_and_per_design_kinematics() -> None:
    force, velocity, acceleration, period = stride(50)
    forces = np.stack([force, 2.0 * force, 3.0 * force, 4.0 * force]).reshape(2, 2, 50)
    velocities = np.broadcast_to(velocity, (2, 2, 50)).copy()
    drive = Drive()
    shared = drive_summary(drive, forces, velocity, acceleration, period=float(period))
    per_design = drive_summary(drive, forces, velocities, acceleration, period=float(period))
    assert shared.peak_current.shape == (2, 2)
    for name in SUMMARY_FIELDS:
        assert np.allclose(getattr(shared, name), getattr(per_design, name)), name
    response = drive_response(drive, forces, velocity, acceleration)
    assert response.current.shape == (2, 2, 50)
    assert response.current_limit_exceeded.shape == (2, 2)


# ------------------------------------------------------------------------------- energy


def test_stride_energy_of_a_sinusoid() -> None:
    n, period = 64, 1.3
    time = np.arange(n) * period / n
    power = 40.0 + 25.0 * np.sin(2.0 * np.pi * time / period + 0.3)
    assert stride_energy(power, period) == pytest.approx(40.0 * period, rel=1e-13)
    # the positive part of a pure sinusoid integrates to A T / pi (sampled: close to it)
    rectified = np.maximum(25.0 * np.sin(2.0 * np.pi * time / period), 0.0)
    assert stride_energy(rectified, period) == pytest.approx(25.0 * period / np.pi, rel=2e-3)
    two = stride_energy(np.stack([power, 2.0 * power]), period)
    assert two == pytest.approx([40.0 * period, 80.0 * period], rel=1e-13)


def test_stride_energy_rejects_bad_input() -> None:
    with pytest.raises(ValueError, match="period"):
        stride_energy([1.0, 2.0], 0.0)
    with pytest.raises(ValueError, match="time axis"):
        stride_energy(3.0, 1.0)


# ------------------------------------------------------------------------------- limits


def test_limit_flags_and_messages() -> None:
    drive = Drive(reduction=Reduction.direct_drive())
    # direct drive: 2000 N needs 2000 * 0.002 / (2 pi 0.9) / 0.0206 = 34.3 A > 30 A
    force = np.array([2000.0, 100.0, 100.0, 100.0])
    velocity = np.array([0.01, 0.01, 0.01, 0.01])
    summary = drive_summary(drive, force, velocity, period=1.0)
    assert summary.current_limit_exceeded
    assert not summary.voltage_limit_exceeded
    assert summary.continuous_current_limit_exceeded  # RMS 17.2 A > 6 A
    messages = summary.exceeded_limits()
    assert messages[0] == "peak current 34.3 A > current_limit 30.0 A"
    assert messages[1] == "RMS current 17.2 A > continuous_current_limit 6.0 A"
    assert not summary.feasible
    # fast stroke: back-EMF alone, 0.3 m/s -> 2 * 2 pi 0.3 / 0.002 * 0.0206 = 38.8 V > 36 V
    fast = drive_summary(Drive(), np.zeros(3), np.full(3, 0.3), period=1.0)
    assert fast.voltage_limit_exceeded and not fast.current_limit_exceeded
    assert fast.exceeded_limits() == ["peak voltage 38.8 V > voltage_limit 36.0 V"]
    response = drive_response(Drive(), np.zeros(3), np.full(3, 0.3))
    assert response.voltage_limit_exceeded and not response.current_limit_exceeded
    light = drive_summary(Drive(), np.full(3, 10.0), np.full(3, 0.01), period=1.0)
    assert light.feasible and light.exceeded_limits() == []
    many = drive_summary(drive, np.stack([force, force / 100.0]), velocity, period=1.0)
    assert many.current_limit_exceeded.tolist() == [True, False]
    assert many.exceeded_limits(1) == []


# ------------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: BallScrew(lead=0.0), "BallScrew.lead"),
        (lambda: BallScrew(lead=-0.002), "BallScrew.lead"),
        (lambda: BallScrew(efficiency_driving=1.2), "BallScrew.efficiency_driving"),
        (lambda: BallScrew(efficiency_backdriven=0.0), "BallScrew.efficiency_backdriven"),
        (lambda: BallScrew(inertia=-1e-9), "BallScrew.inertia"),
        (lambda: BallScrew(lead=float("nan")), "BallScrew.lead"),
        (lambda: BallScrew(lead="2 mm"), "BallScrew.lead"),
        (lambda: Reduction(ratio=0.5), "Reduction.ratio"),
        (lambda: Reduction(efficiency=1.01), "Reduction.efficiency"),
        (lambda: motor(torque_constant=0.0), "Motor.torque_constant"),
        (lambda: motor(resistance=-0.1), "Motor.resistance"),
        (lambda: motor(rotor_inertia=-1.0), "Motor.rotor_inertia"),
        (lambda: motor(voltage_limit=0.0), "Motor.voltage_limit"),
        (lambda: motor(current_limit=-1.0), "Motor.current_limit"),
        (lambda: motor(continuous_current_limit=40.0), "Motor.continuous_current_limit"),
        (lambda: motor(mass=-0.3), "Motor.mass"),
        (lambda: motor(name=""), "Motor.name"),
        (lambda: motor(source="  "), "Motor.source"),
        (lambda: Drive(regeneration_efficiency=1.5), "Drive.regeneration_efficiency"),
        (lambda: Drive(regeneration_efficiency=True), "Drive.regeneration_efficiency"),
        (lambda: Drive(motor="maxon"), "Drive.motor"),
    ],
)
def test_validation_names_field(build: object, field: str) -> None:
    with pytest.raises(DesignError, match=field.replace(".", r"\.")):
        build()  # type: ignore[operator]


def test_validation_message_gives_value_and_range() -> None:
    with pytest.raises(DesignError) as error:
        BallScrew(efficiency_driving=1.2)
    assert str(error.value) == (
        "BallScrew.efficiency_driving = 1.2 is outside the valid range (0, 1]"
    )
    with pytest.raises(DesignError, match=r"\[1, inf\)"):
        Reduction(ratio=0.5)


def test_parameters_are_frozen_and_keyword_only() -> None:
    screw = BallScrew()
    with pytest.raises(AttributeError):
        screw.lead = 0.004  # type: ignore[misc]
    with pytest.raises(TypeError):
        BallScrew(0.002)  # type: ignore[misc]
    assert BallScrew(lead=1).lead == 1.0 and isinstance(BallScrew(lead=1).lead, float)


def test_bad_input_arrays() -> None:
    drive = Drive()
    with pytest.raises(ValueError, match="broadcast"):
        drive_response(drive, np.zeros(3), np.zeros(4))
    with pytest.raises(ValueError, match="time axis"):
        drive_summary(drive, 1.0, 0.1, period=1.0)
    with pytest.raises(ValueError, match="actuator_force"):
        drive_summary(drive, [1.0, np.nan], [0.1, 0.1], period=1.0)
    with pytest.raises(ValueError, match="stroke_velocity"):
        drive_response(drive, [1.0, 1.0], [0.1, np.inf])
    with pytest.raises(ValueError, match="period"):
        drive_summary(drive, [1.0], [0.1], period=-1.0)


def test_screw_efficiencies_follow_the_lead_angle_by_the_power_screw_law():
    """BallScrew.with_lead: the friction angles implied by the design's efficiencies at its
    lead, carried to other leads. Checked against the law written out by hand (eta_d =
    tan l / tan(l + phi), eta_b = tan(l - phi) / tan l) with friction angles found
    independently by root finding, and monotone in the lead."""
    import math

    from scipy.optimize import brentq

    from ankleopt.drive import BallScrew
    from ankleopt.errors import DesignError

    screw = BallScrew()
    assert screw.with_lead(screw.lead) is screw
    lam0 = math.atan(screw.lead / (math.pi * screw.diameter))
    tight = {"xtol": 1e-16, "rtol": 1e-15}
    phi_d = brentq(lambda p: math.tan(lam0) / math.tan(lam0 + p) - 0.90, 0.0, 0.5, **tight)
    phi_b = brentq(lambda p: math.tan(lam0 - p) / math.tan(lam0) - 0.80, 0.0, lam0, **tight)
    previous = (0.0, 0.0)
    for lead in (0.0008, 0.001, 0.0025, 0.005, 0.01):
        other = screw.with_lead(lead)
        lam = math.atan(lead / (math.pi * 0.008))
        assert other.efficiency_driving == pytest.approx(
            math.tan(lam) / math.tan(lam + phi_d), rel=1e-12)
        assert other.efficiency_backdriven == pytest.approx(
            math.tan(lam - phi_b) / math.tan(lam), rel=1e-12)
        assert other.efficiency_driving > previous[0]
        assert other.efficiency_backdriven > previous[1]
        previous = (other.efficiency_driving, other.efficiency_backdriven)
    with pytest.raises(DesignError, match="would not back-drive"):
        screw.with_lead(0.0003)


def test_pulley_inertia_reflects_with_the_ratio():
    """Reduction.input_pulley_inertia: the output pulley (ratio x the diameter) has ratio^4
    times the input's inertia and reflects by 1 / ratio^2, by hand."""
    from dataclasses import replace

    from ankleopt.drive import Drive, Reduction

    base = Drive()
    j_in = 5.5e-8
    for ratio in (1.0, 2.0, 4.5):
        drive = replace(base, reduction=Reduction(ratio=ratio, input_pulley_inertia=j_in))
        expected = (base.motor.rotor_inertia + j_in + j_in * ratio ** 4 / ratio ** 2
                    + base.screw.inertia / ratio ** 2)
        assert drive.reflected_inertia == pytest.approx(expected, rel=1e-14)
    assert Drive().reflected_inertia == (base.motor.rotor_inertia
                                        + base.screw.inertia / base.reduction.ratio ** 2)
