"""The bundled motor catalogue (ankleopt/data/motors.csv) and its loader."""

from __future__ import annotations

import csv
import io
from dataclasses import replace
from importlib import resources

import numpy as np
import pytest

from ankleopt.design_file import design_from_dict, design_to_dict
from ankleopt.drive import Drive, Motor, load_motor_catalogue
from ankleopt.drive.catalogue import COLUMNS
from ankleopt.errors import DesignError
from ankleopt.simulation import Design

DEPHY = "Dephy ActPack 4.1 (Open-Source Leg)"


def _bundled_text() -> str:
    return resources.files("ankleopt").joinpath("data", "motors.csv").read_text("utf-8")


def test_the_catalogue_loads_and_every_row_is_physical():
    motors = load_motor_catalogue()
    assert len(motors) >= 8
    for name, m in motors.items():
        assert isinstance(m, Motor) and m.name == name
        assert 1e-3 <= m.torque_constant <= 1.0, name           # N m/A
        assert 0.01 <= m.resistance <= 20.0, name               # ohm
        assert 0.0 < m.rotor_inertia <= 1e-3, name              # kg m^2
        assert 12.0 <= m.nominal_voltage <= 60.0, name          # V
        assert 100.0 <= m.no_load_speed <= 3000.0, name         # rad/s
        assert m.max_speed >= 500.0, name
        assert 0.5 <= m.continuous_current_limit <= m.current_limit <= 60.0, name
        assert 100.0 <= m.max_winding_temperature <= 200.0, name  # C
        assert 0.05 <= m.thermal_resistance_winding_housing <= 20.0, name  # K/W
        assert 0.5 <= m.thermal_resistance_housing_ambient <= 20.0, name   # K/W
        assert 1.0 <= m.winding_thermal_capacitance < m.housing_thermal_capacitance, name
        assert m.housing_thermal_capacitance <= 2000.0, name    # J/K
        assert 0.05 <= m.mass <= 1.0, name                      # kg
        assert m.source and "voltage_limit" in m.source, name
        # back-EMF at the no-load speed is at most the nominal voltage (no-load current > 0)
        assert m.torque_constant * m.no_load_speed <= 1.001 * m.nominal_voltage, name


def test_the_dephy_actuator_as_given():
    m = load_motor_catalogue()[DEPHY]
    assert m.torque_constant == 0.1133
    assert m.resistance == 0.376 and m.resistance_temperature == 65.0
    assert m.winding_thermal_capacitance == pytest.approx(16.3, abs=0.01)
    assert m.housing_thermal_capacitance == pytest.approx(512.0, abs=0.3)
    assert m.thermal_resistance_winding_housing == pytest.approx(1.07, abs=0.001)
    assert m.thermal_resistance_housing_ambient == pytest.approx(1.94, abs=0.001)
    assert m.max_winding_temperature == 110.0
    assert "q-axis" in m.source


def test_the_default_motor_is_its_catalogue_row_but_for_the_assumed_ratings():
    row = load_motor_catalogue()["maxon EC-4pole 30 200W 36V"]
    default = Motor.maxon_ec_4pole_30_200w_36v()
    for name in ("torque_constant", "resistance", "rotor_inertia", "voltage_limit", "mass",
                 "resistance_temperature", "max_winding_temperature",
                 "thermal_resistance_winding_housing", "thermal_resistance_housing_ambient",
                 "winding_thermal_capacitance", "housing_thermal_capacitance",
                 "nominal_voltage", "no_load_speed", "max_speed"):
        assert getattr(row, name) == pytest.approx(getattr(default, name), rel=1e-5), name
    assert row.continuous_current_limit == 5.06  # the datasheet's nominal current
    assert default.continuous_current_limit == 6.0  # the project's assumption, kept


def _row(**changes: str) -> dict[str, str]:
    rows = list(csv.DictReader(line for line in io.StringIO(_bundled_text())
                               if not line.startswith("#")))
    row = dict(rows[0])
    row.update(changes)
    return row


def _write(path, *rows: dict[str, str]) -> None:
    with path.open("w", newline="", encoding="utf-8") as handle:
        handle.write("# a user's motors\n")
        writer = csv.DictWriter(handle, fieldnames=COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def test_a_user_row_is_added(tmp_path):
    extra = tmp_path / "my_motors.csv"
    _write(extra, _row(name="my motor", torque_constant_N_m_per_A="0.05",
                       winding_thermal_time_constant_s="",
                       winding_thermal_capacitance_J_per_K="12.5"))
    motors = load_motor_catalogue(extra=extra)
    assert list(motors)[-1] == "my motor"
    assert motors["my motor"].torque_constant == 0.05
    assert motors["my motor"].winding_thermal_capacitance == 12.5
    assert len(motors) == len(load_motor_catalogue()) + 1
    only = load_motor_catalogue(extra)
    assert list(only) == ["my motor"]


@pytest.mark.parametrize(("changes", "column", "text"), [
    ({"resistance_ohm": "-0.2"}, "resistance_ohm", "Motor.resistance = -0.2 ohm"),
    ({"resistance_ohm": "abc"}, "resistance_ohm", "'abc' is not a number"),
    ({"mass_kg": ""}, "mass_kg", "is empty"),
    ({"nominal_current_A": "99"}, "nominal_current_A", "Motor.continuous_current_limit"),
    ({"winding_thermal_capacitance_J_per_K": "3"}, "winding_thermal_time_constant_s",
     "give exactly one"),
])
def test_a_bad_row_is_a_one_line_error(tmp_path, changes, column, text):
    extra = tmp_path / "bad.csv"
    _write(extra, _row(name="good"), _row(name="bad", **changes))
    with pytest.raises(DesignError) as info:
        load_motor_catalogue(extra=extra)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{extra}: line 4: column {column}")
    assert text in message


def test_bad_files_are_named(tmp_path):
    with pytest.raises(DesignError, match="no such motor catalogue file"):
        load_motor_catalogue(tmp_path / "missing.csv")
    header = tmp_path / "header.csv"
    header.write_text("name,torque\nx,1\n", encoding="utf-8")
    with pytest.raises(DesignError, match=r"header.csv: line 1: bad header \(missing"):
        load_motor_catalogue(header)
    twice = tmp_path / "twice.csv"
    _write(twice, _row(name="maxon EC-4pole 30 200W 36V"))
    with pytest.raises(DesignError, match="already in"):
        load_motor_catalogue(extra=twice)


def test_a_catalogue_motor_round_trips_through_the_design_file():
    motor = load_motor_catalogue()[DEPHY]
    design = Design(drive=Drive(motor=motor, current_limit=20.0, ambient_temperature=40.0))
    back = design_from_dict(design_to_dict(design))
    assert back.drive == design.drive
    assert replace(back.drive.motor) == motor


def test_ec45_flat_thermal_order_barely_matters():
    """The EC 45 flat rows' two thermal resistances may be swapped in the source: the
    stride-periodic steady state depends on their sum, so swapping them (time constants kept)
    moves the peak winding temperature rise by well under 0.5 % (data/README.md)."""
    from dataclasses import replace

    from ankleopt.drive.catalogue import load_motor_catalogue
    from ankleopt.drive.thermal import periodic_thermal_response

    motor = load_motor_catalogue()["maxon EC 45 flat 70W 36V"]
    r_wh, r_ha = (motor.thermal_resistance_winding_housing,
                  motor.thermal_resistance_housing_ambient)
    swapped = replace(motor, thermal_resistance_winding_housing=r_ha,
                      thermal_resistance_housing_ambient=r_wh,
                      winding_thermal_capacitance=motor.winding_thermal_capacitance * r_wh / r_ha,
                      housing_thermal_capacitance=motor.housing_thermal_capacitance * r_ha / r_wh)
    period = 1.234
    phase = np.linspace(0.0, 1.0, 1000, endpoint=False)
    current = 2.5 * np.sin(2 * np.pi * phase) ** 2 + 0.5  # a stride-periodic load [A]
    rises = [periodic_thermal_response(m, current, period).peak_winding_temperature - 25.0
             for m in (motor, swapped)]
    assert rises[0] > 5.0  # a real load, not a trivial case
    change = abs(rises[1] - rises[0]) / rises[0]
    assert change < 0.005
    print(f"swap changes the peak winding rise by {100 * change:.2f} %")
