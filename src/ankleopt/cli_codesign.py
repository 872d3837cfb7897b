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
              out_dir: Path, *, build: Any = None) -> None:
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
                                else cast(Literal["track", "seed"], trajectory_profile)))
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
