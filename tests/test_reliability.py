"""Reliability: transactional output folders, one-line errors, exit codes, Ctrl-C, safe and
exact checkpoints (README, "Reliability")."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import ankleopt
from ankleopt import OptimizationError
from ankleopt.cli import main
from ankleopt.io.folder import MARKER, partial_folder
from ankleopt.optimize.checkpoint import VERSION, load_checkpoint, save_checkpoint
from ankleopt.optimize.problem import SpringProblem, SpringSlot
from ankleopt.optimize.search import optimize_pareto, optimize_single
from ankleopt.simulation import Design

COMMANDS = {
    "kinematics": ["kinematics", "--samples", "5"],
    "gait": ["gait"],
    "simulate": ["simulate"],
    "study": ["study", "--quiet", "--stiffness", "0,1000", "--pairs", "3-4,2-3"],
    "optimize": ["optimize", "--quiet", "--generations", "2"],
    "population": ["population", "--trials", "subject01", "--samples", "200"],
}


def _one_line_error(result) -> str:
    """The command failed with exit code 2 and one line starting 'error:' (no traceback)."""
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file()}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_out_under_a_file_is_one_line_before_any_work(tmp_path, command):
    blocker = tmp_path / "results.txt"
    blocker.write_text("not a folder")
    result = CliRunner().invoke(main, [*COMMANDS[command], "--out", str(blocker / "out")])
    line = _one_line_error(result)
    assert "is a file, not a folder" in line
    assert blocker.read_text() == "not a folder"


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_out_that_refuses_writes_is_one_line(tmp_path, monkeypatch, command):
    # root may write anywhere, so a folder that refuses writes is simulated at the OS call
    import ankleopt.io.folder as folder

    def refuse(self, *args, **kwargs):
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(folder.Path, "mkdir", refuse)
    result = CliRunner().invoke(main, [*COMMANDS[command], "--out", str(tmp_path / "out")])
    assert "Permission denied" in _one_line_error(result)
    assert not (tmp_path / "out").exists()


def test_a_folder_of_someone_elses_files_is_never_replaced(tmp_path):
    mine = tmp_path / "thesis"
    mine.mkdir()
    (mine / "chapter1.tex").write_text("my work")
    result = CliRunner().invoke(main, ["gait", "--out", str(mine)])
    assert "did not write" in _one_line_error(result)
    assert _snapshot(mine) == {"chapter1.tex": b"my work"}


def test_results_replace_earlier_results_whole(tmp_path):
    out = tmp_path / "out"
    first = CliRunner().invoke(main, ["simulate", "--out", str(out)])
    assert first.exit_code == 0, first.output
    (out / "stale.csv").write_text("from an older version")  # a file the new run does not write
    again = CliRunner().invoke(main, ["kinematics", "--samples", "5", "--out", str(out)])
    assert again.exit_code == 0, again.output
    names = set(_snapshot(out))
    assert names == {MARKER, "kinematics.csv", "kinematics_methods.png", "kinematics_methods.svg",
                     "mechanism.png", "mechanism.svg"}
    assert not partial_folder(out).exists()


def test_printed_paths_are_the_final_ones(tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["gait", "--out", str(out)])
    assert f"wrote {out / 'gait_cycle.csv'}" in result.output
    assert ".partial" not in result.output


def _ankleopt(args: list[str], cwd: Path, interrupt_after: float | None = None
              ) -> subprocess.CompletedProcess[str]:
    """Run the installed command in a subprocess; optionally send SIGINT (Ctrl-C) after a delay.
    """
    process = subprocess.Popen(
        [sys.executable, "-c", "from ankleopt.cli import main; main()", *args], cwd=cwd,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    if interrupt_after is not None:
        time.sleep(interrupt_after)
        process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=600)
    return subprocess.CompletedProcess(process.args, process.returncode, out, err)


@pytest.mark.slow
@pytest.mark.parametrize("delay", [1.0, 2.0, 3.5])
def test_ctrl_c_during_study_leaves_the_previous_results(tmp_path, delay):
    out = tmp_path / "res"
    first = _ankleopt(["study", "--quiet", "--out", "res"], tmp_path)
    assert first.returncode == 0, first.stderr
    before = _snapshot(out)
    second = _ankleopt(["study", "--quiet", "--stiffness", "0,2000", "--out", "res"], tmp_path,
                       interrupt_after=delay)
    if second.returncode == 0:  # finished before the signal: the new complete results
        assert json.loads((out / "summary.json").read_text())["stiffnesses_N_per_m"] == [
            0.0, 2000.0]
    else:
        assert second.returncode == 130, second.stderr
        assert "Traceback" not in second.stderr
        # "interrupted: res is unchanged", or "nothing was written" before the work began
        assert second.stderr.startswith("interrupted")
        assert _snapshot(out) == before
    assert not partial_folder(out).exists()


def _comparable(folder: Path) -> dict[str, object]:
    summary = json.loads((folder / "optimization.json").read_text())
    summary.pop("command")
    return {"summary": summary, "design": (folder / "best_design.toml").read_text(),
            "pareto": (folder / "pareto.csv").read_text()}


@pytest.mark.slow
def test_ctrl_c_during_optimize_then_resume_is_identical(tmp_path):
    args = ["optimize", "--quiet", "--generations", "120"]
    whole = _ankleopt([*args, "--out", "whole"], tmp_path)
    assert whole.returncode == 0, whole.stderr
    reference = _comparable(tmp_path / "whole")
    for delay in (1.5, 3.0):
        out = tmp_path / f"cut{delay}"
        cut = _ankleopt([*args, "--out", out.name], tmp_path, interrupt_after=delay)
        if cut.returncode == 130:
            assert "--resume" in cut.stderr and "Traceback" not in cut.stderr
            assert not out.exists()  # nothing half-written where the results go
            assert partial_folder(out).is_dir()  # kept for --resume (checkpoints, if any)
        resumed = _ankleopt([*args, "--resume", "--out", out.name], tmp_path)
        assert resumed.returncode == 0, resumed.stderr
        assert _comparable(out) == reference
    # resuming a finished folder reproduces it without further work
    again = _ankleopt([*args, "--resume", "--out", "whole"], tmp_path)
    assert again.returncode == 0, again.stderr
    assert _comparable(tmp_path / "whole") == reference


def test_corrupt_checkpoint_is_one_line(tmp_path):
    out = tmp_path / "out"
    args = ["optimize", "--quiet", "--generations", "2", "--out", str(out)]
    assert CliRunner().invoke(main, args).exit_code == 0
    checkpoint = next((out / "checkpoints").glob("de_*.npz"))
    checkpoint.write_bytes(checkpoint.read_bytes()[:100])  # truncated
    line = _one_line_error(CliRunner().invoke(main, [*args, "--resume"]))
    assert "not a readable ankleopt checkpoint" in line
    assert checkpoint.read_bytes()[:2] == b"PK"  # the finished folder was left as it was


@pytest.mark.parametrize("content", [
    b"",
    b"\x80\x04\x95 pickled data",
    b"garbage that is no zip",
])
def test_foreign_checkpoint_files_are_refused(tmp_path, content):
    path = tmp_path / "ck.npz"
    path.write_bytes(content)
    with pytest.raises(OptimizationError, match="not a readable ankleopt checkpoint"):
        load_checkpoint(path, kind="de", fingerprint="x")


def test_pickled_arrays_in_a_checkpoint_are_not_loaded(tmp_path):
    path = tmp_path / "ck.npz"
    with path.open("wb") as handle:
        np.savez(handle, meta=np.array(json.dumps({"format": "ankleopt-checkpoint"})),
                 payload=np.array([object()], dtype=object))
    with pytest.raises(OptimizationError, match="not a readable ankleopt checkpoint"):
        load_checkpoint(path, kind="de", fingerprint="x")


def test_checkpoint_version_and_owner_are_checked(tmp_path):
    path = save_checkpoint(tmp_path / "ck.npz", kind="de", fingerprint="abc",
                           meta={"generations": 1}, arrays={"x": np.zeros(3)})
    meta, arrays = load_checkpoint(path, kind="de", fingerprint="abc")
    assert meta["generations"] == 1 and meta["version"] == VERSION
    np.testing.assert_array_equal(arrays["x"], np.zeros(3))
    with pytest.raises(OptimizationError, match="another problem"):
        load_checkpoint(path, kind="de", fingerprint="other")
    with pytest.raises(OptimizationError, match="another problem"):
        load_checkpoint(path, kind="nsga2", fingerprint="abc")
    document = json.loads(str(np.load(path)["meta"]))
    document["version"] = VERSION + 1
    with path.open("wb") as handle:
        np.savez(handle, meta=np.array(json.dumps(document)), x=np.zeros(3))
    with pytest.raises(OptimizationError, match=f"reads version {VERSION}"):
        load_checkpoint(path, kind="de", fingerprint="abc")


@pytest.fixture(scope="module")
def small_problem():
    return SpringProblem(Design(), [SpringSlot(pair="3-4")])


def test_a_converged_search_resumes_without_further_generations(small_problem, tmp_path):
    path = tmp_path / "de.npz"
    # a loose tolerance: differential evolution converges long before its 500 generations
    first = optimize_single(small_problem, "energy", generations=500, tolerance=0.05,
                            checkpoint=path)
    assert first.generations < 500
    saved = path.read_bytes()
    calls: list[int] = []
    again = optimize_single(small_problem, "energy", generations=500, tolerance=0.05,
                            checkpoint=path, resume=True, progress=lambda g, v: calls.append(g))
    assert calls == [] and path.read_bytes() == saved
    assert again.generations == first.generations
    assert again.evaluations == first.evaluations
    assert np.array_equal(again.x, first.x)
    assert again.history == first.history


def test_a_finished_front_resumes_without_further_generations(small_problem, tmp_path):
    path = tmp_path / "front.npz"
    objectives = ["energy", "peak_force"]
    first = optimize_pareto(small_problem, objectives, generations=4, population=12,
                            checkpoint=path)
    saved = path.read_bytes()
    calls: list[int] = []
    again = optimize_pareto(small_problem, objectives, generations=4, population=12,
                            checkpoint=path, resume=True, progress=lambda g, v: calls.append(g))
    assert calls == [] and path.read_bytes() == saved
    assert again.generations == first.generations == 4
    assert again.evaluations == first.evaluations
    assert np.array_equal(again.x, first.x)
    assert np.array_equal(again.values, first.values)


@pytest.mark.slow
def test_no_feasible_design_exits_3_with_the_report_written(tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["optimize", "--quiet", "--rms-limit", "--generations",
                                       "10", "--out", str(out)])
    assert result.exit_code == 3, result.output
    assert "NO, violates" in result.output and "RMS motor current" in result.output
    summary = json.loads((out / "optimization.json").read_text())
    assert summary["best"]["feasible"] is False
    assert any("RMS" in v for v in summary["best"]["violated_limits"])
    assert "violates" in (out / "report.html").read_text()


def test_no_code_executing_deserialiser_in_the_package():
    root = Path(ankleopt.__file__).parent
    offenders = []
    for path in root.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        for word in ("import pickle", "pickle.load", "import dill", "import shelve",
                     "import marshal", "allow_pickle=True", "cloudpickle"):
            if word in text:
                offenders.append(f"{path.relative_to(root)}: {word}")
    assert offenders == []


# --- physically odd designs warned -----------------------------------------------------------

@pytest.fixture(scope="module")
def gait_cycle():
    from ankleopt.gait import load_gait

    return load_gait()


def _warnings(design, gait):
    from ankleopt.simulation import simulate

    result = simulate(design, gait)
    names = [w.name for w in result.warnings()]
    assert [w["name"] for w in result.summary()["warnings"]] == names
    return names, result


@pytest.mark.parametrize(("mode", "free_length", "expected"), [
    ("compression-only", 0.020, "spring_never_engages"),   # shorter than it ever gets
    ("tension-only", 0.060, "spring_never_engages"),       # longer than it ever gets
    ("linear", 0.060, "spring_longer_than_its_gap"),       # the 3-4 gap is 27.4-47.5 mm
    ("linear", 0.020, "spring_never_relaxes"),
])
def test_odd_springs_are_named_warnings(gait_cycle, mode, free_length, expected):
    from ankleopt.springs import Spring, SpringMode

    design = Design(load_mode="free-swing", springs=(
        Spring(pair="3-4", stiffness=1000.0, free_length=free_length, mode=SpringMode(mode)),))
    names, _ = _warnings(design, gait_cycle)
    assert expected in names


def test_a_sound_spring_gives_no_spring_warning(gait_cycle):
    from ankleopt.springs import Spring

    names, _ = _warnings(Design(load_mode="free-swing",
                                springs=(Spring(pair="3-4", stiffness=1000.0),)), gait_cycle)
    assert not [n for n in names if n.startswith("spring")]


def test_motor_limits_are_named_warnings_on_the_console(tmp_path, gait_cycle):
    names, result = _warnings(Design(), gait_cycle)
    assert names.count("motor_limit_exceeded") == len(result.summary()["motor_limits_exceeded"])
    assert names.count("motor_limit_exceeded") >= 1  # the default drive is over its ratings
    out = CliRunner().invoke(main, ["simulate", "--out", str(tmp_path / "o")]).output
    assert "WARNING (motor_limit_exceeded) motor limit exceeded: peak current" in out


def test_results_of_an_earlier_version_without_the_marker_are_replaced(tmp_path):
    old = tmp_path / "results"
    old.mkdir()
    for name in ("summary.json", "report.html", "fig7_stance.png", "curves.csv"):
        (old / name).write_text("from an earlier version")
    (old / "checkpoints").mkdir()
    result = CliRunner().invoke(main, ["gait", "--out", str(old)])
    assert result.exit_code == 0, result.output
    assert (old / "gait_cycle.csv").exists() and not (old / "summary.json").exists()
    # one file of the user's among them: refused, nothing touched
    mixed = tmp_path / "mixed"
    mixed.mkdir()
    (mixed / "summary.json").write_text("x")
    (mixed / "my_notes.txt").write_text("mine")
    assert "did not write" in _one_line_error(CliRunner().invoke(main, ["gait", "--out",
                                                                        str(mixed)]))
    assert _snapshot(mixed) == {"my_notes.txt": b"mine", "summary.json": b"x"}
