"""Spring kinds beyond linear: the clutched spring and the nonlinear (power-law) spring.

Hand cases of both laws, their exactness against the full Newton-Euler solve (synthetic motion
and the bundled gait, both fast-path engines), energy balances, the design file, the optimiser's
variables per kind and the command line.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ankleopt import DesignError, LinkageGeometry
from ankleopt.design_file import design_from_dict, design_to_dict, load_design, write_design
from ankleopt.dynamics import ExternalLoads, ground_wrench, newton_euler
from ankleopt.errors import OptimizationError
from ankleopt.optimize import (
    CLUTCHED_VARIABLES,
    NONLINEAR_VARIABLES,
    VARIABLES,
    SpringProblem,
    SpringSlot,
    optimize_single,
)
from ankleopt.simulation import Design, simulate
from ankleopt.springs import (
    DEFAULT_REFERENCE_DEFLECTION,
    Spring,
    SpringBasis,
    SpringMode,
    clutch_engagement,
    clutch_window,
    spring_energy,
    spring_force,
    spring_length,
    spring_loads,
)
from motions import default_inertia, make_motion

G = LinkageGeometry()
T = np.linspace(0.0, 1.2, 300, endpoint=False)
CLUTCHED = [m for m in SpringMode if m.is_clutched]
NONLINEAR = [m for m in SpringMode if m.is_nonlinear]
LINEAR = [m for m in SpringMode if not (m.is_clutched or m.is_nonlinear)]
SUMMARY_KEYS = {"energy": "electrical_energy_per_stride_J",
                "peak_force": "peak_abs_actuator_force_N",
                "peak_power": "peak_electrical_power_W",
                "rms_current": "rms_motor_current_A",
                "energy_no_regeneration": "electrical_energy_per_stride_no_regeneration_J",
                "drive_mass": "drive_mass_kg"}


def _rel(a: float, b: float) -> float:
    return abs(a - b) / max(abs(b), 1e-300)


# -- the modes ------------------------------------------------------------------------------


def test_mode_codes_keep_the_linear_ones():
    assert [m.code for m in LINEAR] == [0, 1, 2]
    assert {m.code & 3 for m in CLUTCHED} == {m.code & 3 for m in NONLINEAR} == {0, 1, 2}
    assert len({m.code for m in SpringMode}) == 9
    assert SpringMode("clutched").is_clutched and SpringMode("nonlinear").is_nonlinear
    assert not SpringMode.LINEAR.is_clutched and not SpringMode.LINEAR.is_nonlinear


# -- the clutch's window on the grid --------------------------------------------------------

GRID = np.arange(10) / 10


@pytest.mark.parametrize(("engage", "release", "start", "count"), [
    (0.25, 0.55, 3, 3),   # samples 0.3, 0.4, 0.5
    (0.3, 0.6, 3, 3),     # engage on a sample: that sample; release on one: not it
    (0.9, 0.3, 9, 4),     # wraps: 0.9, 0.0, 0.1, 0.2
    (0.95, 0.3, 0, 3),    # the first sample at or after 0.95 is the next cycle's 0.0
    (1.0, 0.2, 0, 2),
    (0.0, 1.0, 0, 10),    # all cycle, engaged at heel strike
    (0.4, 0.4, 4, 10),    # equal: all cycle, re-engaged at 0.4
    (0.21, 0.29, 3, 0),   # between two samples: never held
])
def test_clutch_window_by_hand(engage, release, start, count):
    assert clutch_window(GRID, engage, release) == (start, count)
    spring = Spring(pair="3-4", stiffness=1.0, mode="clutched", engage=engage, release=release)
    held = spring.engaged(10, GRID)
    assert held.sum() == count
    assert count == 0 or held[start]
    if 0 < count < 10:
        assert not held[(start - 1) % 10] and not held[(start + count) % 10]


def _history(n: int = 200) -> np.ndarray:
    """A synthetic length history over a cycle [m]."""
    phase = 2 * np.pi * np.arange(n) / n
    return 0.04 + 0.008 * np.sin(phase) + 0.003 * np.cos(3 * phase + 0.4)


def test_clutched_force_and_lost_energy_by_hand():
    length = _history()
    n = length.size
    k = 20_000.0
    spring = Spring(pair="3-4", stiffness=k, mode="clutched", engage=0.9, release=0.45)
    start, count = 180, 110  # 0.9 * 200, and 0.45 * 200 - 180 + 200 (wrapping)
    held = (np.arange(n) >= 180) | (np.arange(n) < 90)
    force = spring.force(length, 0.0)
    expected = np.where(held, k * (length - length[start]), 0.0)
    np.testing.assert_array_equal(force, expected)
    assert force[start] == 0.0  # engages at zero force
    assert np.all(force[~held] == 0.0)
    last = (start + count - 1) % n
    lost = 0.5 * k * (length[last] - length[start]) ** 2
    assert spring.dissipated_energy(length) == pytest.approx(lost, rel=1e-15)
    # the work done on the spring while held, trapezoidal in l (exact for a linear law),
    # is what it stores at release: the clutch discards it
    order = (start + np.arange(count)) % n
    f, lengths = force[order], length[order]
    work = np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(lengths))
    assert work == pytest.approx(lost, rel=1e-12)
    energy = spring.energy(length, 0.0)
    assert energy[last] == pytest.approx(lost, rel=1e-15) and np.all(energy[~held] == 0.0)


def test_clutch_on_a_constant_length_gives_zero_force():
    length = _history()
    length[40:120] = 0.037  # constant over the window
    spring = Spring(pair="3-4", stiffness=1e5, mode="clutched", engage=0.2, release=0.6)
    assert not np.any(spring.force(length, 0.0))
    assert spring.dissipated_energy(length) == 0.0


def test_one_way_clutches():
    length = _history()
    for mode, part in (("clutched-compression-only", np.minimum),
                       ("clutched-tension-only", np.maximum)):
        spring = Spring(pair="3-4", stiffness=1000.0, mode=mode, engage=0.1, release=0.8)
        held = spring.engaged(length.size)
        expected = np.where(held, 1000.0 * part(length - length[20], 0.0), 0.0)
        np.testing.assert_array_equal(spring.force(length, 0.0), expected)


@settings(max_examples=60, deadline=None)
@given(engage=st.floats(0.0, 1.0), release=st.floats(0.0, 1.0),
       n=st.integers(8, 400), k=st.floats(0.0, 1e6))
def test_property_clutch(engage, release, n, k):
    """Force 0 outside the window and at engagement; lost energy = k (l_last - l_e)^2 / 2;
    the numpy basis path and the spring's own law agree."""
    length = _history(n)
    spring = Spring(pair="3-4", stiffness=k, mode="clutched", engage=engage, release=release)
    start, count = clutch_window(np.arange(n) / n, engage, release)
    held = spring.engaged(n)
    force = spring.force(length, 0.0)
    assert held.sum() == count and np.all(force[~held] == 0.0)
    assert force[start] == 0.0
    last = (start + count - 1) % n
    lost = 0.5 * k * (length[last] - length[start]) ** 2 if count else 0.0
    assert spring.dissipated_energy(length) == pytest.approx(lost, rel=1e-14, abs=1e-300)
    rest, engaged = clutch_engagement(np.stack([length, length]), [[engage], [engage]],
                                      [[release], [release]])
    assert np.array_equal(engaged[0], held) and rest[1, 0] == length[start]


# -- the nonlinear law ----------------------------------------------------------------------


@pytest.mark.parametrize("direction", range(3))
def test_exponent_one_is_the_linear_spring_exactly(direction):
    length = np.linspace(0.02, 0.06, 401)
    linear, nonlinear = LINEAR[direction], NONLINEAR[direction]
    for reference in (0.001, 0.01, 0.3):
        np.testing.assert_array_equal(
            spring_force(length, 12_345.0, 0.041, nonlinear, exponent=1.0,
                         reference_deflection=reference),
            spring_force(length, 12_345.0, 0.041, linear))
        np.testing.assert_array_equal(
            spring_energy(length, 12_345.0, 0.041, nonlinear, exponent=1.0,
                          reference_deflection=reference),
            spring_energy(length, 12_345.0, 0.041, linear))


def test_power_law_by_hand():
    k, reference, l0 = 8000.0, 0.01, 0.05
    d = np.array([-0.02, -0.01, -0.005, 0.0, 0.005, 0.01, 0.02])
    for p in (0.5, 1.5, 2.0, 3.0):
        force = spring_force(l0 + d, k, l0, "nonlinear", exponent=p,
                             reference_deflection=reference)
        expected = k * reference * np.sign(d) * np.abs(d / reference) ** p
        np.testing.assert_allclose(force, expected, rtol=1e-12, atol=1e-12)
        assert force[3] == 0.0
        assert force[5] == pytest.approx(k * reference)  # the secant stiffness at d_ref
    comp = spring_force(l0 + d, k, l0, "nonlinear-compression-only", exponent=2.0)
    assert np.all(comp[d >= 0] == 0.0) and np.all(comp[d < 0] < 0.0)
    tens = spring_force(l0 + d, k, l0, "nonlinear-tension-only", exponent=2.0)
    assert np.all(tens[d <= 0] == 0.0) and np.all(tens[d > 0] > 0.0)


@settings(max_examples=80, deadline=None)
@given(p=st.floats(0.5, 3.0), reference=st.floats(1e-4, 0.5), k=st.floats(1.0, 1e6),
       mode=st.sampled_from(NONLINEAR))
def test_property_power_law_is_monotone_odd_and_its_energy_integrates_it(p, reference, k,
                                                                         mode):
    l0 = 0.05
    d = np.linspace(-0.03, 0.03, 601)
    force = spring_force(l0 + d, k, l0, mode, exponent=p, reference_deflection=reference)
    assert np.all(np.isfinite(force)) and np.all(np.diff(force) >= 0)  # monotone
    if mode is SpringMode.NONLINEAR:
        np.testing.assert_allclose(force, -force[::-1], rtol=1e-12, atol=0)  # odd
        secant = force[d != 0] / d[d != 0]  # hardening: grows with |d|; softening: falls
        order = np.argsort(np.abs(d[d != 0]))
        steps = np.diff(secant[order][::2])
        assert np.all(steps >= -1e-9 * k) if p >= 1 else np.all(steps <= 1e-9 * k)
    energy = spring_energy(l0 + d, k, l0, mode, exponent=p, reference_deflection=reference)
    assert np.all(energy >= 0) and energy[300] == 0.0
    # dV/dl = F away from d = 0 (central differences)
    h = 1e-7
    inner = np.abs(d) > 1e-3
    plus = spring_energy(l0 + d + h, k, l0, mode, exponent=p, reference_deflection=reference)
    minus = spring_energy(l0 + d - h, k, l0, mode, exponent=p, reference_deflection=reference)
    np.testing.assert_allclose(((plus - minus) / (2 * h))[inner], force[inner],
                               rtol=1e-5, atol=1e-6 * k * reference)


def test_nonlinear_preload_sets_the_force_at_stroke_min():
    spring = Spring(pair="2-3", stiffness=5000.0, preload=-30.0, mode="nonlinear",
                    exponent=2.5, reference_deflection=0.004)
    length, _ = spring_length(G, spring, G.stroke_min)
    assert spring.force(length, spring.resolved_free_length(G))[0] == pytest.approx(-30.0)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"mode": "nonlinear", "exponent": 0.4}, r"exponent must be within \[0.5, 3\]"),
    ({"mode": "nonlinear", "exponent": 3.5}, "p < 1 softening, p > 1 hardening"),
    ({"mode": "nonlinear", "reference_deflection": 0.0}, "reference_deflection"),
    ({"mode": "nonlinear", "reference_deflection": 0.6}, r"\(0, 0.5\] m"),
    ({"mode": "clutched", "engage": -0.1}, r"engage must be a cycle fraction within \[0, 1\]"),
    ({"mode": "clutched", "release": 1.5}, "release must be a cycle fraction"),
    ({"mode": "clutched", "preload": 5.0}, "takes no preload"),
    ({"exponent": 2.0}, "exponent applies to nonlinear springs only"),
    ({"mode": "clutched", "exponent": 2.0}, "exponent applies to nonlinear springs only"),
    ({"mode": "nonlinear", "engage": 0.2}, "engage applies to clutched springs only"),
    ({"mode": "clutched", "engage": True}, "engage must be a number"),
    ({"mode": "springy"}, "is not one of"),
])
def test_bad_kind_parameters(kwargs, message):
    with pytest.raises(DesignError, match=message):
        Spring(pair="3-4", stiffness=1000.0, **kwargs)


# -- exact against the full Newton-Euler solve (synthetic motion, as tests/test_springs.py) --

KIND_SPRINGS = [
    {"mode": "clutched", "engage": 0.85, "release": 0.4},
    {"mode": "clutched-compression-only", "engage": 0.1, "release": 0.7},
    {"mode": "clutched-tension-only", "engage": 0.3, "release": 0.3},
    {"mode": "nonlinear", "exponent": 2.4, "reference_deflection": 0.006},
    {"mode": "nonlinear-compression-only", "exponent": 0.6},
    {"mode": "nonlinear-tension-only", "exponent": 1.7, "reference_deflection": 0.02},
]


@pytest.mark.parametrize("pair", ["3-4", "2-3", "4-1", "shank-foot"])
@pytest.mark.parametrize("kind", KIND_SPRINGS, ids=lambda k: k["mode"])
@pytest.mark.parametrize("loaded", [False, True])
def test_fast_path_equals_full_solve(pair, kind, loaded):
    inertia = default_inertia()
    motion, (_, _, stroke) = make_motion(T)
    base = (ground_wrench(np.stack([0 * T + 50, 0 * T + 700], 1), 100 * np.sin(T), (0.03, 0))
            if loaded else ExternalLoads())
    probe, _ = spring_length(G, Spring(pair=pair, stiffness=1.0, attachment_a=(0.012, -0.004)),
                             stroke.value)
    free = 0.5 * (probe.min() + probe.max())  # inside its range: one-way springs act part-time
    spring = Spring(pair=pair, stiffness=40_000.0, attachment_a=(0.012, -0.004),
                    free_length=None if "clutched" in kind["mode"] else free, **kind)
    l0 = spring.resolved_free_length(G)
    loads, _, force = spring_loads(motion, spring, l0)
    assert np.any(force != 0.0)
    with_spring = newton_euler(motion, inertia, loads=base + loads)["actuator_force"]
    without = newton_euler(motion, inertia, loads=base)["actuator_force"]
    length, slope = spring_length(G, spring, stroke.value)
    fast = without + spring.force(length, l0) * slope
    assert np.max(np.abs(fast - with_spring)) <= 1e-9 * np.max(np.abs(with_spring))
    # the basis path (the optimiser's numpy engine) gives the same share
    basis = SpringBasis.build(G, spring.pair, stroke.value)
    state = basis.state(SpringBasis.weights(*spring.attachments(G)), spring.stiffness, l0,
                        spring.mode, exponent=spring.resolved_exponent,
                        reference_deflection=spring.resolved_reference_deflection,
                        engage=spring.window[0], release=spring.window[1])
    np.testing.assert_allclose(without + state.share[0], with_spring, rtol=0,
                               atol=1e-9 * np.max(np.abs(with_spring)))


# -- simulate: the bundled gait, reports, energy ---------------------------------------------


@pytest.fixture(scope="module")
def gait():
    return Design().gait.load()


@pytest.fixture(scope="module")
def clutched_run(gait):
    spring = Spring(pair="3-4", stiffness=30_000.0, mode="clutched", engage=0.05,
                    release=0.55)
    return simulate(Design(springs=(spring,)), gait)


def test_clutched_spring_in_simulate(clutched_run, gait):
    bare = simulate(Design(), gait)
    sp = clutched_run.springs[0]
    scale = np.max(np.abs(clutched_run.actuator_force))
    np.testing.assert_allclose(clutched_run.actuator_force_without_springs, bare.actuator_force,
                               rtol=0, atol=1e-9 * scale)
    start, count = clutch_window(gait.gait_cycle, 0.05, 0.55)
    assert sp.free_length == sp.length[start]  # the rest length: the length at engagement
    assert sp.force[start] == 0.0 and np.all(sp.force[~sp.engaged] == 0.0)
    assert sp.engaged.sum() == count and np.any(sp.force != 0.0)
    assert sp.dissipated_energy > 0.0
    # power balance: the actuator's work on the spring over the stride is what the clutch
    # discards (the spring does -dissipated_energy on the mechanism): the power F dl/dt,
    # trapezoidal in time over the held samples, O(h^2) (1.1e-3 at 1000 samples, 6e-5 at 4000)
    order = (start + np.arange(count)) % gait.time.size
    power = (sp.actuator_share * clutched_run.stroke_velocity)[order]
    work = float(np.sum(0.5 * (power[1:] + power[:-1]))) * gait.period / gait.time.size
    assert work == pytest.approx(sp.dissipated_energy, rel=2e-3)
    # exactly, trapezoidal in length over the held samples
    f, lengths = sp.force[order], sp.length[order]
    exact = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(lengths)))
    assert exact == pytest.approx(sp.dissipated_energy, rel=1e-12)
    summary = clutched_run.summary()["springs"][0]
    assert summary["clutch_dissipated_energy_per_stride_J"] == sp.dissipated_energy
    assert summary["mode"] == "clutched" and summary["engage_pct"] == pytest.approx(5.0)
    assert summary["engaged_pct_of_cycle"] == pytest.approx(100 * count / gait.time.size)
    columns = clutched_run.timeseries()
    np.testing.assert_array_equal(columns["spring_engaged"], sp.engaged.astype(float))
    np.testing.assert_array_equal(columns["spring_energy_J"], sp.energy)
    assert not [w for w in clutched_run.warnings() if w.name.startswith("spring")]


def test_clutch_that_never_holds_is_a_named_warning(gait):
    spring = Spring(pair="3-4", stiffness=30_000.0, mode="clutched", engage=0.5001,
                    release=0.5002)
    result = simulate(Design(load_mode="free-swing", springs=(spring,)), gait)
    names = [w.name for w in result.warnings()]
    assert names.count("spring_never_engages") == 1
    assert result.springs[0].dissipated_energy == 0.0


def test_nonlinear_spring_does_no_net_work_and_reports(gait):
    probe = Spring(pair="3-4", stiffness=1.0)
    length, _ = spring_length(G, probe, np.linspace(G.stroke_min, G.stroke_max, 50))
    spring = Spring(pair="3-4", stiffness=30_000.0, mode="nonlinear", exponent=0.7,
                    free_length=float(length.max()) + 0.001)  # compressed all cycle: smooth
    result = simulate(Design(springs=(spring,)), gait)
    sp = result.springs[0]
    power = sp.actuator_share * result.stroke_velocity
    work = float(np.mean(power)) * gait.period
    gross = float(np.mean(np.abs(power))) * gait.period
    assert gross > 0.1 and abs(work) <= 1e-6 * gross
    assert sp.dissipated_energy == 0.0 and sp.engaged is None
    summary = result.summary()["springs"][0]
    assert summary["exponent"] == 0.7
    assert summary["reference_deflection_m"] == DEFAULT_REFERENCE_DEFLECTION
    assert "spring_engaged" not in result.timeseries()


def test_linear_spring_outputs_are_unchanged(gait):
    """A linear spring's summary and timeseries keep their keys (no new kinds' keys)."""
    result = simulate(Design(springs=(Spring(pair="3-4", stiffness=1000.0),)), gait)
    assert set(result.summary()["springs"][0]) == {
        "pair", "stiffness_N_per_m", "free_length_m", "length_range_m", "peak_abs_force_N",
        "peak_abs_actuator_share_N"}
    assert not [c for c in result.timeseries() if c.startswith(("spring_energy",
                                                                "spring_engaged"))]


# -- the design file -------------------------------------------------------------------------


def test_design_file_round_trip(tmp_path, gait):
    springs = (Spring(pair="3-4", stiffness=25_000.0, mode="clutched-compression-only",
                      engage=0.9, release=0.45, attachment_a=(0.02, 0.003)),
               Spring(pair="2-3", stiffness=8000.0, mode="nonlinear", exponent=2.2,
                      reference_deflection=0.004, preload=-10.0))
    design = Design(springs=springs, load_mode="free-swing")
    again = load_design(write_design(design, tmp_path / "kinds.toml"))
    for a, b in zip(again.springs, springs, strict=True):
        assert (a.mode, a.exponent, a.reference_deflection, a.engage, a.release) == (
            b.mode, b.exponent, b.reference_deflection, b.engage, b.release)
        assert a.attachments(G) == b.attachments(G)
    np.testing.assert_array_equal(simulate(again, gait).actuator_force,
                                  simulate(design, gait).actuator_force)
    text = (tmp_path / "kinds.toml").read_text()
    assert 'mode = "clutched-compression-only"' in text and "engage = 0.9" in text
    assert "exponent = 2.2" in text and "reference_deflection_m = 0.004" in text
    linear = design_to_dict(Design(springs=(Spring(pair="3-4", stiffness=1.0),)))["springs"][0]
    assert not {"exponent", "reference_deflection_m", "engage", "release"} & set(linear)


@pytest.mark.parametrize(("spring", "message"), [
    ({"exponent": 3.5, "mode": "nonlinear"}, "exponent"),
    ({"engage": 1.2, "mode": "clutched"}, "engage"),
    ({"reference_deflection_mm": 0.0, "mode": "nonlinear"}, "reference_deflection"),
    ({"release": 0.5}, "release applies to clutched springs only"),
])
def test_design_file_refuses_bad_kind_keys(spring, message):
    with pytest.raises(DesignError, match=message):
        design_from_dict({"schema_version": 1, "springs": [
            {"pair": "3-4", "stiffness_N_per_m": 1000.0, **spring}]})


def test_reference_deflection_in_mm():
    design = design_from_dict({"schema_version": 1, "springs": [
        {"pair": "3-4", "stiffness_N_per_m": 1000.0, "mode": "nonlinear",
         "reference_deflection_mm": 5.0, "exponent": 2.0}]})
    assert design.springs[0].reference_deflection == pytest.approx(0.005)


# -- the optimiser ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def kinds_problem(gait):
    return SpringProblem(Design(), [SpringSlot(pair="3-4", mode="clutched"),
                                    SpringSlot(pair="2-3", mode="nonlinear-compression-only"),
                                    SpringSlot(pair="4-1")], cycles=[gait])


def test_variables_per_kind(kinds_problem):
    names = kinds_problem.variable_names()
    assert names == ([f"spring1_3-4_{v}" for v in CLUTCHED_VARIABLES]
                     + [f"spring2_2-3_{v}" for v in NONLINEAR_VARIABLES]
                     + [f"spring3_4-1_{v}" for v in VARIABLES])
    assert kinds_problem.dimension == len(kinds_problem.bounds) == 7 + 7 + 6
    assert CLUTCHED_VARIABLES[-2:] == ("engage", "release")
    assert NONLINEAR_VARIABLES == (*VARIABLES, "exponent")
    bounds = dict(zip(names, kinds_problem.bounds, strict=True))
    assert bounds["spring1_3-4_engage"] == bounds["spring1_3-4_release"] == (0.0, 1.0)
    assert bounds["spring2_2-3_exponent"] == (0.5, 3.0)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=20, max_size=20))
def test_springs_for_and_vector_for_are_inverses(kinds_problem, unit):
    bounds = np.array(kinds_problem.bounds)
    x = bounds[:, 0] + np.array(unit) * (bounds[:, 1] - bounds[:, 0])
    springs = kinds_problem.springs_for(x)
    assert [s.mode.value for s in springs] == ["clutched", "nonlinear-compression-only",
                                               "linear"]
    assert springs[0].window == (x[5], x[6]) and springs[0].free_length is None
    assert springs[1].exponent == x[13]
    assert springs[1].reference_deflection == DEFAULT_REFERENCE_DEFLECTION
    assert np.array_equal(kinds_problem.vector_for(springs), x)
    assert kinds_problem.springs_for(kinds_problem.vector_for(springs)) == springs
    assert kinds_problem.design_for(x).springs == springs


def test_slot_bounds_and_vectors_are_checked(kinds_problem):
    for kwargs in ({"exponent_bounds": (0.2, 2.0)}, {"exponent_bounds": (2.0, 1.0)},
                   {"engage_bounds": (0.5, 1.2)}, {"release_bounds": (0.5, 0.5)},
                   {"reference_deflection": 0.0}):
        with pytest.raises(OptimizationError):
            SpringSlot(pair="3-4", **kwargs)
    other = Spring(pair="2-3", stiffness=1.0, mode="nonlinear", reference_deflection=0.02)
    with pytest.raises(OptimizationError, match="reference deflection"):
        kinds_problem.vector_for([Spring(pair="3-4", stiffness=1.0), other,
                                  Spring(pair="4-1", stiffness=1.0)])
    # a linear spring of no stiffness in every slot: the baseline the search starts from
    zero = kinds_problem.vector_for([Spring(pair=s.pair, stiffness=0.0)
                                     for s in kinds_problem.slots])
    np.testing.assert_array_equal(kinds_problem.actuator_force(zero[None])[0],
                                  kinds_problem.cycles[0].baseline_force)


def test_linear_problem_fingerprint_does_not_see_the_kind_settings(gait):
    plain = SpringProblem(Design(), [SpringSlot(pair="3-4")], cycles=[gait])
    other = SpringProblem(Design(), [SpringSlot(pair="3-4", exponent_bounds=(1.0, 2.0))],
                          cycles=[gait])
    clutched = SpringProblem(Design(), [SpringSlot(pair="3-4", mode="clutched")],
                             cycles=[gait])
    narrow = SpringProblem(Design(), [SpringSlot(pair="3-4", mode="clutched",
                                                 engage_bounds=(0.0, 0.5))], cycles=[gait])
    assert plain.fingerprint() == other.fingerprint()
    assert len({plain.fingerprint(), clutched.fingerprint(), narrow.fingerprint()}) == 3


def _kind_designs(problem: SpringProblem, count: int, seed: int) -> np.ndarray:
    """Random designs within the bounds, attachment points apart, free lengths inside the
    springs' length ranges, windows at least 10 % of the cycle (so the springs act)."""
    rng = np.random.default_rng(seed)
    bounds = np.array(problem.bounds)
    stroke = problem.cycles[0].stroke
    rows = []
    while len(rows) < count:
        x = bounds[:, 0] + rng.random(problem.dimension) * (bounds[:, 1] - bounds[:, 0])
        springs = problem.springs_for(x)
        lengths = [spring_length(problem.design.geometry, s, stroke)[0] for s in springs]
        if min(float(length.min()) for length in lengths) < 0.005:
            continue
        if any(s.mode.is_clutched and (s.window[1] - s.window[0]) % 1.0 < 0.1
               for s in springs):
            continue
        for columns, length in zip(problem.columns, lengths, strict=True):
            if "free_length" in columns:
                x[columns["free_length"]] = 0.4 * length.min() + 0.6 * length.max()
        fractions = problem.cycles[0].fractions
        forces = [s.force(length, s.resolved_free_length(problem.design.geometry), fractions)
                  for s, length in zip(problem.springs_for(x), lengths, strict=True)]
        if all(np.any(f != 0.0) for f in forces):  # a one-way clutch may never pull
            rows.append(x)
    return np.array(rows)


@pytest.mark.parametrize("modes", [("clutched",), ("nonlinear",),
                                   ("clutched-tension-only", "nonlinear-compression-only"),
                                   ("nonlinear-tension-only", "clutched-compression-only")])
@pytest.mark.parametrize("engine", ["compiled", "numpy"])
def test_fast_path_equals_full_simulation(gait, modes, engine):
    slots = [SpringSlot(pair=pair, mode=mode)
             for pair, mode in zip(("3-4", "2-3"), modes, strict=False)]
    problem = SpringProblem(Design(), slots, cycles=[gait], engine=engine)
    x = _kind_designs(problem, 3, seed=sum(len(m) for m in modes))
    evaluation = problem.evaluate(x)
    force = problem.actuator_force(x)
    for i, row in enumerate(x):
        result = simulate(problem.design_for(row), gait)
        summary = result.summary()
        for name, key in SUMMARY_KEYS.items():
            assert _rel(evaluation.objectives[name][i], summary[key]) <= 1e-9, name
        reference = result.actuator_force
        assert np.max(np.abs(force[i] - reference)) <= 1e-9 * np.max(np.abs(reference))
        for sp in result.springs:
            acting = np.abs(sp.force) > 0
            assert acting.any()
            if sp.spring.mode.is_clutched:
                assert not acting.all()
        assert _rel(evaluation.details["spring_force"][i],
                    max(float(np.max(np.abs(s.force))) for s in result.springs)) <= 1e-9
        assert _rel(evaluation.details["spring_length"][i],
                    min(float(s.length.min()) for s in result.springs)) <= 1e-9
        deflection = max(float(np.max(np.abs(
            s.length - s.free_length)[s.engaged if s.engaged is not None else slice(None)]))
            for s in result.springs)
        assert _rel(evaluation.details["spring_deflection"][i], deflection) <= 1e-9


def test_a_clutched_optimum_resimulates_exactly(gait, tmp_path):
    problem = SpringProblem(Design(), [SpringSlot(pair="3-4", mode="clutched")],
                            cycles=[gait])
    result = optimize_single(problem, "energy", seed=0, generations=6)
    best = simulate(result.best_design, gait).summary()
    assert _rel(best["electrical_energy_per_stride_J"], result.values[0]) <= 1e-9
    loaded = load_design(write_design(result.best_design, tmp_path / "best.toml"))
    assert loaded.springs == result.best_design.springs


def test_cli_optimize_clutched(tmp_path):
    from click.testing import CliRunner

    from ankleopt.cli import main

    result = CliRunner().invoke(main, [
        "optimize", "--quiet", "--mode", "clutched", "--generations", "3", "--population",
        "4", "--out", str(tmp_path)])
    assert result.exit_code in (0, 3), result.output
    run = json.loads((tmp_path / "optimization.json").read_text())["runs"][0]
    assert {"spring1_3-4_engage", "spring1_3-4_release"} <= set(run["variables"])
    assert "spring1_3-4_free_length" not in run["variables"]
    best = load_design(tmp_path / "best_design.toml").springs[0]
    assert best.mode is SpringMode.CLUTCHED
