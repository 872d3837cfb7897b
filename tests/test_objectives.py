"""The objectives registry: every objective formed once, equal to the full simulation's."""

from __future__ import annotations

import numpy as np
import pytest

from ankleopt import Design, simulate
from ankleopt.drive import DriveSummary, drive_summary
from ankleopt.gait import load_gait
from ankleopt.optimize import OBJECTIVES, SpringProblem, SpringSlot
from ankleopt.optimize.problem import objective_values
from ankleopt.optimize.search import optimize_pareto
from ankleopt.springs import SPRING_HARDWARE_FACTOR, SPRING_SPECIFIC_ENERGY


@pytest.fixture(scope="module")
def gait():
    return load_gait()


def test_every_objective_is_in_the_summary_and_the_drive(gait):
    summary = simulate(Design(), gait).summary()
    for name, objective in OBJECTIVES.items():
        assert objective.name == name
        assert objective.summary_key in summary, name
        if objective.drive_attribute is not None:
            assert objective.drive_attribute in DriveSummary.__dataclass_fields__, name
    assert {"energy_no_regeneration", "drive_mass"} <= set(OBJECTIVES)


def test_objective_values_by_hand():
    """One drive summary by hand: the drive objectives are its attributes, the drive's mass
    the motor's plus 2 x U / 264 J/kg of the springs' peak stored energy U."""
    design = Design()
    n = 200
    t = np.arange(n) / n
    force = 800.0 * np.sin(2 * np.pi * t)
    velocity = 0.05 * np.cos(2 * np.pi * t)
    acceleration = -0.1 * np.pi * np.sin(2 * np.pi * t)
    summary = drive_summary(design.drive, force[None], velocity[None], acceleration[None],
                            period=1.1)
    values = objective_values(summary, np.array([800.0]), np.array([2.64]),
                              design.drive.motor.mass)
    assert list(values) == list(OBJECTIVES)
    assert values["energy"][0] == summary.energy_with_regeneration[0]
    assert values["energy_no_regeneration"][0] == summary.energy_no_regeneration[0]
    assert values["peak_power"][0] == summary.peak_electrical_power[0]
    assert values["rms_current"][0] == summary.rms_current[0]
    assert values["peak_force"][0] == 800.0
    assert SPRING_HARDWARE_FACTOR * 2.64 / SPRING_SPECIFIC_ENERGY == pytest.approx(0.02)
    assert values["drive_mass"][0] == pytest.approx(design.drive.motor.mass + 0.02, rel=1e-12)


@pytest.mark.parametrize("engine", ["compiled", "numpy"])
def test_a_front_of_energy_and_drive_mass_resimulates(gait, engine):
    """``--pareto energy,drive_mass``: every member's two objectives equal its full
    simulation's, and none dominates another."""
    problem = SpringProblem(Design(), [SpringSlot(pair="3-4")], cycles=[gait], engine=engine)
    front = optimize_pareto(problem, ("energy", "drive_mass"), seed=3, generations=6,
                            population=16)
    assert front.x.ndim == 2 and front.x.shape[0] >= 2
    motor = problem.design.drive.motor.mass
    assert np.all(front.values[:, 1] >= motor)
    assert np.ptp(front.values[:, 1]) > 1e-4  # the springs' mass varies along the front
    for x, values in zip(front.x[:4], front.values[:4], strict=False):
        full = simulate(problem.design_for(x), gait).summary()
        assert values[0] == pytest.approx(full["electrical_energy_per_stride_J"], rel=1e-9)
        assert values[1] == pytest.approx(full["drive_mass_kg"], rel=1e-9)
    for a in front.values:
        assert not np.any(np.all(front.values <= a, axis=1) & np.any(front.values < a, axis=1))


def test_the_codesign_by_drive_mass_picks_the_lightest_drive(gait):
    """``optimize --vary ... --objective drive_mass`` over motors of different masses: the best
    run is the lightest of those within every rating (ties to the lower energy), and every
    run's drive mass is its motor's plus its spring's estimate."""
    from ankleopt.optimize.codesign import CoDesignSettings, catalogue_motors
    from ankleopt.optimize.codesign_runner import codesign

    motors = [m for m in catalogue_motors() if m.name.startswith(("maxon EC-i 40", "Dephy"))]
    assert len({m.mass for m in motors}) == 2
    result = codesign(Design(), CoDesignSettings(vary=("spring", "trajectory", "drive"),
                                                 samples=48),
                      objective="drive_mass", motors=motors, generations=3, population=5)
    for run in result.runs:
        summary = run.simulation.summary()
        assert run.value("drive_mass") == summary["drive_mass_kg"]
        assert summary["drive_mass_kg"] == pytest.approx(
            run.motor.mass + summary["spring_mass_estimate_kg"], rel=1e-12)
    pool = [r for r in result.runs if r.feasible] or list(result.runs)
    lightest = min(r.value("drive_mass") for r in pool)
    assert result.best.value("drive_mass") == lightest
    assert result.best.value("energy") == min(r.value("energy") for r in pool
                                              if r.value("drive_mass") == lightest)


def test_an_optimum_above_its_reference_is_said_so():
    from ankleopt.report.optimize import _relative

    assert _relative(44.94) == "44.9 % below"
    assert _relative(-7.3) == "7.3 % above"
