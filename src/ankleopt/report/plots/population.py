"""Figures of ``ankleopt population``: each metric's distribution over the cycles, per case,
and the metrics against walking speed. They draw a :class:`~ankleopt.population.
PopulationResult`; they compute nothing."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ankleopt.population import RATINGS, PopulationResult
from ankleopt.report.plots.common import new_figure

#: (metric, axis label with its unit), the distributions figure's panels.
PANELS = (
    ("electrical_energy_per_stride_J", "electrical energy per stride [J]"),
    ("electrical_energy_per_stride_no_regeneration_J",
     "electrical energy per stride,\nno regeneration [J]"),
    ("peak_abs_actuator_force_N", "peak |actuator force| [N]"),
    ("peak_actuator_power_W", "peak actuator power [W]"),
    ("peak_electrical_power_W", "peak electrical power [W]"),
    ("min_rating_margin_pct", "smallest rating margin [%]"),
)

CASE_LABELS = {"design": "design", "no_spring": "no spring", "seed": "seed spring"}
CASE_COLOURS = {"design": "tab:blue", "no_spring": "0.45", "seed": "tab:orange"}


def _distribution(ax: Axes, result: PopulationResult, metric: str, label: str) -> None:
    data = [np.array([v for v in result.values(metric, c) if math.isfinite(v)])
            for c in result.cases]
    positions = np.arange(1, len(result.cases) + 1)
    shown = [d if d.size else np.array([np.nan]) for d in data]
    if all(d.size >= 5 for d in data):  # enough cycles for a violin to mean something
        parts = ax.violinplot(shown, positions=positions, showextrema=False)
        bodies: Any = parts["bodies"]
        for body, case in zip(bodies, result.cases, strict=True):
            body.set_facecolor(CASE_COLOURS[case])
            body.set_alpha(0.35)
    ax.boxplot(shown, positions=positions, widths=0.25,
               medianprops={"color": "k"}, showfliers=False)
    rng = np.random.default_rng(0)  # fixed jitter: the same figure every run
    for x, d, case in zip(positions, data, result.cases, strict=True):
        ax.scatter(x + rng.uniform(-0.08, 0.08, d.size), d, s=9,
                   color=CASE_COLOURS[case], zorder=3, lw=0)
    ax.set_xticks(positions, [CASE_LABELS.get(c, c) for c in result.cases])
    ax.set_ylabel(label)
    if metric.endswith("margin_pct"):
        ax.axhline(0.0, color="tab:red", lw=0.8, ls="--")


def plot_distributions(result: PopulationResult) -> Figure:
    """Energy per stride (with the design's regeneration and with none), peak actuator force
    and power, peak electrical power and the smallest rating margin over every cycle: a box
    (quartiles, whiskers 1.5 IQR) per case, a violin when there are at least five cycles,
    every cycle a dot."""
    fig, axes = new_figure(2, 3, width=10.0, height=5.6, sharex=False)
    for ax, (metric, label) in zip(axes.flat, PANELS, strict=True):
        _distribution(ax, result, metric, label)
    n = len(result.trial_set.cycles)
    fig.suptitle(f"{n} cycle(s) of {result.trial_set.source}, "
                 f"{result.design.load_mode.value} mode")
    return fig


def plot_margins(result: PopulationResult) -> Figure:
    """Every rating's margin [%] over every cycle, per case (below 0: the rating exceeded)."""
    fig, axes = new_figure(1, len(RATINGS), width=9.5, height=3.2, sharex=False)
    for ax, name in zip(axes.flat, RATINGS, strict=True):
        _distribution(ax, result, f"{name}_margin_pct", f"{name.replace('_', ' ')} margin [%]")
        ax.tick_params(axis="x", labelrotation=30)
    return fig


def plot_speed(result: PopulationResult) -> Figure | None:
    """Energy per stride and per metre, peak force and peak electrical power against the
    walking speed [m/s], per case; None when no cycle has a speed."""
    if not any(c.speed is not None for c in result.trial_set.cycles):
        return None
    fig, axes = new_figure(2, 2, width=7.5, height=5.2, sharex=True)
    panels = (("electrical_energy_per_stride_J", "electrical energy per stride [J]"),
              ("electrical_energy_per_metre_J_per_m", "electrical energy per metre [J/m]"),
              ("peak_abs_actuator_force_N", "peak |actuator force| [N]"),
              ("peak_electrical_power_W", "peak electrical power [W]"))
    for ax, (metric, label) in zip(axes.flat, panels, strict=True):
        for case in result.cases:
            rows = [r for r in result.case_rows(case) if math.isfinite(r["speed_m_s"])]
            rows.sort(key=lambda r: r["speed_m_s"])
            ax.plot([r["speed_m_s"] for r in rows], [r[metric] for r in rows], "o-",
                    color=CASE_COLOURS[case], label=CASE_LABELS.get(case, case), ms=4)
        ax.set_ylabel(label)
    for ax in axes[-1]:
        ax.set_xlabel("walking speed [m/s]")
    axes[0, 0].legend(frameon=False)
    return fig
