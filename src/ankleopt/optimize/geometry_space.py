"""The geometry variables of the co-design (``--vary geometry``): names, bounds, decoding.

The variables are fields of :class:`~ankleopt.geometry.LinkageGeometry` (SI): the four link
lengths, ``theta1`` (link 1's angle in the mechanism frame), ``theta3_foot`` (the sole's angle
to link 3: how the foot is bolted on), the mechanism offset (Table 1's H_MS: how far below the
shank segment's end O sits) and the stroke range (``stroke_min``, ``stroke_max``). The
assembly branch stays the base design's. The actuator's pivots are O and P, joints of the
linkage (:mod:`ankleopt.buildability`): they move with the links and have no variables of
their own.

Default bounds are around the base design (Table 1 by default), **assumptions**: each length
and the stroke ends within -30 %/+30 % and -20 %/+20 %, ``theta1`` within ±20 deg,
``theta3_foot`` within ±10 deg, the offset within 0-40 mm. Any can be replaced.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from ankleopt.buildability import BuildLimits
from ankleopt.errors import OptimizationError
from ankleopt.geometry import LinkageGeometry

#: Every geometry variable, in their order in the design vector.
GEOMETRY_VARIABLES = ("link1_length", "link2_length", "link3_length", "link4_length",
                      "theta1", "theta3_foot", "mechanism_offset", "stroke_min", "stroke_max")
_LENGTH_SPAN = 0.3
_STROKE_SPAN = 0.2
_ANGLE_SPAN = {"theta1": math.radians(20.0), "theta3_foot": math.radians(10.0)}
_OFFSET_BOUNDS = (0.0, 0.040)


def default_geometry_bounds(base: LinkageGeometry) -> dict[str, tuple[float, float]]:
    """The default bounds around ``base`` (SI; see the module docstring)."""
    out: dict[str, tuple[float, float]] = {}
    for name in GEOMETRY_VARIABLES:
        value = float(getattr(base, name))
        if name.startswith("link"):
            out[name] = ((1 - _LENGTH_SPAN) * value, (1 + _LENGTH_SPAN) * value)
        elif name.startswith("stroke"):
            out[name] = ((1 - _STROKE_SPAN) * value, (1 + _STROKE_SPAN) * value)
        elif name in _ANGLE_SPAN:
            out[name] = (value - _ANGLE_SPAN[name], value + _ANGLE_SPAN[name])
        else:
            out[name] = (min(_OFFSET_BOUNDS[0], value), max(_OFFSET_BOUNDS[1], value))
    return out


@dataclass(frozen=True, kw_only=True)
class GeometrySettings:
    """Which geometry variables vary, within which bounds, under which build limits.

    Parameters
    ----------
    variables : tuple of str
        Any of :data:`GEOMETRY_VARIABLES` (default all).
    bounds : mapping, optional
        name -> (low, high) [SI], replacing :func:`default_geometry_bounds`.
    build : BuildLimits
        The buildability constraints' limits (:class:`ankleopt.buildability.BuildLimits`).
    """

    variables: tuple[str, ...] = GEOMETRY_VARIABLES
    bounds: Mapping[str, tuple[float, float]] | None = None
    build: BuildLimits = field(default_factory=BuildLimits)

    def __post_init__(self) -> None:
        variables = tuple(dict.fromkeys(self.variables))
        unknown = [v for v in variables if v not in GEOMETRY_VARIABLES]
        if unknown or not variables:
            raise OptimizationError(f"geometry variables {unknown or '()'} : give one or more "
                                    f"of {', '.join(GEOMETRY_VARIABLES)}")
        object.__setattr__(self, "variables", variables)
        for name, (low, high) in (self.bounds or {}).items():
            if name not in GEOMETRY_VARIABLES:
                raise OptimizationError(f"bounds for unknown geometry variable {name!r}; the "
                                        f"variables are {', '.join(GEOMETRY_VARIABLES)}")
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise OptimizationError(f"geometry bounds {name} = {(low, high)} must be "
                                        f"finite with low < high")
        if self.bounds is not None:
            object.__setattr__(self, "bounds", dict(self.bounds))

    def table(self, base: LinkageGeometry) -> list[tuple[str, float, tuple[float, float]]]:
        """(name, the base's value, bounds) of every varied variable."""
        bounds = {**default_geometry_bounds(base), **(self.bounds or {})}
        return [(name, float(getattr(base, name)), bounds[name]) for name in self.variables]

    def values(self, base: LinkageGeometry, values: Sequence[float]) -> dict[str, Any]:
        """Every geometry field (:data:`GEOMETRY_VARIABLES`) with ``values`` for the varied."""
        out: dict[str, Any] = {name: float(getattr(base, name)) for name in GEOMETRY_VARIABLES}
        out.update(zip(self.variables, (float(v) for v in values), strict=True))
        return out

    def geometry(self, base: LinkageGeometry, values: Sequence[float]) -> LinkageGeometry:
        """The geometry of ``values`` (the varied variables, in order) on ``base``.

        Raises
        ------
        GeometryError
            If it does not assemble over its stroke range.
        """
        return replace(base, **self.values(base, values))


__all__ = ["GEOMETRY_VARIABLES", "GeometrySettings", "default_geometry_bounds"]
