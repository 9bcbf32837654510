"""Render docs/screenshot.png from the real recording of the paper's scenario.

Run: ``.venv/bin/python tools/screenshot.py [time_s]`` (needs chromium; see
tests/support/browser.py).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import mobile_pointer as mp
from mobile_pointer.simulation import PointingSimulation, load_scenario
from mobile_pointer.views import write_recording

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from support.browser import open_page  # noqa: E402

OUT = ROOT / "docs" / "screenshot.png"


def main() -> None:
    t = float(sys.argv[1]) if len(sys.argv) > 1 else 5.0
    robot, scenario = mp.load_robot(), load_scenario()
    run = PointingSimulation(robot, scenario).run(scenario.animation.gains)
    with tempfile.TemporaryDirectory() as folder:
        page_path = Path(folder) / "animation.html"
        write_recording(
            page_path,
            robot,
            scenario.target.position,
            run,
            scenario.animation.frame_rate,
        )
        with open_page(page_path.as_uri(), width=960, height=600) as page:
            page.wait_for(["/meshcat/mobile_pointer/robot/arm/barrel/<object>"])
            page.scrub(t)
            page.screenshot(OUT)
    print(f"wrote {OUT} (t = {t} s)")


if __name__ == "__main__":
    main()
