"""MuJoCo (the bench extra) computes ankleopt's actuator force: an independent multibody code."""

import numpy as np
import pytest
from hypothesis import given, settings

from ankleopt.simulation import Design, GaitSource, LoadMode
from ankleopt.simulation import simulate as run
from strategies import geometries

pytest.importorskip("mujoco")

from mujoco_chain import mujoco_inverse_dynamics

GAIT = GaitSource(samples=120).load()


@settings(max_examples=8)
@given(geometry=geometries(any_branch=False))
def test_mujoco_inverse_dynamics_equals_ours_on_random_geometries(geometry):
    """The seven-body tree cut at P, closed by its Jacobians: the actuator force equals the
    21-equation solve to 1e-9 of its peak, stance loads, random geometry and theta1."""
    for mode in LoadMode:
        design = Design(geometry=geometry, load_mode=mode)
        ours = run(design, GAIT).actuator_force
        found = mujoco_inverse_dynamics(design, GAIT, repeats=1)
        assert found is not None
        assert np.max(np.abs(found[2] - ours)) <= 1e-9 * np.max(np.abs(ours))
