"""A recorded route is smoothed once per content of its file, not per run."""

from __future__ import annotations

import os
from pathlib import Path

import mobile_pointer as mp

ROUTE = Path(__file__).resolve().parents[2] / "examples" / "recorded_route.csv"


def test_the_same_file_is_smoothed_once_and_a_changed_one_again(robot, tmp_path):
    route = tmp_path / "route.csv"
    lines = ROUTE.read_text().splitlines()
    route.write_text("\n".join(lines[:1] + lines[1::4]) + "\n")  # quicker to smooth
    scenario = mp.load_scenario({"platform": {"kind": "csv", "csv": str(route)}})
    first = scenario.platform_trajectory(robot)
    assert scenario.platform_trajectory(robot) is first
    # Shift every x by 1 m, and keep the file's modification time.
    before_stat = route.stat()
    lines = route.read_text().splitlines()
    header, rows = lines[0], [line.split(",") for line in lines[1:]]
    names = header.split(",")
    k = names.index("x")
    for row in rows:
        row[k] = f"{float(row[k]) + 1.0:.9f}"
    route.write_text("\n".join([header, *(",".join(r) for r in rows)]) + "\n")
    os.utime(route, ns=(before_stat.st_atime_ns, before_stat.st_mtime_ns))
    assert route.stat().st_mtime_ns == before_stat.st_mtime_ns
    second = scenario.platform_trajectory(robot)
    assert second is not first
    before, after = first.state(3.0), second.state(3.0)
    assert abs((after.x - before.x) - 1.0) < 1e-6
    assert abs(after.heading - before.heading) < 1e-9
