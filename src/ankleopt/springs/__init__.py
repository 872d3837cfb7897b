"""Passive springs between any two links (seed Eq. 4-5, §3.2-3.3), exact and fast.

A spring joins a body-fixed point on one link to a body-fixed point on another. Its length is
computed exactly from the two points (default: the links' midpoints, as the seed's Eq. 5
implies). Three kinds of force law (:class:`SpringMode`), each acting both ways or in
compression or tension only (+ force = tension):

- **linear**: ``F = k (l - l0)`` (seed Eq. 4);
- **clutched**: a linear spring held by a clutch, engaged over a window ``[engage, release)`` of
  the gait cycle (fractions, wrapping around 1 allowed); at engagement the clutch fixes the rest
  length to the spring's length then, ``F = k (l - l_engage)`` while engaged and 0 while
  released; the energy still stored at release is lost (:meth:`Spring.dissipated_energy`);
- **nonlinear**: a monotone power law ``F = k d_ref sign(d) |d / d_ref|^p`` of the deflection
  ``d = l - l0``, ``p`` in [0.5, 3] (p < 1 softening, p > 1 hardening, p = 1 linear exactly)
  and ``k`` the secant stiffness at the reference deflection ``d_ref``.

Link names: ``link1`` (fixed in the shank), ``link2``, ``link3`` (the foot), ``link4``. Pairs
are written ``"3-4"``; ``"shank-foot"`` is ``"1-3"``.

A massless spring adds to the actuator force exactly ``F dl/d(stroke)`` whatever the other loads
and whatever sets ``F`` (virtual work of a force pair along the spring), so very many designs
are evaluated at once from a few per-sample basis functions: ``l^2 = W(design) @ G(samples)``
(:class:`SpringBasis`).

The per-sample laws (the weights ``W``, the force law, the clutch's window and the share
``F dl/d(stroke)``) are written once, as :func:`basis_weights`, :func:`force_law`,
:func:`power_factor`, :func:`clutch_window`, :func:`in_window` and :func:`spring_law`: plain
Python on numpy arrays, and compiled for scalars when called from numba code (the optimiser's
kernel, :mod:`ankleopt.optimize.kernel`).

The package: :mod:`~ankleopt.springs.laws` (the per-sample laws, written once for numpy and
numba), :mod:`~ankleopt.springs.spring` (:class:`Spring`), :mod:`~ankleopt.springs.basis` (the
exact length over the stroke, the fast path's basis, the loads). Every name is importable
from here.
"""

from ankleopt.springs.basis import (
    SPRING_HARDWARE_FACTOR,
    SPRING_SPECIFIC_ENERGY,
    SpringBasis,
    seed_spring_length,
    spring_length,
    spring_loads,
    spring_mass_estimate,
)
from ankleopt.springs.laws import (
    CLUTCHED_KIND,
    DEFAULT_REFERENCE_DEFLECTION,
    LINEAR_KIND,
    LINKS,
    MAX_EXPONENT,
    MAX_REFERENCE_DEFLECTION,
    MIN_EXPONENT,
    MIN_LENGTH,
    NONLINEAR_KIND,
    PAIR_ALIASES,
    POWER_RATIO_FLOOR,
    SEED_PAIRS,
    SQUARED_LENGTH_FLOOR,
    SpringMode,
    SpringState,
    acting_stretch,
    basis_weights,
    clutch_engagement,
    clutch_window,
    force_law,
    in_window,
    length_and_slope,
    parse_pair,
    power_factor,
    spring_energy,
    spring_force,
    spring_law,
    spring_share,
    spring_state,
    stored_energy,
)
from ankleopt.springs.spring import (
    Spring,
    link_midpoint,
)

__all__ = [
    "CLUTCHED_KIND",
    "DEFAULT_REFERENCE_DEFLECTION",
    "LINEAR_KIND",
    "LINKS",
    "MAX_EXPONENT",
    "MAX_REFERENCE_DEFLECTION",
    "MIN_EXPONENT",
    "MIN_LENGTH",
    "NONLINEAR_KIND",
    "PAIR_ALIASES",
    "POWER_RATIO_FLOOR",
    "SEED_PAIRS",
    "SPRING_HARDWARE_FACTOR",
    "SPRING_SPECIFIC_ENERGY",
    "SQUARED_LENGTH_FLOOR",
    "Spring",
    "SpringBasis",
    "SpringMode",
    "SpringState",
    "acting_stretch",
    "basis_weights",
    "clutch_engagement",
    "clutch_window",
    "force_law",
    "in_window",
    "length_and_slope",
    "link_midpoint",
    "parse_pair",
    "power_factor",
    "seed_spring_length",
    "spring_energy",
    "spring_force",
    "spring_law",
    "spring_length",
    "spring_loads",
    "spring_mass_estimate",
    "spring_share",
    "spring_state",
    "stored_energy",
]
