"""A recorded route is smoothed once per content of its file, not per run."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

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


def test_a_run_smooths_its_route_once(robot, tmp_path, monkeypatch):
    """The scenario check and the run share one build (they took two)."""
    from mobile_pointer.motion import recorded_route

    route = tmp_path / "route.csv"
    lines = ROUTE.read_text().splitlines()
    route.write_text("\n".join(lines[:1] + lines[1::8]) + "\n")
    builds = []
    original = recorded_route.RecordedDrive.__init__

    def counting(self, *args, **kwargs):
        builds.append(args)
        original(self, *args, **kwargs)

    monkeypatch.setattr(recorded_route.RecordedDrive, "__init__", counting)
    scenario = mp.load_scenario(
        {
            "platform": {"kind": "csv", "csv": str(route)},
            "simulation": {"duration": 1.0},
        }
    )
    mp.simulate(robot, scenario)
    assert len(builds) == 1


def test_a_long_record_is_thinned_and_its_table_bounded(tmp_path, monkeypatch):
    """At most MAX_SMOOTHED_RECORDS records go to the cross-validated fit (1 ms
    each), evenly spaced with both ends; at most about MAX_NODES nodes."""
    from mobile_pointer.motion import PlatformTrajectory, recorded_route

    count = 3 * recorded_route.MAX_SMOOTHED_RECORDS + 7
    t = np.arange(count) * 0.5  # 50 min of 2 Hz odometry along a circle
    x, y = 50.0 * np.cos(0.001 * t), 50.0 * np.sin(0.001 * t)
    heading = 0.001 * t + np.pi / 2
    route = tmp_path / "route.csv"
    np.savetxt(
        route,
        np.column_stack([t, x, y, heading]),
        delimiter=",",
        header="t,x,y,heading",
        comments="",
    )
    sizes = []
    import scipy.interpolate

    smooth = scipy.interpolate.make_smoothing_spline

    def counting(times, values, *args, **kwargs):
        sizes.append(len(times))
        assert times[0] == 0.0 and times[-1] == t[-1]  # the ends are kept
        return smooth(times, values, *args, **kwargs)

    # (imported where the route is built: patched in scipy's namespace)
    monkeypatch.setattr(scipy.interpolate, "make_smoothing_spline", counting)
    drive = recorded_route.RecordedDrive(route)
    assert sizes == [recorded_route.MAX_SMOOTHED_RECORDS] * 3
    assert drive.records == count
    nodes = PlatformTrajectory(drive, drive.start_pose).position_nodes[0]
    assert len(nodes) <= recorded_route.MAX_NODES + recorded_route.MAX_SMOOTHED_RECORDS
    # The thinned record still follows the circle (speed 0.05 m/s).
    state = PlatformTrajectory(drive, drive.start_pose).state(1000.0)
    assert np.hypot(state.x, state.y) == pytest.approx(50.0, abs=1e-3)
    assert state.speed == pytest.approx(0.05, abs=1e-4)
