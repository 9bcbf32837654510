"""Shared fixtures: one robot per session (loading the URDF takes ~50 ms)."""

from __future__ import annotations

import pytest

import mobile_pointer as mp
from mobile_pointer.motion import WheelDrive


@pytest.fixture(scope="session")
def robot() -> mp.Robot:
    return mp.load_robot()


@pytest.fixture(scope="session")
def params(robot: mp.Robot) -> mp.RobotParameters:
    return robot.parameters


@pytest.fixture(scope="session")
def default_path(params: mp.RobotParameters) -> mp.PlatformTrajectory:
    return mp.PlatformTrajectory(
        WheelDrive(mp.default_wheel_speed_profile(), params.wheel_radius, params.track)
    )


@pytest.fixture
def no_run(monkeypatch):
    """Make any simulation fail the test: the checks must come first."""
    import mobile_pointer.simulation

    def refuse(*args, **kwargs):
        raise AssertionError("the simulation started")

    monkeypatch.setattr(mobile_pointer.simulation, "PointingSimulation", refuse)
