"""Spring design optimisation on the exact fast path.

``problem`` (variables, bounds, the fast evaluation), ``kernel`` (the compiled evaluation),
``search`` (differential evolution, NSGA-II, checkpoints), ``objectives`` (the registry),
``runner`` (:func:`optimize_springs`, what ``ankleopt optimize`` runs); ``robust`` and
``robust_runner`` (designs over a trial set, ``optimize --trials``).
Names are loaded on first use, so ``from ankleopt.optimize.objectives import ...`` stays light.
"""

from __future__ import annotations

import importlib
from typing import Any

_LAZY = {
    "OBJECTIVES": "objectives", "OBJECTIVE_NAMES": "objectives", "Objective": "objectives",
    "CONSTRAINTS": "problem", "VARIABLES": "problem", "AttachmentRegion": "problem",
    "NONLINEAR_VARIABLES": "problem", "CLUTCHED_VARIABLES": "problem",
    "CycleData": "problem", "Evaluation": "problem", "Limits": "problem",
    "SpringProblem": "problem", "SpringSlot": "problem", "default_cycles": "problem",
    "OptimizationResult": "search", "PymooAdapter": "search", "optimize_pareto": "search",
    "optimize_single": "search",
    "OptimizeSettings": "runner", "PairRun": "runner", "SpringOptimization": "runner",
    "optimize_springs": "runner", "SEED_REFERENCE": "runner",
    "CoDesignProblem": "codesign", "CoDesignSettings": "codesign",
    "CoDesign": "codesign_runner",
}


#: The subpackage's modules, reachable as attributes.
_MODULES = frozenset({"chain", "checkpoint", "codesign", "codesign_runner", "kernel",
                      "explore", "objectives", "problem", "robust", "robust_runner", "runner",
                      "search"})


def __getattr__(name: str) -> Any:
    if name in _MODULES:
        return importlib.import_module(f"ankleopt.optimize.{name}")
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'ankleopt.optimize' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"ankleopt.optimize.{module}"), name)
    globals()[name] = value
    return value


__all__ = sorted(_LAZY)
