"""The linkage's transmission over the gait cycle: the transmission angle at P and
d(ankle angle)/d(stroke), stance and the gait events marked."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ankleopt.kinematics import ankle_angle_rate
from ankleopt.report.plots.common import (
    close_cycle,
    gait_axis,
    legend_outside,
    mark_gait_phases,
    new_figure,
)
from ankleopt.simulation import SimulationResult
from ankleopt.task import TaskLimits, stroke_average_transmission_ratio, transmission_angle


def plot_transmission_angle(result: SimulationResult, ax: Axes | None = None, *,
                            limits: TaskLimits | None = None) -> Axes:
    """The transmission angle at P (screw against link 4, :func:`ankleopt.task.
    transmission_angle`) over the gait cycle [deg], the task's minimum drawn, stance marked."""
    k = result.motion.kinematics
    limits = limits or TaskLimits()
    if ax is None:
        _, axes = new_figure(1, 1, height=2.8)
        ax = axes[0, 0]
    x, mu = close_cycle(100.0 * result.gait.gait_cycle,
                        np.rad2deg(transmission_angle(k.geometry, k.stroke)))
    (line,) = ax.plot(x, mu, color="tab:blue", lw=1.6, label="transmission angle at P")
    line.set_gid("transmission_angle")
    ax.axhline(math.degrees(limits.min_transmission_angle), color="tab:red", lw=1.0, ls="--",
               label=f"task minimum {math.degrees(limits.min_transmission_angle):g} deg")
    mark_gait_phases(ax, result.gait, label=True)
    ax.set_ylabel("transmission angle [deg]")
    gait_axis(ax)
    ax.set_title("Transmission angle (screw P-O against link 4 P-A)", fontsize=9)
    legend_outside(ax)
    return ax


def plot_transmission_ratio(result: SimulationResult, ax: Axes | None = None) -> Axes:
    """d(ankle angle)/d(stroke) [rad/m] over the gait cycle
    (:func:`ankleopt.kinematics.ankle_angle_rate`), its stroke average drawn, stance marked."""
    k = result.motion.kinematics
    if ax is None:
        _, axes = new_figure(1, 1, height=2.8)
        ax = axes[0, 0]
    x, rate = close_cycle(100.0 * result.gait.gait_cycle, ankle_angle_rate(k.geometry, k.stroke))
    (line,) = ax.plot(x, rate, color="tab:green", lw=1.6, label=r"d$\theta$/ds (ankle/stroke)")
    line.set_gid("transmission_ratio")
    average = stroke_average_transmission_ratio(k.geometry)
    ax.axhline(average, color="0.4", lw=1.0, ls="--",
               label=f"stroke average {average:.2f} rad/m")
    mark_gait_phases(ax, result.gait, label=False)
    ax.set_ylabel("d(ankle angle)/d(stroke) [rad/m]")
    gait_axis(ax)
    ax.set_title("Transmission ratio: ankle angle per stroke", fontsize=9)
    legend_outside(ax)
    return ax


def plot_transmission(result: SimulationResult) -> Figure:
    """Both transmission panels, over the gait cycle: :func:`plot_transmission_angle` above,
    :func:`plot_transmission_ratio` below."""
    fig, axes = new_figure(2, 1, height=4.8)
    plot_transmission_angle(result, axes[0, 0])
    axes[0, 0].set_xlabel("")
    plot_transmission_ratio(result, axes[1, 0])
    return fig


__all__ = ["plot_transmission", "plot_transmission_angle", "plot_transmission_ratio"]
