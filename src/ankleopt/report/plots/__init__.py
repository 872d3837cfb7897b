"""Figures. Plots consume results; they never compute physics.

A one-panel plot is ``plot_x(result, ax=None) -> Axes``: it draws on ``ax`` (a new figure when
``None``), so it can be a panel of a figure of your own. A plot of several panels that belong
together (seed Fig. 6, the motor's view, the comparison, the gait cycle) returns its
``Figure``. :func:`~ankleopt.report.plots.common.save_figure` writes either.

matplotlib is imported here (and only here), so importing :mod:`ankleopt` or running
``ankleopt --help`` stays fast.
"""

from ankleopt._lazy import lazy_modules as _lazy_modules

#: The subpackage's modules, reachable as attributes (imported on first use).
__getattr__ = _lazy_modules(__name__, __file__)
