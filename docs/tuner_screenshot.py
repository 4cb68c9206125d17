"""Make docs/tuner.png, the README's screenshot of ``wsort tune-hsv --serve``, in headless Chromium.

    .venv/bin/python docs/tuner_screenshot.py docs/tuner.png

A simulated capture (random scenario, seed 0, 6 cubes, warm light) in a temporary folder; the page is
auto-tuned, a cube's pixel is read, and the ROI's corner is dragged over a pad, which is rejected with its
reason. Needs what tests/test_tuner_browser.py needs (chromium, chromium-driver, selenium).
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

from wsort.capture import capture_sim
from wsort.config import load_cell
from wsort.tuner import open_tuner

WINDOW = (1400, 1100)  # [px]


def main(target: Path) -> None:
    cell = load_cell()
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        Path("calib").mkdir()
        frame = capture_sim(cell, "random", 0, "warm", 6)
        frame.save("capture.png")
        server = open_tuner(out=Path("calib/vision.yaml"), image=Path("capture.png"), port=0).start()
        opts = webdriver.ChromeOptions()
        opts.binary_location = shutil.which("chromium") or "chromium"
        for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update", "--disable-sync",
                     f"--user-data-dir={tmp}/profile", f"--window-size={WINDOW[0]},{WINDOW[1]}"):
            opts.add_argument(flag)
        driver = webdriver.Chrome(options=opts, service=webdriver.ChromeService(shutil.which("chromedriver")))
        try:
            wait = WebDriverWait(driver, 20)
            driver.get(server.url)
            wait.until(lambda d: d.find_element(By.TAG_NAME, "body").get_attribute("data-ready") == "1")
            driver.find_element(By.ID, "auto").click()
            wait.until(lambda d: d.find_element(By.ID, "status").text.startswith("auto-tuned"))
            canvas = driver.find_element(By.ID, "view")
            rect = driver.execute_script("return arguments[0].getBoundingClientRect().toJSON()", canvas)
            scale = rect["width"] / frame.image.shape[1]

            def offset(u: float, v: float) -> tuple[int, int]:
                return int(u * scale - rect["width"] / 2), int(v * scale - rect["height"] / 2)

            roi = driver.execute_script("return state.config.roi")
            start, end = offset(roi[0] + roi[2], roi[1] + roi[3]), offset(639, 479)
            (ActionChains(driver).move_to_element_with_offset(canvas, *start).click_and_hold()
             .move_by_offset(end[0] - start[0], end[1] - start[1]).release().perform())
            wait.until(lambda d: "rejected" in d.find_element(By.ID, "blob-summary").text
                       and not d.find_element(By.ID, "blob-summary").text.endswith(" 0 blob(s) rejected"))
            u, v = next((d["u"], d["v"]) for d in driver.execute_script("return state.analysis.detections"))
            ActionChains(driver).move_to_element_with_offset(canvas, *offset(u, v)).click().perform()
            wait.until(lambda d: d.find_element(By.ID, "pixel-readout").text.startswith("("))
            driver.save_screenshot(str(target))
        finally:
            driver.quit()
            server.stop()
    print(f"wrote {target}")


if __name__ == "__main__":
    main(Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else Path("docs/tuner.png").resolve())
