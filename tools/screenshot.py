"""Render docs/screenshot.png from the real recording of the paper's scenario.

Run: ``.venv/bin/python tools/screenshot.py [time_s]`` (needs chromium; see
mobile_pointer/browser.py).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import mobile_pointer as mp
from mobile_pointer.animation import write_recording
from mobile_pointer.browser import open_page
from mobile_pointer.scenario import load_scenario
from mobile_pointer.simulation import PointingSimulation

OUT = Path(__file__).resolve().parents[1] / "docs" / "screenshot.png"


def main() -> None:
    t = float(sys.argv[1]) if len(sys.argv) > 1 else 5.0
    robot, scenario = mp.load_robot(), load_scenario()
    run = PointingSimulation(robot, scenario).run(scenario["animation.gains"])
    with tempfile.TemporaryDirectory() as folder:
        page_path = Path(folder) / "animation.html"
        write_recording(
            page_path,
            robot,
            scenario["target.position"],
            run,
            scenario["animation.frame_rate"],
        )
        with open_page(page_path.as_uri(), width=960, height=600) as page:
            page.wait_for(["/meshcat/mobile_pointer/robot/arm/barrel/<object>"])
            page.seek(t, [])
            page.screenshot(OUT)
    print(f"wrote {OUT} (t = {t} s)")


if __name__ == "__main__":
    main()
