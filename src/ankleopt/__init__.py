"""ankleopt: design powered ankle-foot prostheses and their passive springs.

Kinematics and inverse dynamics of the active-alignment ankle prosthesis of LaPre, Umberger &
Sup (2016) over a real gait cycle, and the choice and optimisation of passive springs that cut
the motor's force, power and energy. Everything is SI inside.

The public names below are loaded on first use (PEP 562), so ``import ankleopt`` and
``ankleopt --help`` do not pay for numpy, scipy or matplotlib until they are needed.
"""

from __future__ import annotations

import importlib
from typing import Any

from ankleopt._version import __version__
from ankleopt.errors import (
    AnkleAngleRangeError,
    AnkleoptError,
    AssemblyError,
    DesignError,
    GaitDataError,
    GeometryError,
    OptimizationError,
    StrokeRangeError,
)
from ankleopt.geometry import SEED_BRANCH, AssemblyBranch, LinkageGeometry

#: public name -> module that defines it
_LAZY = {
    "KinematicsResult": "kinematics",
    "solve_kinematics": "kinematics",
    "ankle_angle_from_stroke": "kinematics",
    "ankle_angle_range": "kinematics",
    "stroke_from_ankle_angle": "kinematics",
    "GaitCycle": "gait",
    "load_gait": "gait",
    "Spring": "springs",
    "SpringMode": "springs",
    "Design": "simulation",
    "LoadMode": "simulation",
    "SimulationResult": "simulation",
    "simulate": "simulation",
    "load_design": "design_file",
    "write_design": "design_file",
}


#: subpackages and modules reachable as attributes after ``import ankleopt``
_SUBMODULES = frozenset({
    "io", "geometry", "kinematics", "gait", "stroke", "inertia", "dynamics", "springs", "drive",
    "metrics", "simulation", "design_file", "study", "optimize", "report", "units", "cli",
    "buildability",
})
#: trial sets and populations (``ankleopt population``)
_SUBMODULES = _SUBMODULES | {"trials", "population"}
#: tasks serially or on Dask (``optimize --trials``)
_SUBMODULES = _SUBMODULES | {"parallel"}


def __getattr__(name: str) -> Any:
    if name in _SUBMODULES:
        submodule = importlib.import_module(f".{name}", __name__)
        globals()[name] = submodule
        return submodule
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'ankleopt' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "__version__",
    "AnkleoptError", "GeometryError", "StrokeRangeError", "AnkleAngleRangeError",
    "AssemblyError", "GaitDataError", "DesignError", "OptimizationError",
    "AssemblyBranch", "LinkageGeometry", "SEED_BRANCH",
    *_LAZY,
]
