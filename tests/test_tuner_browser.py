"""The tuner's page in a real headless Chromium (Debian's chromium + chromium-driver, through selenium).

It samples each colour from a cube, moves a hue slider and watches the mask's pixel count change and come
back, saves, and checks that the saved vision.yaml detects every cube of the capture; it is refused an
overlap with the command line's own message, drags the ROI, runs the automatic tuner, takes a screenshot,
and fails on any error in the browser's console. Without a browser it is skipped locally, and fails in
CI (``CI=true``), where ``.ci/run`` installs one.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.tuner_helpers import matches_truth, running_tuner, truth_pixels, write_capture
from wsort.config import Cell
from wsort.vision import detect, load_vision

WAIT_S = 20.0  # longest wait for the page to react [s]
WINDOW = (1400, 1100)  # browser window [px]
HUE_KEY_PRESSES = 30  # arrow-key steps of 0.5 deg on the hue slider: 15 deg into green's cubes
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-dev-shm-usage", "--disable-extensions")


def _unavailable(why: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"the browser test cannot run in CI: {why} (.ci/run installs chromium and chromium-driver)")
    pytest.skip(why)


@pytest.fixture
def browser(tmp_path: Path) -> Iterator[Any]:
    try:
        from selenium import webdriver
    except ImportError:
        _unavailable("selenium is not installed (pip install -e '.[dev]')")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver_path = shutil.which("chromedriver")
    if chromium is None or driver_path is None:
        _unavailable("no chromium / chromedriver on PATH (apt-get install chromium chromium-driver)")
    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for flag in CHROMIUM_FLAGS:
        opts.add_argument(flag)
    opts.add_argument(f"--user-data-dir={tmp_path / 'chromium-profile'}")
    opts.add_argument(f"--window-size={WINDOW[0]},{WINDOW[1]}")
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=opts, service=webdriver.ChromeService(executable_path=driver_path))
    try:
        yield driver
    finally:
        driver.quit()


def test_tune_in_the_browser(browser: Any, tmp_path: Path, cell: Cell, run_cli: Callable[..., Any]) -> None:
    from selenium.common.exceptions import TimeoutException
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import WebDriverWait

    png, frame = write_capture(tmp_path, cell)
    truth = truth_pixels(frame, cell)
    out = tmp_path / "vision.yaml"
    wait = WebDriverWait(browser, WAIT_S)

    def text(css: str) -> str:
        found = browser.find_elements(By.CSS_SELECTOR, css)
        return str(found[0].text) if found else ""

    def until_text(css: str, pred: Callable[[str], bool]) -> str:
        try:
            wait.until(lambda d: pred(text(css)))
        except TimeoutException:
            pytest.fail(f"{css}: not as expected after {WAIT_S} s: {text(css)!r}; status: {text('#status')!r}")
        return text(css)

    def canvas_offset(u: float, v: float) -> tuple[int, int]:
        """Selenium's offset from the canvas centre [CSS px] of image pixel (u, v)."""
        rect = browser.execute_script("return document.getElementById('view').getBoundingClientRect().toJSON()")
        sx, sy = rect["width"] / 640.0, rect["height"] / 480.0
        return int(round((u + 0.5) * sx - rect["width"] / 2)), int(round((v + 0.5) * sy - rect["height"] / 2))

    def analyses() -> int:
        return int(browser.find_element(By.TAG_NAME, "body").get_attribute("data-analyses") or 0)

    with running_tuner(out=out, image=png) as srv:
        browser.get(srv.url)
        wait.until(lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-ready") == "1")
        assert "no colour yet" in text("#no-colors").lower()
        canvas = browser.find_element(By.ID, "view")

        # click a cube of each colour, read its HSV, start a colour from it
        for color in ("red", "green", "blue"):
            _, u, v = next(t for t in truth if t[0] == color)
            x, y = int(u), int(v)
            before = text("#pixel-readout")  # the previous click's readout until this click's arrives
            ActionChains(browser).move_to_element_with_offset(canvas, *canvas_offset(x, y)).click().perform()
            readout = until_text("#pixel-readout", lambda t, b=before: t.startswith("(") and t != b)
            px, py = (int(s) for s in readout[1:readout.index(")")].split(","))
            assert abs(px - x) <= 1 and abs(py - y) <= 1, readout
            assert " H " in readout and " S " in readout and " V " in readout
            browser.find_element(By.ID, "sample").click()
            until_text(f"#color-{color} .cubes", lambda t, c=color: t == str(sum(1 for k in truth if k[0] == c)))
        assert "new colour blue" in text("#status")

        # move green's hue slider into its cubes: fewer mask pixels; back: the same count again
        pixels = int(text("#color-green .pixels"))
        slider = browser.find_element(By.CSS_SELECTOR, "#color-green input.hmin_deg")
        slider.send_keys(*[Keys.ARROW_RIGHT] * HUE_KEY_PRESSES)
        moved = int(until_text("#color-green .pixels", lambda t: t.isdigit() and int(t) != pixels))
        assert 0 <= moved < pixels
        slider.send_keys(*[Keys.ARROW_LEFT] * HUE_KEY_PRESSES)
        until_text("#color-green .pixels", lambda t: t == str(pixels))
        until_text("#color-green .cubes", lambda t: t == "2")

        # save: the file detects every cube of the capture
        browser.find_element(By.ID, "save").click()
        until_text("#status", lambda t: t.startswith(f"wrote {out}"))
        assert matches_truth(detect(frame.image, load_vision(out)), truth)
        saved = out.read_bytes()

        # an overlap is shown live and refused on save with the command line's own line
        slider.send_keys(Keys.HOME)  # green from 0 deg: into red
        problem = until_text("#problem", lambda t: "overlaps colors.red" in t)
        browser.find_element(By.ID, "save").click()
        refused = until_text("#status", lambda t: "overlaps colors.red" in t)
        assert refused == problem
        assert "error" in (browser.find_element(By.ID, "status").get_attribute("class") or "")
        assert out.read_bytes() == saved
        r = run_cli("tune-hsv", "--color", "green", "--hmin", "0", "--out", out)
        assert r.exit_code == 2 and r.err.strip() == f"error: {refused}", (r.err, refused)
        assert out.read_bytes() == saved

        # the automatic tuner, its summary and warnings on the page
        roi0 = browser.execute_script("return state.config.roi")
        roi_probe = (roi0[0] + 6, roi0[1] + 6)  # the table, in the ROI's corner
        browser.find_element(By.ID, "auto").click()
        until_text("#status", lambda t: t.startswith("auto-tuned: red"))
        until_text("#problem", lambda t: t == "")
        assert [c.get_attribute("data-name") for c in browser.find_elements(By.CSS_SELECTOR, ".color")] == [
            "red", "green", "blue"]

        # a colour started from the grey table comes with a warning on the page; remove it again
        ActionChains(browser).move_to_element_with_offset(canvas, *canvas_offset(roi_probe[0], roi_probe[1])).click().perform()
        until_text("#pixel-readout", lambda t: t.startswith(f"({roi_probe[0]}, {roi_probe[1]})"))
        browser.find_element(By.ID, "sample").click()
        until_text("#warnings", lambda t: "close to the table" in t)
        cards = browser.find_elements(By.CSS_SELECTOR, ".color")
        assert len(cards) == 4
        cards[-1].find_element(By.CSS_SELECTOR, "button.remove").click()
        wait.until(lambda d: len(d.find_elements(By.CSS_SELECTOR, ".color")) == 3)

        # drag the ROI's bottom-right corner to the image's: the pads come in, rejected, each with why
        roi = browser.execute_script("return state.config.roi")
        before = analyses()
        corner = canvas_offset(roi[0] + roi[2], roi[1] + roi[3])
        end = canvas_offset(639, 479)
        (ActionChains(browser).move_to_element_with_offset(canvas, *corner).click_and_hold()
         .move_by_offset(end[0] - corner[0], end[1] - corner[1]).release().perform())
        wait.until(lambda d: d.execute_script("return state.config.roi")[2] > roi[2] and analyses() > before)
        new_roi = browser.execute_script("return state.config.roi")
        assert new_roi[:2] == roi[:2] and new_roi[0] + new_roi[2] >= 630 and new_roi[1] + new_roi[3] >= 470
        until_text("#blob-summary", lambda t: "rejected" in t and not t.endswith(" 0 blob(s) rejected"))
        reasons = [e.text for e in browser.find_elements(By.CSS_SELECTOR, "#blobs td.reason")]
        assert reasons and all("touching" in r or "area" in r for r in reasons), reasons
        until_text("#blob-summary", lambda t: t.startswith(f"{len(truth)} cube(s) detected"))

        shot = Path(os.environ.get("WSORT_TUNER_SCREENSHOT", tmp_path / "tuner.png"))
        assert browser.save_screenshot(str(shot)) and shot.stat().st_size > 10_000
        errors = [e for e in browser.get_log("browser") if e.get("level") == "SEVERE"]
        browser.get("about:blank")
    assert not errors, errors


def test_a_live_source_keeps_the_page_moving(browser: Any, tmp_path: Path, cell: Cell) -> None:
    """--camera with a video file (looped at 10 frames/s): the page redraws each new frame by itself."""
    import cv2
    import numpy as np
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    _, frame = write_capture(tmp_path, cell)
    video = tmp_path / "cam.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (640, 480))
    for k in range(4):
        writer.write(cv2.cvtColor(np.roll(frame.image, 15 * k, axis=1), cv2.COLOR_RGB2BGR))
    writer.release()
    with running_tuner(out=tmp_path / "v.yaml", camera=str(video)) as srv:
        browser.get(srv.url)
        wait = WebDriverWait(browser, WAIT_S)
        wait.until(lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-ready") == "1")
        assert browser.find_element(By.ID, "source").text.endswith("(looped) (live)")
        first = browser.execute_script("return state.seq")
        wait.until(lambda d: d.execute_script("return state.seq") >= first + 3)  # three new frames, no input
        errors = [e for e in browser.get_log("browser") if e.get("level") == "SEVERE"]
        browser.get("about:blank")  # stop polling before the server stops
    assert not errors, errors
