"""``ankleopt explore``: the browser explorer (registered on :data:`ankleopt.cli.main`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from ankleopt.cli import (
    DESIGN_OPTION,
    OUT_OPTION,
    Outcome,
    _design,
    _execute,
    main,
)


@main.command()
@DESIGN_OPTION
@click.option("--motors", "motors_file", type=click.Path(dir_okay=False, path_type=Path),
              help="A motor CSV (the catalogue's columns) whose rows the page offers besides "
                   "the design's motor and the bundled catalogue.")
@click.option("--trials", "trials_source", metavar="SOURCE",
              help="Open the page on a cycle of a trial set (a manifest, folder, glob or "
                   "bundled set: schwartz2008, subject01) instead of the design's own gait.")
@click.option("--cycle", "cycle_label", metavar="LABEL",
              help="With --trials: the cycle's label (TRIAL/SIDE/cycleK; default the first).")
@OUT_OPTION
def explore(design_file: Path | None, motors_file: Path | None, trials_source: str | None,
            cycle_label: str | None, out_dir: Path) -> None:
    """Design by hand in the browser: write explorer.html, opened at the design.

    One self-contained page (no server, works offline): choose the spring's pair and kind,
    its stiffness, free length or preload, clutch window or exponent, drag its attachment
    points on the linkage drawn to scale, set the screw lead, belt ratio and motor; the force,
    power and current curves, the energy per stride and every rating's margin follow at once,
    exactly (the engine's laws, in the page). A button downloads the design file for
    simulate --design. The geometry and stroke trajectory are the design's own.
    """
    from ankleopt.optimize.explore import explorer_data
    from ankleopt.report.explorer import explorer_text, write_explorer_page

    if cycle_label is not None and trials_source is None:
        raise click.BadParameter("--cycle goes with --trials")

    def body(folder: Path) -> Outcome:
        design = _design(design_file)
        if trials_source is not None:
            design = _on_trial_cycle(design, trials_source, cycle_label)
        data = explorer_data(design, extra_motors=motors_file)
        path = write_explorer_page(folder, data)
        return Outcome(explorer_text(path, data), [path])

    _execute(out_dir, body)


def _on_trial_cycle(design: Any, source: str, label: str | None) -> Any:
    """The design with its gait source replaced by one cycle of a trial set (its own files, side
    and cycle: the page, and the design file it downloads, are on that cycle)."""
    from dataclasses import replace

    from ankleopt.errors import GaitDataError
    from ankleopt.trials import load_trial_set

    trial_set = load_trial_set(source)
    chosen = label or trial_set.labels[0]
    try:
        gait = trial_set.gait_source(chosen)
    except KeyError as exc:
        raise GaitDataError(str(exc.args[0])) from None
    return replace(design, gait=gait)
