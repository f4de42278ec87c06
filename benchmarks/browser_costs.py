"""What an exported replay costs in headless Chromium: loading it, a draw, a capture.

Exports RUN_DIR (a run's output folder) to a temporary page, opens it in headless Chromium
(SwiftShader WebGL) at the given window size, and prints the median of ``--repeat`` timings
of: a JavaScript round trip, a draw (``viewer.render()``, back to back: each waits for the
GPU process to finish the one before), a draw then a capture (which waits for it), updating the
camera and world matrices without drawing (what ``MeshcatPage.pixel_of`` does), and
``Page.captureScreenshot`` of a drawn page as PNG, with and without ``optimizeForSpeed``.
Loading is timed from the navigation until the page shows all its objects. The numbers
depend on the load of the machine: run it beside nothing, or quote the load average.

    python benchmarks/browser_costs.py RUN_DIR [--window 1200x900] [--repeat 5]

Per-test timings of each DevTools call of the browser tests: ``benchmarks/browser_calls.py``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from afsmc_pin.viz import export_html, load_run
from afsmc_pin.viz.browser import HeadlessChromium
from afsmc_pin.viz.meshcat_page import _OBJECT_COUNT_JS, MeshcatPage, drawn_objects

DRAW = "viewer.render()"
MATRICES = (
    "viewer.controls.update(); viewer.camera.updateProjectionMatrix();"
    " viewer.scene.updateMatrixWorld(true); 1"
)


def median_ms(action: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        action()
        times.append(time.perf_counter() - start)
    return 1000 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--window", default="1200x900", help="WIDTHxHEIGHT [px]")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    width, height = (int(n) for n in args.window.split("x"))
    with tempfile.TemporaryDirectory() as folder:
        html = export_html(load_run(args.run_dir), Path(folder) / "page.html").path
        with HeadlessChromium(window=(width, height)) as browser:
            start = time.perf_counter()
            page = MeshcatPage(browser, html.resolve().as_uri(), drawn_objects(html.read_text()))
            loaded = time.perf_counter() - start
            page.show_time(0.9 * page.animation().duration)
            browser.evaluate(DRAW)
            rows = {
                "JavaScript round trip": lambda: browser.evaluate("1"),
                "draw (back to back)": lambda: browser.evaluate(DRAW),
                "draw, then capture PNG": lambda: (
                    browser.evaluate(DRAW),
                    browser.call("Page.captureScreenshot", {"format": "png"}),
                ),
                "camera and world matrices, no draw": lambda: browser.evaluate(MATRICES),
                "capture PNG": lambda: browser.call("Page.captureScreenshot", {"format": "png"}),
                "capture PNG, optimizeForSpeed": lambda: browser.call(
                    "Page.captureScreenshot", {"format": "png", "optimizeForSpeed": True}
                ),
            }
            print(f"{args.run_dir} at {width} x {height}, load average {os.getloadavg()[0]:.2f}")
            print(f"  load until {browser.evaluate(_OBJECT_COUNT_JS)} objects: {loaded:.2f} s")
            for label, action in rows.items():
                print(f"  {label}: {median_ms(action, args.repeat):.0f} ms (median)")


if __name__ == "__main__":
    main()
