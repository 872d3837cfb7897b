"""``ankleopt population``: a design over a trial set (registered on :data:`ankleopt.cli.main`)."""

from __future__ import annotations

from pathlib import Path

import click

from ankleopt.cli import (
    DESIGN_OPTION,
    EXIT_OK,
    EXIT_SOME_TRIALS_FAILED,
    OUT_OPTION,
    Outcome,
    _command_line,
    _design,
    _execute,
    main,
)


@main.command()
@click.option("--trials", "trials_source", required=True, metavar="SOURCE",
              help="The trial set: a manifest (.toml or .csv), a folder, a glob in quotes "
                   "('data/*.csv') or a bundled set (schwartz2008, subject01).")
@DESIGN_OPTION
@click.option("--load-mode", type=click.Choice(["stance", "free-swing"]), default=None,
              help="Override the design's load mode (default: the design's, stance).")
@click.option("--body-mass", type=click.FloatRange(10.0, 300.0), metavar="KG",
              help="Body mass [kg] for the trials whose manifest entry and files state none.")
@click.option("--height", type=click.FloatRange(0.5, 2.5), metavar="M",
              help="Body height [m] for the trials whose manifest entry and files state none.")
@click.option("--samples", type=click.IntRange(32, 100_000), default=None,
              help="Samples per cycle (default: the manifest's, else 1000).")
@click.option("--scheduler", default="local", show_default=True,
              metavar="local|serial|ADDRESS",
              help="Where the cycles run, one task each: an embedded Dask LocalCluster, this "
                   "process only, or an existing Dask scheduler's address (tcp://HOST:8786).")
@click.option("--workers", type=click.IntRange(1, 4096), default=None,
              help="With --scheduler local: worker processes (default: the cores).")
@OUT_OPTION
def population(trials_source: str, design_file: Path | None, load_mode: str | None,
               body_mass: float | None, height: float | None, samples: int | None,
               scheduler: str, workers: int | None, out_dir: Path) -> None:
    """Run a design, no spring and the seed's spring over every cycle of a trial set.

    Writes population.csv (one row per cycle and case), the distributions as PNG and SVG,
    summary.json and report.html. Exit code 4 when some trials could not be loaded or some
    cycles not simulated (the rest are written; every error is named); 2 when none loads.
    """
    from dataclasses import replace

    from ankleopt.population import run_population
    from ankleopt.report.population import population_text, write_population
    from ankleopt.simulation import LoadMode
    from ankleopt.trials import load_trial_set

    def body(folder: Path) -> Outcome:
        design = _design(design_file)
        if load_mode is not None:
            design = replace(design, load_mode=LoadMode(load_mode))
        trial_set = load_trial_set(trials_source, body_mass=body_mass, height=height,
                                   samples=samples)
        result = run_population(trial_set, design, scheduler=scheduler, workers=workers)
        paths, summary = write_population(result, folder, command=_command_line())
        code = (EXIT_SOME_TRIALS_FAILED if summary["load_errors"] or summary["simulation_errors"]
                else EXIT_OK)
        return Outcome(population_text(result, summary), paths, exit_code=code)

    _execute(out_dir, body)
