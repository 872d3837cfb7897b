"""Pictures of the mechanism: the linkage drawn to scale, compared, animated; its transmission.

The drawing is to scale in millimetres, with equal axes, in one of two frames with the origin
at O (the pivot of link 2 and the screw housing on the shank):

- ``"shank"`` (default): the shank frame, the shank vertical, forward to the right and up the
  shank upward. It is the mechanism frame M of ``docs/conventions.md`` turned by 180 deg;
  the gait's loads are turned into it.
- ``"world"``: the world orientation (forward to the right, up is up), the shank tilted by its
  world angle at that instant; still with O at the origin (the model's hip is fixed, so the
  mechanism's world position is not a place on a floor).

A design or a geometry without a simulation has no shank angle: both frames then draw the
shank vertical.

What is drawn: links 1-4 and the pins O, A, B, P; the ball screw O-P (its housing at O); the
shank above O up to its distal end (the mechanism offset H_MS) and beyond; a foot outline fixed
to link 3 (:data:`FOOT_OUTLINE`, schematic: the model's foot has no shape, only its inertia);
each spring as a zigzag between its attachment points; and, from a stance-mode simulation,
the ground reaction force as an arrow whose head is the prosthetic ankle reference point on
link 3 — the point where the model applies it, together with a couple (minus the data's ankle
moment), whose value the panel prints. The arrow is to a stated scale, ``force_scale`` N per
mm of arrow. The data's centre of pressure is not drawn: the model's hip is fixed, so its foot
has no floor to stand on.

Plots consume results; they compute no physics: the points come from the kinematics
(:class:`~ankleopt.kinematics.KinematicsResult`), the springs' attachments from
:meth:`~ankleopt.springs.Spring.attachments`, the loads from the simulation result.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch

from ankleopt.errors import DesignError
from ankleopt.geometry import LinkageGeometry
from ankleopt.io.atomic import atomic_path
from ankleopt.kinematics import KinematicsResult
from ankleopt.report.plots.common import STYLE, legend_outside, new_figure
from ankleopt.report.plots.mechanism_poses import (
    FOOT_OUTLINE,
    Array,
    Drawable,
    DrawingFrame,
    DrawnSpring,
    MechanismPoses,
    key_instants,
    mechanism_poses,
)
from ankleopt.report.plots.transmission import (
    plot_transmission,
    plot_transmission_angle,
    plot_transmission_ratio,
)
from ankleopt.simulation import Design, SimulationResult

#: Default arrow scale of the ground reaction force [N per mm of arrow].
FORCE_SCALE_N_PER_MM = 10.0

_MM = 1e3
_COLOURS = {"link1": "0.25", "link2": "tab:blue", "link3": "tab:red", "link4": "tab:green",
            "screw": "tab:orange", "foot": "0.45", "shank": "0.6",
            "ground_force": "tab:brown", "pins": "k"}
_NAMES = {"link1": "link 1 O-A (shank)", "link2": "link 2 O-B", "link3": "link 3 B-P (foot)",
          "link4": "link 4 A-P", "screw": "ball screw O-P", "shank": "shank (to H_MS and up)",
          "foot": "foot outline (schematic)"}
_STYLES = ("solid", "ghost")
_SPRING_COLOURS = ("tab:purple", "tab:pink", "tab:olive", "tab:cyan")


# --------------------------------------------------------------------------------------------
# drawing one pose; updating it (the animation)
# --------------------------------------------------------------------------------------------


def zigzag(end_a: Array, end_b: Array, *, coils: int = 6, amplitude: float = 0.003,
           lead: float = 0.15) -> Array:
    """A spring's zigzag between two points (2,) [m]: straight leads of ``lead`` of the length
    at each end, ``coils`` full zigzags of half-width ``amplitude`` [m] between. The first
    and last points are the ends exactly; returns (2 coils + 3, 2)."""
    a, b = np.asarray(end_a, dtype=float), np.asarray(end_b, dtype=float)
    d = b - a
    length = float(np.hypot(*d))
    t = np.concatenate([[0.0, lead], np.linspace(lead, 1.0 - lead, 2 * coils + 1)[1:-1],
                        [1.0 - lead, 1.0]])
    side = np.zeros_like(t)
    side[2:-2] = np.where(np.arange(2 * coils - 1) % 2 == 0, 1.0, -1.0)
    normal = np.array([-d[1], d[0]]) / length if length > 0 else np.zeros(2)
    points = a + t[:, None] * d + (amplitude * side)[:, None] * normal
    points[0], points[-1] = a, b
    return np.asarray(points)


@dataclass
class _Artists:
    """The artists of one drawn pose, updated in place by the animation."""

    lines: dict[str, Line2D]
    pin_labels: dict[str, Any]
    arrow: FancyArrowPatch | None
    title: Any
    heading: str
    force_scale: float

    def moving(self) -> list[Any]:
        """Every artist a new sample moves, in drawing order."""
        out = [*self.lines.values(), *self.pin_labels.values()]
        out += [a for a in (self.arrow, self.title) if a is not None]
        return sorted(out, key=lambda a: a.get_zorder())


def _segment(poses: MechanismPoses, i: int, *names: str) -> tuple[Array, Array]:
    xy = np.array([poses.points[name][i] for name in names]) * _MM
    return xy[:, 0], xy[:, 1]


def _line_data(poses: MechanismPoses, i: int) -> dict[str, tuple[Array, Array]]:
    """The (x, y) data [mm] of every line of the drawing at sample i."""
    data = {"link1": _segment(poses, i, "O", "A"), "link2": _segment(poses, i, "O", "B"),
            "link3": _segment(poses, i, "B", "P"), "link4": _segment(poses, i, "A", "P"),
            "screw": _segment(poses, i, "O", "P"),
            "screw_housing": _segment(poses, i, "O", "housing"),
            "shank": _segment(poses, i, "O", "shank_end", "shank_top"),
            "pins": _segment(poses, i, "O", "A", "B", "P")}
    foot = np.vstack([poses.foot[i], poses.foot[i][:1]]) * _MM
    data["foot"] = (foot[:, 0], foot[:, 1])
    for j, spring in enumerate(poses.springs):
        zz = zigzag(spring.end_a[i], spring.end_b[i]) * _MM
        data[f"spring_{j + 1}"] = (zz[:, 0], zz[:, 1])
    return data


def _info_text(poses: MechanismPoses, i: int) -> str:
    """The numbers of sample i: stroke, ankle angle, screw force; ground force and couple;
    spring forces (two or three lines)."""
    first = (f"stroke {poses.stroke[i] * _MM:.1f} mm, ankle "
             f"{math.degrees(poses.ankle_angle[i]):+.1f} deg")
    if poses.actuator_force is not None:
        first += f", screw {poses.actuator_force[i]:+.0f} N"
    lines = [first]
    if poses.ground_force is not None and poses.ground_couple is not None:
        lines.append(f"ground force {np.hypot(*poses.ground_force[i]):.0f} N, couple "
                     f"{poses.ground_couple[i]:+.1f} N m")
    springs = [f"spring {s.label} {s.force[i]:+.1f} N" for s in poses.springs
               if s.force is not None]
    if springs:
        lines.append(", ".join(springs))
    return "\n".join(lines)


def _title(heading: str, poses: MechanismPoses, i: int) -> str:
    when = _instant_title(poses, i, None) if poses.gait_cycle is not None else ""
    return "\n".join(part for part in (heading, when, _info_text(poses, i)) if part)


def _arrow_ends(poses: MechanismPoses, i: int, scale: float) -> tuple[Array, Array]:
    assert poses.ground_force is not None
    head = poses.reference_point[i] * _MM
    tail = head - poses.ground_force[i] / scale
    return tail, head


def _draw(ax: Axes, poses: MechanismPoses, i: int, *, style: str, label: str | None,
          force_scale: float, legend: bool = True, heading: str | None = None) -> _Artists:
    """Draw sample i on ax; a solid drawing's title is ``heading`` (default ``label``), the
    instant and its numbers."""
    if style not in _STYLES:
        raise DesignError(f"style must be one of {_STYLES}, got {style!r}")
    ghost = style == "ghost"
    alpha = 0.45 if ghost else 1.0
    widths = {"link1": 4.0, "link2": 3.0, "link3": 3.0, "link4": 3.0, "screw": 1.6,
              "screw_housing": 5.0, "shank": 6.0, "foot": 1.0}
    data = _line_data(poses, i)
    lines: dict[str, Line2D] = {}
    for name, (x, y) in data.items():
        if name == "pins":
            continue
        if name.startswith("spring"):  # one colour per spring
            colour = _SPRING_COLOURS[(int(name.split("_")[1]) - 1) % len(_SPRING_COLOURS)]
        else:
            colour = _COLOURS["screw" if name.startswith("screw") else name]
        width = widths.get(name, 1.4) * (0.5 if ghost else 1.0)
        text = None if ghost else _NAMES.get(name)
        if name.startswith("spring") and not ghost:
            spring = poses.springs[int(name.split("_")[1]) - 1]
            text = f"spring {spring.label} (zigzag)"
        (line,) = ax.plot(x, y, color=colour, lw=width, alpha=alpha * (0.5 if name in (
            "shank", "screw_housing") else 1.0), ls="--" if ghost else "-",
            solid_capstyle="round", label=text, zorder=2 if name != "shank" else 1)
        line.set_gid(name)
        lines[name] = line
    x, y = data["pins"]
    (pins,) = ax.plot(x, y, "o", color="k", ms=3.5 if ghost else 4.5, alpha=alpha, zorder=4,
                      label=None if ghost else "pins O, A, B, P")
    pins.set_gid("pins")
    lines["pins"] = pins
    if ghost:  # one legend entry for the whole faded design
        lines["link1"].set_label(f"{label or 'other'} (dashed)")
    labels = {}
    for name, px, py in zip("OABP", x, y, strict=True):
        labels[name] = ax.annotate(name, (px, py), textcoords="offset points", xytext=(5, 4),
                                   fontsize=8 if ghost else 10, fontweight="bold",
                                   alpha=alpha, zorder=5)
    arrow = None
    if poses.ground_force is not None:
        tail, head = _arrow_ends(poses, i, force_scale)
        arrow = FancyArrowPatch(tuple(tail), tuple(head), arrowstyle="-|>", mutation_scale=12,
                                color=_COLOURS["ground_force"], lw=1.8, alpha=alpha, zorder=3,
                                label=None if ghost else
                                f"ground force at the ankle reference point "
                                f"(1 mm = {force_scale:g} N)")
        arrow.set_gid("ground_force")
        ax.add_patch(arrow)
    title = None
    heading = (label or "") if heading is None else heading
    if not ghost:
        title = ax.set_title(_title(heading, poses, i), fontsize=7)
    if legend and not ghost:
        legend_outside(ax)
    return _Artists(lines, labels, arrow, title, heading, force_scale)


def _update(artists: _Artists, poses: MechanismPoses, i: int) -> None:
    for name, (x, y) in _line_data(poses, i).items():
        artists.lines[name].set_data(x, y)
    pins = np.column_stack(artists.lines["pins"].get_data())
    for name, (px, py) in zip("OABP", pins, strict=True):
        artists.pin_labels[name].xy = (px, py)
    if artists.arrow is not None:
        tail, head = _arrow_ends(poses, i, artists.force_scale)
        artists.arrow.set_positions(tuple(tail), tuple(head))
    if artists.title is not None:
        artists.title.set_text(_title(artists.heading, poses, i))


def _axes_labels(ax: Axes, frame: str, shank_known: bool) -> None:
    if frame == "world" and shank_known:
        ax.set_xlabel("world x, forward, from O [mm]")
        ax.set_ylabel("world y, up, from O [mm]")
    else:
        ax.set_xlabel("shank frame x, forward, from O [mm]")
        ax.set_ylabel("shank frame y, up the shank, from O [mm]")


def _set_limits(ax: Axes, bounds: tuple[float, float, float, float], pad: float = 0.012
                ) -> None:
    x0, x1, y0, y1 = bounds
    ax.set_xlim((x0 - pad) * _MM, (x1 + pad) * _MM)
    ax.set_ylim((y0 - pad) * _MM, (y1 + pad) * _MM)
    ax.set_aspect("equal", adjustable="box")


def _union(bounds: Sequence[tuple[float, float, float, float]]
           ) -> tuple[float, float, float, float]:
    b = np.array(bounds)
    return float(b[:, 0].min()), float(b[:, 1].max()), float(b[:, 2].min()), float(b[:, 3].max())


def _range_bounds(drawable: Drawable, poses: MechanismPoses, frame: DrawingFrame,
                  force_scale: float) -> tuple[float, float, float, float]:
    """Limits that fit the whole motion: a simulation's cycle, a design's stroke range."""
    if isinstance(drawable, Design | LinkageGeometry):
        g = poses.geometry
        sweep = mechanism_poses(drawable, frame=frame,
                                stroke=np.linspace(g.stroke_min, g.stroke_max, 9))
        return _union([sweep.bounds(force_scale), poses.bounds(force_scale)])
    return poses.bounds(force_scale)


def _instant_title(poses: MechanismPoses, i: int, label: str | None) -> str:
    head = f"{label}: " if label else ""
    if poses.gait_cycle is None:
        return f"{head}stroke {poses.stroke[i] * _MM:.1f} mm"
    phase = "stance" if poses.stance is not None and poses.stance[i] else "swing"
    return f"{head}{100.0 * poses.gait_cycle[i]:.1f} % of the gait cycle ({phase})"


def plot_mechanism(drawable: Drawable, *, sample: int | float | None = None,
                   stroke: float | None = None, ax: Axes | None = None,
                   label: str | None = None, style: str = "solid",
                   frame: DrawingFrame = "shank",
                   force_scale: float = FORCE_SCALE_N_PER_MM, legend: bool = True) -> Axes:
    """The linkage drawn to scale [mm] at one instant, pins named, screw, springs, foot and
    the ground force (module docstring).

    Parameters
    ----------
    drawable
        A simulation result, a design, a geometry or a kinematics solution.
    sample
        For a simulation or kinematics: a sample index, or a gait fraction in [0, 1] (nearest
        sample), or ``None`` (the sample of largest |actuator force|; sample 0 of kinematics).
    stroke
        For a design or a geometry: the stroke to draw [m] (default mid-range).
    ax
        Axes to draw on (a new figure when ``None``).
    label
        The design's name, in the title (and the legend entry of a ``"ghost"``).
    style
        ``"solid"`` or ``"ghost"`` (thin, dashed, faded: a second design over a first one).
    frame
        ``"shank"`` (default) or ``"world"``.
    force_scale
        Ground-force arrow scale [N per mm of arrow], > 0.
    legend
        Draw the legend beside the axes (solid style only).

    Returns
    -------
    Axes
        The lines carry gids: ``link1`` … ``link4``, ``screw``, ``screw_housing``, ``shank``,
        ``foot``, ``spring_1`` …, ``pins`` (O, A, B, P in this order); the arrow ``ground_force``.

    Raises
    ------
    DesignError
        For a bad sample, stroke, frame, style or force scale.
    """
    if not (math.isfinite(force_scale) and force_scale > 0):
        raise DesignError(f"force_scale must be > 0 N per mm, got {force_scale!r}")
    if isinstance(drawable, SimulationResult | KinematicsResult):
        poses = mechanism_poses(drawable, frame=frame)
        i = poses.index(sample)
    else:
        if sample is not None:
            raise DesignError("sample needs a simulation result or kinematics; give a design "
                              "or geometry a stroke= [m] instead")
        poses = mechanism_poses(drawable, frame=frame, stroke=stroke)
        i = 0
    if ax is None:
        _, axes = new_figure(1, 1, width=6.4, height=4.2)
        ax = axes[0, 0]
    _draw(ax, poses, i, style=style, label=label, force_scale=force_scale, legend=legend)
    if style == "solid":
        _set_limits(ax, _range_bounds(drawable, poses, frame, force_scale))
        _axes_labels(ax, frame, isinstance(drawable, SimulationResult))
    return ax


# --------------------------------------------------------------------------------------------
# several instants, several designs, the animation
# --------------------------------------------------------------------------------------------



def plot_mechanism_instants(result: SimulationResult, instants: Mapping[str, int] | None = None,
                            *, frame: DrawingFrame = "shank",
                            force_scale: float = FORCE_SCALE_N_PER_MM,
                            label: str | None = None) -> Figure:
    """The mechanism of one simulation at a few instants (default :func:`key_instants`), one
    panel each, all to the same scale; the legend below."""
    instants = dict(instants) if instants is not None else key_instants(result)
    poses = mechanism_poses(result, frame=frame)
    fig, axes = new_figure(1, len(instants), width=2.9 * len(instants) + 0.4, height=4.4,
                           sharex=False)
    bounds = poses.bounds(force_scale)
    for ax, (name, i) in zip(axes[0], instants.items(), strict=True):
        _draw(ax, poses, i, style="solid", label=label, force_scale=force_scale, legend=False,
              heading=name)
        _set_limits(ax, bounds)
        _axes_labels(ax, frame, True)
        if ax is not axes[0, 0]:
            ax.set_ylabel("")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=7, frameon=False)
    fig.suptitle(f"{label + ': ' if label else ''}the mechanism to scale at four instants "
                 f"({frame} frame)", fontsize=9)
    return fig


def _check_labels(results: Sequence[Drawable], labels: Sequence[str]) -> None:
    if len(results) == 0:
        raise DesignError("give at least one design to draw")
    if len(labels) != len(results):
        raise DesignError(f"{len(labels)} labels for {len(results)} designs: give one each")


def plot_mechanism_comparison(results: Sequence[Drawable], labels: Sequence[str], *,
                              sample: int | float | None = None,
                              stroke: float | None = None, overlay: bool = False,
                              frame: DrawingFrame = "shank",
                              force_scale: float = FORCE_SCALE_N_PER_MM) -> Figure:
    """Several designs to the same scale, side by side (or overlaid, the first solid, the
    others dashed and faded), at the same instant.

    Parameters
    ----------
    results
        Simulation results, designs, geometries or kinematics solutions (may be mixed).
    labels
        One name each (e.g. ``["Table 1", "optimum"]``).
    sample
        For simulations: an index or a gait fraction; ``None`` = the gait fraction of the
        first simulation's largest |actuator force|, used for all (the same instant).
    stroke
        For designs and geometries: the stroke [m] (default each one's mid-range).
    overlay
        One panel with all designs (O, the shank pivot, in common) instead of one each.
    frame, force_scale
        As :func:`plot_mechanism`.
    """
    _check_labels(results, labels)
    simulated = [r for r in results if isinstance(r, SimulationResult)]
    if sample is None and simulated:
        first = mechanism_poses(simulated[0], frame=frame)
        sample = float(first.gait_cycle[first.index(None)]) if first.gait_cycle is not None \
            else None
    panels = 1 if overlay else len(results)
    fig, axes = new_figure(1, panels, width=max(3.4 * panels + 1.6, 7.5), height=4.6,
                           sharex=False)
    bounds = []
    title = None
    for j, (drawable, label) in enumerate(zip(results, labels, strict=True)):
        ax = axes[0, 0 if overlay else j]
        timed = isinstance(drawable, SimulationResult | KinematicsResult)
        poses = mechanism_poses(drawable, frame=frame, stroke=None if timed else stroke)
        at = sample if isinstance(drawable, SimulationResult) else (
            sample if isinstance(sample, int) and timed else None)
        i = poses.index(at) if timed else 0
        style = "ghost" if overlay and j > 0 else "solid"
        drawn = _draw(ax, poses, i, style=style, label=label, force_scale=force_scale,
                      legend=False)
        if style == "solid":
            title = drawn.title
        elif title is not None:  # the faded design's numbers under the first one's
            numbers = _info_text(poses, i).replace("\n", "; ")
            title.set_text(f"{title.get_text()}\n{label} (dashed): {numbers}")
        bounds.append(_range_bounds(drawable, poses, frame, force_scale))
        if style == "solid":
            _axes_labels(ax, frame, isinstance(drawable, SimulationResult))
    for ax in axes[0]:
        _set_limits(ax, _union(bounds))
    handles, names = [], []
    for ax in axes[0]:
        for h, n in zip(*ax.get_legend_handles_labels(), strict=True):
            if n not in names:
                handles.append(h)
                names.append(n)
    fig.legend(handles, names, loc="outside lower center", ncol=4, fontsize=7, frameon=False)
    fig.suptitle(" against ".join(labels) + f", to the same scale ({frame} frame)", fontsize=9)
    return fig


def animate_mechanism(results: Sequence[SimulationResult], labels: Sequence[str],
                      path: str | Path, *, frames: int = 40, fps: int = 10,
                      frame: DrawingFrame = "shank", force_scale: float = FORCE_SCALE_N_PER_MM,
                      dpi: int = 80) -> Path:
    """Write an animated GIF of one or more simulated designs over the gait cycle, one panel
    each, to the same scale, with the screw, the springs and the ground force, and the gait
    percentage in the title. Written atomically (a temporary file beside ``path``, renamed).

    Parameters
    ----------
    results
        Simulation results (each drawn at the sample nearest each frame's gait fraction).
    labels
        One name each.
    path
        The GIF to write.
    frames
        Frames over one cycle, 2-200, at gait fractions ``j / frames``.
    fps
        Frames per second, 1-50.
    frame, force_scale
        As :func:`plot_mechanism`.
    dpi
        Resolution, 30-200 (the figure is 3.6 in wide per panel, at least 5 in, and 4.8 in
        high).

    Returns
    -------
    Path
        ``path``.
    """
    from PIL import Image

    _check_labels(results, labels)
    for name, value, low, high in (("frames", frames, 2, 200), ("fps", fps, 1, 50),
                                   ("dpi", dpi, 30, 200)):
        if not (isinstance(value, int) and low <= value <= high):
            raise DesignError(f"{name} must be an integer within [{low}, {high}], got {value!r}")
    for r in results:
        if not isinstance(r, SimulationResult):
            raise DesignError(f"animate_mechanism needs simulation results, got "
                              f"{type(r).__name__}")
    poses = [mechanism_poses(r, frame=frame) for r in results]
    fractions = np.arange(frames) / frames
    indices = [[p.index(float(f)) for f in fractions] for p in poses]
    with plt.rc_context(STYLE):
        fig, axes = new_figure(1, len(results), width=max(3.6 * len(results), 5.0),
                               height=4.8, sharex=False)
        bounds = _union([p.bounds(force_scale) for p in poses])
        drawn = []
        for ax, p, label, idx in zip(axes[0], poses, labels, indices, strict=True):
            drawn.append(_draw(ax, p, idx[0], style="solid", label=label,
                               force_scale=force_scale, legend=False))
            _set_limits(ax, bounds)
            _axes_labels(ax, frame, True)
        handles, names = axes[0, 0].get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncol=2 if len(results) == 1
                   else 3, fontsize=6, frameon=False)
        title = fig.suptitle("gait cycle 00.0 % (stance)", fontsize=9)  # room for the text

        def update(j: int) -> None:
            for artists, p, idx in zip(drawn, poses, indices, strict=True):
                _update(artists, p, idx[j])
            stance = poses[0].stance
            phase = "stance" if stance is not None and stance[indices[0][j]] else "swing"
            title.set_text(f"gait cycle {100.0 * fractions[j]:.1f} % ({phase})")

        fig.set_dpi(dpi)
        fig.canvas.draw()  # lay the figure out once, then keep it: the frames only move lines
        fig.set_layout_engine("none")
        moving = [a for artists in drawn for a in artists.moving()] + [title]
        for artist in moving:
            artist.set_animated(True)
        fig.canvas.draw()  # everything that does not move
        canvas: Any = fig.canvas
        background = canvas.copy_from_bbox(fig.bbox)
        images: list[Image.Image] = []
        for j in range(frames):
            canvas.restore_region(background)
            update(j)
            for artist in moving:
                fig.draw_artist(artist)
            rgb = Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy())
            # one palette for all frames (from the first), no dithering: steady colours and
            # a small file
            palette = images[0] if images else rgb.quantize(colors=96, dither=Image.Dither.NONE)
            images.append(palette if not j else rgb.quantize(palette=palette,
                                                             dither=Image.Dither.NONE))
        with atomic_path(path) as tmp:
            images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                           duration=round(1000 / fps), loop=0)
        plt.close(fig)
    return Path(path)


__all__ = [
    "FOOT_OUTLINE",
    "FORCE_SCALE_N_PER_MM",
    "Drawable",
    "DrawingFrame",
    "DrawnSpring",
    "MechanismPoses",
    "animate_mechanism",
    "key_instants",
    "mechanism_poses",
    "plot_mechanism",
    "plot_mechanism_comparison",
    "plot_mechanism_instants",
    "plot_transmission",
    "plot_transmission_angle",
    "plot_transmission_ratio",
    "zigzag",
]
