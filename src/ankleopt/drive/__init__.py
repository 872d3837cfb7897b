"""The drive: ball screw, optional reduction and DC motor, from actuator load to electrical power.

:mod:`~ankleopt.drive.parameters` holds the parameters (:class:`BallScrew`, :class:`Reduction`,
:class:`Motor`, :class:`Drive`) with their sources, :mod:`~ankleopt.drive.catalogue` the
bundled motor catalogue (:func:`load_motor_catalogue`), :mod:`~ankleopt.drive.screws` the
reader of a user's table of real ball screws (:func:`load_screws`),
:mod:`~ankleopt.drive.thermal` the two-node thermal model and :mod:`~ankleopt.drive.ratings`
the ratings checked on a stride;
:mod:`~ankleopt.drive.law` the one per-sample law (:func:`motor_torque`,
:func:`terminal_voltage`) and the one per-stride reduction (:func:`accumulate`,
:class:`DriveSummary`), compiled with numba and used by every path: the per-sample arrays of
:func:`drive_response`, the per-design summaries of :func:`drive_summary` and the optimiser's
kernel. Every public name is importable from here.

Examples
--------
The default drive carrying 1.2 kN at 0.15 m/s (a push-off):

>>> response = drive_response(Drive(), [1200.0], [0.15])
>>> round(float(response.current[0]), 2), round(float(response.voltage[0]), 2)
(10.84, 21.69)
"""

from ankleopt.drive.catalogue import load_motor_catalogue
from ankleopt.drive.law import (
    SUMS,
    DriveResponse,
    DriveSummary,
    accumulate,
    drive_response,
    drive_step,
    drive_summary,
    motor_torque,
    sample_terms,
    start_sums,
    stride_energy,
    terminal_voltage,
)
from ankleopt.drive.parameters import (
    COPPER_TEMPERATURE_COEFFICIENT,
    BallScrew,
    Drive,
    Motor,
    Reduction,
)
from ankleopt.drive.ratings import Rating, drive_ratings, exceeded_ratings
from ankleopt.drive.screws import load_screws
from ankleopt.drive.thermal import (
    ThermalResponse,
    mean_winding_temperature,
    periodic_thermal_response,
    thermal_stride,
    winding_temperature_bound,
)

__all__ = [
    "COPPER_TEMPERATURE_COEFFICIENT", "SUMS", "BallScrew", "Drive", "DriveResponse",
    "DriveSummary", "Motor", "Rating", "Reduction", "ThermalResponse", "accumulate",
    "drive_ratings", "drive_response", "drive_step", "drive_summary", "exceeded_ratings",
    "load_motor_catalogue", "load_screws", "mean_winding_temperature", "motor_torque",
    "periodic_thermal_response", "sample_terms", "start_sums", "stride_energy",
    "terminal_voltage", "thermal_stride", "winding_temperature_bound",
]
