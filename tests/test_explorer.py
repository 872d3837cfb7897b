"""The explorer without a browser: its embedded data are exact, the page is self-contained.

The data the page embeds (the force without the edited spring, the spring bases, the drive's
inputs) give back, through ankleopt's own numpy spring law and compiled drive law, what
:func:`ankleopt.simulate` computes with the spring in the full Newton-Euler equations: the
second way of the page's exactness (the first, the page itself in a browser, is
``tests/test_explorer_browser.py``).
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from ankleopt import Design, Spring, simulate
from ankleopt.cli import main
from ankleopt.drive import drive_summary
from ankleopt.optimize.explore import (
    PAIRS,
    design_of_state,
    explorer_data,
    explorer_motors,
    spring_of_state,
)
from ankleopt.report.explorer import explorer_html
from ankleopt.springs import SpringBasis, SpringMode

SPRINGS = (
    Spring(pair="3-4", stiffness=1000.0),
    Spring(pair="2-3", stiffness=30_000.0, preload=-40.0, mode="compression-only",
           attachment_a=(0.03, 0.004), attachment_b=(0.02, -0.003)),
    Spring(pair="1-3", stiffness=60_000.0, mode="clutched", engage=0.9, release=0.5),
    Spring(pair="4-1", stiffness=25_000.0, free_length=0.03, mode="nonlinear-tension-only",
           exponent=1.8, reference_deflection=0.012),
)


@pytest.fixture(scope="module")
def gait():
    return Design().gait.load()


def _evaluate(data: dict, state: dict, design: Design):
    """The state's summary from the embedded data, by ankleopt's numpy path (not the page's
    JavaScript): ``F = F_without + F_s dl/d(stroke)``, then the compiled drive law."""
    arrays = data["arrays"]
    n = arrays["cycle"].size
    force = arrays["base_force"].copy()
    spring = spring_of_state(state)
    if spring is not None:
        basis = data["basis"][state["pair"]]
        basis = SpringBasis(pair=spring.pair, values=basis["values"].reshape(8, n),
                            derivatives=basis["derivatives"].reshape(8, n))
        weights = SpringBasis.weights(state["a"], state["b"])
        free = spring.resolved_free_length(design.geometry) if not spring.mode.is_clutched \
            else 0.0
        engage, release = spring.window
        s = basis.state(weights, spring.stiffness, free, spring.mode,
                        exponent=spring.resolved_exponent,
                        reference_deflection=spring.resolved_reference_deflection,
                        engage=engage, release=release, cycle=arrays["cycle"])
        force = force + s.share[0]
    return force, drive_summary(design_of_state(design, state).drive, force,
                                arrays["velocity"], arrays["acceleration"],
                                period=data["gait"]["period"])


@pytest.mark.parametrize("spring", SPRINGS, ids=[s.mode.value for s in SPRINGS])
def test_the_embedded_data_rebuild_the_simulation(spring: Spring, gait) -> None:
    other = Spring(pair="2-4", stiffness=5000.0)
    design = Design(springs=(spring, other))
    result = simulate(design, gait)
    data = explorer_data(design, result=result)
    state = data["state"]
    assert state["pair"] == spring.label and state["mode"] == spring.mode.value
    assert data["fixed_springs"] == ["2-4"]
    force, summary = _evaluate(data, state, design)
    peak = np.max(np.abs(result.actuator_force))
    np.testing.assert_allclose(force, result.actuator_force, rtol=0, atol=1e-10 * peak)
    python = result.summary()
    assert float(summary.energy_with_regeneration) == pytest.approx(
        python["electrical_energy_per_stride_J"], rel=1e-10)
    assert float(summary.peak_electrical_power) == pytest.approx(
        python["peak_electrical_power_W"], rel=1e-10)
    # the state stands for the design itself
    assert simulate(design_of_state(design, state), gait).summary()[
        "electrical_energy_per_stride_J"] == pytest.approx(
        python["electrical_energy_per_stride_J"], rel=1e-12)


def test_the_state_of_another_pair_and_drive_is_the_engines(gait) -> None:
    design = Design(springs=(SPRINGS[0],))
    data = explorer_data(design)
    assert set(PAIRS) <= set(data["basis"])
    geometry = design.geometry
    state = dict(data["state"], pair="2-4", a=[0.05, 0.002], b=[0.03, -0.004],
                 stiffness=40_000.0, free_length=0.045, lead=0.003, ratio=3.0, motor=3)
    _, summary = _evaluate(data, state, design)
    changed = design_of_state(design, state)
    assert changed.drive.motor == explorer_motors(design)[3]
    assert changed.drive.screw.lead == 0.003 and changed.drive.reduction.ratio == 3.0
    result = simulate(changed, gait)
    assert float(summary.energy_with_regeneration) == pytest.approx(
        result.summary()["electrical_energy_per_stride_J"], rel=1e-10)
    assert changed.springs[0].attachments(geometry) == ((0.05, 0.002), (0.03, -0.004))


def test_no_spring_opens_with_none_and_the_seeds_stiffness_in_reserve() -> None:
    data = explorer_data(Design())
    assert data["state"]["pair"] == "none"
    assert data["state"]["stiffness"] == 1000.0
    assert spring_of_state(data["state"]) is None
    assert design_of_state(Design(), data["state"]) == replace(
        Design(), drive=replace(Design().drive, motor=explorer_motors(Design())[0]))


def test_attachment_regions_hold_the_design_points() -> None:
    far = Spring(pair="3-4", stiffness=1000.0, attachment_a=(0.08, 0.02))
    regions = explorer_data(Design(springs=(far,)))["regions"]
    assert regions["link3"]["x"][1] == 0.08 and regions["link3"]["y"][1] == 0.02
    assert regions["link4"] == {"x": [0.0, Design().geometry.link4_length],
                                "y": [-0.008, 0.008]}


def test_the_page_is_self_contained_and_a_few_megabytes(tmp_path: Path) -> None:
    text = explorer_html(explorer_data(Design(springs=(SPRINGS[0],))))
    assert len(text.encode()) < 4_000_000
    assert not re.search(r"<script[^>]*\bsrc=", text)
    assert not re.search(r"<link[^>]*\bhref=", text)
    assert "@import" not in text
    assert "window.ankleoptExplorer" in text


def test_the_explore_command_writes_the_page(tmp_path: Path) -> None:
    out = tmp_path / "explore"
    result = CliRunner().invoke(main, ["explore", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "60.81 J per stride" in result.output
    assert (out / "explorer.html").stat().st_size > 1_000_000
    bad = CliRunner().invoke(main, ["explore", "--motors", str(tmp_path / "none.csv"),
                                    "--out", str(tmp_path / "bad")])
    assert bad.exit_code == 2 and "none.csv" in bad.output
    assert not (tmp_path / "bad").exists()


def test_every_mode_is_offered() -> None:
    text = explorer_html(explorer_data(Design()))
    for mode in SpringMode:
        assert f'"{mode.value}"' in text


def test_a_missing_browser_skips_the_browser_tests_but_fails_them_under_ci(monkeypatch):
    import browser

    monkeypatch.setattr(browser.shutil, "which", lambda name: None)
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI=true and no browser"):
        browser.require_browser()
    monkeypatch.setenv("CI", "false")
    with pytest.raises(pytest.skip.Exception, match="chromium"):
        browser.require_browser()


def test_explore_on_a_trial_cycle(tmp_path):
    """explore --trials --cycle: the page is built on that cycle of the set, exactly: its
    numbers are simulate's on the cycle as the set loads it, and the design it stands for
    (the one the download button writes) carries that cycle's own gait source."""
    from dataclasses import replace

    from click.testing import CliRunner

    from ankleopt import Design, simulate
    from ankleopt.cli import main
    from ankleopt.optimize.explore import explorer_data
    from ankleopt.trials import load_trial_set

    trial_set = load_trial_set("schwartz2008")
    label = "fast/right/cycle0"
    design = replace(Design(), gait=trial_set.gait_source(label))
    data = explorer_data(design)
    on_cycle = simulate(Design(), trial_set.cycle(label).gait).summary()
    assert data["reference"]["electrical_energy_per_stride_J"] == pytest.approx(
        on_cycle["electrical_energy_per_stride_J"], rel=1e-12)
    out = tmp_path / "ex"
    result = CliRunner().invoke(main, ["explore", "--trials", "schwartz2008", "--cycle", label,
                                       "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert f"{on_cycle['electrical_energy_per_stride_J']:.2f} J per stride" in result.output
    bad = CliRunner().invoke(main, ["explore", "--trials", "schwartz2008", "--cycle", "nope",
                                    "--out", str(tmp_path / "bad")])
    assert bad.exit_code == 2 and "no cycle 'nope'" in bad.output and "very_slow" in bad.output
    lone = CliRunner().invoke(main, ["explore", "--cycle", label, "--out",
                                     str(tmp_path / "lone")])
    assert lone.exit_code == 2 and "--cycle goes with --trials" in lone.output
