"""The data of the browser explorer: one design's fixed geometry and trajectory, made exact.

The explorer (``ankleopt explore``, :mod:`ankleopt.report.explorer`) lets a designer change one
spring and the drive of a design and see the motor's answer at once, in the page, with no
server. That is exact because of the fast path (docs/model.md §5): on the design's own geometry
and trajectory a massless spring adds ``F_spring dl/d(stroke)`` to the actuator force without
it, whatever the other loads, and ``l^2`` is linear in the 8 per-sample functions of
:class:`~ankleopt.springs.SpringBasis`; the drive law is per sample
(:mod:`ankleopt.drive.law`) and the thermal model a fixed-point solve over one stride
(:mod:`ankleopt.drive.thermal`). So the page needs, once: the actuator force without the
edited spring (one full simulation; the design's other springs stay in it), the stroke's
velocity and acceleration, the spring basis of every link pair, the link angles (to draw the
linkage), the drive's constants and the motor catalogue. :func:`explorer_data` gathers them.

Everything is SI. The page's JavaScript repeats the laws operation for operation (its numbers
equal :func:`ankleopt.simulate`'s to round-off; ``tests/test_explorer_browser.py`` checks
1e-9 relative).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from ankleopt.design_file import MOTOR, design_to_dict
from ankleopt.drive import COPPER_TEMPERATURE_COEFFICIENT, Motor, load_motor_catalogue
from ankleopt.geometry import LinkageGeometry
from ankleopt.io.toml import table_values
from ankleopt.optimize.problem import AttachmentRegion
from ankleopt.simulation import Design, SimulationResult, simulate
from ankleopt.springs import (
    DEFAULT_REFERENCE_DEFLECTION,
    MAX_EXPONENT,
    MAX_REFERENCE_DEFLECTION,
    MIN_EXPONENT,
    Spring,
    SpringBasis,
    SpringMode,
)

#: The link pairs the explorer offers (each has its basis in the page).
PAIRS = ("1-2", "2-3", "3-4", "4-1", "1-3", "2-4")
#: How far across each link an attachment point may be dragged [m] (the optimiser's default).
HALF_WIDTH = 0.008

__all__ = ["HALF_WIDTH", "PAIRS", "design_of_state", "explorer_data", "explorer_motors",
           "spring_of_state"]


def _region(geometry: LinkageGeometry, link: str,
            point: tuple[float, float] | None) -> dict[str, list[float]]:
    """The link's attachment region (along it, +-8 mm across), grown to hold ``point``."""
    region = AttachmentRegion.on_link(geometry, link, HALF_WIDTH)
    x, y = list(region.x), list(region.y)
    if point is not None:
        x = [min(x[0], point[0]), max(x[1], point[0])]
        y = [min(y[0], point[1]), max(y[1], point[1])]
    return {"x": x, "y": y}


def _spring_state(spring: Spring | None, geometry: LinkageGeometry) -> dict[str, Any]:
    """The edited spring as the page's state (SI; ``pair = "none"`` for no spring)."""
    if spring is None:
        return {"pair": "none", "mode": "linear", "stiffness": 1000.0,  # the seed's, when a
                # pair is chosen
                "length_spec": "free_length", "free_length": 0.0, "preload": 0.0,
                "a": [0.0, 0.0], "b": [0.0, 0.0], "exponent": 1.0,
                "reference_deflection": DEFAULT_REFERENCE_DEFLECTION,
                "engage": 0.0, "release": 1.0}
    a, b = spring.attachments(geometry)
    engage, release = spring.window
    preload_given = spring.free_length is None and spring.preload != 0.0
    # a clutched spring has none (its clutch sets it): keep the seed's rule ready, for when
    # the page switches it to another kind
    free_length = (spring.resolved_free_length(geometry) if not spring.mode.is_clutched
                   else Spring(pair=spring.pair, stiffness=spring.stiffness, attachment_a=a,
                               attachment_b=b).resolved_free_length(geometry))
    return {"pair": spring.label, "mode": spring.mode.value, "stiffness": spring.stiffness,
            "length_spec": "preload" if preload_given else "free_length",
            "free_length": free_length, "preload": spring.preload,
            "a": list(a), "b": list(b), "exponent": spring.resolved_exponent,
            "reference_deflection": spring.resolved_reference_deflection,
            "engage": engage, "release": release}


def spring_of_state(state: dict[str, Any]) -> Spring | None:
    """The :class:`~ankleopt.springs.Spring` of a page state (as the downloaded file writes
    it): what ``ankleopt simulate --design`` re-simulates. ``None`` for ``pair = "none"``."""
    if state["pair"] == "none":
        return None
    mode = SpringMode(state["mode"])
    kind: dict[str, Any] = {}
    if mode.is_nonlinear:
        kind = {"exponent": state["exponent"],
                "reference_deflection": state["reference_deflection"]}
    elif mode.is_clutched:
        kind = {"engage": state["engage"], "release": state["release"]}
    lengths: dict[str, Any] = {}
    if not mode.is_clutched:
        lengths = ({"preload": state["preload"]} if state["length_spec"] == "preload"
                   else {"free_length": state["free_length"]})
    return Spring(pair=state["pair"], stiffness=state["stiffness"],
                  attachment_a=tuple(state["a"]), attachment_b=tuple(state["b"]), mode=mode,
                  **lengths, **kind)


def explorer_motors(design: Design, extra_motors: str | Path | None = None) -> list[Motor]:
    """The motors the page offers, in its order: the design's own, then the catalogue's
    (:func:`ankleopt.drive.load_motor_catalogue`, with the rows of ``extra_motors``)."""
    return [design.drive.motor, *load_motor_catalogue(extra=extra_motors).values()]


def design_of_state(design: Design, state: dict[str, Any],
                    motors: list[Motor] | None = None) -> Design:
    """The design a page state stands for: ``design`` with its first spring, screw lead,
    belt ratio and motor replaced by the state's (its other springs kept, after the edited
    one). ``motors``: :func:`explorer_motors` (computed when not given). What the page's
    download writes, and what ``ankleopt simulate --design`` of that file simulates."""
    motors = motors if motors is not None else explorer_motors(design)
    spring = spring_of_state(state)
    springs = ((spring,) if spring is not None else ()) + tuple(design.springs[1:])
    drive = design.drive
    drive = replace(drive, screw=replace(drive.screw, lead=float(state["lead"])),
                    reduction=replace(drive.reduction, ratio=float(state["ratio"])),
                    motor=motors[int(state["motor"])])
    return replace(design, springs=springs, drive=drive)


def _motor_entry(motor: Motor, label: str) -> dict[str, Any]:
    """A motor as the page needs it: its law's and ratings' numbers and its TOML section."""
    return {"label": label, "name": motor.name, "torque_constant": motor.torque_constant,
            "resistance": motor.resistance, "rotor_inertia": motor.rotor_inertia,
            "voltage_limit": motor.voltage_limit, "current_limit": motor.current_limit,
            "continuous_current_limit": motor.continuous_current_limit,
            "resistance_temperature": motor.resistance_temperature,
            "max_winding_temperature": motor.max_winding_temperature,
            "r_wh": motor.thermal_resistance_winding_housing,
            "r_ha": motor.thermal_resistance_housing_ambient,
            "c_w": motor.winding_thermal_capacitance, "c_h": motor.housing_thermal_capacitance,
            "speed_limit": motor.speed_limit,
            "toml": tomli_w.dumps({"motor": table_values(MOTOR, motor)})}


def _toml_head(design: Design) -> str:
    """The design file without the edited spring, the screw, the reduction and the motor,
    which the page writes from its state (the design's other springs stay); its data files
    named by absolute path."""
    data = design_to_dict(design)
    for section in ("screw", "reduction", "motor"):
        data.pop(section, None)
    # the downloaded file lands anywhere: its data files by absolute path
    for section, keys in (("gait", ("file", "forces_file", "moments_file")),
                          ("stroke", ("file",))):
        for key in keys:
            if key in data.get(section, {}):
                data[section][key] = str(Path(data[section][key]).resolve())
    return ("# ankleopt design file written by the explorer (ankleopt explore), SI units\n"
            + tomli_w.dumps(data))


def _fixed_toml(values: dict[str, Any]) -> str:
    """The keys of a section the page does not edit, as TOML lines."""
    return tomli_w.dumps(values)


def explorer_data(design: Design, *, result: SimulationResult | None = None,
                  extra_motors: str | Path | None = None) -> dict[str, Any]:
    """Everything the explorer page embeds for a design (SI; arrays as numpy float64).

    Parameters
    ----------
    design : Design
        The design the page opens at. Its first spring is the one the page edits (none: the
        page opens with no spring); its other springs stay as they are, in the force without
        the edited spring and in the downloaded file.
    result : SimulationResult, optional
        ``simulate(design)`` if already computed (its gait is used).
    extra_motors : str or Path, optional
        A motor CSV whose rows are added to the bundled catalogue.

    Returns
    -------
    dict
        ``arrays`` (per sample: ``base_force`` [N], ``velocity`` [m/s], ``acceleration``
        [m/s^2], ``cycle`` [-], ``stroke`` [m], ``theta2``..``theta4`` [rad]), ``basis`` (per
        pair: ``values`` and ``derivatives`` (8 n,), ``at_min`` (8,) at ``stroke_min``),
        ``geometry``, ``regions``, ``state`` (the design's spring and drive), ``drive``,
        ``motors``, ``toml`` (the design file's fixed parts), ``gait`` (period and events),
        ``reference`` (the design's own summary numbers, from ``simulate``).

    Raises
    ------
    DesignError
        When the design cannot be simulated.
    """
    if result is None:
        result = simulate(design)
    gait = result.gait
    geometry = design.geometry
    edited = design.springs[0] if design.springs else None
    others = design.springs[1:]
    without = replace(design, springs=others)
    base = simulate(without, gait) if edited is not None else result
    kinematics = result.motion.kinematics
    stroke = np.asarray(kinematics.stroke, dtype=float)
    pairs = list(PAIRS)
    if edited is not None and edited.label not in pairs:
        pairs.append(edited.label)
    basis: dict[str, dict[str, Any]] = {}
    for pair in pairs:
        full = SpringBasis.build(geometry, pair, stroke)
        at_min = SpringBasis.build(geometry, pair, geometry.stroke_min)
        basis[pair] = {"values": np.ascontiguousarray(full.values.reshape(-1)),
                       "derivatives": np.ascontiguousarray(full.derivatives.reshape(-1)),
                       "at_min": [float(v) for v in at_min.values[:, 0]]}
    held: dict[str, tuple[float, float] | None] = {f"link{i}": None for i in range(1, 5)}
    if edited is not None:
        held[edited.pair[0]], held[edited.pair[1]] = edited.attachments(geometry)
    regions = {link: _region(geometry, link, point) for link, point in held.items()}
    drive = design.drive
    own, *catalogue = explorer_motors(design, extra_motors)
    motors = [_motor_entry(own, f"the design's: {own.name}")]
    motors += [_motor_entry(m, m.name) for m in catalogue]
    screw, reduction = drive.screw, drive.reduction
    state = _spring_state(edited, geometry)
    state.update({"lead": screw.lead, "ratio": reduction.ratio, "motor": 0})
    summary = result.summary()
    return {
        "arrays": {
            "base_force": np.asarray(base.actuator_force, dtype=float),
            "velocity": np.asarray(result.stroke_velocity, dtype=float),
            "acceleration": np.asarray(result.stroke.stroke_acceleration, dtype=float),
            "cycle": np.asarray(gait.gait_cycle, dtype=float),
            "stroke": stroke,
            "theta2": np.asarray(kinematics.theta2, dtype=float),
            "theta3": np.asarray(kinematics.theta3, dtype=float),
            "theta4": np.asarray(kinematics.theta4, dtype=float),
        },
        "basis": basis,
        "pairs": pairs,
        "geometry": {"L1": geometry.link1_length, "L2": geometry.link2_length,
                     "L3": geometry.link3_length, "L4": geometry.link4_length,
                     "theta1": geometry.theta1, "stroke_min": geometry.stroke_min,
                     "stroke_max": geometry.stroke_max},
        "regions": regions,
        "limits": {"stiffness": [0.0, max(2.0e5, 2.0 * state["stiffness"])],
                   "free_length": [0.005, max(0.15, 1.5 * state["free_length"])],
                   "exponent": [MIN_EXPONENT, MAX_EXPONENT],
                   "reference_deflection": [1e-4, MAX_REFERENCE_DEFLECTION],
                   "lead": [min(0.001, screw.lead), max(0.010, screw.lead)],
                   "ratio": [1.0, max(5.0, reduction.ratio)]},
        "state": state,
        "drive": {"screw_efficiency_driving": screw.efficiency_driving,
                  "screw_efficiency_backdriven": screw.efficiency_backdriven,
                  "screw_inertia": screw.inertia, "reduction_efficiency": reduction.efficiency,
                  "regeneration_efficiency": drive.regeneration_efficiency,
                  "amplifier_current_limit": drive.current_limit,
                  "ambient_temperature": drive.ambient_temperature,
                  "copper_coefficient": COPPER_TEMPERATURE_COEFFICIENT},
        "motors": motors,
        "toml": {"head": _toml_head(without),
                 "screw": _fixed_toml({"efficiency_driving": screw.efficiency_driving,
                                       "efficiency_backdriven": screw.efficiency_backdriven,
                                       "inertia_kg_m2": screw.inertia}),
                 "reduction": _fixed_toml({"efficiency": reduction.efficiency})},
        "gait": {"period": gait.period, "samples": int(gait.time.size),
                 "toe_off_fraction": gait.toe_off_fraction,
                 "opposite_toe_off_fraction": gait.opposite_toe_off_fraction,
                 "opposite_heel_strike_fraction": gait.opposite_heel_strike_fraction,
                 "source": gait.source, "load_mode": design.load_mode.value},
        "fixed_springs": [s.label for s in others],
        "reference": {"electrical_energy_per_stride_J":
                      summary["electrical_energy_per_stride_J"],
                      "peak_electrical_power_W": summary["peak_electrical_power_W"]},
    }
