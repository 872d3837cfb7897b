"""Figures. Plots consume results; they never compute physics.

A one-panel plot is ``plot_x(result, ax=None) -> Axes``: it draws on ``ax`` (a new figure when
``None``), so it can be a panel of a figure of your own. A plot of several panels that belong
together (seed Fig. 6, the motor's view, the comparison, the gait cycle) returns its
``Figure``. :func:`~ankleopt.report.plots.common.save_figure` writes either.

matplotlib is imported here (and only here), so importing :mod:`ankleopt` or running
``ankleopt --help`` stays fast.
"""


import importlib as _importlib
from pathlib import Path as _Path
from typing import Any as _Any

#: The subpackage's modules, reachable as attributes (imported on first use: figures pull in
#: matplotlib, which ``import ankleopt`` and ``ankleopt --help`` do not need).
_MODULES = frozenset(p.stem for p in _Path(__file__).parent.iterdir()
                     if (p.suffix == ".py" and not p.name.startswith("_"))
                     or (p / "__init__.py").exists())


def __getattr__(name: str) -> _Any:
    if name in _MODULES:
        return _importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
