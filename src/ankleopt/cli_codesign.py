"""``ankleopt optimize --vary``: the co-design's command body (:func:`ankleopt.cli.optimize`)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal, cast

import click

from ankleopt.cli import (
    EXIT_NO_FEASIBLE_DESIGN,
    EXIT_OK,
    Outcome,
    _command_line,
    _design,
    _execute,
    _fail,
    _progress_disabled,
    _run,
)


def _pair_mm(text: str, option: str, scale: float) -> tuple[float, float]:
    """``"A,B"`` -> (A * scale, B * scale), or a one-line usage error naming ``option``."""
    try:
        first, second = (float(v) * scale for v in text.split(","))
    except ValueError:
        raise click.BadParameter(f"{option} needs two numbers A,B, got {text!r}") from None
    return first, second


#: The CLI's ranges of the transmission options (those of the design file's keys).
LEAD_RANGE_MM = (0.0, 100.0)
RATIO_RANGE = (1.0, 1000.0)
#: The co-design's default lead range [m] (``CoDesignSettings.lead_bounds``).
DEFAULT_LEAD_BOUNDS = (0.001, 0.010)


def _numbers(text: str, option: str, valid: str) -> list[float]:
    """Comma-separated finite numbers, or a one-line error naming ``option`` and ``valid``."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        _fail(click.BadParameter(f"{option} {text!r}: not comma-separated numbers ({valid})"))
    if not all(math.isfinite(v) for v in values):
        _fail(click.BadParameter(f"{option} {text!r}: the numbers must be finite ({valid})"))
    return values


def _range(text: str, option: str, valid: tuple[float, float], unit: str,
           low_open: bool) -> tuple[float, float]:
    """``"MIN,MAX"`` within ``valid`` (its low end open when ``low_open``), MIN < MAX."""
    low, high = valid
    where = (f"valid: {low:g} {'<' if low_open else '<='} MIN < MAX <= {high:g}"
             f"{' ' + unit if unit else ''}")
    values = _numbers(text, option, where)
    if len(values) != 2:
        _fail(click.BadParameter(f"{option} {text!r}: give two numbers MIN,MAX ({where})"))
    first, second = values
    if not ((first > low if low_open else first >= low) and first < second <= high):
        _fail(click.BadParameter(f"{option} {text!r}: outside the valid range ({where})"))
    return first, second


def _transmission(vary: list[str], lead_range: str | None, leads: str | None,
                  ratio_range: str | None, screws: Path | None) -> dict[str, Any]:
    """The co-design's transmission settings from ``--lead-range``, ``--leads`` (mm),
    ``--ratio-range`` and ``--screws``: :class:`CoDesignSettings` fields, SI (empty when none
    is given), or a one-line error (exit 2) naming the option, its value and the valid range."""
    given = [name for name, value in (("--lead-range", lead_range), ("--leads", leads),
                                      ("--ratio-range", ratio_range), ("--screws", screws))
             if value is not None]
    if not given:
        return {}
    if "drive" not in vary:
        _fail(click.BadParameter(f"{given[0]} goes with --vary ...,drive (the transmission "
                                 f"varies only then), got --vary "
                                 f"{','.join(vary) if vary else '(not given)'}"))
    if screws is not None and (lead_range is not None or leads is not None):
        _fail(click.BadParameter("--screws chooses one of its rows (their own leads): "
                                 "--lead-range and --leads do not go with it"))
    out: dict[str, Any] = {}
    if ratio_range is not None:
        out["ratio_bounds"] = _range(ratio_range, "--ratio-range", RATIO_RANGE, "", False)
    range_mm = (None if lead_range is None else
                _range(lead_range, "--lead-range", LEAD_RANGE_MM, "mm", True))
    if range_mm is not None:
        out["lead_bounds"] = (range_mm[0] * 1e-3, range_mm[1] * 1e-3)
    if leads is not None:
        values = _numbers(leads, "--leads", f"valid: leads in (0, {LEAD_RANGE_MM[1]:g}] mm")
        bad = [v for v in values if not LEAD_RANGE_MM[0] < v <= LEAD_RANGE_MM[1]]
        if bad:
            _fail(click.BadParameter(f"--leads {leads!r}: {bad[0]:g} mm is outside the valid "
                                     f"range (0, {LEAD_RANGE_MM[1]:g}] mm"))
        if len(set(values)) != len(values):
            _fail(click.BadParameter(f"--leads {leads!r}: a lead repeats"))
        bounds_mm = (range_mm if range_mm is not None else
                     (min(values), max(values)) if len(values) > 1 else
                     (1e3 * DEFAULT_LEAD_BOUNDS[0], 1e3 * DEFAULT_LEAD_BOUNDS[1]))
        outside = [v for v in values if not bounds_mm[0] <= v <= bounds_mm[1]]
        if outside:
            _fail(click.BadParameter(f"--leads {leads!r}: {outside[0]:g} mm is outside the "
                                     f"lead range {bounds_mm[0]:g}-{bounds_mm[1]:g} mm "
                                     f"(--lead-range)"))
        out["leads"] = tuple(sorted(v * 1e-3 for v in values))
        out["lead_bounds"] = (bounds_mm[0] * 1e-3, bounds_mm[1] * 1e-3)
    if screws is not None:
        from ankleopt.drive.screws import load_screws

        out["screws"] = _run(load_screws, screws)
    return out


def _build_limits(envelope_mm: str, min_link_mm: float, ankle_range_deg: str | None) -> Any:
    """The ``--vary geometry`` build limits from the options (mm, deg at the edge)."""
    from ankleopt.buildability import BuildLimits

    width, height = _pair_mm(envelope_mm, "--envelope-mm", 1e-3)
    fields: dict[str, Any] = {"envelope_width": width, "envelope_height": height,
                              "min_link_length": min_link_mm * 1e-3}
    if ankle_range_deg is not None:
        fields["ankle_range"] = _pair_mm(ankle_range_deg, "--ankle-range-deg",
                                         math.pi / 180.0)
    return _run(BuildLimits, **fields)


def _codesign(design_file: Path | None, objective: str, vary: list[str], pairs: list[str],
              mode: str, stiffness_max: float, free_length: tuple[float, float],
              half_width: float, seed: int, generations: int, motors_source: str | None,
              task: tuple[float, float], trajectory_profile: str,
              cluster: tuple[str, int | None], resume: bool, quiet: bool,
              out_dir: Path, *, build: Any = None,
              transmission: dict[str, Any] | None = None) -> None:
    """``optimize --vary``: the co-design of spring, trajectory, drive (and geometry), per
    motor."""
    from tqdm import tqdm

    from ankleopt.optimize.codesign import CoDesignSettings, catalogue_motors
    from ankleopt.optimize.codesign_runner import codesign
    from ankleopt.optimize.geometry_space import GeometrySettings
    from ankleopt.optimize.problem import SpringSlot
    from ankleopt.report.codesign import codesign_text, write_codesign
    from ankleopt.springs import SpringMode
    from ankleopt.task import TaskLimits

    if len(pairs) != 1:
        _fail(click.BadParameter("--vary designs one spring: give one pair, e.g. --pairs 3-4"))

    def body(folder: Path) -> Outcome:
        design = _design(design_file)
        slot = SpringSlot.along_links(design.geometry, pairs[0], half_width,
                                      mode=SpringMode(mode), stiffness_bounds=(0.0, stiffness_max),
                                      free_length_bounds=free_length)
        geometry = (GeometrySettings(build=build) if build is not None and "geometry" in vary
                    else GeometrySettings())
        settings = CoDesignSettings(vary=tuple(vary), slot=slot, task=TaskLimits(
            ankle_band=math.radians(task[0]), work_fraction=task[1]), geometry=geometry,
            trajectory_profile=(None if trajectory_profile == "design"
                                else cast(Literal["track", "seed"], trajectory_profile)),
            **(transmission or {}))
        source = motors_source or ("catalogue" if "drive" in settings.vary else "design")
        motors = (None if source == "design" else
                  catalogue_motors(None if source == "catalogue" else source))
        with tqdm(desc="co-design", unit="gen", disable=_progress_disabled(quiet),
                  leave=False) as bar:
            def tick(phase: str, generation: int, total: int) -> None:
                bar.set_postfix_str(phase)
                bar.update(1)

            result = codesign(design, settings, objective=objective, motors=motors, seed=seed,
                              generations=generations, checkpoint_dir=folder / "checkpoints",
                              resume=resume, progress=tick, scheduler=cluster[0],
                              workers=cluster[1])
        paths = write_codesign(result, folder, command=_command_line())
        code = EXIT_OK if result.feasible else EXIT_NO_FEASIBLE_DESIGN
        return Outcome(codesign_text(result), paths, exit_code=code, list_paths=False)

    _execute(out_dir, body, resumable=True, resume=resume)
