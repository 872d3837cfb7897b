"""``ankleopt explore``: the browser explorer (registered on :data:`ankleopt.cli.main`)."""

from __future__ import annotations

from pathlib import Path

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
@OUT_OPTION
def explore(design_file: Path | None, motors_file: Path | None, out_dir: Path) -> None:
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

    def body(folder: Path) -> Outcome:
        data = explorer_data(_design(design_file), extra_motors=motors_file)
        path = write_explorer_page(folder, data)
        return Outcome(explorer_text(path, data), [path])

    _execute(out_dir, body)
