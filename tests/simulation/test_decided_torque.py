"""Under latency the CSV has both the controller's decision at each tick and
the command in force (decided ``latency`` earlier); at start-up the buffer
holds the t = 0 decision."""

from __future__ import annotations

import numpy as np
import pytest

import mobile_pointer as mp

RATE, LATENCY_TICKS = 100.0, 3


@pytest.mark.parametrize("method", ["RK45", "RK45-fast"])
def test_the_command_in_force_is_the_decision_latency_ticks_earlier(robot, method):
    scenario = {
        "controller": {"rate": RATE, "latency": LATENCY_TICKS / RATE},
        "simulation": {"duration": 1.5, "output_rate": RATE, "method": method},
    }
    c = mp.simulate(robot, scenario).columns
    for joint in ("pan", "tilt"):
        decided, in_force = c[f"tau_{joint}_decided"], c[f"tau_{joint}"]
        # Output samples fall on the ticks: sample k is tick k.
        np.testing.assert_array_equal(
            in_force[LATENCY_TICKS:], decided[:-LATENCY_TICKS]
        )
        np.testing.assert_array_equal(in_force[:LATENCY_TICKS], decided[0])
        assert np.max(np.abs(decided - in_force)) > 1e-3  # [N m] they differ


def test_without_latency_the_decision_is_the_command(robot):
    c = mp.simulate(
        robot, {"controller": {"rate": RATE}, "simulation": {"duration": 1.0}}
    ).columns
    np.testing.assert_array_equal(c["tau_pan_decided"], c["tau_pan"])
    c = mp.simulate(robot, {"simulation": {"duration": 1.0}}).columns
    np.testing.assert_array_equal(c["tau_tilt_decided"], c["tau_tilt"])
