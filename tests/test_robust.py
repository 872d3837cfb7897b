"""Robust designs over a set of cycles: the aggregates by hand, the cycle-set problem against
the spring problem's own multi-cycle evaluation, serial against a real LocalCluster of two
worker processes (bit for bit, also with a worker killed mid-run), the robust optimum against
the single-trial optimum, and the command line."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given
from hypothesis import strategies as st

from ankleopt.cli import main
from ankleopt.errors import OptimizationError
from ankleopt.optimize.codesign import CoDesignSettings
from ankleopt.optimize.problem import Evaluation, SpringProblem, SpringSlot
from ankleopt.optimize.robust import CycleSetProblem, aggregate, plan_tasks
from ankleopt.optimize.robust_runner import (
    RobustSettings,
    TrialCycles,
    bundled_trial_cycles,
    robust_codesign,
    robust_springs,
)
from ankleopt.optimize.runner import OptimizeSettings
from ankleopt.parallel import TaskPool
from ankleopt.simulation import Design


@pytest.fixture(scope="module")
def cluster() -> TaskPool:
    with TaskPool("local", workers=2) as pool:
        yield pool


@pytest.fixture(scope="module")
def trials() -> TrialCycles:
    return bundled_trial_cycles()


@pytest.fixture(scope="module")
def problems(trials: TrialCycles) -> list[SpringProblem]:
    design = Design()
    slot = SpringSlot.along_links(design.geometry, "3-4")
    return [SpringProblem(design, [slot], cycles=[g]) for g in trials.gaits]


def random_designs(problem: SpringProblem, m: int, seed: int = 0) -> np.ndarray:
    bounds = np.array(problem.bounds)
    rng = np.random.default_rng(seed)
    return bounds[:, 0] + rng.random((m, bounds.shape[0])) * (bounds[:, 1] - bounds[:, 0])


# -- the aggregates ---------------------------------------------------------------------------
def test_aggregates_by_hand() -> None:
    v = np.array([[3.0, 1.0, 5.0, 2.0, 4.0]])
    assert aggregate(v, "mean")[0] == 3.0
    assert aggregate(v, "worst")[0] == 5.0
    assert aggregate(v, "cvar", 0.2)[0] == 5.0            # the worst fifth: one cycle
    assert aggregate(v, "cvar", 0.4)[0] == 4.5            # (5 + 4) / 2
    assert aggregate(v, "cvar", 0.5)[0] == pytest.approx((5 + 4 + 0.5 * 3) / 2.5, abs=1e-15)
    assert aggregate(v, "cvar", 1.0)[0] == pytest.approx(3.0, abs=1e-15)  # the mean
    assert aggregate(v, "cvar", 0.01)[0] == pytest.approx(5.0, abs=1e-15)  # -> the worst
    assert aggregate(np.array([7.0]), "cvar", 0.2) == 7.0  # one cycle: itself


@pytest.mark.parametrize(("how", "alpha", "match"), [
    ("median", 0.2, "aggregate 'median' is not one of mean, worst, cvar"),
    ("cvar", 0.0, r"cvar_alpha = 0.0 must be within \(0, 1\]"),
    ("cvar", 1.5, r"cvar_alpha = 1.5 must be within \(0, 1\]")])
def test_bad_aggregate_is_named(how: str, alpha: float, match: str) -> None:
    with pytest.raises(OptimizationError, match=match):
        aggregate(np.ones((1, 3)), how, alpha)


@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=30), st.integers(1, 30))
def test_cvar_of_k_worst_is_their_mean(values: list[float], k: int) -> None:
    k = min(k, len(values))
    top = sorted(values, reverse=True)[:k]
    expected = sum(top) / k
    got = float(aggregate(np.array(values), "cvar", k / len(values)))
    assert got == pytest.approx(expected, rel=1e-9, abs=1e-6)
    assert float(np.mean(values)) - 1e-6 <= got <= max(values) + 1e-6


@given(st.integers(1, 60), st.integers(1, 12), st.integers(1, 200))
def test_plan_covers_every_design_and_cycle_once(designs: int, cycles: int, size: int) -> None:
    seen = np.zeros((cycles, designs), dtype=int)
    for group, part in plan_tasks(designs, cycles, size):
        seen[group, part] += 1
    assert np.all(seen == 1)


# -- the cycle-set problem --------------------------------------------------------------------
@pytest.mark.parametrize("how", ["mean", "worst"])
def test_cycle_set_equals_the_spring_problems_own_multi_cycle_evaluation(
        problems: list[SpringProblem], trials: TrialCycles, how: str) -> None:
    design = Design()
    slot = SpringSlot.along_links(design.geometry, "3-4")
    together = SpringProblem(design, [slot], cycles=list(trials.gaits), aggregate=how)
    x = random_designs(together, 200)
    expected = together.evaluate(x)
    got = CycleSetProblem(problems, trials.labels, aggregate=how).evaluate(x)
    for name in expected.objectives:
        np.testing.assert_allclose(got.objectives[name], expected.objectives[name], rtol=1e-12)
        np.testing.assert_allclose(got.per_cycle[name], expected.per_cycle[name], rtol=1e-12)
    assert got.constraints.keys() == expected.constraints.keys()
    for key in expected.constraints:
        np.testing.assert_allclose(got.constraints[key], expected.constraints[key], rtol=1e-12,
                                   atol=1e-14)
    assert np.array_equal(got.feasible, expected.feasible)


def test_how_designs_are_split_into_tasks_changes_no_bit(problems: list[SpringProblem],
                                                        trials: TrialCycles) -> None:
    x = random_designs(problems[0], 101, seed=3)
    one = CycleSetProblem(problems, trials.labels, aggregate="cvar", task_size=10**9)
    many = CycleSetProblem(problems, trials.labels, aggregate="cvar", task_size=7)
    assert len(plan_tasks(101, len(problems), 7)) > len(problems)
    assert_same(one.evaluate(x), many.evaluate(x))


def assert_same(a: Evaluation, b: Evaluation) -> None:
    for field in ("objectives", "per_cycle", "constraints", "details"):
        left, right = getattr(a, field), getattr(b, field)
        assert left.keys() == right.keys()
        for key in left:
            assert np.array_equal(left[key], right[key]), (field, key)


def test_local_cluster_equals_serial_bit_for_bit(problems: list[SpringProblem],
                                                trials: TrialCycles, cluster: TaskPool) -> None:
    x = random_designs(problems[0], 300, seed=5)
    serial = CycleSetProblem(problems, trials.labels, aggregate="worst", task_size=60)
    parallel = CycleSetProblem(problems, trials.labels, aggregate="worst", task_size=60,
                               pool=cluster)
    assert_same(serial.evaluate(x), parallel.evaluate(x))


class DiesOnce:
    """A per-cycle problem whose first evaluation kills its worker process (marker file)."""

    def __init__(self, inner: SpringProblem, marker: str) -> None:
        self.inner, self.marker = inner, marker

    def variable_names(self) -> list[str]:
        return self.inner.variable_names()

    @property
    def bounds(self) -> list[tuple[float, float]]:
        return self.inner.bounds

    @property
    def design_limits(self) -> dict[str, float]:
        return self.inner.design_limits

    def evaluate(self, x: np.ndarray) -> Evaluation:
        if not os.path.exists(self.marker):
            Path(self.marker).write_text("killed once")
            os._exit(1)
        return self.inner.evaluate(x)


def test_a_worker_killed_mid_evaluation_changes_nothing(
        problems: list[SpringProblem], trials: TrialCycles, cluster: TaskPool,
        tmp_path: Path) -> None:
    x = random_designs(problems[0], 120, seed=8)
    marker = tmp_path / "killed"
    dying = [problems[0], problems[1], DiesOnce(problems[2], str(marker)), *problems[3:]]
    parallel = CycleSetProblem(dying, trials.labels, aggregate="mean", task_size=40,
                               pool=cluster)  # type: ignore[arg-type]
    got = parallel.evaluate(x)
    assert marker.exists()
    assert_same(CycleSetProblem(problems, trials.labels, aggregate="mean").evaluate(x), got)


def test_cycles_must_share_variables_and_labels_be_unique(problems: list[SpringProblem],
                                                          trials: TrialCycles) -> None:
    with pytest.raises(OptimizationError, match="unique label"):
        CycleSetProblem(problems[:2], ["a", "a"])
    design = Design()
    other = SpringProblem(design, [SpringSlot.along_links(design.geometry, "2-3")],
                          cycles=[trials.gaits[0]])
    with pytest.raises(OptimizationError, match="variables or bounds differ"):
        CycleSetProblem([problems[0], other], ["a", "b"])


# -- the robust runs --------------------------------------------------------------------------
def test_robust_springs_serial_equals_cluster_and_beats_single(trials: TrialCycles,
                                                              cluster: TaskPool) -> None:
    settings = OptimizeSettings(generations=8)
    address = cluster.client.scheduler.address
    runs = {name: robust_springs(settings=settings, trials=trials, robust=RobustSettings(
        aggregate="worst", scheduler=name, task_size=100)) for name in ("serial", address)}
    serial, parallel = runs["serial"], runs[address]
    assert parallel.workers == 2 and serial.workers == 1
    assert np.array_equal(serial.best.robust.x, parallel.best.robust.x)
    assert serial.best.robust.history == parallel.best.robust.history
    for key, values in serial.robust_cycles.values.items():
        assert np.array_equal(values, parallel.robust_cycles.values[key])
    best = serial.best
    # the robust optimum is no worse on the aggregate than the single-trial optimum
    assert best.value <= best.single_aggregate("energy")
    # its aggregate is the worst cycle's energy of the full simulation (the fast path is exact)
    energies = serial.robust_cycles.values["electrical_energy_per_stride_J"]
    assert best.value == pytest.approx(float(np.max(energies)), rel=1e-9)
    assert serial.robust_cycles.cycles_within_limits == len(trials.labels)


def test_robust_codesign_beats_single_and_is_the_same_on_the_cluster(
        trials: TrialCycles, cluster: TaskPool) -> None:
    subset = TrialCycles(labels=trials.labels[:3], gaits=trials.gaits[:3], source="test")
    settings = CoDesignSettings(vary=("spring", "drive"))
    address = cluster.client.scheduler.address
    runs = [robust_codesign(Design(), settings, subset, RobustSettings(
        aggregate="cvar", cvar_alpha=0.5, scheduler=name, task_size=20), generations=3)
        for name in ("serial", address)]
    assert np.array_equal(runs[0].best.robust.x, runs[1].best.robust.x)
    best = runs[0].best
    assert best.value <= best.single_aggregate("energy")
    assert runs[0].best_design.drive.screw.lead == pytest.approx(
        best.robust.x[best.problem.variable_names().index("drive_lead")])


def test_trials_and_robust_are_exclusive() -> None:
    with pytest.raises(OptimizationError, match="give one"):
        robust_springs(settings=OptimizeSettings(robust="both-sides"),
                       robust=RobustSettings(scheduler="serial"))


# -- the command line -------------------------------------------------------------------------
def test_cli_trials_writes_the_comparison(tmp_path: Path) -> None:
    out = tmp_path / "robust"
    result = CliRunner().invoke(main, ["optimize", "--trials", "bundled", "--aggregate", "cvar",
                                       "--cvar-alpha", "0.34", "--scheduler", "serial",
                                       "--generations", "4", "--quiet", "--out", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "robust.json").read_text())
    assert summary["trials"]["cycles"] == 6 and summary["aggregate"] == "cvar"
    assert summary["best"]["robust_value"] <= summary["best"]["single_trial_value_on_set"]
    assert len(summary["per_cycle"]) == 6
    for name in ("best_design.toml", "single_trial_design.toml", "per_cycle.csv", "spread.png",
                 "report.html"):
        assert (out / name).is_file()
    assert "single-trial optimum" in (out / "report.html").read_text()


@pytest.mark.parametrize(("args", "message"), [
    (["--trials", "bundled", "--robust", "both-sides"], "give one"),
    (["--trials", "bundled", "--scheduler", "nowhere"], "scheduler 'nowhere' is not"),
    (["--trials", "bundled", "--aggregate", "cvar", "--cvar-alpha", "0"], "--cvar-alpha"),
    (["--aggregate", "cvar"], "aggregate 'cvar' is not 'mean' or 'worst'")])
def test_cli_bad_robust_options_are_one_line(tmp_path: Path, args: list[str],
                                             message: str) -> None:
    result = CliRunner().invoke(main, ["optimize", *args, "--generations", "1", "--quiet",
                                       "--out", str(tmp_path / "x")])
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert "Traceback" not in result.output


def test_cli_manifest_with_one_bad_file_runs_the_others_and_names_it(tmp_path: Path) -> None:
    from importlib.resources import files

    data = Path(str(files("ankleopt") / "data" / "schwartz2008"))
    manifest = tmp_path / "trials.toml"
    manifest.write_text(
        "schema_version = 1\n[defaults]\nside = \"right\"\n"
        f"[[trials]]\nlabel = \"free\"\nfile = \"{(data / 'free.csv').as_posix()}\"\n"
        f"[[trials]]\nlabel = \"broken\"\nfile = \"missing.csv\"\n"
        f"[[trials]]\nlabel = \"fast\"\nfile = \"{(data / 'fast.csv').as_posix()}\"\n")
    out = tmp_path / "robust"
    result = CliRunner().invoke(main, ["optimize", "--trials", str(manifest), "--scheduler",
                                       "serial", "--generations", "3", "--quiet", "--out",
                                       str(out)])
    assert result.exit_code == 4, result.output  # some trials failed, the others' results
    summary = json.loads((out / "robust.json").read_text())
    assert summary["trials"]["labels"] == ["free/right/cycle0", "fast/right/cycle0"]
    [error] = summary["trials"]["errors"]
    assert "broken" in error and "missing.csv" in error
    assert "error (trial set):" in result.output and "broken" in result.output


def _readme_robust_rows() -> list[list[str]]:
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = readme.split("<!-- robust-numbers:")[1].split("\n\n")[0]
    return [[c.strip() for c in line.split("|")[1:-1]] for line in block.splitlines()
            if line.startswith("| ") and not line.startswith("| --aggregate")]


@pytest.mark.slow
@pytest.mark.parametrize("row", _readme_robust_rows(), ids=lambda r: r[0])
def test_readme_robust_table(tmp_path: Path, row: list[str]) -> None:
    """The README's robust-against-single table is what its command prints now (serial: the
    same bits as the default LocalCluster, tested above)."""
    how, robust, single, robust_worst, single_worst, robust_mean, single_mean, within = row
    result = CliRunner().invoke(main, ["optimize", "--trials", "schwartz2008", "--aggregate",
                                       how, "--scheduler", "serial", "--quiet", "--out",
                                       str(tmp_path)])
    assert result.exit_code == 0, result.output
    best = json.loads((tmp_path / "robust.json").read_text())["best"]
    spread = best["spread_full_simulation"]
    assert f"{best['robust_value']:.2f}" == robust
    assert f"{best['single_trial_value_on_set']:.2f}" == single
    assert f"{spread['robust']['max']:.2f}" == robust_worst
    assert f"{spread['single']['max']:.2f}" == single_worst
    assert f"{spread['robust']['mean']:.2f}" == robust_mean
    assert f"{spread['single']['mean']:.2f}" == single_mean
    counts = best["cycles_within_every_rating"]
    assert within == f"{counts['robust']} and {counts['single']} of 5"


def test_cli_dask_options_without_trials_are_refused(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["optimize", "--workers", "2", "--out",
                                       str(tmp_path / "x")])
    assert result.exit_code == 2
    assert "go with --trials" in result.output


def test_a_violation_names_its_worst_cycle_and_that_cycles_limit(
        problems: list[SpringProblem], trials: TrialCycles) -> None:
    problem = CycleSetProblem(problems, trials.labels, aggregate="mean")
    x = random_designs(problems[0], 400, seed=11)
    evaluation = problem.evaluate(x)
    index = int(np.argmax(evaluation.constraints["spring_force"]))
    assert evaluation.constraints["spring_force"][index] > 0  # some design is too stiff
    per_cycle = [p.evaluate(x[index]).details["spring_force"][0] for p in problems]
    worst = int(np.argmax(per_cycle))
    [message] = [m for m in evaluation.violations(index, problem.design_limits)
                 if m.startswith("peak |spring force|")]
    assert f"{per_cycle[worst]:.4g} N" in message
    assert message.endswith(f"(cycle {trials.labels[worst]})")


def test_resuming_a_finished_robust_run_reproduces_it(trials: TrialCycles, tmp_path: Path) -> None:
    subset = TrialCycles(labels=trials.labels[:2], gaits=trials.gaits[:2], source="test")
    settings = OptimizeSettings(generations=4)
    robust = RobustSettings(aggregate="mean", scheduler="serial")
    first = robust_springs(settings=settings, trials=subset, robust=robust,
                           checkpoint_dir=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robust_3-4_energy.npz",
                                                          "single_3-4_energy.npz"]
    again = robust_springs(settings=settings, trials=subset, robust=robust,
                           checkpoint_dir=tmp_path, resume=True)
    assert np.array_equal(first.best.robust.x, again.best.robust.x)
    assert first.best.robust.history == again.best.robust.history
    other = RobustSettings(aggregate="worst", scheduler="serial")  # another problem
    with pytest.raises(OptimizationError):
        robust_springs(settings=settings, trials=subset, robust=other,
                       checkpoint_dir=tmp_path, resume=True)


def test_cli_trials_with_vary_runs_the_robust_codesign(tmp_path: Path) -> None:
    out = tmp_path / "cd"
    result = CliRunner().invoke(main, ["optimize", "--trials", "bundled", "--vary",
                                       "spring,drive", "--motors", "design", "--generations",
                                       "2", "--scheduler", "serial", "--quiet", "--out",
                                       str(out)])
    assert result.exit_code in (0, 3), result.output
    summary = json.loads((out / "robust.json").read_text())
    assert summary["kind"] == "codesign" and summary["options"]["vary"] == ["spring", "drive"]
    assert len(summary["candidates"]) == 1  # the design's own motor
    assert summary["best"]["robust_value"] <= summary["best"]["single_trial_value_on_set"] or (
        summary["best"]["single_trial_violated_limits_on_set"])


def test_cli_default_local_cluster_gives_the_serial_numbers(tmp_path: Path) -> None:
    summaries = []
    for extra in (["--scheduler", "serial"], ["--workers", "2"]):  # default: LocalCluster
        out = tmp_path / extra[0].strip("-")
        result = CliRunner().invoke(main, ["optimize", "--trials", "bundled", "--aggregate",
                                           "worst", "--generations", "3", "--quiet", *extra,
                                           "--out", str(out)])
        assert result.exit_code == 0, result.output
        summaries.append(json.loads((out / "robust.json").read_text()))
    serial, local = summaries
    assert (serial["scheduler"], local["scheduler"], local["workers"]) == ("serial", "local", 2)
    assert serial["candidates"] == local["candidates"]
    assert serial["per_cycle"] == local["per_cycle"]


def test_cli_resume_of_a_finished_robust_folder_reproduces_it(tmp_path: Path) -> None:
    out = tmp_path / "r"
    args = ["optimize", "--trials", "bundled", "--generations", "3", "--scheduler", "serial",
            "--quiet", "--out", str(out)]
    assert CliRunner().invoke(main, args).exit_code == 0
    first = json.loads((out / "robust.json").read_text())
    result = CliRunner().invoke(main, [*args, "--resume"])
    assert result.exit_code == 0, result.output
    again = json.loads((out / "robust.json").read_text())
    assert first["candidates"] == again["candidates"]
    assert first["per_cycle"] == again["per_cycle"]
