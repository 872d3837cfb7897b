"""Pictures of the mechanism (report/plots/mechanism.py): the drawing is checked against the
kinematics and, independently, against the simulation's world motion and the loop's link
lengths; the GIF by its frames and size; the transmission plot against task.transmission_angle
and a finite difference of the ankle angle over the stroke."""

from __future__ import annotations

import fnmatch
import json
import math

import matplotlib.pyplot as plt
import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from PIL import Image

from ankleopt import Design, LinkageGeometry, Spring, simulate
from ankleopt.cli import main
from ankleopt.errors import DesignError
from ankleopt.io.atomic import atomic_path
from ankleopt.io.folder import OUTPUT_NAMES
from ankleopt.kinematics import ankle_angle_from_stroke, solve_kinematics
from ankleopt.report.plots import mechanism as mp
from ankleopt.simulation import LoadMode
from ankleopt.springs.basis import spring_length
from ankleopt.task import transmission_angle
from strategies import geometries

MM = 1e-3


@pytest.fixture(scope="module")
def result():
    return simulate(Design(springs=(Spring(pair="3-4", stiffness=1000.0),
                                    Spring(pair="1-3", stiffness=200.0,
                                           attachment_a=(0.02, 0.01),
                                           attachment_b=(0.03, -0.02)))))


@pytest.fixture(scope="module")
def other():
    geometry = LinkageGeometry.from_mm_deg(link1_length=60.0, link4_length=80.0,
                                           stroke_max=124.0)
    return simulate(Design(geometry=geometry, springs=(Spring(pair="2-3", stiffness=500.0),)))


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _lines(ax):
    """Drawn lines by gid, their (x, y) data in metres (n_points, 2)."""
    return {line.get_gid(): np.column_stack(line.get_data()) * MM for line in ax.get_lines()
            if line.get_gid()}


def _pins(ax):
    return dict(zip("OABP", _lines(ax)["pins"], strict=True))


def _arrow(ax):
    (arrow,) = [p for p in ax.patches if p.get_gid() == "ground_force"]
    tail, head = (np.array(p) * MM for p in arrow._posA_posB)
    return tail, head


SAMPLES = [0, 137, 495, 640, 999]


@pytest.mark.parametrize("i", SAMPLES)
def test_drawn_pins_are_the_kinematics_positions(result, i):
    """Shank frame = the mechanism frame M turned by 180 deg: drawn = -(M position)."""
    k = result.motion.kinematics
    pins = _pins(mp.plot_mechanism(result, sample=i))
    for name in "OABP":
        expected = -getattr(k, f"joint_{name.lower()}")[i]
        np.testing.assert_allclose(pins[name], expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize("i", SAMPLES)
def test_world_drawing_matches_the_simulated_world_motion(result, i):
    """Independent of the drawing's own transform: the chain's world frames (complex
    arithmetic in dynamics.motion), relative to O."""
    motion = result.motion
    origin = motion["link1"].origin[i]
    ax = mp.plot_mechanism(result, sample=i, frame="world")
    pins = _pins(ax)
    expected = {"O": origin, "A": motion["link4"].origin[i], "B": motion["link3"].origin[i],
                "P": motion["rod"].origin[i]}
    for name, point in expected.items():
        np.testing.assert_allclose(pins[name], point - origin, rtol=0, atol=1e-12)
    lines = _lines(ax)
    for spring, j in zip(result.design.springs, (1, 2), strict=True):
        a, b = spring.attachments(result.design.geometry)
        zz = lines[f"spring_{j}"]
        pair = [f"link{c}" for c in spring.label.split("-")]
        np.testing.assert_allclose(zz[0], motion[pair[0]].point(np.array(a))[0][i] - origin,
                                   atol=1e-12)
        np.testing.assert_allclose(zz[-1], motion[pair[1]].point(np.array(b))[0][i] - origin,
                                   atol=1e-12)
    tail, head = _arrow(ax)
    reference = motion["link3"].point(np.array(result.design.reference_point()))[0][i]
    np.testing.assert_allclose(head, reference - origin, atol=1e-12)
    applied = result.loads.point_forces[0]  # the ground wrench, as the dynamics applied it
    assert applied.frame == "link3"
    np.testing.assert_allclose((head - tail) / MM * mp.FORCE_SCALE_N_PER_MM,
                               applied.force[i], atol=1e-9)


@pytest.mark.parametrize("i", SAMPLES)
@pytest.mark.parametrize("frame", ["shank", "world"])
def test_the_drawn_loop_closes(result, i, frame):
    """From the drawn points alone: every link has its length and the screw the stroke."""
    g = result.design.geometry
    ax = mp.plot_mechanism(result, sample=i, frame=frame)
    pins = _pins(ax)
    lengths = {("O", "A"): g.link1_length, ("O", "B"): g.link2_length,
               ("B", "P"): g.link3_length, ("A", "P"): g.link4_length,
               ("O", "P"): result.motion.kinematics.stroke[i]}
    for (a, b), length in lengths.items():
        assert abs(np.hypot(*(pins[a] - pins[b])) - length) < 1e-12
    lines = _lines(ax)
    for gid, (a, b) in {"link1": "OA", "link2": "OB", "link3": "BP", "link4": "AP",
                        "screw": "OP"}.items():
        np.testing.assert_allclose(lines[gid], np.array([pins[a], pins[b]]), atol=1e-15)
    for spring, j in zip(result.springs, (1, 2), strict=True):
        zz = lines[f"spring_{j}"]
        assert abs(np.hypot(*(zz[-1] - zz[0])) - spring.length[i]) < 1e-12


def test_the_ground_force_arrow_in_the_shank_frame(result):
    g = result.gait
    phi = result.motion["shank"].angle
    for i in (137, 495):
        tail, head = _arrow(mp.plot_mechanism(result, sample=i, force_scale=20.0))
        drawn = (head - tail) / MM * 20.0
        c, s = math.cos(phi[i]), math.sin(phi[i])
        back = np.array([c * drawn[0] - s * drawn[1], s * drawn[0] + c * drawn[1]])
        np.testing.assert_allclose(back, g.ground_reaction_force[i], atol=1e-9)
    swing = int(np.flatnonzero(~g.stance)[10])
    tail, head = _arrow(mp.plot_mechanism(result, sample=swing))
    np.testing.assert_array_equal(tail, head)  # no ground force in swing


def test_free_swing_draws_no_ground_force():
    r = simulate(Design(load_mode=LoadMode.FREE_SWING))
    ax = mp.plot_mechanism(r, sample=0.5)
    assert not [p for p in ax.patches if p.get_gid() == "ground_force"]


def test_sample_by_gait_fraction_and_the_default(result):
    poses = mp.mechanism_poses(result)
    cycle = result.gait.gait_cycle
    assert poses.index(0.5) == int(np.argmin(np.abs(cycle - 0.5)))
    assert poses.index(1.0) == 0 and poses.index(0.9999) == 0  # the cycle wraps
    assert poses.index(None) == int(np.argmax(np.abs(result.actuator_force)))
    for bad in (-1, 1000, 1.5, float("nan"), True):
        with pytest.raises(DesignError, match="sample"):
            poses.index(bad)


def test_bad_requests_are_named(result):
    with pytest.raises(DesignError, match="stroke"):
        mp.plot_mechanism(LinkageGeometry(), sample=3)
    with pytest.raises(DesignError, match="stroke is only"):
        mp.mechanism_poses(result, stroke=0.11)
    with pytest.raises(DesignError, match="frame"):
        mp.plot_mechanism(result, frame="lab")  # type: ignore[arg-type]
    with pytest.raises(DesignError, match="style"):
        mp.plot_mechanism(result, style="bold")
    with pytest.raises(DesignError, match="force_scale"):
        mp.plot_mechanism(result, force_scale=0.0)
    with pytest.raises(DesignError, match="cannot draw"):
        mp.plot_mechanism("Table 1")  # type: ignore[arg-type]
    with pytest.raises(DesignError, match="labels"):
        mp.plot_mechanism_comparison([result], ["a", "b"])


def test_key_instants(result):
    g = result.gait
    instants = mp.key_instants(result)
    assert list(instants) == ["heel strike", "mid-stance", "peak ankle moment", "toe-off"]
    assert instants["heel strike"] == 0
    assert abs(g.gait_cycle[instants["toe-off"]] - g.toe_off_fraction) <= 1.0 / g.time.size
    assert abs(g.gait_cycle[instants["mid-stance"]] - g.toe_off_fraction / 2) <= 1.0 / g.time.size
    assert abs(g.ankle_moment[instants["peak ankle moment"]]) == np.max(np.abs(g.ankle_moment))


def test_comparison_is_to_one_scale(result, other):
    fig = mp.plot_mechanism_comparison([result, other, Design()], ["Table 1", "other", "design"])
    axes = [ax for ax in fig.axes if ax.get_lines()]
    assert len(axes) == 3
    assert len({ax.get_xlim() for ax in axes}) == 1 and len({ax.get_ylim() for ax in axes}) == 1
    # the same instant: the first result's peak-load fraction, in both simulations
    peak = float(result.gait.gait_cycle[np.argmax(np.abs(result.actuator_force))])
    np.testing.assert_allclose(_pins(axes[1])["P"],
                               -other.motion.kinematics.joint_p[
                                   mp.mechanism_poses(other).index(peak)], atol=1e-15)
    overlay = mp.plot_mechanism_comparison([result, other], ["Table 1", "other"], overlay=True)
    (ax,) = [ax for ax in overlay.axes if ax.get_lines()]
    dashed = [line for line in ax.get_lines() if line.get_linestyle() == "--"
              and line.get_gid() == "link4"]
    assert len(dashed) == 1
    assert abs(np.hypot(*np.diff(np.column_stack(dashed[0].get_data()), axis=0)[0]) * MM
               - other.design.geometry.link4_length) < 1e-12


@settings(max_examples=30, deadline=None)
@given(geometry=geometries(), where=st.floats(0.0, 1.0),
       pair=st.sampled_from(["1-2", "2-3", "3-4", "4-1", "1-3", "2-4"]),
       a=st.tuples(st.floats(-0.05, 0.1), st.floats(-0.05, 0.05)),
       b=st.tuples(st.floats(-0.05, 0.1), st.floats(-0.05, 0.05)))
def test_random_geometries_are_drawn_to_their_link_lengths(geometry, where, pair, a, b):
    stroke = geometry.stroke_min + where * (geometry.stroke_max - geometry.stroke_min)
    spring = Spring(pair=pair, stiffness=100.0, attachment_a=a, attachment_b=b)
    try:
        exact = float(spring_length(geometry, spring, stroke)[0][0])  # the springs' own basis
    except DesignError:  # attachments closer than the shortest spring
        assume(False)
    design = Design(geometry=geometry, springs=(spring,))
    ax = mp.plot_mechanism(design, stroke=stroke)
    pins = _pins(ax)
    k = solve_kinematics(geometry, stroke)
    for name in "OABP":
        np.testing.assert_allclose(pins[name], -getattr(k, f"joint_{name.lower()}")[0],
                                   atol=1e-15)
    for (p, q), length in {("O", "A"): geometry.link1_length, ("O", "B"): geometry.link2_length,
                           ("B", "P"): geometry.link3_length, ("A", "P"): geometry.link4_length,
                           ("O", "P"): stroke}.items():
        assert abs(np.hypot(*(pins[p] - pins[q])) - length) < 1e-12
    zz = _lines(ax)["spring_1"]
    assert abs(np.hypot(*(zz[-1] - zz[0])) - exact) < 1e-12
    plt.close(ax.figure)


def test_zigzag_runs_from_end_to_end():
    a, b = np.array([0.01, 0.02]), np.array([0.05, -0.01])
    zz = mp.zigzag(a, b, coils=5, amplitude=0.002)
    assert zz.shape == (13, 2)
    np.testing.assert_array_equal(zz[0], a)
    np.testing.assert_array_equal(zz[-1], b)
    u = (b - a) / np.hypot(*(b - a))
    offsets = (zz - a) @ np.array([-u[1], u[0]])
    np.testing.assert_allclose(np.abs(offsets[2:-2]), 0.002, atol=1e-15)
    np.testing.assert_allclose(offsets[[0, 1, -2, -1]], 0.0, atol=1e-15)


def test_the_gif_has_its_frames_and_size(result, other, tmp_path):
    path = tmp_path / "m.gif"
    written = mp.animate_mechanism([result, other], ["Table 1", "other"], path, frames=12,
                                   fps=5, dpi=50)
    assert written == path
    with Image.open(path) as image:
        assert image.n_frames == 12
        assert image.size == (round(7.2 * 50), round(4.8 * 50))
        assert image.info["duration"] == 200
        image.seek(0)
        first = np.asarray(image.convert("RGB"))
        image.seek(6)
        middle = np.asarray(image.convert("RGB"))
    assert np.mean(np.any(first != middle, axis=-1)) > 0.005  # the mechanism moves
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.gif"]  # no temporary file left


def test_the_gif_is_written_completely_or_not_at_all(result, tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(Image.Image, "save", broken)
    with pytest.raises(OSError, match="disk full"):
        mp.animate_mechanism([result], ["x"], tmp_path / "m.gif", frames=3, dpi=30)
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(DesignError, match="frames"):
        mp.animate_mechanism([result], ["x"], tmp_path / "m.gif", frames=1)
    with pytest.raises(DesignError, match="simulation results"):
        mp.animate_mechanism([Design()], ["x"], tmp_path / "m.gif")  # type: ignore[list-item]


def test_atomic_path_keeps_the_suffix_and_cleans_up(tmp_path):
    target = tmp_path / "a.gif"
    with atomic_path(target) as tmp:
        assert tmp.parent == tmp_path and tmp.suffix == ".gif" and tmp != target
        tmp.write_bytes(b"x")
    assert target.read_bytes() == b"x"
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_bytes(b"y")
        raise RuntimeError
    assert target.read_bytes() == b"x" and sorted(tmp_path.iterdir()) == [target]


def test_transmission_angle_curve_is_the_task_s(result):
    k = result.motion.kinematics
    ax = mp.plot_transmission_angle(result)
    (line,) = [line for line in ax.get_lines() if line.get_gid() == "transmission_angle"]
    x, y = (np.asarray(v) for v in line.get_data())
    np.testing.assert_allclose(x[:-1], 100.0 * result.gait.gait_cycle)
    np.testing.assert_array_equal(y[:-1], np.rad2deg(transmission_angle(k.geometry, k.stroke)))
    # independently: the angle at P between P-O and P-A from the joint positions (vectors,
    # not the law of cosines)
    to_o, to_a = k.joint_o - k.joint_p, k.joint_a - k.joint_p
    mu = np.rad2deg(np.arctan2(np.abs(to_o[:, 0] * to_a[:, 1] - to_o[:, 1] * to_a[:, 0]),
                               np.sum(to_o * to_a, axis=1)))
    np.testing.assert_allclose(y[:-1], np.minimum(mu, 180.0 - mu), atol=1e-9)


def test_transmission_ratio_is_a_finite_difference_of_the_ankle_angle(result):
    k = result.motion.kinematics
    g = k.geometry
    ax = mp.plot_transmission_ratio(result)
    (line,) = [line for line in ax.get_lines() if line.get_gid() == "transmission_ratio"]
    y = np.asarray(line.get_data()[1])[:-1]
    h = 1e-6
    s = k.stroke

    def angle(x):
        return ankle_angle_from_stroke(g, x)

    # second order everywhere: central inside, one-sided at the ends of the stroke range
    central = (s - h >= g.stroke_min) & (s + h <= g.stroke_max)
    difference = np.empty_like(s)
    difference[central] = (angle(s[central] + h) - angle(s[central] - h)) / (2 * h)
    top = ~central & (s + h > g.stroke_max)
    difference[top] = (3 * angle(s[top]) - 4 * angle(s[top] - h) + angle(s[top] - 2 * h)) / (2 * h)
    bottom = ~central & ~top
    difference[bottom] = (-3 * angle(s[bottom]) + 4 * angle(s[bottom] + h)
                          - angle(s[bottom] + 2 * h)) / (2 * h)
    assert top.any()  # the seed profile reaches stroke_max: the one-sided case is exercised
    np.testing.assert_allclose(y, difference, rtol=1e-6)
    fig = mp.plot_transmission(result)
    assert len([a for a in fig.axes if a.get_lines()]) == 2


def test_simulate_writes_the_pictures(tmp_path):
    out = tmp_path / "sim"
    run = CliRunner().invoke(main, ["simulate", "--spring", "3-4", "--stiffness", "1000",
                                    "--out", str(out)])
    assert run.exit_code == 0, run.output
    for name in ("mechanism.png", "mechanism.svg", "transmission.png", "transmission.svg",
                 "mechanism.gif"):
        assert (out / name).stat().st_size > 0, name
        assert f"wrote {out / name}" in run.output
    with Image.open(out / "mechanism.gif") as image:
        assert image.n_frames == 40
    assert (out / "mechanism.gif").stat().st_size < 3_000_000
    # every file is one ankleopt writes, so a folder from an earlier version may be replaced
    for entry in out.iterdir():
        if entry.name != ".ankleopt-output":
            assert any(fnmatch.fnmatchcase(entry.name, p) for p in OUTPUT_NAMES), entry.name
    assert json.loads((out / ".ankleopt-output").read_text())["written_by"] == "ankleopt"
