"""Buildability constraints: Table 1 meets each, a hand-made geometry violates each."""

import math

import numpy as np
import pytest
from hypothesis import given, settings

from ankleopt.buildability import (
    TABLE1_ANKLE_RANGE,
    BuildLimits,
    assembly_margin,
    build_constraints,
    dyad_transmission_angle,
    envelope,
)
from ankleopt.errors import DesignError, GeometryError
from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics import solve_kinematics
from strategies import geometries

TABLE1 = LinkageGeometry()
LIMITS = BuildLimits()


def _constraints(geometry, limits=LIMITS, stroke=None, angle_deg=15.0):
    g = geometry
    stroke = np.linspace(g.stroke_min, g.stroke_max, 50) if stroke is None else stroke
    return build_constraints([[g.link1_length, g.link2_length, g.link3_length, g.link4_length]],
                             [[g.stroke_min, g.stroke_max]], [g], [stroke], limits,
                             math.radians(angle_deg))


def _violated(constraints):
    return {name for name, c in constraints.items() if float(c.violation[0]) > 0}


def test_table1_meets_every_default_and_its_envelope_by_hand():
    """Table 1: joints span x from P at 126.5 mm (-118.86 mm) to B at 100.5 mm (+0.28 mm),
    and y from O and A (0) to B at 100.5 mm (77.40 mm), 17 mm below the shank's end."""
    assert _violated(_constraints(TABLE1)) == set()
    width, height = envelope(TABLE1)
    assert width == pytest.approx((118.86 + 0.28) * 1e-3, abs=0.01e-3)
    assert height == pytest.approx((77.40 + 17.0) * 1e-3, abs=0.01e-3)
    np.testing.assert_allclose(np.rad2deg(TABLE1_ANKLE_RANGE), [-9.61, -0.05], atol=0.005)


@pytest.mark.parametrize(("name", "geometry", "limits"), [
    ("envelope_width", TABLE1, BuildLimits(envelope_width=0.110)),
    ("envelope_height", LinkageGeometry.from_mm_deg(mechanism_offset=40.0), LIMITS),
    ("link_length", TABLE1, BuildLimits(min_link_length=0.060)),
    ("actuator_length", TABLE1, BuildLimits(actuator_body_length=0.080)),
    ("assembly", TABLE1, BuildLimits(min_assembly_margin=0.006)),
    ("ankle_range", LinkageGeometry.from_mm_deg(stroke_max=120.0), LIMITS),
    ("ankle_range", TABLE1, BuildLimits(ankle_range=(math.radians(-15), math.radians(5)))),
])
def test_each_constraint_is_violated_by_a_hand_made_geometry(name, geometry, limits):
    """Each violation alone: the others stay met."""
    assert _violated(_constraints(geometry, limits)) == {name}


def test_the_dyad_transmission_angle_near_a_flat_obp_triangle():
    """L2 + L3 = 130.0 mm against a 126.5 mm stroke: links 2 and 3 26.7 deg from in line at
    B, against a 30 deg minimum (Table 1: 55.2 deg)."""
    geometry = LinkageGeometry.from_mm_deg(link2_length=70.0, link3_length=60.0)
    assert "dyad_transmission_angle" in _violated(_constraints(geometry, angle_deg=30.0))
    assert "dyad_transmission_angle" not in _violated(_constraints(geometry, angle_deg=25.0))
    assert _violated(_constraints(TABLE1, angle_deg=30.0)) == set()
    # by hand: cos(angle at B) = (L2^2 + L3^2 - s^2) / (2 L2 L3)
    s = 0.1265
    by_hand = math.pi - math.acos((0.07**2 + 0.06**2 - s**2) / (2 * 0.07 * 0.06))
    assert float(dyad_transmission_angle(geometry, s)) == pytest.approx(by_hand, rel=1e-12)


def test_a_geometry_that_does_not_assemble_is_violated_and_finite():
    """L1 + L4 = 120 mm < stroke_max: no LinkageGeometry exists, the margin says by how much
    and every other kinematic constraint is reported violated (1), never NaN."""
    with pytest.raises(GeometryError):
        LinkageGeometry.from_mm_deg(link1_length=42.6)
    c = build_constraints([[0.0426, 0.0774, 0.0652, 0.0774]], [[0.1005, 0.1265]], [None],
                          [None], LIMITS, math.radians(15.0))
    assert float(c["assembly"].value[0]) == pytest.approx(0.0426 + 0.0774 - 0.1265)
    assert float(c["assembly"].violation[0]) > 1.0
    for name in ("dyad_transmission_angle", "envelope_width", "envelope_height", "ankle_range"):
        assert float(c[name].violation[0]) == 1.0


@settings(max_examples=40)
@given(geometry=geometries())
def test_assembly_margin_is_positive_on_valid_geometries_and_envelope_holds_every_joint(
        geometry):
    """A valid geometry has margin > 0 (its own check) and the envelope holds every joint of
    a dense stroke grid (the kinematics' own positions) to within 1 um."""
    g = geometry
    assert assembly_margin(g.link1_length, g.link2_length, g.link3_length, g.link4_length,
                           g.stroke_min, g.stroke_max) > 0
    k = solve_kinematics(g, np.linspace(g.stroke_min, g.stroke_max, 1001))
    points = np.concatenate([k.joint_o, k.joint_a, k.joint_b, k.joint_p])
    width, height = envelope(g)
    assert np.ptp(points[:, 0]) <= width + 1e-6
    top = min(points[:, 1].min(), -g.mechanism_offset)
    assert points[:, 1].max() - top <= height + 1e-6


def test_bad_limits_are_refused_naming_the_field():
    with pytest.raises(DesignError, match="envelope_width must be a length"):
        BuildLimits(envelope_width=0.0)
    with pytest.raises(DesignError, match="ankle_range"):
        BuildLimits(ankle_range=(0.1, -0.1))
