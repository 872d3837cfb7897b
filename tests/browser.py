"""A real headless browser for the explorer's tests: Debian's chromium driven by Selenium.

The browser must be installed (``.ci/run`` installs ``chromium`` and ``chromium-driver`` when
missing). Without it the tests are skipped, except under ``CI=true``, where they fail: CI
must not pass without having driven the page. Selenium Manager never runs (the driver's path
is given), and chromium runs with every background network feature off (the machine may have
no network; chromium otherwise stalls on it).
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import pytest

#: Where the browser tests leave their screenshots (git-ignored).
ARTEFACTS = Path(__file__).parent / "artefacts"

FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--window-size=1400,1150")


def browser_paths() -> tuple[str, str] | None:
    """``(chromium, chromedriver)`` when both are installed."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    return (chromium, driver) if chromium and driver else None


def require_browser() -> tuple[str, str]:
    """The browser's paths; skip the test without one (fail under ``CI=true``)."""
    paths = browser_paths()
    if paths is None:
        message = ("the explorer's browser tests need Debian's chromium and chromedriver "
                   "(apt-get install chromium chromium-driver; .ci/run installs them)")
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true and no browser: {message}")
        pytest.skip(message)
    try:
        import selenium  # noqa: F401
    except ImportError:  # pragma: no cover - selenium is a test extra
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("CI=true and selenium is not installed (pip install '.[test]')")
        pytest.skip("selenium is not installed (pip install '.[test]')")
    return paths


def start_browser(download_dir: Path) -> Any:
    """A headless chromium that saves downloads into ``download_dir``."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    chromium, driver_path = require_browser()
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    profile = tempfile.mkdtemp(prefix="ankleopt-chromium-")
    for flag in (*FLAGS, f"--user-data-dir={profile}"):
        options.add_argument(flag)
    options.add_experimental_option("prefs", {
        "download.default_directory": str(download_dir), "download.prompt_for_download": False,
        "safebrowsing.enabled": False})
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    driver.execute_cdp_cmd("Page.setDownloadBehavior",
                           {"behavior": "allow", "downloadPath": str(download_dir)})
    driver.set_script_timeout(60)
    driver._ankleopt_profile = profile  # removed by stop_browser
    return driver


def stop_browser(driver: Any) -> None:
    profile = getattr(driver, "_ankleopt_profile", None)
    driver.quit()
    if profile:
        shutil.rmtree(profile, ignore_errors=True)


def open_page(driver: Any, path: Path, timeout: float = 30.0) -> None:
    """Load the page and wait until its program has computed the first design."""
    driver.get(path.resolve().as_uri())
    wait_for(driver, "return !!(window.ankleoptExplorer && window.ankleoptExplorer.result "
                     "|| (window.ankleoptExplorer && window.ankleoptExplorer.error));",
             timeout)


def wait_for(driver: Any, script: str, timeout: float = 20.0) -> Any:
    end = time.monotonic() + timeout
    while True:
        value = driver.execute_script(script)
        if value:
            return value
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting for: {script}")
        time.sleep(0.05)


def model_text(driver: Any, name: str) -> str:
    """The text of the page's Div named ``name`` (as Bokeh displays it)."""
    return driver.execute_script(
        "return Bokeh.documents[0].get_model_by_name(arguments[0]).text;", name)


def exact(driver: Any) -> dict[str, Any]:
    """The page's full-precision numbers and state (its hidden ``exact`` Div, JSON)."""
    return json.loads(model_text(driver, "exact"))


def displayed(driver: Any) -> str:
    """The numbers the page shows, as text (its ``numbers`` Div, tags removed)."""
    return driver.execute_script(
        "const v = Bokeh.index.find_one(Bokeh.documents[0].get_model_by_name('numbers'));"
        "return v.el.shadowRoot ? v.el.shadowRoot.textContent : v.el.textContent;")


def control(driver: Any, name: str) -> Any:
    """The HTML input (or select) element of the page's widget ``name``."""
    return driver.execute_script(
        "const v = Bokeh.index.find_one(Bokeh.documents[0].get_model_by_name(arguments[0]));"
        "return v.input_el;", name)


def type_into(driver: Any, name: str, text: str) -> None:
    """Type a value into a numeric control as a user does: erase, type, Enter."""
    from selenium.webdriver.common.keys import Keys

    element = control(driver, name)
    element.click()
    element.send_keys(Keys.END)
    element.send_keys(Keys.BACKSPACE * (len(element.get_attribute("value") or "") + 2))
    element.send_keys(text)
    element.send_keys(Keys.ENTER)


def choose(driver: Any, name: str, label: str) -> None:
    """Pick an option of a select control by the text it shows."""
    from selenium.webdriver.support.ui import Select

    Select(control(driver, name)).select_by_visible_text(label)


def point_on_screen(driver: Any, index: int) -> tuple[float, float]:
    """Viewport coordinates [px] of attachment handle ``index`` (0: a, 1: b) on the drawing."""
    return tuple(driver.execute_script(
        "const doc = Bokeh.documents[0];"
        "const view = Bokeh.index.find_one(doc.get_model_by_name('drawing'));"
        "const points = doc.get_model_by_name('attachments').data;"
        "const i = arguments[0];"
        "const box = view.canvas_view.el.getBoundingClientRect();"
        "return [box.left + view.frame.x_scale.compute(points.x[i]),"
        "        box.top + view.frame.y_scale.compute(points.y[i])];", index))


def drag(driver: Any, start: tuple[float, float], end: tuple[float, float],
         steps: int = 8) -> None:
    """Press the mouse at ``start``, move to ``end`` in steps, release (viewport px)."""
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    # each move lasts 20 ms (Selenium's default, 250 ms, is slower than Bokeh's 300 ms press
    # threshold: a press not moved 5 px within it is a press, not a drag)
    builder = ActionBuilder(driver, duration=20)
    pointer = builder.pointer_action
    pointer.move_to_location(round(start[0]), round(start[1]))
    pointer.pointer_down()
    for k in range(1, steps + 1):
        pointer.move_to_location(round(start[0] + (end[0] - start[0]) * k / steps),
                                 round(start[1] + (end[1] - start[1]) * k / steps))
    pointer.pointer_up()
    builder.perform()
