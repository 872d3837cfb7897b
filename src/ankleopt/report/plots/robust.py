"""The figure of a robust design: its spread over the cycles against the single-trial optimum's."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from ankleopt.report.plots.common import new_figure


def plot_spread(panels: Sequence[tuple[str, np.ndarray, np.ndarray]],
                names: tuple[str, str] = ("robust optimum", "single-trial optimum"),
                marks: Sequence[tuple[float, float]] | None = None,
                mark_label: str = "aggregate") -> Figure:
    """One box plot per quantity: the per-cycle values of two designs side by side.

    ``panels``: (axis label with its unit, the first design's values (c,), the second's (c,));
    every cycle is drawn as a point over its box; ``marks``: per panel, each design's
    aggregate, drawn as a diamond.
    """
    fig, axes = new_figure(1, len(panels), width=3.4 * len(panels) + 0.6, height=3.6,
                           sharex=False)
    rng = np.random.default_rng(0)  # a fixed jitter: the same figure every run
    for k, (label, first, second) in enumerate(panels):
        ax = axes[0, k]
        data = [np.asarray(first, dtype=float), np.asarray(second, dtype=float)]
        ax.boxplot(data, widths=0.5, showfliers=False)
        ax.set_xticks([1, 2], [n.replace(" optimum", "\noptimum") for n in names])
        for i, (values, colour) in enumerate(zip(data, ("tab:blue", "tab:orange"),
                                                 strict=True)):
            jitter = rng.uniform(-0.12, 0.12, values.size)
            ax.plot(1 + i + jitter, values, "o", ms=3.0, alpha=0.6, color=colour)
        if marks is not None:
            for i, value in enumerate(marks[k]):
                ax.plot(1 + i, value, "D", ms=7, mfc="none", mec="k",
                        label=mark_label if i == 0 else None)
            ax.legend(loc="best", fontsize=7)
        ax.set_ylabel(label)
    fig.suptitle(f"Per-cycle spread over {len(panels[0][1])} cycles", fontsize=10)
    return fig


__all__ = ["plot_spread"]
