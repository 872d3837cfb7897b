"""The ``ankleopt`` command line: a thin layer over the Python API.

Heavy modules (numpy, scipy, matplotlib) are imported inside the commands, so
``ankleopt --help`` answers at once.
"""

from __future__ import annotations

import math
import shutil
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, NoReturn, ParamSpec, TypeVar, cast

import click

from ankleopt._version import __version__
from ankleopt.optimize.objectives import OBJECTIVE_NAMES

if TYPE_CHECKING:
    from ankleopt.simulation import Design

Side = Literal["right", "left"]
Robust = Literal["both-sides", "cadence"] | None
Aggregate = Literal["mean", "worst"]

OUT_OPTION = click.option("--out", "out_dir", required=True,
                          type=click.Path(file_okay=False, path_type=Path),
                          help="Output folder (created if missing).")


def _fail(exc: Exception) -> NoReturn:
    click.echo(f"error: {exc}", err=True)
    sys.exit(2)


P = ParamSpec("P")
R = TypeVar("R")

#: Exit codes (README, "Reliability").
EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_NO_FEASIBLE_DESIGN = 3
#: Some trials of a trial set could not be loaded or some cycles not simulated: the others'
#: results are written and every error is named (README, "Trial sets and populations").
EXIT_SOME_TRIALS_FAILED = 4
EXIT_INTERRUPTED = 130


def _run(func: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
    """Run a step before any output is written; an ankleopt error becomes one line, exit 2."""
    from ankleopt.errors import AnkleoptError

    try:
        return func(*args, **kwargs)
    except AnkleoptError as exc:
        _fail(exc)


def _progress_disabled(quiet: bool) -> bool:
    """Progress bars draw only on a terminal, and never with --quiet."""
    return quiet or not sys.stderr.isatty()


@dataclass(frozen=True)
class Outcome:
    """What a command body reports: console text, written paths, exit code."""

    text: str
    paths: list[Path]
    exit_code: int = EXIT_OK
    list_paths: bool = True


def _execute(out_dir: Path, body: Callable[[Path], Outcome], *, resumable: bool = False,
             resume: bool = False) -> None:
    """Run a command body that writes into a fresh folder, then move the folder into place.

    Errors become one line and exit code 2; Ctrl-C leaves ``out_dir`` as it was (exit 130);
    the results appear in ``out_dir`` only when complete.
    """
    from ankleopt.errors import AnkleoptError
    from ankleopt.io.folder import output_folder, partial_folder

    try:
        with output_folder(out_dir, command=_command_line(), keep_on_interrupt=resumable,
                           reuse_partial=resume) as folder:
            outcome = body(folder)
    except AnkleoptError as exc:
        _fail(exc)
    except KeyboardInterrupt:
        kept = (f"; the run so far is kept in {partial_folder(out_dir)}: run the same command "
                f"with --resume to continue" if resumable else "")
        click.echo(f"interrupted: {out_dir} is unchanged{kept}", err=True)
        sys.exit(EXIT_INTERRUPTED)
    except OSError as exc:  # the environment: a full disk, a file that cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        click.echo(f"error: {where}{exc.strerror or exc}", err=True)
        sys.exit(EXIT_BAD_INPUT)
    click.echo(outcome.text)
    if outcome.list_paths:
        for path in outcome.paths:
            click.echo(f"wrote {out_dir / path.relative_to(folder)}")
    else:
        click.echo(f"wrote {len(outcome.paths)} files to {out_dir}; open "
                   f"{out_dir / 'report.html'}")
    if outcome.exit_code != EXIT_OK:
        sys.exit(outcome.exit_code)


class _Commands(click.Group):
    """The command group; Ctrl-C anywhere is a one-line message and exit code 130."""

    def main(self, *args: Any, **kwargs: Any) -> Any:
        try:
            return super().main(*args, **kwargs)
        except KeyboardInterrupt:  # outside a command's body (e.g. while parsing)
            click.echo("interrupted", err=True)
            sys.exit(EXIT_INTERRUPTED)

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            click.echo("interrupted: nothing was written", err=True)
            sys.exit(EXIT_INTERRUPTED)


@click.group(cls=_Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="ankleopt")
def main() -> None:
    """Design powered ankle-foot prostheses and their passive springs.

    Kinematics and inverse dynamics of the active-alignment ankle prosthesis (LaPre et al.
    2016) over a real gait cycle, the seed paper's spring study, and spring optimisation
    against motor energy. Everything is SI; every output column names its unit.
    """


@main.command()
@click.option("--geometry", "geometry_file", type=click.Path(dir_okay=False, path_type=Path),
              help="TOML file with a [geometry] section (a design file works). "
                   "Default: the seed's Table 1.")
@click.option("--samples", default=201, show_default=True, type=click.IntRange(2, 1_000_000),
              help="Strokes evenly spaced over [stroke_min, stroke_max].")
@OUT_OPTION
def kinematics(geometry_file: Path | None, samples: int, out_dir: Path) -> None:
    """Solve the four-bar over its stroke by both methods (seed Eq. 1-2, Fig. 6).

    Writes kinematics.csv, kinematics_methods.png/svg (both solvers and their largest
    difference) and mechanism.png/svg (the linkage at the shortest, middle and longest stroke).
    """
    from ankleopt.design_file import load_geometry
    from ankleopt.geometry import LinkageGeometry
    from ankleopt.kinematics import compare_solvers
    from ankleopt.report.kinematics import kinematics_text, write_kinematics

    def body(folder: Path) -> Outcome:
        geometry = load_geometry(geometry_file) if geometry_file else LinkageGeometry()
        comparison = compare_solvers(geometry, samples)
        return Outcome(kinematics_text(comparison), write_kinematics(comparison, folder))

    _execute(out_dir, body)


def _cycle_choice(ctx: click.Context, param: click.Parameter, value: str) -> int | str:
    """--cycle: a number from 0, or "all"."""
    if value == "all":
        return value
    try:
        number = int(value)
    except ValueError:
        raise click.BadParameter(f"{value!r} is not a cycle number (0, 1, ...) or 'all'") \
            from None
    if number < 0:
        raise click.BadParameter(f"{value} is not a cycle number: cycles are numbered from 0")
    return number


@main.command()
@click.argument("file", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--forces", type=click.Path(dir_okay=False, path_type=Path),
              help="OpenSim ground-reaction .mot (with an IK .mot as FILE).")
@click.option("--moments", type=click.Path(dir_okay=False, path_type=Path),
              help="OpenSim inverse-dynamics .sto (with an IK .mot as FILE).")
@click.option("--side", type=click.Choice(["right", "left"]), default="right",
              show_default=True)
@click.option("--cycle", default="0", show_default=True, callback=_cycle_choice,
              metavar="N|all", help="Which complete cycle (0 = the first), or all of them "
                                    "(gait_cycle_0.csv, gait_cycle_1.csv, ...).")
@click.option("--body-mass", type=click.FloatRange(10.0, 300.0), metavar="KG",
              help="The subject's body mass [kg], 10-300. Default: what the file states (the "
                   "bundled trial's scale setup, a CSV's '# body_mass_kg=' line, an OpenSim "
                   "header line 'body_mass_kg='); if it differs, the loads are scaled to it.")
@click.option("--height", type=click.FloatRange(0.5, 2.5), metavar="M",
              help="The subject's height [m], 0.5-2.5 (default: what the file states).")
@click.option("--floor-height", type=click.FloatRange(-2.0, 2.0), metavar="M",
              help="The floor's height in the lab frame [m], for a centre of pressure given "
                   "without one (default 0 m, reported as a note).")
@click.option("--pelvis-tilt", type=click.FloatRange(-57.0, 57.0), metavar="DEG",
              help="A constant pelvis tilt [deg] for data without a pelvis_tilt column "
                   "(default: level, reported as a note).")
@click.option("--samples", default=1000, show_default=True, type=click.IntRange(32, 100_000))
@OUT_OPTION
def gait(file: Path | None, forces: Path | None, moments: Path | None, side: str,
         cycle: int | str, body_mass: float | None, height: float | None,
         floor_height: float | None, pelvis_tilt: float | None, samples: int,
         out_dir: Path) -> None:
    """One gait cycle from OpenSim .mot/.sto or CSV (default: the bundled subject01 trial).

    Writes gait_cycle.csv (the uniform cycle, SI, units in the column names) and
    gait_cycle.png/svg (angles, ground reaction force, ankle moment; stance and toe-off
    marked); with --cycle all, one of each per cycle. Defaults used where the data are
    silent are printed as notes.
    """

    from ankleopt.report.gait import gait_text, write_gait
    from ankleopt.simulation import GaitSource

    source = GaitSource(
        path=None if file is None else str(file),
        forces=None if forces is None else str(forces),
        moments=None if moments is None else str(moments), side=cast(Side, side),
        cycle=cast(Any, cycle), samples=samples, body_mass=body_mass, height=height,
        floor_height=floor_height,
        pelvis_tilt=None if pelvis_tilt is None else math.radians(pelvis_tilt), spelling="cli")

    def body(folder: Path) -> Outcome:
        cycles = source.load_cycles()
        if cycle != "all":
            return Outcome(gait_text(cycles[0]), write_gait(cycles[0], folder))
        paths: list[Path] = []
        for k, one in enumerate(cycles):
            paths += write_gait(one, folder, name=f"gait_cycle_{k}")
        text = "\n".join(f"cycle {k}: {gait_text(one)}" for k, one in enumerate(cycles))
        return Outcome(text, paths)

    _execute(out_dir, body)


def _command_line() -> str:
    import shlex

    return " ".join(["ankleopt", *(shlex.quote(a) for a in sys.argv[1:])])


DESIGN_OPTION = click.option("--design", "design_file",
                             type=click.Path(dir_okay=False, path_type=Path),
                             help="Design file (TOML, schema_version = 1). Default: the bundled "
                                  "defaults (seed geometry, subject01 gait).")


def _design(design_file: Path | None) -> Design:
    from ankleopt.design_file import load_design
    from ankleopt.simulation import Design

    return load_design(design_file) if design_file else Design()


def _with_cli_springs(design: Design, load_mode: str | None, springs: tuple[str, ...],
                      stiffness: float | None, free_length: float | None) -> Design:
    """The design with the simulate command's --load-mode and --spring options applied."""
    from dataclasses import replace

    from ankleopt.errors import DesignError
    from ankleopt.simulation import LoadMode
    from ankleopt.springs import Spring

    if load_mode is not None:
        design = replace(design, load_mode=LoadMode(load_mode))
    if springs:
        if stiffness is None:
            raise DesignError("--spring needs --stiffness N_PER_M")
        return replace(design, springs=tuple(
            Spring(pair=pair, stiffness=stiffness, free_length=free_length) for pair in springs))
    if stiffness is not None or free_length is not None:
        raise DesignError("--stiffness and --free-length need --spring PAIR (e.g. --spring 3-4)")
    return design


@main.command()
@DESIGN_OPTION
@click.option("--load-mode", type=click.Choice(["stance", "free-swing"]), default=None,
              help="stance: the gait data's ground reaction and ankle moment on the foot "
                   "(default); free-swing: gravity and inertia only, the seed's setting.")
@click.option("--spring", "springs", multiple=True, metavar="PAIR",
              help="Add a spring between two links, e.g. 3-4 (repeatable; replaces the "
                   "design file's springs).")
@click.option("--stiffness", type=click.FloatRange(0.0, 1e8), metavar="N_PER_M",
              help="Stiffness of the --spring springs [N/m], 0-1e8.")
@click.option("--free-length", type=click.FloatRange(0.0, 1.0, min_open=True), metavar="M",
              help="Free length of the --spring springs [m]; default the seed's rule (the "
                   "length at the shortest stroke).")
@OUT_OPTION
def simulate(design_file: Path | None, load_mode: str | None, springs: tuple[str, ...],
             stiffness: float | None, free_length: float | None, out_dir: Path) -> None:
    """Simulate one gait cycle: kinematics, 21-equation inverse dynamics, motor.

    Writes timeseries.csv, resolved_design.json, summary.json, actuator.png/svg,
    mechanism.png/svg (the mechanism to scale at four instants), transmission.png/svg and
    mechanism.gif (the mechanism over the gait cycle).
    """
    from ankleopt.report.simulate import simulation_text, write_simulation
    from ankleopt.simulation import simulate as run_simulation

    def body(folder: Path) -> Outcome:
        design = _with_cli_springs(_design(design_file), load_mode, springs, stiffness,
                                   free_length)
        result = run_simulation(design)
        paths = write_simulation(result, folder, command=_command_line())
        return Outcome(simulation_text(result), paths)

    _execute(out_dir, body)


def _floats(text: str | None) -> list[float] | None:
    if not text:
        return None
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise click.BadParameter(f"{text!r} is not a comma-separated list of numbers, "
                                 f"e.g. 0,500,1000") from None
    if any(not (0 <= v <= 1e8) for v in values):  # also refuses nan and inf
        raise click.BadParameter(f"stiffnesses must be within [0, 1e8] N/m, got {text!r}")
    return values


def _names(text: str | None) -> list[str]:
    return [p.strip() for p in text.split(",") if p.strip()] if text else []


@main.command()
@DESIGN_OPTION
@click.option("--stiffness", "stiffness_list", metavar="K1,K2,...",
              help="Stiffness sweep at links 3-4 [N/m] (default the seed's 0,500,1000,1200,1500).")
@click.option("--pairs", "pair_list", metavar="P1,P2,...",
              help="Placement sweep at 1000 N/m (default the seed's 1-2,2-3,3-4,4-1).")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@OUT_OPTION
def study(design_file: Path | None, stiffness_list: str | None, pair_list: str | None,
          quiet: bool, out_dir: Path) -> None:
    """The seed paper's study on real gait data, in free-swing and stance-loaded modes.

    Writes report.html (self-contained), every figure as PNG and SVG (seed Figs. 6-9, the
    motor's view, the stiffness scan), curves.csv, stiffness_scan.csv and summary.json.
    """
    from tqdm import tqdm

    from ankleopt.report.study import study_text, write_study
    from ankleopt.springs import SEED_PAIRS, parse_pair
    from ankleopt.study import SEED_STIFFNESSES, run_study

    stiffnesses = _floats(stiffness_list) or list(SEED_STIFFNESSES)
    pairs = _names(pair_list) or list(SEED_PAIRS)
    for pair in pairs:
        _run(parse_pair, pair)

    def body(folder: Path) -> Outcome:
        design = _design(design_file)
        own = 1 if design.springs else 0  # the design's own springs: one more case
        total = 2 * (1 + len(stiffnesses) + len(pairs) + own) + 1
        with tqdm(total=total, desc="study", unit="sim", disable=_progress_disabled(quiet),
                  leave=False) as bar:
            def tick(label: str) -> None:
                bar.set_postfix_str(label)
                bar.update(1)

            result = run_study(design, stiffnesses=stiffnesses, pairs=pairs, progress=tick)
        paths, summary = write_study(result, folder, command=_command_line())
        return Outcome(study_text(summary), paths, list_paths=False)

    _execute(out_dir, body)


@main.command()
@DESIGN_OPTION
@click.option("--objective", type=click.Choice(OBJECTIVE_NAMES), default="energy",
              show_default=True, help="What to minimise (energy = electrical energy per "
                                      "stride).")
@click.option("--pareto", "pareto_list", default="energy,peak_force", show_default=True,
              help="Two or more objectives for the Pareto front (NSGA-II).")
@click.option("--pairs", "pair_list", default="3-4", show_default=True,
              help="Link pairs to try, each optimised on its own (comma-separated).")
@click.option("--mode", type=click.Choice([
    "linear", "compression-only", "tension-only", "clutched", "clutched-compression-only",
    "clutched-tension-only", "nonlinear", "nonlinear-compression-only", "nonlinear-tension-only"]),
              default="linear", show_default=True,
              help="How the spring acts: linear (both ways) or one way; clutched (held over a "
                   "window of the cycle, also designed: engage and release); nonlinear (power "
                   "law, its exponent also designed).")
@click.option("--two-springs", is_flag=True,
              help="Design two springs at once, on the first two --pairs.")
@click.option("--robust", type=click.Choice(["both-sides", "cadence"]), default=None,
              help="Optimise over several cycles: the right and left cycles of the trial, or "
                   "the cycle at 0.9x, 1x and 1.1x its period.")
@click.option("--aggregate", type=click.Choice(["mean", "worst", "cvar"]), default="mean",
              show_default=True, help="Over the robust cycles or the --trials: mean, worst "
                                      "case, or cvar (the mean of the worst --cvar-alpha "
                                      "share; with --trials only).")
@click.option("--trials", "trials_source", metavar="SOURCE",
              help="Robust design over a trial set (a manifest, folder or glob; 'bundled': the "
                   "bundled trial's right and left cycles at 0.9x, 1x, 1.1x their period): "
                   "the objective aggregated by --aggregate, every limit met on every cycle, "
                   "compared with the optimum on the first cycle alone.")
@click.option("--cvar-alpha", default=0.2, show_default=True,
              type=click.FloatRange(0.0, 1.0, min_open=True),
              help="With --aggregate cvar: the share of the worst cycles averaged.")
@click.option("--scheduler", default="local", show_default=True,
              metavar="local|serial|ADDRESS",
              help="With --trials or --vary: where the evaluations (the co-design: each "
                   "motor) run: an embedded Dask LocalCluster, "
                   "this process only, or an existing Dask scheduler's address "
                   "(tcp://HOST:8786).")
@click.option("--workers", type=click.IntRange(1, 4096), default=None,
              help="With --scheduler local: worker processes (default: the cores).")
@click.option("--stiffness-max", default=2.0e5, show_default=True, metavar="N_PER_M",
              type=click.FloatRange(0.0, 1e8, min_open=True),
              help="Upper bound of the stiffness [N/m].")
@click.option("--free-length-mm", "free_length_mm", default="5,150", show_default=True,
              metavar="MIN,MAX", help="Bounds of the free length [mm].")
@click.option("--half-width-mm", default=8.0, show_default=True, metavar="MM",
              type=click.FloatRange(0.0, 100.0),
              help="Attachment points may lie this far across each link (and anywhere "
                   "along it) [mm].")
@click.option("--rms-limit", is_flag=True,
              help="Also constrain the RMS motor current to the motor's continuous limit "
                   "(by default it is reported, not constrained).")
@click.option("--seed", default=0, show_default=True, type=click.IntRange(0),
              help="Random seed (>= 0).")
@click.option("--generations", default=60, show_default=True, type=click.IntRange(1, 100_000))
@click.option("--population", default=12, show_default=True, type=click.IntRange(4, 10_000),
              help="Population per variable (differential evolution's popsize).")
@click.option("--vary", "vary_list", metavar="PARTS",
              help="Co-design: any of spring,trajectory,drive,geometry (comma-separated), "
                   "each motor optimised on its own; without spring, the best design with no "
                   "spring (the fair baseline); geometry varies the linkage under the build "
                   "constraints. Default: springs only, on the design's trajectory and drive.")
@click.option("--ankle-band-deg", type=click.FloatRange(0.0, 90.0, min_open=True),
              default=5.0, show_default=True, metavar="DEG",
              help="With --vary trajectory or geometry: the prosthesis ankle within this "
                   "band of the target motion [deg] (assumption).")
@click.option("--work-fraction", type=click.FloatRange(0.0, 1000.0), default=1.0,
              show_default=True,
              help="With --vary trajectory or geometry: deliver at least this share of the "
                   "data's net ankle work per stride.")
@click.option("--trajectory-profile", type=click.Choice(["track", "seed", "design"]),
              default="track", show_default=True,
              help="With --vary trajectory: the stroke profile whose parameters vary: track "
                   "(the data's ankle angle, offset and reshaped by three harmonics), seed (one "
                   "opening and closing of the screw) or the design's own.")
@click.option("--motors", "motors_source", metavar="catalogue|design|FILE",
              help="With --vary: the motors to co-design for, each on its own: the bundled "
                   "catalogue (default when the drive varies), the design's own motor "
                   "(default otherwise), or the catalogue plus the rows of a CSV FILE.")
@click.option("--envelope-mm", "envelope_mm", default="130,105", show_default=True,
              metavar="WIDTH,HEIGHT",
              help="With --vary geometry: the box the joints must fit over the whole stroke, "
                   "fore-aft width and build height below the shank's end [mm] (assumption: "
                   "Table 1's 119.1 x 94.4 mm plus about 10 %).")
@click.option("--min-link-mm", default=25.0, show_default=True, metavar="MM",
              type=click.FloatRange(0.0, 1000.0, min_open=True),
              help="With --vary geometry: no link shorter than this [mm] (assumption).")
@click.option("--ankle-range-deg", "ankle_range_deg", default=None, metavar="LOW,HIGH",
              help="With --vary geometry: the ankle angles the linkage must reach over its "
                   "stroke [deg], + dorsiflexion. Default Table 1's reach, -9.61,-0.05.")
@click.option("--lead-range", "lead_range", metavar="MIN,MAX",
              help="With --vary ...,drive: the screw lead's range [mm] (default 1,10).")
@click.option("--leads", "leads_list", metavar="LIST",
              help="With --vary ...,drive: standard leads to snap to [mm], e.g. 1,2,2.5,4,5 "
                   "(the lead's range is theirs unless --lead-range is given).")
@click.option("--ratio-range", "ratio_range", metavar="MIN,MAX",
              help="With --vary ...,drive: the reduction ratio's range [-] (default 1,5).")
@click.option("--screws", "screws_file", type=click.Path(dir_okay=False, path_type=Path),
              help="With --vary ...,drive: a CSV of real ball screws (name, lead_mm, "
                   "diameter_mm, efficiency_driving, efficiency_backdriven, inertia_kg_m2, "
                   "source): the search chooses one row and uses its own efficiencies and "
                   "inertia.")
@click.option("--resume", is_flag=True, help="Continue from the checkpoints in --out.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@OUT_OPTION
def optimize(design_file: Path | None, objective: str, pareto_list: str, pair_list: str,
             mode: str, two_springs: bool, robust: str | None, aggregate: str,
             trials_source: str | None, cvar_alpha: float, scheduler: str,
             workers: int | None, stiffness_max: float, free_length_mm: str,
             half_width_mm: float, rms_limit: bool,
             seed: int, generations: int, population: int, vary_list: str | None,
             ankle_band_deg: float, work_fraction: float, trajectory_profile: str,
             motors_source: str | None, envelope_mm: str, min_link_mm: float,
             ankle_range_deg: str | None, lead_range: str | None, leads_list: str | None,
             ratio_range: str | None, screws_file: Path | None, resume: bool, quiet: bool,
             out_dir: Path) -> None:
    """Optimise spring stiffness, free length and attachment points against the motor.

    Writes best_design.toml (for simulate/study --design), pareto.csv and pareto.png/svg,
    comparison.png/svg, optimization.json and report.html (optimum vs no spring vs the seed's
    spring). Checkpoints every generation; --resume continues an interrupted run exactly.
    With --trials, a robust design over a trial set against the single-trial optimum
    (robust.json, per_cycle.csv, spread.png/svg, report.html), on Dask (--scheduler).
    """
    from tqdm import tqdm

    from ankleopt.optimize.runner import OptimizeSettings, optimize_springs
    from ankleopt.report.optimize import optimization_text, write_optimization
    from ankleopt.springs import SpringMode

    pareto = _names(pareto_list)
    bad = [p for p in pareto if p not in OBJECTIVE_NAMES]
    if bad or len(pareto) < 2 or len(set(pareto)) != len(pareto):
        raise click.BadParameter(f"--pareto needs two or more different objectives of "
                                 f"{list(OBJECTIVE_NAMES)}, got {pareto_list!r}")
    pairs = _names(pair_list)
    if not pairs:
        raise click.BadParameter("--pairs needs at least one link pair, e.g. 3-4")
    try:
        low, high = (float(v) / 1000.0 for v in free_length_mm.split(","))
    except ValueError:
        raise click.BadParameter(f"--free-length-mm needs MIN,MAX in mm, got "
                                 f"{free_length_mm!r}") from None
    if not 0.0 < low < high <= 1000.0:
        raise click.BadParameter(f"--free-length-mm needs 0 < MIN < MAX <= 1000000, got "
                                 f"{free_length_mm!r}")
    if two_springs and len(pairs) < 2:
        _fail(click.BadParameter("--two-springs needs two pairs, e.g. --pairs 3-4,2-3"))
    from ankleopt.cli_codesign import _transmission

    transmission = _transmission(_names(vary_list or ""), lead_range, leads_list, ratio_range,
                                 screws_file)
    if trials_source is not None:
        from ankleopt.cli_robust import robust_command

        robust_command(design_file=design_file, trials=trials_source, aggregate=aggregate,
                       cvar_alpha=cvar_alpha, scheduler=scheduler, workers=workers,
                       robust=robust, objective=objective, vary=vary_list, pairs=pairs,
                       mode=mode, two_springs=two_springs, stiffness_max=stiffness_max,
                       free_length=(low, high), half_width=half_width_mm / 1000.0,
                       rms_limit=rms_limit, seed=seed, generations=generations,
                       population=population, motors_source=motors_source,
                       task=(ankle_band_deg, work_fraction), transmission=transmission,
                       resume=resume, quiet=quiet, out_dir=out_dir)
        return
    if cvar_alpha != 0.2:
        _fail(click.BadParameter("--cvar-alpha goes with --trials"))
    if vary_list is not None:
        from ankleopt.cli_codesign import _build_limits, _codesign

        build = _build_limits(envelope_mm, min_link_mm, ankle_range_deg)
        _codesign(design_file, objective, _names(vary_list), pairs, mode, stiffness_max,
                  (low, high), half_width_mm / 1000.0, seed, generations, motors_source,
                  (ankle_band_deg, work_fraction), trajectory_profile, (scheduler, workers),
                  resume, quiet, out_dir, build=build, transmission=transmission)
        return
    if scheduler != "local" or workers is not None:
        _fail(click.BadParameter("--scheduler and --workers go with --trials or --vary"))
    if motors_source is not None:
        _fail(click.BadParameter("--motors goes with --vary (the co-design)"))
    settings = _run(OptimizeSettings, objective=objective, pareto=tuple(pareto),
                    pairs=tuple(pairs), mode=SpringMode(mode), two_springs=two_springs,
                    robust=cast(Robust, robust), aggregate=cast(Aggregate, aggregate),
                    stiffness_bounds=(0.0, stiffness_max), free_length_bounds=(low, high),
                    half_width=half_width_mm / 1000.0, rms_limit=rms_limit, seed=seed,
                    generations=generations, population=population)

    def body(folder: Path) -> Outcome:
        design = _design(design_file)
        checkpoints = folder / "checkpoints"
        finished = out_dir / "checkpoints"
        if resume and not checkpoints.exists() and finished.is_dir():
            shutil.copytree(finished, checkpoints)  # resume a finished run: reproduce it
        phases = len(settings.groups) + 1  # every search, then the Pareto front
        with tqdm(total=generations * phases, desc="optimize", unit="gen",
                  disable=_progress_disabled(quiet), leave=False) as bar:
            done: dict[str, int] = {}

            def tick(phase: str, generation: int, total: int) -> None:
                start = done.setdefault(phase, len(done) * total)
                bar.set_postfix_str(phase)
                bar.n = start + generation
                bar.refresh()

            result = optimize_springs(design, settings, checkpoint_dir=checkpoints,
                                      resume=resume, progress=tick)
        paths = write_optimization(result, folder, command=_command_line())
        code = EXIT_OK if result.best.result.feasible else EXIT_NO_FEASIBLE_DESIGN
        return Outcome(optimization_text(result), paths, exit_code=code, list_paths=False)

    _execute(out_dir, body, resumable=True, resume=resume)


# the commands defined in their own modules register themselves on ``main`` when imported
from ankleopt import cli_explore, cli_population  # noqa: E402, F401

if __name__ == "__main__":  # pragma: no cover
    main()
