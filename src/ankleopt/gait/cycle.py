"""The gait cycle: one cycle of walking on a uniform grid, in SI, and its events.

:class:`GaitCycle` is what every later stage reads: the joint angles with their exactly
consistent velocities and accelerations (one :class:`~ankleopt.gait.signals.PeriodicSignal`
each), the ground reaction force, the centre of pressure and the ankle moment, stance, the
events, and where it all came from, on a uniform grid from heel strike, endpoint excluded
(``time[k] = k * period / n``). :func:`ankleopt.gait.load_gait` builds one from a trial.

Events
    Heel strike and toe-off are the instants the vertical force crosses ``force_threshold``
    (default 20 N, :data:`DEFAULT_FORCE_THRESHOLD`, as in the data README), found by
    :func:`detect_gait_events` by linear interpolation between the 600 Hz samples. For the
    bundled trial: heel strike 0.6182 s, toe-off 1.4086 s (64.1 % of the cycle), next heel
    strike 1.8522 s; the left foot's toe-off and heel strike inside the cycle are at 13.8 % and
    50.8 %. (The data README's 0.6183 s, 1.4100 s, 1.8533 s and 50.9 % are the first samples
    past the threshold; the interpolated crossings lie up to one 600 Hz sample earlier.)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ankleopt.errors import GaitDataError
from ankleopt.gait.signals import PeriodicSignal, cycle_grid
from ankleopt.io.opensim import Side

__all__ = [
    "ANGLE_NAMES",
    "DEFAULT_CUTOFF_FREQUENCY",
    "DEFAULT_FORCE_THRESHOLD",
    "GaitCycle",
    "GaitEvents",
    "detect_gait_events",
]

#: Default low-pass cut-off of the joint angles [Hz]; measured in :mod:`ankleopt.gait.loading`.
DEFAULT_CUTOFF_FREQUENCY = 8.0
#: Default vertical-force threshold of the gait events [N] (the data README's choice).
DEFAULT_FORCE_THRESHOLD = 20.0

#: The joint angles of a gait cycle, each with ``_velocity`` and ``_acceleration``.
ANGLE_NAMES = ("hip_flexion", "knee_flexion", "ankle_angle")
_LOAD_NAMES = ("grf_x", "grf_y", "ankle_moment")


# --------------------------------------------------------------------------------------------
# The gait cycle
# --------------------------------------------------------------------------------------------


def _frozen_array(value: ArrayLike, shape: tuple[int, ...], name: str) -> NDArray[Any]:
    array = np.array(value, copy=True)
    if array.shape != shape:
        raise GaitDataError(f"GaitCycle.{name} must have shape {shape}, got {array.shape}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, kw_only=True, eq=False)
class GaitCycle:
    """One gait cycle on a uniform grid, SI, 0 at heel strike, endpoint excluded.

    Attributes
    ----------
    time : numpy.ndarray
        (n,) cycle time ``k * period / n`` [s].
    period : float
        Stride time, heel strike to the next heel strike of the same foot [s].
    gait_cycle : numpy.ndarray
        (n,) cycle fraction ``time / period`` (0-1).
    hip_flexion, knee_flexion, ankle_angle : numpy.ndarray
        (n,) joint angles [rad]: hip + flexion, knee + flexion (minus OpenSim's
        ``knee_angle``), ankle + dorsiflexion (``docs/conventions.md``).
    hip_flexion_velocity, knee_flexion_velocity, ankle_angle_velocity : numpy.ndarray
        (n,) [rad/s], from :attr:`signals`.
    hip_flexion_acceleration, knee_flexion_acceleration, ankle_angle_acceleration : ndarray
        (n,) [rad/s^2], from :attr:`signals`.
    signals : Mapping[str, PeriodicSignal]
        The three angles as periodic signals in cycle time (time origin 0) [rad].
    ankle_moment : numpy.ndarray
        (n,) internal ankle joint moment [N m], + dorsiflexor (OpenSim's sign).
    ground_reaction_force : numpy.ndarray
        (n, 2) ground reaction force on the foot [N], x forward, y up.
    centre_of_pressure : numpy.ndarray or None
        (n, 2) point of application of ``ground_reaction_force`` in the lab frame [m]; NaN
        outside stance.
    stance : numpy.ndarray
        (n,) bool, True from heel strike to toe-off.
    toe_off_fraction : float
        Toe-off as a cycle fraction (0-1).
    opposite_toe_off_fraction, opposite_heel_strike_fraction : float or None
        The other foot's toe-off and heel strike inside this cycle (0-1), when known.
    body_mass : float
        [kg], > 0.
    height : float or None
        [m].
    side : {"right", "left"}
        The leg the angles and loads belong to.
    heel_strike_time : float
        The cycle's heel strike in the source file's time [s].
    cutoff_frequency : float
        Low-pass cut-off of the angles [Hz].
    force_threshold : float
        Vertical-force threshold of the events [N].
    source : str
        Human-readable description of the files, the cycle and the side.
    periodicity_mismatch : Mapping[str, float]
        End-to-start mismatch of the source cycle per quantity, in its SI unit: the angles'
        linear drift removed before fitting [rad]; for ``grf_x``, ``grf_y`` [N] and
        ``ankle_moment`` [N m] the jump that the periodic grid leaves at 100 %.
    notes : tuple of str
        Every default or derivation used where the data were silent (a level pelvis, the
        centre of pressure on the floor, a moment computed from the centre of pressure, loads
        scaled to another body mass, a stride ended with the record, ...), one sentence each.
        Empty for the bundled trial.
    body_mass_source : str
        Where :attr:`body_mass` comes from (the file, the caller, the design).
    """

    time: NDArray[np.float64]
    period: float
    gait_cycle: NDArray[np.float64]
    hip_flexion: NDArray[np.float64]
    hip_flexion_velocity: NDArray[np.float64]
    hip_flexion_acceleration: NDArray[np.float64]
    knee_flexion: NDArray[np.float64]
    knee_flexion_velocity: NDArray[np.float64]
    knee_flexion_acceleration: NDArray[np.float64]
    ankle_angle: NDArray[np.float64]
    ankle_angle_velocity: NDArray[np.float64]
    ankle_angle_acceleration: NDArray[np.float64]
    signals: Mapping[str, PeriodicSignal]
    ankle_moment: NDArray[np.float64]
    ground_reaction_force: NDArray[np.float64]
    centre_of_pressure: NDArray[np.float64] | None
    stance: NDArray[np.bool_]
    toe_off_fraction: float
    opposite_toe_off_fraction: float | None = None
    opposite_heel_strike_fraction: float | None = None
    body_mass: float
    height: float | None = None
    side: Side = "right"
    heel_strike_time: float = 0.0
    cutoff_frequency: float = DEFAULT_CUTOFF_FREQUENCY
    force_threshold: float = DEFAULT_FORCE_THRESHOLD
    source: str = ""
    periodicity_mismatch: Mapping[str, float] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    body_mass_source: str = ""

    def __post_init__(self) -> None:
        n = int(np.shape(self.time)[0]) if np.ndim(self.time) == 1 else -1
        if n < 3:
            raise GaitDataError(f"GaitCycle.time must be 1-D with >= 3 samples, got shape "
                                f"{np.shape(self.time)}")
        if not (math.isfinite(self.period) and self.period > 0.0):
            raise GaitDataError(f"GaitCycle.period must be finite and > 0 s, got {self.period}")
        if not (math.isfinite(self.body_mass) and self.body_mass > 0.0):
            raise GaitDataError(f"body_mass must be finite and > 0 kg, got {self.body_mass}")
        if self.height is not None and not (math.isfinite(self.height) and self.height > 0.0):
            raise GaitDataError(f"height must be finite and > 0 m or None, got {self.height}")
        if self.side not in ("right", "left"):
            raise GaitDataError(f"side must be 'right' or 'left', got {self.side!r}")
        if not 0.0 < self.toe_off_fraction < 1.0:
            raise GaitDataError(
                f"toe_off_fraction must lie in (0, 1), got {self.toe_off_fraction}")
        for name in ("time", "gait_cycle", "ankle_moment", *ANGLE_NAMES,
                     *(f"{a}_velocity" for a in ANGLE_NAMES),
                     *(f"{a}_acceleration" for a in ANGLE_NAMES)):
            object.__setattr__(self, name, _frozen_array(getattr(self, name), (n,), name))
        object.__setattr__(self, "ground_reaction_force",
                           _frozen_array(self.ground_reaction_force, (n, 2),
                                         "ground_reaction_force"))
        object.__setattr__(self, "stance",
                           _frozen_array(np.asarray(self.stance, dtype=bool), (n,), "stance"))
        if self.centre_of_pressure is not None:
            object.__setattr__(self, "centre_of_pressure", _frozen_array(
                self.centre_of_pressure, (n, 2), "centre_of_pressure"))
        expected = cycle_grid(self.period, n)
        if not np.allclose(self.time, expected, rtol=0.0, atol=1e-9 * self.period):
            raise GaitDataError("GaitCycle.time must be k * period / n (uniform, 0 at heel "
                                "strike, endpoint excluded)")
        missing = [a for a in ANGLE_NAMES if a not in self.signals]
        if missing:
            raise GaitDataError(f"GaitCycle.signals lacks {missing}")
        object.__setattr__(self, "signals", MappingProxyType(dict(self.signals)))
        object.__setattr__(self, "periodicity_mismatch",
                           MappingProxyType(dict(self.periodicity_mismatch)))
        object.__setattr__(self, "notes", tuple(str(n) for n in self.notes))

    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]:
        """Pickle as the constructor's arguments (the read-only mappings as plain dicts), so a
        cycle can be sent to another process (a Dask worker) and rebuilt there, checked."""
        state = {f.name: getattr(self, f.name) for f in fields(self)}
        state["signals"] = dict(self.signals)
        state["periodicity_mismatch"] = dict(self.periodicity_mismatch)
        return _rebuild_gait_cycle, (state,)

    @property
    def samples(self) -> int:
        """Number of grid samples ``n``."""
        return int(self.time.size)

    def thigh_angle(self, derivative: int = 0) -> NDArray[np.float64]:
        """World angle of the thigh, ``pelvis_tilt + hip_flexion``, on the grid [rad], and its
        first or second time derivative [rad/s], [rad/s^2].

        OpenSim's ``hip_flexion`` is measured from the pelvis, and the ground reaction force
        is in the world (ground) frame, so the thigh's angle in the world adds the pelvis
        tilt. ``signals["pelvis_tilt"]`` is present when the data have a ``pelvis_tilt``
        column; without it the pelvis is taken as level (the angle is ``hip_flexion``).
        """
        names = ["hip_flexion"] + (["pelvis_tilt"] if "pelvis_tilt" in self.signals else [])
        angle = np.zeros(self.samples)
        for name in names:
            angle = angle + self.signals[name].evaluate(self.time, derivative)
        return angle

    @property
    def toe_off_time(self) -> float:
        """Toe-off in cycle time [s]."""
        return self.toe_off_fraction * self.period

    def scaled(self, *, body_mass: float | None = None,
               period: float | None = None) -> GaitCycle:
        """This cycle for another body mass and/or stride time.

        Parameters
        ----------
        body_mass : float, optional
            [kg]. The ground reaction force and the ankle moment scale by
            ``body_mass / self.body_mass``; angles and centre of pressure are unchanged.
        period : float, optional
            [s]. The cycle is stretched in time: every quantity keeps its value at each cycle
            fraction, angular velocities scale by ``T / T'`` and accelerations by
            ``(T / T')^2`` exactly (from the stretched signals), and the cut-off frequency by
            ``T / T'`` (same harmonics). The loads are not changed: a real change of walking
            speed would change them, this is a pure time stretch.

        Returns
        -------
        GaitCycle
        """
        changes: dict[str, Any] = {}
        notes = []
        if body_mass is not None:
            if not (math.isfinite(body_mass) and body_mass > 0.0):
                raise GaitDataError(f"body_mass must be finite and > 0 kg, got {body_mass}")
            ratio = body_mass / self.body_mass
            changes.update(body_mass=float(body_mass),
                           ground_reaction_force=self.ground_reaction_force * ratio,
                           ankle_moment=self.ankle_moment * ratio)
            mismatch = dict(changes.get("periodicity_mismatch", self.periodicity_mismatch))
            for name in _LOAD_NAMES:
                if name in mismatch:
                    mismatch[name] *= ratio
            changes["periodicity_mismatch"] = mismatch
            notes.append(f"loads scaled to body mass {body_mass:g} kg "
                         f"(from {self.body_mass:g} kg)")
        if period is not None:
            if not (math.isfinite(period) and period > 0.0):
                raise GaitDataError(f"period must be finite and > 0 s, got {period}")
            time = cycle_grid(period, self.samples)
            signals = {name: s.with_period(period) for name, s in self.signals.items()}
            changes.update(time=time, period=float(period), signals=signals,
                           cutoff_frequency=self.cutoff_frequency * self.period / period)
            for name in ANGLE_NAMES:
                changes[f"{name}_velocity"] = signals[name].evaluate(time, 1)
                changes[f"{name}_acceleration"] = signals[name].evaluate(time, 2)
            notes.append(f"time stretched to period {period:g} s (from {self.period:g} s)")
        if not changes:
            return self
        changes["source"] = self.source + "".join(f"; {n}" for n in notes)
        changes["notes"] = (*self.notes, *notes)
        return replace(self, **changes)

    def resampled(self, samples: int) -> GaitCycle:
        """This cycle on another uniform grid of ``samples`` points.

        The angles and their derivatives are evaluated exactly from :attr:`signals`; the loads
        and the centre of pressure are interpolated linearly (periodically) between the
        current grid points; stance follows from the toe-off fraction.
        """
        time = cycle_grid(self.period, samples)
        fraction = time / self.period
        old = self.gait_cycle

        def periodic(values: NDArray[np.float64]) -> NDArray[np.float64]:
            return np.interp(fraction, old, values, period=1.0)

        stance = fraction < self.toe_off_fraction
        centre = None
        if self.centre_of_pressure is not None:
            valid = np.isfinite(self.centre_of_pressure).all(axis=1)
            centre = np.full((samples, 2), np.nan)
            if valid.any():
                for j in range(2):
                    centre[:, j] = np.interp(fraction, old[valid],
                                             self.centre_of_pressure[valid, j])
            centre[~stance] = np.nan
        changes: dict[str, Any] = dict(
            time=time, gait_cycle=fraction, stance=stance, centre_of_pressure=centre,
            ankle_moment=periodic(self.ankle_moment),
            ground_reaction_force=np.column_stack([periodic(self.ground_reaction_force[:, 0]),
                                                   periodic(self.ground_reaction_force[:, 1])]))
        for name in ANGLE_NAMES:
            signal = self.signals[name]
            changes[name] = signal.evaluate(time)
            changes[f"{name}_velocity"] = signal.evaluate(time, 1)
            changes[f"{name}_acceleration"] = signal.evaluate(time, 2)
        return replace(self, **changes)


# --------------------------------------------------------------------------------------------
# Events
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GaitEvents:
    """Threshold crossings of one foot's vertical force.

    Attributes
    ----------
    heel_strikes : numpy.ndarray
        Times the force rises through the threshold [s].
    toe_offs : numpy.ndarray
        Times it falls through the threshold [s].
    threshold : float
        [N].
    """

    heel_strikes: NDArray[np.float64]
    toe_offs: NDArray[np.float64]
    threshold: float


def _rebuild_gait_cycle(state: dict[str, Any]) -> GaitCycle:
    """A :class:`GaitCycle` from its pickled arguments (:meth:`GaitCycle.__reduce__`)."""
    return GaitCycle(**state)


def detect_gait_events(time: ArrayLike, vertical_force: ArrayLike, threshold: float
                       ) -> GaitEvents:
    """Heel strikes and toe-offs where the vertical force crosses ``threshold``.

    Parameters
    ----------
    time : array_like
        (m,) strictly increasing [s].
    vertical_force : array_like
        (m,) vertical ground reaction force of one foot [N].
    threshold : float
        [N]. A sample is in contact when its force is >= ``threshold``.

    Returns
    -------
    GaitEvents
        Crossing times, linearly interpolated between the two samples that bracket each
        crossing. A record that starts in stance has no heel strike at its start.
    """
    time = np.asarray(time, dtype=float)
    force = np.asarray(vertical_force, dtype=float)
    above = force >= threshold
    rising = np.flatnonzero(~above[:-1] & above[1:]) + 1
    falling = np.flatnonzero(above[:-1] & ~above[1:]) + 1

    def crossing(index: NDArray[np.int64]) -> NDArray[np.float64]:
        f0, f1 = force[index - 1], force[index]
        t0, t1 = time[index - 1], time[index]
        return t0 + (threshold - f0) / (f1 - f0) * (t1 - t0)

    return GaitEvents(heel_strikes=crossing(rising), toe_offs=crossing(falling),
                      threshold=float(threshold))
