"""The spring laws, each written once: usable on numpy arrays and inside numba code."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any, TypeVar

import numpy as np
from numba.extending import register_jitable
from numpy.typing import ArrayLike, NDArray

from ankleopt.errors import DesignError

Array = NDArray[np.float64]
#: Arguments of the per-sample laws: float arrays from Python, floats from numba code.
Values = TypeVar("Values", NDArray[np.float64], float)


LINKS = ("link1", "link2", "link3", "link4")
PAIR_ALIASES = {"shank-foot": "1-3", "foot-shank": "3-1"}
#: Shortest spring length accepted by :func:`spring_length` [m].
MIN_LENGTH = 1e-3
#: The seed's four placements (§3.3, Fig. 9), in the paper's order.
SEED_PAIRS = ("1-2", "2-3", "3-4", "4-1")
#: Floor of the squared length in :func:`spring_state` [m^2] (keeps ``dl/d(stroke)`` finite).
SQUARED_LENGTH_FLOOR = 1e-18
#: Integer codes of the spring modes in the compiled laws: ``4 * kind + direction`` (bit
#: fields, cheap to take apart per sample); the directions (``code & 3``) are these three, the
#: codes of the linear modes.
LINEAR_CODE, COMPRESSION_ONLY_CODE, TENSION_ONLY_CODE = 0, 1, 2
#: The kinds of force law (``code >> 2``).
LINEAR_KIND, CLUTCHED_KIND, NONLINEAR_KIND = 0, 1, 2
#: Bounds of a nonlinear spring's exponent ``p`` [-].
MIN_EXPONENT, MAX_EXPONENT = 0.5, 3.0
#: A nonlinear spring's default reference deflection ``d_ref`` [m] and its upper bound [m].
DEFAULT_REFERENCE_DEFLECTION, MAX_REFERENCE_DEFLECTION = 0.01, 0.5
#: Floor of ``|d / d_ref|`` in :func:`power_factor` (keeps the law finite at ``d = 0``).
POWER_RATIO_FLOOR = 1e-300


class SpringMode(StrEnum):
    """Which force law a spring follows and which way it acts.

    ``linear`` (acting both ways; the historic name), ``compression-only``, ``tension-only``:
    the linear law. ``clutched...``: the linear law while a clutch holds the spring (its window
    of the cycle). ``nonlinear...``: the power law. See the module docstring.
    """

    LINEAR = "linear"
    COMPRESSION_ONLY = "compression-only"
    TENSION_ONLY = "tension-only"
    CLUTCHED = "clutched"
    CLUTCHED_COMPRESSION_ONLY = "clutched-compression-only"
    CLUTCHED_TENSION_ONLY = "clutched-tension-only"
    NONLINEAR = "nonlinear"
    NONLINEAR_COMPRESSION_ONLY = "nonlinear-compression-only"
    NONLINEAR_TENSION_ONLY = "nonlinear-tension-only"

    @property
    def code(self) -> int:
        """The mode's integer code in the laws (:func:`spring_law`): ``4 * kind + direction``."""
        return _CODES[self.value]

    @property
    def kind(self) -> int:
        """:data:`LINEAR_KIND`, :data:`CLUTCHED_KIND` or :data:`NONLINEAR_KIND`."""
        return self.code >> 2

    @property
    def is_clutched(self) -> bool:
        """A clutched spring (its force depends on its window of the cycle)."""
        return self.kind == CLUTCHED_KIND

    @property
    def is_nonlinear(self) -> bool:
        """A power-law spring."""
        return self.kind == NONLINEAR_KIND


_CODES = {mode.value: 4 * (index // 3) + index % 3 for index, mode in enumerate(SpringMode)}


# ------------------------------------------------------------------------------------------
# the per-sample laws, written once (numpy arrays in Python, scalars in numba code)
# ------------------------------------------------------------------------------------------


@register_jitable(inline="always")
def basis_weights(ax: Values, ay: Values, bx: Values, by: Values) -> tuple[Values | float, ...]:
    """The 8 weights ``W`` of :class:`SpringBasis` for attachment points ``(ax, ay)`` on the
    first link and ``(bx, by)`` on the second, each in its link's frame [m]; arrays (m,) or
    scalars. Returns a tuple of 8 (the second is the constant 1.0)."""
    return (ax * ax + ay * ay + (bx * bx + by * by), 1.0, 2 * bx, 2 * by, -2 * ax, -2 * ay,
            -2 * (ax * bx + ay * by), 2 * (ax * by - ay * bx))


@register_jitable(inline="always")
def acting_stretch(stretch: Values, mode: int) -> Values:
    """The stretch ``l - l0`` [m] a spring of mode code ``mode`` acts on: all of it (acting
    both ways), its negative part (compression-only) or its positive part (tension-only)."""
    direction = mode & 3
    if direction == COMPRESSION_ONLY_CODE:
        return np.minimum(stretch, 0.0)
    if direction == TENSION_ONLY_CODE:
        return np.maximum(stretch, 0.0)
    return stretch


@register_jitable(inline="always")
def length_and_slope(squared: Values, squared_slope: Values) -> tuple[Values, Values]:
    """Length ``l`` [m] and ``dl/d(stroke) = d(l^2)/d(stroke) / (2 l)`` [-] from ``l^2``
    [m^2] and its derivative [m]; ``l^2`` is floored at :data:`SQUARED_LENGTH_FLOOR`."""
    length = np.sqrt(np.maximum(squared, SQUARED_LENGTH_FLOOR))
    return length, 0.5 * squared_slope / length


@register_jitable(inline="always")
def force_law(length: Values, stiffness: Values, free_length: Values,
              mode: int) -> tuple[Values, Values]:
    """Stretch ``l - l0`` [m] and force ``k * acting stretch`` [N, + tension] (seed Eq. 4) of a
    spring of mode code ``mode`` (:attr:`SpringMode.code`) at length ``l`` [m]: the linear law
    (of every kind: :func:`spring_law` adds the clutch and the power law to it)."""
    stretch = length - free_length
    return stretch, stiffness * acting_stretch(stretch, mode)


@register_jitable(inline="always")
def power_factor(acting: Values, exponent: Values, reference: Values) -> Values:
    """``|d / d_ref|^(p - 1)`` [-] for the acting deflection ``d`` [m], exponent ``p`` [-] and
    reference deflection ``d_ref`` [m]: the power law is ``F = k d |d / d_ref|^(p - 1)``
    (``= k d_ref sign(d) |d / d_ref|^p``), exactly linear at ``p = 1`` (the factor is 1.0).
    The ratio is floored at :data:`POWER_RATIO_FLOOR`, so that at ``d = 0`` the factor is
    finite (for ``p >= 0.5``) and the force is 0."""
    return np.maximum(np.abs(acting) / reference, POWER_RATIO_FLOOR) ** (exponent - 1.0)


@register_jitable(inline="always")
def clutch_window(cycle: NDArray[np.float64], engage: Any, release: Any) -> tuple[Any, Any]:
    """The samples a clutch holds: the window ``[engage, release)`` on the grid ``cycle``.

    Parameters
    ----------
    cycle : ndarray
        (n,) the samples' cycle fractions, increasing, within [0, 1).
    engage, release : float or ndarray
        Cycle fractions [-] in [0, 1]; ``release <= engage`` wraps around the end of the
        cycle (``engage == release``: held all cycle, re-engaged at ``engage``).

    Returns
    -------
    start, count : int or ndarray of int
        The first sample at or after ``engage`` (``n`` wraps to 0), where the clutch engages
        and the rest length is taken, and how many samples from it on (cyclically) it holds:
        those before the first sample at or after ``release``. ``count = 0``: it never holds.
    """
    samples = cycle.shape[0]
    first = np.searchsorted(cycle, engage)
    last = np.searchsorted(cycle, release)
    return first % samples, last - first + samples * (release <= engage)


@register_jitable(inline="always")
def in_window(index: Any, start: Any, count: Any, samples: int) -> Any:
    """Whether sample ``index`` lies in the cyclic run of ``count`` samples from ``start`` of
    a grid of ``samples`` (:func:`clutch_window`); bool (arrays broadcast)."""
    end = start + count
    return ((index >= start) & (index < end)) | (index < end - samples)


@register_jitable(inline="always")
def spring_law(length: Values, slope: Values, stiffness: Values, rest_length: Values, mode: int,
               exponent: Values, reference: Values,
               engaged: Any) -> tuple[Values, Values, Values]:
    """The force law of every kind and the spring's share of the actuator force.

    Parameters
    ----------
    length, slope : array_like
        ``l`` [m] and ``dl/d(stroke)`` [-].
    stiffness : array_like
        ``k`` [N/m] (the secant stiffness at ``d_ref`` for a nonlinear spring).
    rest_length : array_like
        ``l0`` [m]; for a clutched spring its length at engagement ``l_engage``.
    mode : int
        :attr:`SpringMode.code`.
    exponent, reference : array_like
        ``p`` [-] and ``d_ref`` [m] of a nonlinear spring (unused by the other kinds).
    engaged : array_like
        1 where a clutched spring's clutch holds it, 0 where not (unused by the other kinds).

    Returns
    -------
    tuple
        ``(stretch [m], force [N, + tension], share force * slope [N])``; a released clutched
        spring has zero stretch and force.
    """
    stretch, force = force_law(length, stiffness, rest_length, mode)
    kind = mode >> 2
    if kind == CLUTCHED_KIND:
        stretch = stretch * engaged
        force = force * engaged
    elif kind == NONLINEAR_KIND:
        force = force * power_factor(acting_stretch(stretch, mode), exponent, reference)
    return stretch, force, force * slope


@register_jitable(inline="always")
def stored_energy(stretch: Values, force: Values, mode: int, exponent: Values) -> Values:
    """The energy a spring stores [J] at stretch ``d`` [m] under its force ``F`` [N] (of
    :func:`spring_law`): ``F d / 2`` on the linear law, ``F d / (p + 1)`` on the power law of
    exponent ``p`` [-] (``= k d_ref^2 |d / d_ref|^(p + 1) / (p + 1)``); zero where a one-way
    spring does not act or a clutch does not hold it (``F = 0`` there)."""
    if mode >> 2 == NONLINEAR_KIND:
        return force * stretch / (exponent + 1.0)
    return 0.5 * force * stretch


@register_jitable(inline="always")
def spring_share(length: Values, slope: Values, stiffness: Values, free_length: Values,
                 mode: int) -> tuple[Values, Values, Values]:
    """The share of the actuator force of a spring on the linear law (:func:`force_law`):
    stretch [m], force [N] and share ``force * dl/d(stroke)`` [N] at length ``l`` [m] with
    ``slope = dl/d(stroke)`` [-]. Every kind: :func:`spring_law`."""
    stretch, force = force_law(length, stiffness, free_length, mode)
    return stretch, force, force * slope


@register_jitable(inline="always")
def spring_state(squared: Values, squared_slope: Values, stiffness: Values,
                 free_length: Values, mode: int) -> tuple[Values, Values, Values, Values, Values]:
    """A spring on the linear law at one sample (or arrays of them) from its squared length
    (every kind: :func:`length_and_slope`, then :func:`spring_law`).

    Parameters
    ----------
    squared, squared_slope : array_like
        ``l^2`` [m^2] and ``d(l^2)/d(stroke)`` [m] (``W @ G`` and ``W @ G'``).
    stiffness, free_length : array_like
        ``k`` [N/m] and ``l0`` [m]; broadcast with ``squared``.
    mode : int
        :attr:`SpringMode.code`.

    Returns
    -------
    tuple
        ``(length [m], dl/d(stroke) [-], stretch l - l0 [m], force [N, + tension], share
        force * dl/d(stroke) [N])``: :func:`length_and_slope`, then :func:`spring_share`.
    """
    length, slope = length_and_slope(squared, squared_slope)
    stretch, force, share = spring_share(length, slope, stiffness, free_length, mode)
    return length, slope, stretch, force, share




def _cycle_grid(cycle: ArrayLike | None, samples: int) -> NDArray[np.float64]:
    """The samples' cycle fractions: ``cycle``, or the uniform grid ``j / n``."""
    if cycle is None:
        return np.arange(samples) / samples
    grid = np.asarray(cycle, dtype=float)
    if grid.shape != (samples,):
        raise DesignError(f"cycle fractions must have shape ({samples},), got {grid.shape}")
    return grid


def clutch_engagement(length: Array, engage: ArrayLike, release: ArrayLike,
                      cycle: ArrayLike | None = None) -> tuple[Array, NDArray[np.bool_]]:
    """A clutched spring's rest length and where its clutch holds it, from its history.

    Parameters
    ----------
    length : ndarray
        (..., n) lengths over the cycle's sample grid [m].
    engage, release : array_like
        Cycle fractions [-]: scalars, or one per history (shape ``length.shape[:-1] + (1,)``).
    cycle : array_like, optional
        (n,) the samples' cycle fractions (default ``j / n``).

    Returns
    -------
    rest_length, engaged
        ``l_engage`` (..., 1) [m], the length at the engaging sample (:func:`clutch_window`),
        and (..., n) bool.
    """
    samples = length.shape[-1]
    grid = _cycle_grid(cycle, samples)
    lead = length.shape[:-1] + (1,)
    e = np.broadcast_to(np.asarray(engage, dtype=float), lead)[..., 0]
    r = np.broadcast_to(np.asarray(release, dtype=float), lead)[..., 0]
    start, count = clutch_window(grid, e, r)
    start, count = np.asarray(start)[..., None], np.asarray(count)[..., None]
    rest = np.take_along_axis(length, np.broadcast_to(start, lead), axis=-1)
    return rest, np.asarray(in_window(np.arange(samples), start, count, samples), dtype=bool)


def _law(length: Array, slope: ArrayLike, stiffness: ArrayLike, free_length: ArrayLike,
         mode: SpringMode, exponent: ArrayLike, reference_deflection: ArrayLike,
         engage: ArrayLike, release: ArrayLike, cycle: ArrayLike | None
         ) -> tuple[Array, Array, Array, NDArray[np.bool_] | None]:
    """:func:`spring_law` on numpy arrays, the clutch's rest length and window resolved."""
    engaged: NDArray[np.bool_] | None = None
    rest = np.asarray(free_length, dtype=float)
    if mode.is_clutched:
        rest, engaged = clutch_engagement(length, engage, release, cycle)
    stretch, force, share = spring_law(length, np.asarray(slope, dtype=float),
                                       np.asarray(stiffness, dtype=float), rest, mode.code,
                                       np.asarray(exponent, dtype=float),
                                       np.asarray(reference_deflection, dtype=float),
                                       1.0 if engaged is None else engaged)
    return np.asarray(stretch), np.asarray(force), np.asarray(share), engaged


def spring_force(length: ArrayLike, stiffness: ArrayLike, free_length: ArrayLike,
                 mode: SpringMode | str = SpringMode.LINEAR, *, exponent: ArrayLike = 1.0,
                 reference_deflection: ArrayLike = DEFAULT_REFERENCE_DEFLECTION,
                 engage: ArrayLike = 0.0, release: ArrayLike = 1.0,
                 cycle: ArrayLike | None = None) -> Array:
    """The force [N, + tension] of :func:`spring_law`: ``k (l - l0)`` (seed Eq. 4), limited to
    one direction by ``mode``, held by a clutch or on the power law.

    ``exponent`` [-] and ``reference_deflection`` [m] are the nonlinear law's; ``engage``,
    ``release`` [-] and ``cycle`` (the samples' cycle fractions, default ``j / n``) the
    clutched law's, whose ``length`` is a history over the cycle (last axis) and which ignores
    ``free_length``.
    """
    _, force, _, _ = _law(np.asarray(length, dtype=float), 0.0, stiffness, free_length,
                          SpringMode(mode), exponent, reference_deflection, engage, release,
                          cycle)
    return force


def spring_energy(length: ArrayLike, stiffness: ArrayLike, free_length: ArrayLike,
                  mode: SpringMode | str = SpringMode.LINEAR, *, exponent: ArrayLike = 1.0,
                  reference_deflection: ArrayLike = DEFAULT_REFERENCE_DEFLECTION,
                  engage: ArrayLike = 0.0, release: ArrayLike = 1.0,
                  cycle: ArrayLike | None = None) -> Array:
    """Stored energy [J] in the acting direction (arguments of :func:`spring_force`):
    ``k d^2 / 2`` on the linear law (``d = l - l0``, or ``l - l_engage`` while a clutch holds
    it), ``F d / (p + 1) = k d_ref^2 |d / d_ref|^(p + 1) / (p + 1)`` on the power law."""
    mode = SpringMode(mode)
    stretch, force, _, _ = _law(np.asarray(length, dtype=float), 0.0, stiffness, free_length,
                                mode, exponent, reference_deflection, engage, release, cycle)
    return np.asarray(stored_energy(stretch, force, mode.code, np.asarray(exponent,
                                                                          dtype=float)))


@dataclass(frozen=True)
class SpringState:
    """Springs over the samples (:meth:`SpringBasis.state`), arrays (m, n) or (n,).

    Attributes
    ----------
    length : ndarray
        [m].
    slope : ndarray
        d(length)/d(stroke) [-].
    stretch : ndarray
        ``l - l0`` [m], + longer than free, whichever way the spring acts (``l - l_engage``
        while a clutch holds the spring, 0 while it does not).
    force : ndarray
        [N], + tension (zero where a one-way spring does not act or a clutch does not hold).
    share : ndarray
        The spring's part of the actuator force, ``force * slope`` [N].
    engaged : ndarray or None
        Where the clutch holds a clutched spring (bool); ``None`` for the other kinds.
    """

    length: Array
    slope: Array
    stretch: Array
    force: Array
    share: Array
    engaged: NDArray[np.bool_] | None = None


def parse_pair(pair: str) -> tuple[str, str]:
    """``"3-4"`` -> ``("link3", "link4")``; ``"shank-foot"`` -> ``("link1", "link3")``.

    Raises
    ------
    DesignError
        For anything but two different link numbers 1-4.
    """
    text = PAIR_ALIASES.get(str(pair).strip().lower(), str(pair).strip())
    parts = text.split("-")
    if (len(parts) != 2 or not all(p in {"1", "2", "3", "4"} for p in parts)
            or parts[0] == parts[1]):
        raise DesignError(f"spring pair {pair!r} is not valid: write two different link "
                          f"numbers 1-4 joined by '-', e.g. '3-4', or 'shank-foot'")
    return f"link{parts[0]}", f"link{parts[1]}"
