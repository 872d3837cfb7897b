"""The objectives registry: every objective's name, meaning, unit and result key, once.

The CLI's ``--objective``/``--pareto`` choices, the optimiser's evaluation and the reports'
tables all read this table. Pure Python (no numpy), so the CLI can import it for ``--help``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Objective:
    """One quantity the optimiser can minimise.

    Attributes
    ----------
    name : str
        The key used on the command line and in results (``energy``).
    description : str
        What it is, in words.
    unit : str
        Its SI unit.
    summary_key : str
        The key of the same quantity in ``SimulationResult.summary()``.
    drive_attribute : str or None
        The attribute of :class:`~ankleopt.drive.DriveSummary` that holds it (``None``: not a
        drive quantity: the actuator force, or the drive's mass, which
        :func:`ankleopt.optimize.problem.objective_values` forms).
    """

    name: str
    description: str
    unit: str
    summary_key: str
    drive_attribute: str | None = None


OBJECTIVES: dict[str, Objective] = {o.name: o for o in (
    Objective("energy", "electrical energy per stride", "J", "electrical_energy_per_stride_J",
              "energy_with_regeneration"),
    Objective("peak_power", "peak electrical power", "W", "peak_electrical_power_W",
              "peak_electrical_power"),
    Objective("peak_force", "peak |actuator force|", "N", "peak_abs_actuator_force_N"),
    Objective("rms_current", "RMS motor current", "A", "rms_motor_current_A", "rms_current"),
    Objective("energy_no_regeneration",
              "electrical energy per stride drawn, none recovered", "J",
              "electrical_energy_per_stride_no_regeneration_J", "energy_no_regeneration"),
    Objective("drive_mass", "drive mass: the motor's + the springs' estimated from their peak "
              "stored energy", "kg", "drive_mass_kg"),
)}

#: The objective names, in the registry's order (the CLI's choices).
OBJECTIVE_NAMES: tuple[str, ...] = tuple(OBJECTIVES)
