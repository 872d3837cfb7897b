"""The explorer in a real headless browser: its numbers are the engine's.

Debian's chromium, driven by Selenium (tests/browser.py): open the page, type a value into a
control, read the energy per stride it shows and its full-precision numbers and compare them
with :func:`ankleopt.simulate` of that design (1e-9 relative); drag an attachment point on the
drawing; click the download and re-simulate the file; evaluate random designs of every spring
kind, pair and catalogue motor with the page's own program. Skipped without a browser, except
under ``CI=true``. The screenshot is left in ``tests/artefacts/explorer.png``.
"""

from __future__ import annotations

import re
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ankleopt import Design, Spring, simulate
from ankleopt.design_file import load_design
from ankleopt.errors import AnkleoptError
from ankleopt.optimize.explore import PAIRS, design_of_state, explorer_motors
from ankleopt.report.explorer import write_explorer
from ankleopt.springs import SpringBasis, SpringMode, parse_pair
from browser import (
    ARTEFACTS,
    choose,
    control,
    displayed,
    drag,
    exact,
    open_page,
    point_on_screen,
    require_browser,
    start_browser,
    stop_browser,
    type_into,
)

RTOL = 1e-9
#: The summary numbers the page computes, by their summary.json names.
SUMMARY_KEYS = ("electrical_energy_per_stride_J",
                "electrical_energy_per_stride_no_regeneration_J",
                "electrical_energy_per_stride_full_regeneration_J",
                "copper_loss_energy_per_stride_J", "peak_electrical_power_W",
                "peak_actuator_power_W", "peak_abs_actuator_force_N", "rms_motor_current_A",
                "peak_motor_current_A", "peak_motor_voltage_V")

DESIGN = Design(springs=(Spring(pair="3-4", stiffness=1000.0),))


def assert_page_equals_python(page: dict[str, Any], design: Design, gait: Any = None) -> None:
    """The page's summary and ratings equal ``simulate(design)``'s to 1e-9 relative."""
    result = simulate(design, gait)
    summary = result.summary()
    scale = summary["electrical_energy_per_stride_no_regeneration_J"]
    for key in SUMMARY_KEYS:
        tolerance = RTOL * (scale if "energy" in key else abs(summary[key]))
        assert page["summary"][key] == pytest.approx(summary[key], rel=RTOL,
                                                     abs=tolerance), key
    ratings = {r.name: r for r in result.ratings}
    for rating in page["ratings"]:
        python = ratings[rating["name"]]
        if python.value == np.inf:
            assert rating["value"] is None  # JSON has no infinity: thermal runaway
            continue
        assert rating["value"] == pytest.approx(python.value, rel=RTOL), rating["name"]
        assert rating["limit"] == pytest.approx(python.limit, rel=1e-15), rating["name"]
        assert rating["exceeded"] == python.exceeded, rating["name"]
    peak = result.thermal.peak_winding_temperature
    assert page["summary"]["thermal_runaway"] == result.thermal.runaway
    if result.thermal.runaway:
        assert page["summary"]["peak_winding_temperature_C"] is None  # JSON: no infinity
    else:
        assert page["summary"]["peak_winding_temperature_C"] == pytest.approx(peak, rel=RTOL)


@pytest.fixture(scope="module")
def downloads(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("downloads")


@pytest.fixture(scope="module")
def browser(downloads: Path) -> Any:
    require_browser()
    driver = start_browser(downloads)
    yield driver
    stop_browser(driver)


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_explorer(tmp_path_factory.mktemp("explorer"), DESIGN)


@pytest.fixture(scope="module")
def gait() -> Any:
    return DESIGN.gait.load()


def test_the_page_opens_at_the_design_with_the_engines_numbers(browser: Any, page: Path,
                                                                gait: Any) -> None:
    open_page(browser, page)
    fetched = browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name);")
    assert all(name.split(":")[0] in ("file", "data", "blob") for name in fetched), fetched
    numbers = exact(browser)
    assert numbers["error"] is None
    assert_page_equals_python(numbers, DESIGN, gait)
    assert design_of_state(DESIGN, numbers["state"]) == replace(
        DESIGN, springs=(replace(DESIGN.springs[0], free_length=numbers["state"][
            "free_length"], attachment_a=tuple(numbers["state"]["a"]),
            attachment_b=tuple(numbers["state"]["b"])),))


def test_typing_a_stiffness_shows_the_engines_energy(browser: Any, page: Path,
                                                     gait: Any) -> None:
    open_page(browser, page)
    type_into(browser, "stiffness", "50")  # kN/m
    numbers = exact(browser)
    assert numbers["state"]["stiffness"] == 50_000.0
    design = design_of_state(DESIGN, numbers["state"])
    assert design.springs[0].stiffness == 50_000.0
    assert_page_equals_python(numbers, design, gait)
    # what the page shows, to its 3 decimals
    shown = re.search(r"electrical energy per stride\s*([0-9.]+)\s*J", displayed(browser))
    assert shown is not None, displayed(browser)
    energy = simulate(design, gait).summary()["electrical_energy_per_stride_J"]
    assert float(shown.group(1)) == pytest.approx(energy, abs=5e-4)
    assert abs(energy - simulate(DESIGN, gait).summary()[
        "electrical_energy_per_stride_J"]) > 1.0  # the control changed the answer


def test_dragging_an_attachment_point_moves_it_within_its_region(browser: Any, page: Path,
                                                                 gait: Any) -> None:
    open_page(browser, page)
    before = exact(browser)["state"]
    x, y = point_on_screen(browser, 0)
    drag(browser, (x, y), (x - 25, y + 20))
    time.sleep(0.3)
    numbers = exact(browser)
    a = numbers["state"]["a"]
    assert a != before["a"]
    assert numbers["state"]["b"] == before["b"]
    region = browser.execute_script("return window.ankleoptExplorer.data.regions.link3;")
    assert region["x"][0] <= a[0] <= region["x"][1]
    assert region["y"][0] <= a[1] <= region["y"][1]
    assert_page_equals_python(numbers, design_of_state(DESIGN, numbers["state"]), gait)
    # far outside the region: clamped to its edge
    x, y = point_on_screen(browser, 0)
    drag(browser, (x, y), (x - 400, y + 400), steps=12)
    time.sleep(0.3)
    clamped = exact(browser)["state"]["a"]
    assert any(value in (region["x"][0], region["x"][1], region["y"][0], region["y"][1])
               for value in clamped)
    ARTEFACTS.mkdir(exist_ok=True)
    shot = ARTEFACTS / "explorer_dragged.png"
    browser.save_screenshot(str(shot))
    print(f"screenshot: {shot}")


def test_the_downloaded_design_re_simulates_to_the_pages_numbers(browser: Any, page: Path,
                                                                 downloads: Path,
                                                                 gait: Any) -> None:
    open_page(browser, page)
    choose(browser, "mode", "nonlinear-compression-only")
    type_into(browser, "exponent", "1.7")
    type_into(browser, "stiffness", "80")
    type_into(browser, "lead", "3.5")
    type_into(browser, "ratio", "2.6")
    choose(browser, "motor", explorer_motors(DESIGN)[2].name)
    numbers = exact(browser)
    assert numbers["error"] is None
    assert numbers["state"]["motor"] == 2
    assert numbers["state"]["mode"] == "nonlinear-compression-only"
    assert numbers["state"]["lead"] == pytest.approx(0.0035, rel=1e-15)
    ARTEFACTS.mkdir(exist_ok=True)
    shot = ARTEFACTS / "explorer.png"
    browser.save_screenshot(str(shot))
    print(f"screenshot: {shot}")
    for old in downloads.glob("*"):
        old.unlink()
    browser.execute_script(
        "Bokeh.index.find_one(Bokeh.documents[0].get_model_by_name('download'))"
        ".button_el.click();")
    end = time.monotonic() + 20
    while not list(downloads.glob("*.toml")) and time.monotonic() < end:
        time.sleep(0.1)
    files = list(downloads.glob("*.toml"))
    assert len(files) == 1, list(downloads.iterdir())
    design = load_design(files[0])
    expected = design_of_state(DESIGN, numbers["state"])
    assert design.springs == expected.springs
    assert design.drive == expected.drive
    assert_page_equals_python(numbers, design)  # its own gait source, loaded again


def _random_state(rng: np.random.Generator, data: dict[str, Any]) -> dict[str, Any]:
    """A random page state: any pair, kind, attachment, rest length, window, drive."""
    pair = str(rng.choice(PAIRS))
    mode = str(rng.choice([m.value for m in SpringMode]))
    links = parse_pair(pair)
    regions = data["regions"]
    a = [float(rng.uniform(*regions[links[0]]["x"])), float(rng.uniform(*regions[links[0]]["y"]))]
    b = [float(rng.uniform(*regions[links[1]]["x"])), float(rng.uniform(*regions[links[1]]["y"]))]
    geometry = DESIGN.geometry
    basis = SpringBasis.build(geometry, pair, geometry.stroke_min)
    shortest = float(basis.length(SpringBasis.weights(a, b))[0][0, 0])
    preload = bool(rng.random() < 0.3) and not SpringMode(mode).is_clutched
    return {"pair": pair, "mode": mode, "stiffness": float(rng.uniform(0.0, 2e5)),
            "length_spec": "preload" if preload else "free_length",
            "free_length": max(0.005, shortest + float(rng.uniform(-0.01, 0.01))),
            "preload": float(rng.uniform(-300.0, 300.0)) if preload else 0.0,
            "a": a, "b": b, "exponent": float(rng.uniform(0.5, 3.0)),
            "reference_deflection": float(rng.uniform(0.002, 0.03)),
            "engage": float(rng.uniform(0, 1)), "release": float(rng.uniform(0, 1)),
            "lead": float(rng.uniform(0.001, 0.01)), "ratio": float(rng.uniform(1.0, 5.0)),
            "motor": int(rng.integers(0, len(data["motors"])))}


def test_random_designs_of_every_kind_equal_the_engine(browser: Any, page: Path,
                                                       gait: Any) -> None:
    open_page(browser, page)
    data = browser.execute_script(
        "const d = window.ankleoptExplorer.data; return {regions: d.regions, motors: "
        "d.motors.map(m => m.name)};")
    motors = explorer_motors(DESIGN)
    assert [m.name for m in motors] == data["motors"]
    rng = np.random.default_rng(20261216)
    kinds = set()
    for _ in range(12):
        state = _random_state(rng, data)
        page_result = browser.execute_script(
            "try { const r = window.ankleoptExplorer.evaluate(arguments[0]);"
            "return JSON.parse(JSON.stringify({summary: r.summary, ratings: r.ratings})); }"
            "catch (e) { return {error: String(e.message)}; }", state)
        try:
            design = design_of_state(DESIGN, state, motors)
            simulate(design, gait)
        except AnkleoptError:
            assert "error" in page_result, state  # refused by both
            continue
        assert "error" not in page_result, (state, page_result)
        assert_page_equals_python(page_result, design, gait)
        kinds.add(SpringMode(state["mode"]).kind)
    assert kinds == {0, 1, 2}  # linear, clutched and nonlinear laws all compared


def test_a_second_spring_stays_in_the_design(tmp_path: Path, browser: Any,
                                             gait: Any) -> None:
    design = Design(springs=(Spring(pair="2-3", stiffness=4000.0, mode="compression-only"),
                             Spring(pair="3-4", stiffness=20000.0, free_length=0.04)))
    path = write_explorer(tmp_path, design)
    open_page(browser, path)
    assert_page_equals_python(exact(browser), design, gait)
    type_into(browser, "stiffness", "12.5")
    numbers = exact(browser)
    changed = design_of_state(design, numbers["state"])
    assert changed.springs[1] == design.springs[1]
    assert_page_equals_python(numbers, changed, gait)
    assert control(browser, "pair").get_attribute("value") == "links 2-3"
    choose(browser, "pair", "links 1-3")  # another pair: its links' midpoints, the seed's l0
    numbers = exact(browser)
    spring = design_of_state(design, numbers["state"]).springs[0]
    assert spring.pair == ("link1", "link3") and spring.stiffness == 12_500.0
    geometry = design.geometry
    assert spring.attachments(geometry) == ((geometry.link1_length / 2, 0.0),
                                            (geometry.link3_length / 2, 0.0))
    seed_rule = replace(spring, free_length=None).resolved_free_length(geometry)
    assert spring.free_length == pytest.approx(seed_rule, rel=1e-14)
    assert_page_equals_python(numbers, design_of_state(design, numbers["state"]), gait)


def test_the_readme_screenshot(browser: Any, tmp_path: Path, gait: Any) -> None:
    """The README's picture and numbers: the spring ``ankleopt optimize`` finds (rounded),
    with the belt ratio typed as 2.5: 30.28 J per stride, within every rating."""
    spring = Spring(pair="3-4", stiffness=155_000.0, attachment_a=(0.0316, -0.0076),
                    attachment_b=(0.0424, 0.0054), free_length=0.0497)
    design = Design(springs=(spring,))
    open_page(browser, write_explorer(tmp_path, design))
    type_into(browser, "ratio", "2.5")
    numbers = exact(browser)
    assert_page_equals_python(numbers, design_of_state(design, numbers["state"]), gait)
    assert round(numbers["summary"]["electrical_energy_per_stride_J"], 2) == 30.28
    assert not any(r["exceeded"] for r in numbers["ratings"])
    browser.execute_script(
        "Bokeh.documents[0].get_model_by_name('frame').value = 49.5;")
    time.sleep(0.3)
    ARTEFACTS.mkdir(exist_ok=True)
    shot = ARTEFACTS / "explorer_readme.png"
    browser.save_screenshot(str(shot))
    print(f"screenshot: {shot}")


def test_every_kind_of_control_reaches_the_law(browser: Any, page: Path, gait: Any) -> None:
    """Through the controls: a clutched window that wraps, a preload, then a design the
    engine refuses (both attachment points at O), which the page names instead of a number."""
    open_page(browser, page)
    choose(browser, "mode", "clutched")
    type_into(browser, "stiffness", "60")
    type_into(browser, "engage", "90")
    type_into(browser, "release", "50")
    numbers = exact(browser)
    assert (numbers["state"]["engage"], numbers["state"]["release"]) == (0.9, 0.5)
    clutched = design_of_state(DESIGN, numbers["state"])
    assert clutched.springs[0].window == (0.9, 0.5)
    assert_page_equals_python(numbers, clutched, gait)
    choose(browser, "mode", "tension-only")
    choose(browser, "length_spec", "preload at the shortest stroke")
    type_into(browser, "preload", "-150")
    numbers = exact(browser)
    preloaded = design_of_state(DESIGN, numbers["state"])
    assert preloaded.springs[0].preload == -150.0 and preloaded.springs[0].free_length is None
    assert_page_equals_python(numbers, preloaded, gait)
    choose(browser, "pair", "links 1-2")
    for name in ("a_x", "a_y", "b_x", "b_y"):
        type_into(browser, name, "0")
    numbers = exact(browser)
    assert numbers["state"]["a"] == [0, 0] and numbers["state"]["b"] == [0, 0]
    assert "coincide" in numbers["error"]
    assert "cannot be evaluated" in displayed(browser)
    with pytest.raises(AnkleoptError, match="coincide"):
        simulate(design_of_state(DESIGN, numbers["state"]), gait)


def test_the_linkage_is_animated_over_the_cycle(browser: Any, page: Path) -> None:
    open_page(browser, page)
    start = browser.execute_script("return window.ankleoptExplorer.frame;")
    browser.execute_script(
        "Bokeh.index.find_one(Bokeh.documents[0].get_model_by_name('play'))"
        ".button_el.click();")
    frames = []
    for _ in range(4):
        time.sleep(0.3)
        frames.append(browser.execute_script("return window.ankleoptExplorer.frame;"))
    assert frames[0] != start and len(set(frames)) > 1
    slider = browser.execute_script(
        "return Bokeh.documents[0].get_model_by_name('frame').value;")
    assert slider > 0.0  # the slider follows the animation
    links = browser.execute_script(
        "return Bokeh.documents[0].get_model_by_name('drawing').renderers"
        ".map(r => r.data_source.data.xs ? r.data_source.data.xs.length : -1);")
    assert 5 in links  # the four links and the screw are drawn
