"""The batched full chain over geometries against the single-design path (docs/model.md §3)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ankleopt import simulate
from ankleopt.dynamics import UNKNOWNS
from ankleopt.dynamics.batched import GeometryBatch, batched_inertia
from ankleopt.geometry import LinkageGeometry
from ankleopt.inertia import BodyInertia, ChainInertia, LegSegments
from ankleopt.optimize.geometry_chain import geometry_forces
from ankleopt.simulation import Design, GaitSource, LoadMode
from strategies import geometries

GAIT = GaitSource(samples=160).load()


def _relative_error(batched, single):
    """Largest |difference| per unknown over the samples, relative to the unknown's largest
    magnitude over the cycle."""
    scale = np.max(np.abs(single), axis=0)
    return np.max(np.abs(batched - single), axis=0) / np.where(scale > 0, scale, 1.0)


@settings(max_examples=20)
@given(chosen=st.lists(geometries(), min_size=1, max_size=3),
       load_mode=st.sampled_from(list(LoadMode)), rod_pivot=st.sampled_from(["link3", "link4"]))
def test_every_unknown_equals_the_single_design_path(chosen, load_mode, rod_pivot):
    """All 21 unknowns of a batch of random valid geometries (any branch, any theta1, each with
    its own seed trajectory, inertia and reference point) equal ``simulate`` of each design
    to 1e-9 relative."""
    design = Design(load_mode=load_mode, rod_pivot=rod_pivot)
    chain = geometry_forces(design, GAIT, chosen, unknowns="all")
    actuator = geometry_forces(design, GAIT, chosen).force
    for index, geometry in enumerate(chosen):
        single = simulate(Design(geometry=geometry, load_mode=load_mode, rod_pivot=rod_pivot),
                          GAIT)
        assert np.max(_relative_error(chain.force[index], single.dynamics.unknowns)) <= 1e-9
        np.testing.assert_array_equal(chain.stroke[index], single.stroke.stroke)
        np.testing.assert_array_equal(actuator[index], chain.force[index, :, -1])


def test_table1_design_to_round_off_with_overrides_and_a_fixed_reference_point():
    """The default design with an inertia override and a given reference point: the batched
    engine's 21 unknowns are the single path's to round-off (1e-12)."""
    design = Design(inertia_overrides={"link3": BodyInertia(mass=0.9, com=(0.02, -0.04),
                                                            inertia=0.004)},
                    ankle_reference_point=(0.01, -0.02))
    single = simulate(design, GAIT)
    chain = geometry_forces(design, GAIT, [design.geometry, design.geometry], unknowns="all")
    for row in chain.force:
        assert np.max(_relative_error(row, single.dynamics.unknowns)) <= 1e-12
    assert chain.force.shape == (2, GAIT.samples, len(UNKNOWNS))


@settings(max_examples=30)
@given(chosen=st.lists(geometries(), min_size=1, max_size=4), mass=st.floats(40.0, 120.0),
       height=st.floats(1.4, 2.0))
def test_batched_inertia_is_chain_inertia_default(chosen, mass, height):
    """Every body of every geometry as :meth:`ChainInertia.default` (to round-off)."""
    table = batched_inertia(GeometryBatch.of(chosen), body_mass=mass, height=height)
    segments = LegSegments.anthropometric(height)
    for row, geometry in zip(table, chosen, strict=True):
        reference = ChainInertia.default(body_mass=mass, height=height, geometry=geometry,
                                         segments=segments)
        for body, values in zip(ChainInertia.BODIES, row, strict=True):
            b = getattr(reference, body)
            np.testing.assert_allclose(values, [b.mass, *b.com, b.inertia], rtol=1e-13,
                                       atol=1e-15)


def test_an_empty_batch_and_a_wrong_shape_are_refused():
    from ankleopt.dynamics.batched import batched_inverse_dynamics
    from ankleopt.errors import DesignError

    with pytest.raises(DesignError, match="at least one geometry"):
        GeometryBatch.of([])
    batch = GeometryBatch.of([LinkageGeometry()])
    zeros = np.zeros(10)
    with pytest.raises(DesignError, match=r"stroke must have shape \(G, n\) = \(1, 10\)"):
        batched_inverse_dynamics(batch, np.zeros((7, 4)), LegSegments.anthropometric(1.8),
                                 (zeros,) * 3, (zeros,) * 3, (np.zeros((2, 10)),) * 3)
