"""One closed-loop run: its sampled trajectory and what it was run with.

Its summary metrics are :func:`mobile_pointer.results.summarize`'s.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..control import GainSchedule, GainSet
from ..motion import PlatformDemands
from ..robot import JointLimits, Robot
from ..scenario import Integrator, Scenario
from ..values import Joints
from .stops import StopRecord

if TYPE_CHECKING:
    from .perceived import PerceptionLog

__all__ = ["PanAxisCrossingError", "Run", "uniform_times"]


def uniform_times(duration: float, rate: float) -> np.ndarray:
    """Times ``k / rate`` [s] for k = 0, 1, ... while ``k / rate <= duration``."""
    count = math.floor(duration * rate + 1e-9) + 1
    return np.arange(count) / rate


class PanAxisCrossingError(Exception):
    """The target came onto the pan axis at ``time`` [s]: pan is undefined.

    An integration path raises it; the simulation names the scenario key.
    """

    def __init__(self, time: float) -> None:
        super().__init__(f"target on the pan axis at t = {time:.6g} s")
        self.time = time


@dataclass(frozen=True)
class Run:
    """One closed-loop run.

    Attributes:
        name: Gain set (``"optimal"``, ``"riccati"`` or ``"riccati_finite"``).
        schedule: The gains used.
        columns: Sampled trajectory, ``CSV_COLUMNS`` -> array (SI, radians).
        horizon: t_f [s].
        error_at_tf: Pan and tilt errors at exactly t_f [rad] (signed).
        e_max: Admissible pan and tilt errors at t_f [rad].
        rhs_evaluations: Right-hand-side evaluations of the integration.
        wall_time_s: Integration wall time [s].
        configuration: ``t -> (x, y, heading, pan, tilt)`` at any time of the
            run, from the integrator's dense output (for animations).
        target: ``t -> (x, y, z)`` of the target [m] at any time of the run.
        platform: What the path demands of the wheels.
        integration_tolerance: ``atol + rtol max|angle|`` per joint [rad]:
            errors below it are the integrator's, not the controller's.
        limits: The URDF's arm joint limits (reported against the run).
        torque_limited: Whether the applied torques saturated at the limits'
            efforts (``actuators.limits = "urdf"``).
        unreachable_time: Time the target was out of the joint ranges (the
            desired angles clamped to them) [s]: the duration times the share
            of output samples out of reach.
        robot_name: The robot's name (for the views' labels).
        scenario: The resolved scenario it ran (None if built by hand).
        robot: The robot it ran on (None if built by hand).
        stops: What the joint stops did (``arm.joint_stops``): time held,
            impacts, impact speeds.
        method: The integrator that ran (``simulation.method``, ``"auto"``
            resolved).
        method_reason: Why that one (``"simulation.method"`` if set).
        cache_load_s: Importing and loading the compiled path in this
            process before the run, apart from ``wall_time_s`` [s] (0 if
            none: loaded already, or not needed).
        perception: What the camera and the estimator did (None: no
            camera); ``columns`` then also holds ``PERCEPTION_COLUMNS``.
        base_pose: ``t -> `` the base's world-from-base transform (4x4) on a
            rolling base (``[platform.attitude]``; for the views); None on a
            level base, whose pose ``configuration`` gives.
    """

    name: GainSet
    schedule: GainSchedule
    columns: dict[str, np.ndarray]
    horizon: float
    error_at_tf: Joints[float]
    e_max: Joints[float]
    rhs_evaluations: int
    wall_time_s: float
    configuration: Callable[[float], np.ndarray] = field(repr=False)
    target: Callable[[float], np.ndarray] = field(repr=False)
    limits: Joints[JointLimits]
    torque_limited: bool
    unreachable_time: float
    integration_tolerance: Joints[float]
    platform: PlatformDemands
    robot_name: str = "paper"
    scenario: Scenario | None = field(default=None, repr=False, compare=False)
    robot: Robot | None = field(default=None, repr=False, compare=False)
    stops: StopRecord = field(default_factory=StopRecord)
    method: Integrator = "RK45"
    method_reason: str = "simulation.method"
    cache_load_s: float = 0.0
    perception: PerceptionLog | None = field(default=None, repr=False, compare=False)
    base_pose: Callable[[float], np.ndarray] | None = field(
        default=None, repr=False, compare=False
    )

    @property
    def controller_rate(self) -> float:
        """The controller's tick rate [Hz] (0: continuous, or no scenario).

        A ticking controller's torque is held between ticks.
        """
        return 0.0 if self.scenario is None else self.scenario.controller.rate
