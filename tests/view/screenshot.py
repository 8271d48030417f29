"""The README's picture of the viewer: `python -m tests.view.screenshot` runs paper-260, writes its page
and photographs it in headless Chromium at t = 900 s into docs/img/viewer-paper-260.png."""

from __future__ import annotations

import tempfile
from pathlib import Path

from firedevs.forest.outputs import write_outputs
from firedevs.forest.run import simulate
from firedevs.forest.scenario import Form, load_scenario
from firedevs.view import write_report
from tests.view.conftest import CHROMIUM, CHROMIUM_FLAGS

PICTURE = Path(__file__).resolve().parents[2] / "docs" / "img" / "viewer-paper-260.png"


def main() -> None:
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as temporary:
        out = Path(temporary) / "paper-260-atomic"
        write_outputs(simulate(load_scenario("paper-260"), Form.ATOMIC), out)
        page_path = write_report(out)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_FLAGS)
            page = browser.new_page(viewport={"width": 1100, "height": 1000})
            page.goto(page_path.as_uri())
            page.wait_for_selector("body[data-ready=true]")
            page.eval_on_selector("#time", "el => { el.value = '900'; el.dispatchEvent(new Event('input')); }")
            page.mouse.move(300, 300)
            page.screenshot(path=str(PICTURE), clip={"x": 0, "y": 0, "width": 1100, "height": 1000})
            browser.close()
    print(f"wrote {PICTURE}")


if __name__ == "__main__":
    main()
