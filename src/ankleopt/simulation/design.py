"""The design: everything a simulation uses (geometry, gait, stroke, loads, springs, drive)."""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from ankleopt.drive import (
    Drive,
)
from ankleopt.dynamics import (
    GRAVITY,
)
from ankleopt.errors import DesignError
from ankleopt.geometry import LinkageGeometry
from ankleopt.inertia import BodyInertia, ChainInertia, LegSegments
from ankleopt.io.quantities import format_number
from ankleopt.springs import Spring

if TYPE_CHECKING:  # imported where used, to keep importing this module light
    from ankleopt.gait import GaitCycle
    from ankleopt.stroke import StrokeProfile

Array = NDArray[np.float64]



class LoadMode(StrEnum):
    """How the foot is loaded.

    ``FREE_SWING``: gravity and inertia only, the seed's setting (it applies no ground force).
    ``STANCE``: plus the gait data's ground reaction force and ankle moment as a wrench on the
    foot about the prosthetic ankle reference point.
    """

    FREE_SWING = "free-swing"
    STANCE = "stance"


@dataclass(frozen=True, kw_only=True)
class GaitSource:
    """Where the gait cycle comes from: the arguments of :func:`ankleopt.gait.load_gait`.

    The same options as the design file's ``[gait]`` section and ``ankleopt gait``'s flags.

    Parameters
    ----------
    path, forces, moments
        The data files: ``path=None`` is the bundled OpenSim subject01 trial; an OpenSim IK
        ``.mot`` with its GRF ``.mot`` (``forces``) and ID ``.sto`` (``moments``); or one CSV.
    side
        ``"right"`` or ``"left"``.
    cycle
        Which complete cycle, from 0; ``"all"`` for every cycle (:meth:`load_cycles`;
        :meth:`load`, one cycle for :func:`simulate`, refuses it).
    samples, cutoff_frequency, force_threshold
        Grid size; the angles' low-pass [Hz] (None: load_gait's 8 Hz); the events' vertical
        force threshold [N].
    body_mass, height
        [kg], [m], the subject's; None: what the files state, else (body mass) the design's
        ``body_mass`` (:class:`Design` passes it as ``fallback_body_mass``). A body mass that
        differs from the files' scales the loads to it.
    floor_height
        [m], the floor's height for a centre of pressure given without one; None: 0 m.
    pelvis_tilt
        [rad], a constant pelvis tilt for data without one; None: level. Both defaults are
        reported in the cycle's notes.
    fallback_body_mass
        [kg], the body mass when neither ``body_mass`` nor the files give one; set by
        :class:`Design` from its ``body_mass``.
    spelling
        How messages name the options: ``"python"`` (``forces=``), ``"cli"`` (``--forces``),
        ``"design"`` (``[gait] forces_file``; set by the design-file reader).
    """

    path: str | None = None
    forces: str | None = None
    moments: str | None = None
    side: Literal["right", "left"] = "right"
    cycle: int | Literal["all"] = 0
    samples: int = 1000
    cutoff_frequency: float | None = None
    force_threshold: float = 20.0
    body_mass: float | None = None
    height: float | None = None
    floor_height: float | None = None
    pelvis_tilt: float | None = None
    fallback_body_mass: float | None = field(default=None, compare=False, repr=False)
    spelling: Literal["python", "cli", "design"] = field(default="python", compare=False,
                                                         repr=False)

    def _arguments(self) -> dict[str, Any]:
        kwargs: dict[str, Any] = {
            "side": self.side, "forces": self.forces, "moments": self.moments,
            "samples": self.samples, "force_threshold": self.force_threshold,
            "body_mass": self.body_mass, "height": self.height,
            "floor_height": self.floor_height, "pelvis_tilt": self.pelvis_tilt,
            "default_body_mass": self.fallback_body_mass, "spelling": self.spelling}
        if self.cutoff_frequency is not None:
            kwargs["cutoff_frequency"] = self.cutoff_frequency
        return kwargs

    def load_cycles(self) -> tuple[GaitCycle, ...]:
        """Every cycle :attr:`cycle` selects (one for a number, all for ``"all"``)."""
        from ankleopt.gait import load_gait_cycles

        return load_gait_cycles(self.path, cycle=self.cycle, **self._arguments())

    def load(self) -> GaitCycle:
        """Load the gait cycle (one: ``cycle = "all"`` is an error naming how many there are).

        Raises
        ------
        DesignError
            For ``cycle = "all"``: a simulation runs one cycle.
        """
        if self.cycle == "all":
            count = len(self.load_cycles())
            shown = {"python": "cycle='all'", "cli": "--cycle all",
                     "design": "[gait] cycle = 'all'"}[self.spelling]
            raise DesignError(
                f"{shown} selects every cycle of the trial ({count} here), but a simulation "
                f"runs one: give a cycle number from 0 to {count - 1}")
        from ankleopt.gait import load_gait

        return load_gait(self.path, cycle=int(self.cycle), **self._arguments())


@dataclass(frozen=True, kw_only=True)
class StrokeSpec:
    """How the actuator stroke is driven over the cycle.

    ``profile``: ``"seed"`` (one smooth opening and closing timed from the gait events),
    ``"track"`` (follow the data's ankle angle plus ``ankle_offset`` [rad] as far as the stroke
    range allows) or ``"file"`` (column ``column`` of ``file``).

    The other fields are the named, bounded parameters of the seed and tracking profiles
    (:data:`ankleopt.stroke.TRAJECTORY_PARAMETERS`: units, limits, optimiser bounds; the
    defaults are the profiles' own): seed: ``heel_strike_level`` [-], ``dwell_end_fraction``,
    ``peak_delay_fraction`` (after the data's peak stance dorsiflexion),
    ``minimum_delay_fraction`` (after toe-off), ``return_fraction`` [cycle fractions]; both:
    ``long_margin`` (from ``stroke_max``) and ``short_margin`` (from ``stroke_min``) [m];
    track: ``ankle_offset``, ``saturation_width`` and the amplitudes of three harmonics of the
    stride added to the data's ankle angle, ``ankle_cos1`` ... ``ankle_sin3`` [rad]. See
    :func:`ankleopt.stroke.trajectory_variables` and :func:`ankleopt.stroke.spec_with`.
    """

    profile: Literal["seed", "track", "file"] = "seed"
    file: str | None = None
    column: str = "stroke"
    ankle_offset: float = 0.0
    heel_strike_level: float = 0.9
    dwell_end_fraction: float = 0.05
    peak_delay_fraction: float = 0.0
    minimum_delay_fraction: float = 0.03  # ankleopt.stroke.DEFAULT_MINIMUM_DELAY
    return_fraction: float = 0.9
    long_margin: float = 0.0
    short_margin: float = 0.0
    saturation_width: float = math.radians(2.0)  # ankleopt.stroke.DEFAULT_SATURATION_WIDTH
    ankle_cos1: float = 0.0
    ankle_sin1: float = 0.0
    ankle_cos2: float = 0.0
    ankle_sin2: float = 0.0
    ankle_cos3: float = 0.0
    ankle_sin3: float = 0.0

    def __post_init__(self) -> None:
        from ankleopt.stroke import check_trajectory_parameters

        if self.profile not in ("seed", "track", "file"):
            raise DesignError(f"stroke profile {self.profile!r} is not one of 'seed', 'track', "
                              f"'file'")
        if self.profile == "file" and not self.file:
            raise DesignError("stroke profile 'file' needs a file")
        check_trajectory_parameters(self)

    def build(self, gait: GaitCycle, geometry: LinkageGeometry) -> StrokeProfile:
        """The :class:`~ankleopt.stroke.StrokeProfile` on the gait's grid."""
        from ankleopt import stroke as profiles

        if self.profile != "file":
            return profiles.parametric_profile(self, gait, geometry)
        assert self.file is not None  # __post_init__ refuses profile "file" without a file
        return profiles.stroke_profile_from_file(self.file, gait, geometry, column=self.column)


@dataclass(frozen=True, kw_only=True)
class Design:
    """Everything a simulation uses. Every field has a stated default.

    Parameters
    ----------
    geometry
        The linkage (seed Table 1).
    gait
        The gait cycle's source (bundled subject01 right cycle).
    stroke
        The stroke profile (``seed``).
    load_mode
        :class:`LoadMode` (``STANCE``).
    body_mass, height
        [kg], [m]; ``None`` = the gait data's. Loads are scaled to ``body_mass``.
    segments
        Thigh and shank lengths; ``None`` = Winter's fractions of ``height``.
    inertia_overrides
        Bodies whose inertial parameters replace the defaults (``ChainInertia.default``).
    ankle_reference_point
        The prosthetic ankle reference point on link 3, in link 3's frame [m]; ``None`` = the
        midpoint of link 3 (assumption). The ground wrench is applied about it.
    rod_pivot
        The body the actuator rod is pinned to at P (``link3``; does not change the force).
    springs
        Springs between links (none).
    drive
        Ball screw, reduction and motor (``Drive()``: maxon EC-4pole 30 defaults).
    gravity
        [m/s^2].
    """

    geometry: LinkageGeometry = field(default_factory=LinkageGeometry)
    gait: GaitSource = field(default_factory=GaitSource)
    stroke: StrokeSpec = field(default_factory=StrokeSpec)
    load_mode: LoadMode = LoadMode.STANCE
    body_mass: float | None = None
    height: float | None = None
    segments: LegSegments | None = None
    inertia_overrides: Mapping[str, BodyInertia] = field(default_factory=dict)
    ankle_reference_point: tuple[float, float] | None = None
    rod_pivot: Literal["link3", "link4"] = "link3"
    springs: tuple[Spring, ...] = ()
    drive: Drive = field(default_factory=Drive)
    gravity: float = GRAVITY

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "load_mode", LoadMode(self.load_mode))
        except ValueError:
            raise DesignError(f"load_mode {self.load_mode!r} is not one of "
                              f"{[m.value for m in LoadMode]}") from None
        object.__setattr__(self, "springs", tuple(self.springs))
        object.__setattr__(self, "inertia_overrides", dict(self.inertia_overrides))
        unknown = set(self.inertia_overrides) - set(ChainInertia.BODIES)
        if unknown:
            raise DesignError(f"inertia overrides for unknown bodies {sorted(unknown)}; the "
                              f"bodies are {ChainInertia.BODIES}")
        if self.rod_pivot not in ("link3", "link4"):
            raise DesignError(f"rod_pivot must be 'link3' or 'link4', got {self.rod_pivot!r}")
        for name, low, high in (("body_mass", 10.0, 300.0), ("height", 0.5, 2.5)):
            value = getattr(self, name)
            if value is not None and math.isnan(value):
                raise DesignError(f"{name} is NaN; give a number within [{low:g}, {high:g}]")
            if value is not None and not (math.isfinite(value) and low <= value <= high):
                raise DesignError(f"{name} must be within [{low:g}, {high:g}], got "
                                  f"{format_number(value)}")
        if not isinstance(self.gait, GaitSource):
            raise DesignError(f"gait must be a GaitSource, got {type(self.gait).__name__}")
        if self.gait.fallback_body_mass != self.body_mass:  # the data's mass if they have none
            object.__setattr__(self, "gait", replace(self.gait,
                                                     fallback_body_mass=self.body_mass))
        for spring in self.springs:
            if not isinstance(spring, Spring):
                raise DesignError(f"springs must be Spring objects, got {spring!r} (e.g. "
                                  f"Spring(pair='3-4', stiffness=1000.0))")
        if self.segments is not None and not isinstance(self.segments, LegSegments):
            raise DesignError(f"segments must be a LegSegments, got {self.segments!r}")
        if self.ankle_reference_point is not None:
            point = tuple(self.ankle_reference_point)
            if len(point) != 2 or not all(
                    isinstance(v, numbers.Real) and not isinstance(v, bool)
                    and math.isfinite(v) and abs(v) <= 0.3 for v in point):
                raise DesignError(f"ankle_reference_point must be (x, y) in link 3's frame, "
                                  f"each within [-0.3, 0.3] m, got {self.ankle_reference_point!r}")
            object.__setattr__(self, "ankle_reference_point", (float(point[0]), float(point[1])))
        if not (math.isfinite(self.gravity) and 0.0 <= self.gravity <= 30.0):
            raise DesignError(f"gravity must be within [0, 30] m/s^2, got "
                              f"{format_number(self.gravity)}")

    def with_springs(self, *springs: Spring) -> Design:
        """A copy with these springs instead of the current ones."""
        from dataclasses import replace

        return replace(self, springs=tuple(springs))

    def reference_point(self) -> tuple[float, float]:
        """The ankle reference point in link 3's frame, default resolved [m]."""
        if self.ankle_reference_point is not None:
            return self.ankle_reference_point
        return (self.geometry.link3_length / 2.0, 0.0)


