"""Parameters of the drive: ball screw, reduction stage, DC motor and their combination.

Frozen, keyword-only records, validated on construction (a :class:`~ankleopt.errors.DesignError`
names the field, its value and the valid range). Every default is a stated datasheet value or
an **assumption**. The model that uses them is :mod:`ankleopt.drive` (which re-exports these
classes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ankleopt.errors import DesignError

__all__ = ["COPPER_TEMPERATURE_COEFFICIENT", "BallScrew", "Drive", "Motor", "Reduction"]


# --------------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------------


def _number(owner: str, name: str, value: Any) -> float:
    """``value`` as a finite float, or a DesignError naming ``owner.name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise DesignError(f"{owner}.{name} = {value!r} must be a real number")
    number = float(value)
    if not math.isfinite(number):
        raise DesignError(f"{owner}.{name} = {value!r} must be finite")
    return number


def _in_range(owner: str, name: str, value: Any, low: float, high: float,
              low_open: bool, high_open: bool, unit: str = "") -> float:
    """Check ``low (<|<=) value (<|<=) high``; return the value as a float."""
    number = _number(owner, name, value)
    above = number > low if low_open else number >= low
    below = number < high if high_open else number <= high
    if not (above and below):
        left = "(" if low_open else "["
        right = ")" if high_open else "]"
        high_text = "inf" if math.isinf(high) else f"{high:g}"
        suffix = f" {unit}" if unit else ""
        raise DesignError(
            f"{owner}.{name} = {number:g}{suffix} is outside the valid range "
            f"{left}{low:g}, {high_text}{right}{suffix}"
        )
    return number


def _positive(owner: str, name: str, value: Any, unit: str) -> float:
    return _in_range(owner, name, value, 0.0, math.inf, True, True, unit)


def _non_negative(owner: str, name: str, value: Any, unit: str) -> float:
    return _in_range(owner, name, value, 0.0, math.inf, False, True, unit)


def _efficiency(owner: str, name: str, value: Any) -> float:
    return _in_range(owner, name, value, 0.0, 1.0, True, False)


def _text(owner: str, name: str, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise DesignError(f"{owner}.{name} = {value!r} must be a non-empty string")
    return value


def _set(obj: object, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


# --------------------------------------------------------------------------------------------
# parameters
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class BallScrew:
    """A ball screw: converts the motor's rotation into the actuator's stroke.

    Parameters
    ----------
    lead : float
        Axial travel of the nut per screw revolution [m/rev], > 0. Default 2 mm: an
        **assumption** (a typical lead of small ground ball screws, e.g. 8 x 2 mm).
    efficiency_driving : float
        Efficiency from screw torque to axial load when the motor drives the load, in (0, 1].
        Default 0.90: an **assumption** (typical of ground ball screws).
    efficiency_backdriven : float
        Efficiency from axial load to screw torque when the load drives the screw, in (0, 1].
        Default 0.80: an **assumption** (typical of ground ball screws; lower than driving).
    inertia : float
        Rotational inertia of the screw shaft about its axis [kg m^2], >= 0. Default
        1.0e-7 kg m^2: an **assumption** (a steel shaft of 8 mm diameter and about 60 mm length,
        ``rho pi d^4 L / 32`` = 1.5e-7, rounded down because the thread removes material).
    diameter : float
        Nominal diameter [m], > 0; it sets the lead angle ``atan(lead / (pi d))`` with which
        the efficiencies change when the lead does (:meth:`with_lead`). Default 8 mm (the
        assumed 8 x 2 mm screw).
    name : str or None
        The screw's catalogue name, e.g. a row of a user's screw table
        (:func:`ankleopt.drive.screws.load_screws`); ``None`` (default) for the assumed
        generic screw above. A named screw's efficiencies and inertia are its own (the row's),
        not the lead-angle law's.
    source : str or None
        Where a named screw's values come from (default ``None``).

    See Also
    --------
    BallScrew.with_lead : the same screw at another lead.
    """

    lead: float = 0.002
    efficiency_driving: float = 0.90
    efficiency_backdriven: float = 0.80
    inertia: float = 1.0e-7
    diameter: float = 0.008
    name: str | None = None
    source: str | None = None

    def __post_init__(self) -> None:
        owner = type(self).__name__
        _set(self, "lead", _positive(owner, "lead", self.lead, "m"))
        _set(self, "efficiency_driving",
             _efficiency(owner, "efficiency_driving", self.efficiency_driving))
        _set(self, "efficiency_backdriven",
             _efficiency(owner, "efficiency_backdriven", self.efficiency_backdriven))
        _set(self, "inertia", _non_negative(owner, "inertia", self.inertia, "kg m^2"))
        _set(self, "diameter", _positive(owner, "diameter", self.diameter, "m"))
        for name in ("name", "source"):
            if getattr(self, name) is not None:
                _set(self, name, _text(owner, name, getattr(self, name)))

    @property
    def lead_angle(self) -> float:
        """``atan(lead / (pi d))`` [rad]."""
        return math.atan(self.lead / (math.pi * self.diameter))

    @property
    def friction_angles(self) -> tuple[float, float]:
        """The friction angles ``(phi_d, phi_b)`` [rad] the two efficiencies imply at this lead
        angle ``l`` by the power-screw law: ``eta_d = tan l / tan(l + phi_d)``,
        ``eta_b = tan(l - phi_b) / tan l`` (ball screws: rolling friction, ``phi`` well under
        1 deg)."""
        lam = self.lead_angle
        return (math.atan(math.tan(lam) / self.efficiency_driving) - lam,
                lam - math.atan(self.efficiency_backdriven * math.tan(lam)))

    def with_lead(self, lead: float) -> BallScrew:
        """The same screw (diameter, friction angles, inertia) at another lead [m].

        The efficiencies follow the lead angle by the power-screw law with this screw's
        friction angles (:attr:`friction_angles`), so ``with_lead(self.lead)`` is this screw
        and a smaller lead is less efficient, most of all back-driven. An optimiser that varies
        the lead uses this: constant efficiencies would make a fine lead look free. At another
        lead it is no longer a catalogue screw: ``name`` and ``source`` become ``None``.

        Raises
        ------
        DesignError
            A lead so fine that the screw is not back-drivable (lead angle <= ``phi_b``).
        """
        lead = _positive(type(self).__name__, "lead", lead, "m")
        if lead == self.lead:
            return self  # exactly, not to round-off
        phi_d, phi_b = self.friction_angles
        lam = math.atan(lead / (math.pi * self.diameter))
        if lam <= phi_b:
            raise DesignError(
                f"BallScrew.lead = {lead * 1e3:.4g} mm: the lead angle {math.degrees(lam):.3f} "
                f"deg is not above the back-driven friction angle {math.degrees(phi_b):.3f} deg "
                f"of this screw, so it would not back-drive; use a lead above "
                f"{math.pi * self.diameter * math.tan(phi_b) * 1e3:.3g} mm")
        return replace(self, lead=lead, name=None, source=None,
                       efficiency_driving=min(math.tan(lam) / math.tan(lam + phi_d), 1.0),
                       efficiency_backdriven=min(math.tan(lam - phi_b) / math.tan(lam), 1.0))

    @property
    def lead_per_radian(self) -> float:
        """Axial travel per radian of screw rotation, ``lead / (2 pi)`` [m/rad]."""
        return self.lead / (2.0 * math.pi)


@dataclass(frozen=True, kw_only=True)
class Reduction:
    """One reduction stage between the motor and the screw (or none: ratio 1, efficiency 1).

    Parameters
    ----------
    ratio : float
        Motor turns per screw turn, >= 1. Default 2.0: an **assumption** (one timing-belt stage).
        With it the default :class:`Drive` carries 1.2 kN at 0.15 m/s with about 10.8 A and
        21.7 V, inside the default motor's 36 V and 30 A (direct drive would need 20.6 A).
    efficiency : float
        Power efficiency of the stage, the same in both directions, in (0, 1]. Default 0.95:
        an **assumption** (typical of a timing belt, 0.95-0.98).
    input_pulley_inertia : float
        Inertia of the pulley on the motor shaft [kg m^2], >= 0. The output pulley, of the same
        width and material and ``ratio`` times the diameter, has ``ratio^4`` times it, so the
        stage adds ``J_in (1 + ratio^2)`` at the motor (:attr:`Drive.reflected_inertia`): the
        ratio's cost in inertia. Default 0 (not modelled; e.g. an aluminium pulley of 12 mm
        diameter and 10 mm width has 5.5e-8 kg m^2).

    See Also
    --------
    Reduction.direct_drive : no reduction stage.
    """

    ratio: float = 2.0
    efficiency: float = 0.95
    input_pulley_inertia: float = 0.0

    def __post_init__(self) -> None:
        owner = type(self).__name__
        _set(self, "ratio", _in_range(owner, "ratio", self.ratio, 1.0, math.inf, False, True))
        _set(self, "efficiency", _efficiency(owner, "efficiency", self.efficiency))
        _set(self, "input_pulley_inertia",
             _non_negative(owner, "input_pulley_inertia", self.input_pulley_inertia, "kg m^2"))

    @property
    def inertia_at_input(self) -> float:
        """Both pulleys' inertia at the motor shaft, ``J_in + J_in ratio^4 / ratio^2``
        [kg m^2]."""
        return self.input_pulley_inertia * (1.0 + self.ratio * self.ratio)

    @classmethod
    def direct_drive(cls) -> Reduction:
        """No reduction stage: the motor turns the screw directly (ratio 1, efficiency 1)."""
        return cls(ratio=1.0, efficiency=1.0)


#: Temperature coefficient of the resistance of copper near room temperature [1/K]
#: (0.393 %/K; the value opensourceleg's thermal model uses, and the usual handbook value).
COPPER_TEMPERATURE_COEFFICIENT = 0.00393

#: rpm -> rad/s.
_RPM = 2.0 * math.pi / 60.0

# The default motor's datasheet, maxon EC-4pole 30, 200 W, 36 V winding (part 305014), maxon
# catalogue (March 2021 edition), lines 2, 17-20, 22 and 23: no-load speed 16,700 rpm,
# thermal resistance housing-ambient 7.4 K/W and winding-housing 0.21 K/W, thermal time
# constants of the winding 2.11 s and of the motor 1180 s, maximum winding temperature 155 C,
# maximum speed 25,000 rpm. The terminal resistance (line 10) is given at 25 C.
_EC4POLE30_NO_LOAD_SPEED = 16_700.0 * _RPM
_EC4POLE30_MAX_SPEED = 25_000.0 * _RPM
_EC4POLE30_R_WH = 0.21
_EC4POLE30_R_HA = 7.4
_EC4POLE30_C_W = 2.11 / _EC4POLE30_R_WH  # tau_winding / R_wh = 10.0 J/K
_EC4POLE30_C_H = 1180.0 / _EC4POLE30_R_HA  # tau_motor / R_ha = 159.5 J/K


@dataclass(frozen=True, kw_only=True)
class Motor:
    """A brushless DC motor seen through its linear model ``V = R i + k_e w``, ``tau = k_t i``,
    with a two-node thermal model (winding and housing, :mod:`ankleopt.drive.thermal`).

    The electrical fields are required; :meth:`maxon_ec_4pole_30_200w_36v` gives the default
    motor, :func:`ankleopt.drive.load_motor_catalogue` the bundled catalogue. The thermal and
    speed fields default to the default motor's datasheet values (maxon EC-4pole 30, 200 W,
    36 V, part 305014): set them for any other motor. Temperatures are in degrees Celsius.

    Parameters
    ----------
    name : str
        Catalogue name.
    torque_constant : float
        ``k_t`` [N m/A], > 0. The back-EMF constant ``k_e`` [V s/rad] equals it in SI.
    resistance : float
        Winding resistance, terminal to terminal [ohm], > 0, at ``resistance_temperature``;
        the copper loss is ``resistance * i^2`` at that temperature.
    rotor_inertia : float
        Rotor inertia [kg m^2], >= 0.
    voltage_limit : float
        Largest terminal voltage the supply can give (the bus voltage) [V], > 0.
    current_limit : float
        Peak current [A], > 0 (compared with ``max |i|``): the amplifier's peak current, or the
        motor's own short-time rating where it has one (see also :attr:`Drive.current_limit`).
    continuous_current_limit : float
        Largest RMS current over a stride [A], in (0, current_limit]. Reported as a rating;
        whether the motor can carry a stride continuously is decided by the thermal model.
    mass : float
        Motor mass [kg], >= 0.
    source : str
        Where every value comes from, with what is an assumption.
    resistance_temperature : float
        Temperature at which ``resistance`` is given [C], in [-50, 200]. Default 25 C (maxon
        datasheets give the terminal resistance at 25 C).
    max_winding_temperature : float
        Maximum permissible winding temperature [C], in (-50, 400]. Default 155 C (datasheet
        line 22).
    thermal_resistance_winding_housing : float
        Winding -> housing [K/W], > 0. Default 0.21 K/W (datasheet line 18).
    thermal_resistance_housing_ambient : float
        Housing -> ambient [K/W], > 0. Default 7.4 K/W (datasheet line 17; free air, no
        heat sink).
    winding_thermal_capacitance : float
        Heat capacity of the winding [J/K], > 0. Default 10.0 J/K: the winding's thermal time
        constant 2.11 s (line 19) divided by the winding-housing resistance.
    housing_thermal_capacitance : float
        Heat capacity of the housing (stator and case) [J/K], > 0. Default 159.5 J/K: the
        motor's thermal time constant 1180 s (line 20) divided by the housing-ambient
        resistance.
    nominal_voltage : float
        Nominal voltage of the winding, at which ``no_load_speed`` is given [V], > 0. Default
        36 V (line 1).
    no_load_speed : float
        No-load speed at ``nominal_voltage`` [rad/s], > 0. Default 16,700 rpm (line 2).
    max_speed : float
        Maximum permissible (mechanical) speed [rad/s], > 0; ``inf`` when the datasheet gives
        none. Default 25,000 rpm (line 23).
    """

    name: str
    torque_constant: float
    resistance: float
    rotor_inertia: float
    voltage_limit: float
    current_limit: float
    continuous_current_limit: float
    mass: float
    source: str
    resistance_temperature: float = 25.0
    max_winding_temperature: float = 155.0
    thermal_resistance_winding_housing: float = _EC4POLE30_R_WH
    thermal_resistance_housing_ambient: float = _EC4POLE30_R_HA
    winding_thermal_capacitance: float = _EC4POLE30_C_W
    housing_thermal_capacitance: float = _EC4POLE30_C_H
    nominal_voltage: float = 36.0
    no_load_speed: float = _EC4POLE30_NO_LOAD_SPEED
    max_speed: float = _EC4POLE30_MAX_SPEED

    def __post_init__(self) -> None:
        owner = type(self).__name__
        _set(self, "name", _text(owner, "name", self.name))
        _set(self, "torque_constant",
             _positive(owner, "torque_constant", self.torque_constant, "N m/A"))
        _set(self, "resistance", _positive(owner, "resistance", self.resistance, "ohm"))
        _set(self, "rotor_inertia",
             _non_negative(owner, "rotor_inertia", self.rotor_inertia, "kg m^2"))
        _set(self, "voltage_limit", _positive(owner, "voltage_limit", self.voltage_limit, "V"))
        _set(self, "current_limit", _positive(owner, "current_limit", self.current_limit, "A"))
        _set(self, "continuous_current_limit",
             _in_range(owner, "continuous_current_limit", self.continuous_current_limit,
                       0.0, self.current_limit, True, False, "A"))
        _set(self, "mass", _non_negative(owner, "mass", self.mass, "kg"))
        _set(self, "source", _text(owner, "source", self.source))
        _set(self, "resistance_temperature",
             _in_range(owner, "resistance_temperature", self.resistance_temperature,
                       -50.0, 200.0, False, False, "C"))
        _set(self, "max_winding_temperature",
             _in_range(owner, "max_winding_temperature", self.max_winding_temperature,
                       -50.0, 400.0, True, False, "C"))
        for name, unit in (("thermal_resistance_winding_housing", "K/W"),
                           ("thermal_resistance_housing_ambient", "K/W"),
                           ("winding_thermal_capacitance", "J/K"),
                           ("housing_thermal_capacitance", "J/K"),
                           ("nominal_voltage", "V"), ("no_load_speed", "rad/s")):
            _set(self, name, _positive(owner, name, getattr(self, name), unit))
        max_speed = self.max_speed
        if not (isinstance(max_speed, (int, float, np.integer, np.floating))
                and not isinstance(max_speed, bool) and math.isinf(float(max_speed))
                and float(max_speed) > 0):
            max_speed = _positive(owner, "max_speed", max_speed, "rad/s")
        _set(self, "max_speed", float(max_speed))

    @property
    def speed_limit(self) -> float:
        """Largest motor speed at the bus voltage [rad/s]: the no-load speed scaled from the
        nominal to the bus voltage, ``no_load_speed * voltage_limit / nominal_voltage``, or the
        maximum permissible speed if that is lower."""
        return min(self.max_speed, self.no_load_speed * self.voltage_limit / self.nominal_voltage)

    def resistance_at(self, temperature: Any) -> Any:
        """Winding resistance at a winding temperature [C] (copper,
        :data:`COPPER_TEMPERATURE_COEFFICIENT`) [ohm]; scalar or array."""
        return self.resistance * (1.0 + COPPER_TEMPERATURE_COEFFICIENT
                                  * (np.asarray(temperature) - self.resistance_temperature))

    @classmethod
    def maxon_ec_4pole_30_200w_36v(cls) -> Motor:
        """The default motor: Maxon EC-4pole 30, 200 W, 36 V winding.

        Torque constant 20.6 mN m/A, resistance 0.21 ohm and mass 300 g are datasheet values
        (given to the project). Rotor inertia 33.3 g cm^2 is the catalogue value as we read it:
        verify against the datasheet. The voltage limit is the 36 V nominal voltage of the
        winding (assumption: the battery supplies 36 V). The peak current limit 30 A is an
        **assumption** (the peak current of a 30 A-peak servo amplifier; the motor's own
        short-time limit is thermal). The continuous current limit 6.0 A is an **assumption**
        estimated from the 200 W rating at about 15,000 rpm (0.127 N m / k_t = 6.2 A): verify
        against the datasheet's nominal current.

        The thermal and speed fields are the class defaults, from the datasheet (part 305014,
        maxon catalogue March 2021): 0.21 ohm at 25 C, 155 C maximum winding temperature,
        0.21 and 7.4 K/W, time constants 2.11 s and 1180 s, no-load speed 16,700 rpm at 36 V,
        maximum speed 25,000 rpm. The datasheet's nominal current is 5.06 A (the catalogue row
        ``maxon EC-4pole 30 200W 36V``); this default keeps the project's 6.0 A so that its
        numbers do not change, and continuity is decided thermally anyway.
        """
        return cls(
            name="Maxon EC-4pole 30, 200 W, 36 V",
            torque_constant=0.0206,
            resistance=0.21,
            rotor_inertia=33.3e-7,
            voltage_limit=36.0,
            current_limit=30.0,
            continuous_current_limit=6.0,
            mass=0.300,
            source=(
                "torque_constant 20.6 mN m/A, resistance 0.21 ohm, mass 300 g: Maxon datasheet "
                "values; rotor_inertia 33.3 g cm^2: catalogue value as we read it, verify "
                "against the datasheet; voltage_limit 36 V: nominal voltage of the winding "
                "(assumption: 36 V battery); current_limit 30 A: assumption (servo amplifier "
                "peak); continuous_current_limit 6.0 A: assumption (200 W at ~15,000 rpm), "
                "verify against the datasheet's nominal current"
            ),
        )


@dataclass(frozen=True, kw_only=True)
class Drive:
    """Ball screw + reduction + motor + the battery's acceptance of regenerated power.

    Parameters
    ----------
    screw : BallScrew
        Default ``BallScrew()`` (assumed values, see there).
    reduction : Reduction
        Default ``Reduction()``: one 2:1 belt stage, efficiency 0.95 (assumption).
    motor : Motor
        Default ``Motor.maxon_ec_4pole_30_200w_36v()``.
    regeneration_efficiency : float
        Fraction of the negative electrical power (motor acting as a generator) recovered into
        the battery, in [0, 1]; 0 = no regeneration. Default 0.0: an **assumption** (the
        conservative case of a driver that dumps regenerated power in a shunt). Summaries also
        report the energy with no and with full regeneration.
    current_limit : float or None
        The amplifier's peak current [A], > 0, the limit of the peak-current rating
        (:attr:`peak_current_limit`); ``None`` (default) = the motor's ``current_limit``
        (30 A for the default motor: an **assumption**, a 30 A-peak servo amplifier).
    ambient_temperature : float
        Temperature of the air around the motor [C], in [-50, 100]. Default 25 C: an
        **assumption** (the ambient temperature of maxon's ratings; indoors).
    battery_capacity : float
        Usable energy of the battery [J], > 0, for the strides per charge. Default 360 kJ
        (100 Wh): an **assumption** (a battery of the size carried by powered prostheses).
    """

    screw: BallScrew = field(default_factory=BallScrew)
    reduction: Reduction = field(default_factory=Reduction)
    motor: Motor = field(default_factory=Motor.maxon_ec_4pole_30_200w_36v)
    regeneration_efficiency: float = 0.0
    current_limit: float | None = None
    ambient_temperature: float = 25.0
    battery_capacity: float = 360_000.0

    def __post_init__(self) -> None:
        owner = type(self).__name__
        _set(self, "battery_capacity",
             _positive(owner, "battery_capacity", self.battery_capacity, "J"))
        for name, kind in (("screw", BallScrew), ("reduction", Reduction), ("motor", Motor)):
            value = getattr(self, name)
            if not isinstance(value, kind):
                raise DesignError(
                    f"{owner}.{name} = {value!r} must be a {kind.__name__}"
                )
        _set(self, "regeneration_efficiency",
             _in_range(owner, "regeneration_efficiency", self.regeneration_efficiency,
                       0.0, 1.0, False, False))
        if self.current_limit is not None:
            _set(self, "current_limit",
                 _positive(owner, "current_limit", self.current_limit, "A"))
        _set(self, "ambient_temperature",
             _in_range(owner, "ambient_temperature", self.ambient_temperature,
                       -50.0, 100.0, False, False, "C"))
        if self.ambient_temperature >= self.motor.max_winding_temperature:
            raise DesignError(
                f"{owner}.ambient_temperature = {self.ambient_temperature:g} C must be below "
                f"the motor's max_winding_temperature {self.motor.max_winding_temperature:g} C")

    @property
    def peak_current_limit(self) -> float:
        """The limit of the peak-current rating [A]: the amplifier's :attr:`current_limit`,
        or the motor's ``current_limit`` when that is ``None``."""
        return self.motor.current_limit if self.current_limit is None else self.current_limit

    @property
    def motor_speed_per_velocity(self) -> float:
        """Motor speed per stroke velocity, ``N / c`` [rad/m]."""
        return self.reduction.ratio / self.screw.lead_per_radian

    @property
    def reflected_inertia(self) -> float:
        """Rotor inertia plus the pulleys' and the screw's reflected to the motor,
        ``J_r + J_in (1 + N^2) + J_s / N^2`` [kg m^2] (``J_in`` 0 by default)."""
        ratio = self.reduction.ratio
        return (self.motor.rotor_inertia + self.reduction.inertia_at_input
                + self.screw.inertia / (ratio * ratio))

    @property
    def inertia_torque_per_acceleration(self) -> float:
        """Inertia torque at the motor per stroke acceleration, ``(J_r + J_s / N^2) N / c``
        [N m s^2/m]."""
        return self.reflected_inertia * self.motor_speed_per_velocity

    @property
    def emf_per_velocity(self) -> float:
        """Back-EMF per stroke velocity, ``k_e N / c`` [V s/m]."""
        return self.motor.torque_constant * self.motor_speed_per_velocity

    @property
    def law_constants(self) -> tuple[float, float, float]:
        """The constants of the per-sample law (:func:`ankleopt.drive.motor_torque`,
        :func:`ankleopt.drive.terminal_voltage`), in this order: motor torque per actuator
        force when driving and when back-driven [N m/N]; voltage per motor torque,
        ``R / k_t`` [V/(N m)]."""
        lead_per_radian = self.screw.lead_per_radian
        ratio = self.reduction.ratio
        eta_r = self.reduction.efficiency
        driving = lead_per_radian / (ratio * self.screw.efficiency_driving * eta_r)
        backdriven = lead_per_radian * self.screw.efficiency_backdriven * eta_r / ratio
        return driving, backdriven, self.motor.resistance / self.motor.torque_constant
