"""A user's table of standard ball screws: one CSV row per screw, as :class:`BallScrew` objects.

The co-design (``ankleopt optimize --vary ...,drive --screws FILE``,
:attr:`ankleopt.optimize.codesign.CoDesignSettings.screws`) then chooses one row, and uses
that row's own efficiencies in both power directions and its own inertia, not the lead-angle
law of :meth:`BallScrew.with_lead`. No table is bundled: the numbers are the user's (a
datasheet's); ``docs/example_screws.csv`` shows the format with illustrative values only.

The columns (every one required, in any order; units in the names, lengths in mm at this edge,
SI inside; lines starting with ``#`` are comments):

``name``
    the screw's name, unique in the file (it is reported, and written to the design file).
``lead_mm``
    axial travel per screw revolution [mm], in (0, 100].
``diameter_mm``
    nominal diameter [mm], in (0, 100].
``efficiency_driving``
    screw torque -> axial load, the motor driving the load [-], in (0, 1].
``efficiency_backdriven``
    axial load -> screw torque, the load driving the screw [-], in (0, 1].
``inertia_kg_m2``
    the screw shaft's rotational inertia about its axis [kg m^2], in [0, 1].
``source``
    where the values come from (non-empty).

A bad file is one line of :class:`~ankleopt.errors.DesignError` naming the file, the line, the
column, the value and the valid range; no row is skipped. An empty file (no header, or no
rows) and a missing or unknown column are errors too.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

from ankleopt.drive.parameters import BallScrew
from ankleopt.errors import DesignError

__all__ = ["SCREW_COLUMNS", "load_screws"]

#: The columns of a screw table (units in the names).
SCREW_COLUMNS = ("name", "lead_mm", "diameter_mm", "efficiency_driving",
                 "efficiency_backdriven", "inertia_kg_m2", "source")

#: Numeric column -> (low, high, low open, high open, unit, factor to SI, BallScrew field).
_NUMERIC = {
    "lead_mm": (0.0, 100.0, True, False, "mm", 1e-3, "lead"),
    "diameter_mm": (0.0, 100.0, True, False, "mm", 1e-3, "diameter"),
    "efficiency_driving": (0.0, 1.0, True, False, "", 1.0, "efficiency_driving"),
    "efficiency_backdriven": (0.0, 1.0, True, False, "", 1.0, "efficiency_backdriven"),
    "inertia_kg_m2": (0.0, 1.0, False, False, "kg m^2", 1.0, "inertia"),
}


def _range_text(low: float, high: float, low_open: bool, high_open: bool, unit: str) -> str:
    suffix = f" {unit}" if unit else ""
    return f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}{suffix}"


def _value(where: str, line: int, column: str, text: str) -> float:
    """The SI value of one numeric field, or a DesignError naming it and its valid range."""
    low, high, low_open, high_open, unit, factor, _ = _NUMERIC[column]
    valid = _range_text(low, high, low_open, high_open, unit)
    try:
        value = float(text)
    except ValueError:
        raise DesignError(f"{where}: line {line}: column {column} = {text!r} is not a number "
                          f"(valid range {valid})") from None
    above = value > low if low_open else value >= low
    below = value < high if high_open else value <= high
    if not (math.isfinite(value) and above and below):
        raise DesignError(f"{where}: line {line}: column {column} = {text!r} is outside the "
                          f"valid range {valid}")
    return value * factor


def _header(where: str, lines: list[tuple[int, str]]) -> list[str]:
    if not lines:
        raise DesignError(f"{where}: empty screw table: no header line (expected the columns "
                          f"{', '.join(SCREW_COLUMNS)})")
    line, text = lines[0]
    names = [n.strip() for n in next(csv.reader([text]))]
    missing = [c for c in SCREW_COLUMNS if c not in names]
    unknown = [n for n in names if n not in SCREW_COLUMNS]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if missing or unknown or repeated:
        detail = "; ".join(part for part in (
            f"missing column {', '.join(missing)}" if missing else "",
            f"unknown column {', '.join(unknown)}" if unknown else "",
            f"repeated column {', '.join(repeated)}" if repeated else "") if part)
        raise DesignError(f"{where}: line {line}: bad header ({detail}); the columns are "
                          f"{', '.join(SCREW_COLUMNS)}")
    return names


def read_screws(text: str, where: str) -> tuple[BallScrew, ...]:
    """The screws of a table's text (see the module docstring), in file order.

    Parameters
    ----------
    text : str
        The CSV text.
    where : str
        The file's name, for the errors.

    Returns
    -------
    tuple of BallScrew
        One per row, each with its ``name`` and ``source``; lengths in m.

    Raises
    ------
    DesignError
        The first bad header, row or field, naming the file, line, column, value and range.
    """
    lines = [(i + 1, line) for i, line in enumerate(text.splitlines())
             if line.strip() and not line.lstrip().startswith("#")]
    names = _header(where, lines)
    screws: dict[str, BallScrew] = {}
    for line, row_text in lines[1:]:
        values = [v.strip() for v in next(csv.reader([row_text]))]
        if len(values) != len(names):
            raise DesignError(f"{where}: line {line}: {len(values)} fields, expected "
                              f"{len(names)} (one per column: {', '.join(names)}; quote "
                              f"fields with commas)")
        row = dict(zip(names, values, strict=True))
        for column in ("name", "source"):
            if not row[column]:
                raise DesignError(f"{where}: line {line}: column {column} is empty (a "
                                  f"non-empty text is required)")
        if row["name"] in screws:
            raise DesignError(f"{where}: line {line}: column name = {row['name']!r} is already "
                              f"in the table (names must be unique)")
        fields = {spec[6]: _value(where, line, column, row[column])
                  for column, spec in _NUMERIC.items()}
        screws[row["name"]] = BallScrew(name=row["name"], source=row["source"], **fields)
    if not screws:
        raise DesignError(f"{where}: empty screw table: a header but no rows (one row per "
                          f"screw)")
    return tuple(screws.values())


def load_screws(path: str | Path) -> tuple[BallScrew, ...]:
    """A user's screw table (CSV; columns :data:`SCREW_COLUMNS`, see the module docstring).

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    tuple of BallScrew
        One per row, in file order, each with its ``name`` and ``source``.

    Raises
    ------
    DesignError
        A missing or unreadable file, an empty table, a bad header, row or field (one line
        naming the file, the line, the column, the value and the valid range).
    """
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except (FileNotFoundError, IsADirectoryError):
        raise DesignError(f"{file}: no such screw table file") from None
    except UnicodeDecodeError as error:
        raise DesignError(f"{file}: not UTF-8 text ({error.reason})") from None
    except OSError as error:  # e.g. no permission to read it
        raise DesignError(f"{file}: cannot read the screw table ({error.strerror})") from None
    return read_screws(text, str(file))
