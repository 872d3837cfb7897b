"""``ankleopt optimize --trials``: the robust design over a trial set (the CLI's body).

Kept beside :mod:`ankleopt.cli` (which parses the options and calls :func:`robust_command`):
one library call (:func:`~ankleopt.optimize.robust_runner.robust_springs` or
:func:`~ankleopt.optimize.robust_runner.robust_codesign`), one writer
(:func:`ankleopt.report.robust.write_robust`), the exit codes of ``cli._execute``: 0; 2 bad
input (also no usable trial, a scheduler that cannot be reached); 3 the robust design
violates a constrained limit on some cycle; 4 some trials could not be used (the others'
results are written, each error named); 130 interrupted.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any

import click

from ankleopt.cli import (
    EXIT_NO_FEASIBLE_DESIGN,
    EXIT_OK,
    EXIT_SOME_TRIALS_FAILED,
    Outcome,
    _command_line,
    _design,
    _execute,
    _fail,
    _names,
    _progress_disabled,
    _run,
)


def robust_command(*, design_file: Path | None, trials: str, aggregate: str,
                   cvar_alpha: float, scheduler: str, workers: int | None,
                   robust: str | None, objective: str, vary: str | None, pairs: list[str],
                   mode: str, two_springs: bool, stiffness_max: float,
                   free_length: tuple[float, float], half_width: float, rms_limit: bool,
                   seed: int, generations: int, population: int, motors_source: str | None,
                   task: tuple[float, float], resume: bool, quiet: bool,
                   out_dir: Path, transmission: dict[str, Any] | None = None) -> None:
    """Parse-checked options in, the robust run out (see ``ankleopt optimize --help``)."""
    from tqdm import tqdm

    from ankleopt.optimize.robust_runner import (
        RobustSettings,
        load_trial_cycles,
        robust_codesign,
        robust_springs,
    )
    from ankleopt.optimize.runner import OptimizeSettings
    from ankleopt.report.robust import robust_text, write_robust
    from ankleopt.springs import SpringMode

    if robust is not None:
        _fail(click.BadParameter("--robust and --trials are two ways to give the cycles: "
                                 "give one"))
    if vary is None and motors_source is not None:
        _fail(click.BadParameter("--motors goes with --vary (the co-design)"))
    settings = _run(RobustSettings, aggregate=aggregate, cvar_alpha=cvar_alpha,
                    scheduler=scheduler, workers=workers)
    spring_settings = None
    if vary is None:
        spring_settings = _run(
            OptimizeSettings, objective=objective, pairs=tuple(pairs), mode=SpringMode(mode),
            two_springs=two_springs, stiffness_bounds=(0.0, stiffness_max),
            free_length_bounds=free_length, half_width=half_width, rms_limit=rms_limit,
            seed=seed, generations=generations, population=population)
    elif len(pairs) != 1:
        _fail(click.BadParameter("--vary designs one spring: give one pair, e.g. --pairs 3-4"))

    def body(folder: Path) -> Outcome:
        design = _design(design_file)
        cycles = load_trial_cycles(trials, design)
        finished = out_dir / "checkpoints"
        if resume and not (folder / "checkpoints").exists() and finished.is_dir():
            shutil.copytree(finished, folder / "checkpoints")  # a finished run: reproduce it
        with tqdm(desc="robust", unit="gen", disable=_progress_disabled(quiet),
                  leave=False) as bar:
            def tick(phase: str, generation: int, total: int) -> None:
                bar.set_postfix_str(phase)
                bar.update(1)

            common: dict[str, Any] = {"trials": cycles, "robust": settings, "resume": resume,
                                      "checkpoint_dir": folder / "checkpoints",
                                      "progress": tick}
            if spring_settings is not None or vary is None:
                result = robust_springs(design, spring_settings, **common)
            else:
                result = robust_codesign(design, _codesign_settings(
                    design, _names(vary), pairs[0], mode, stiffness_max, free_length,
                    half_width, task, transmission or {}), objective=objective,
                    motors=_motors(vary, motors_source), seed=seed, generations=generations,
                    **common)
        paths = write_robust(result, folder, command=_command_line())
        code = (EXIT_NO_FEASIBLE_DESIGN if not result.feasible
                else EXIT_SOME_TRIALS_FAILED if result.trials.errors else EXIT_OK)
        return Outcome(robust_text(result), paths, exit_code=code, list_paths=False)

    _execute(out_dir, body, resumable=True, resume=resume)


def _codesign_settings(design: Any, vary: list[str], pair: str, mode: str,
                       stiffness_max: float, free_length: tuple[float, float],
                       half_width: float, task: tuple[float, float],
                       transmission: dict[str, Any]) -> Any:
    from ankleopt.optimize.codesign import CoDesignSettings
    from ankleopt.optimize.problem import SpringSlot
    from ankleopt.springs import SpringMode
    from ankleopt.task import TaskLimits

    slot = SpringSlot.along_links(design.geometry, pair, half_width, mode=SpringMode(mode),
                                  stiffness_bounds=(0.0, stiffness_max),
                                  free_length_bounds=free_length)
    return CoDesignSettings(vary=tuple(vary), slot=slot, task=TaskLimits(
        ankle_band=math.radians(task[0]), work_fraction=task[1]), **transmission)


def _motors(vary: str, source: str | None) -> Any:
    from ankleopt.optimize.codesign import catalogue_motors

    chosen = source or ("catalogue" if "drive" in _names(vary) else "design")
    return None if chosen == "design" else catalogue_motors(
        None if chosen == "catalogue" else chosen)


__all__ = ["robust_command"]
