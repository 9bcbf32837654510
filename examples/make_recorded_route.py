"""Write examples/recorded_route.csv: wheel odometry of a known route, with noise.

The route is the paper robot's default wheel-speed path (analytic); the
record adds what wheel odometry carries: 2 mm of position noise and 3 mrad of
heading noise at 50 Hz (seeded, so the file is the same on every run).
examples/recorded_route.toml drives the platform along this record.

Run: ``.venv/bin/python examples/make_recorded_route.py [OUT.csv]``
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import mobile_pointer as mp

OUT = Path(__file__).resolve().parent / "recorded_route.csv"
RATE, DURATION = 50.0, 12.0  # [Hz], [s]
NOISE_XY, NOISE_HEADING = 0.002, 0.003  # [m], [rad]


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else OUT
    robot = mp.load_robot()
    route = mp.load_scenario().platform_trajectory(robot)
    rng = np.random.default_rng(2026)
    lines = ["t,x,y,heading"]
    for k in range(int(DURATION * RATE) + 1):
        t = k / RATE
        s = route.state(t)
        x, y = s.x + rng.normal(0, NOISE_XY), s.y + rng.normal(0, NOISE_XY)
        heading = s.heading + rng.normal(0, NOISE_HEADING)
        lines.append(f"{t:.3f},{x:.5f},{y:.5f},{heading:.5f}")
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {out} ({len(lines) - 1} records)")


if __name__ == "__main__":
    main()
