"""Render a screenshot of the real recording of a scenario.

Run: ``.venv/bin/python tools/screenshot.py [time_s]`` for docs/screenshot.png
(the paper's scenario), ``tools/screenshot.py --robot tiago --out
docs/screenshot_tiago.png 6`` for TIAGo (on the short drive of
``HEAD_SCENARIO``, a target 6.7 m away), or ``--config SCENARIO.toml`` for
any scenario, on its ``[robot] config`` unless ``--robot`` is given. Needs
chromium; see tests/support/browser.py.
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
#: The scenario of a real robot's screenshot (--robot without --config).
HEAD_SCENARIO = {
    "target": {"position": [6.0, 3.0, 1.5]},
    "platform": {
        "knot_times": [0.0, 2.0, 4.0, 6.0, 8.0],
        "right_wheel_speeds": [0.0, 3.0, 3.5, 2.5, 3.0],
        "left_wheel_speeds": [0.0, 3.0, 2.5, 3.5, 3.0],
    },
    "simulation": {"gains": "optimal"},
}
READY = ["/meshcat/mobile_pointer/path/<object>", "/meshcat/mobile_pointer/target"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("time", nargs="?", type=float, default=5.0, help="t [s]")
    parser.add_argument("--robot", help="paper, tiago, pr2 or a robot TOML")
    parser.add_argument("--config", help="scenario TOML (default: the paper's)")
    parser.add_argument("--out", type=Path, default=OUT, help="PNG to write")
    args = parser.parse_args()
    head = args.robot not in (None, "paper") and args.config is None
    scenario = mp.load_scenario(HEAD_SCENARIO if head else args.config)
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
