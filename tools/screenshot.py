"""Render a screenshot of the real recording of a scenario.

Run: ``.venv/bin/python tools/screenshot.py [time_s]`` for docs/screenshot.png
(the paper's scenario), or ``tools/screenshot.py --robot tiago --config
SCENARIO.toml --out docs/screenshot_tiago.png 6`` for another robot (needs
chromium; see tests/support/browser.py). The robot defaults to the
scenario's ``[robot] config``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import mobile_pointer as mp
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.views import write_recording

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from support.browser import open_page  # noqa: E402

OUT = ROOT / "docs" / "screenshot.png"
READY = ["/meshcat/mobile_pointer/path/<object>", "/meshcat/mobile_pointer/target"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("time", nargs="?", type=float, default=5.0, help="t [s]")
    parser.add_argument("--robot", help="paper, tiago, pr2 or a robot TOML")
    parser.add_argument("--config", help="scenario TOML (default: the paper's)")
    parser.add_argument("--out", type=Path, default=OUT, help="PNG to write")
    args = parser.parse_args()
    scenario = mp.load_scenario(args.config)
    robot = mp.load_robot(args.robot or scenario.robot.config)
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
            page.wait_for(READY)
            page.scrub(args.time)
            page.screenshot(args.out)
    print(f"wrote {args.out} (t = {args.time} s)")


if __name__ == "__main__":
    main()
