"""A controller that runs at its own rate, with a latency (``docs/robustness.md``).

One call of :meth:`DiscreteController.step` per tick: the arm measurements
and the platform's state (as the robot knows them) in, the torques to apply
now out. The torque computed at tick k is applied at tick ``k + latency
ticks`` (the latency buffer is inside); until the buffer has filled, the
first command is repeated: for the first ``latency`` seconds the arm gets
the torque decided at t = 0. Each tick's own decision is kept in
:attr:`DiscreteController.decided` (the run logs it as
``tau_pan_decided``). Between ticks the caller holds the torque (zero-order
hold). The law itself is any :data:`~mobile_pointer.control.laws.
ArmController` (Eqs. 18, 20 for the paper's).
"""

from __future__ import annotations

from collections import deque
from typing import NamedTuple

import numpy as np

from ..errors import InvalidInputError
from ..motion import PlatformState, motion_in_world
from ..pointing import Pointing
from .controller import ArmCommand
from .laws import ArmController, ArmRange, clamp_reference

__all__ = ["ArmMeasurement", "DiscreteController"]


class ArmMeasurement(NamedTuple):
    """What the arm's sensors report at one tick.

    Attributes:
        pan: Pan angle [rad].
        tilt: Tilt angle [rad].
        pan_rate: Pan rate [rad/s].
        tilt_rate: Tilt rate [rad/s].
    """

    pan: float
    tilt: float
    pan_rate: float
    tilt_rate: float


class DiscreteController:
    """Pointing IK and a control law, called once per tick.

    Args:
        pointing: The pointing IK (Eq. 6, corrected).
        law: The control law, e.g. ``ComputedTorqueController``.
        limits: The joints' position limits [rad]: the desired angles are
            clamped to them (an unreachable target holds the arm at a limit).
        latency_ticks: Ticks from measurement to applied torque (>= 0).
    """

    def __init__(
        self,
        pointing: Pointing,
        law: ArmController,
        limits: ArmRange,
        latency_ticks: int = 0,
    ) -> None:
        if not isinstance(latency_ticks, int) or latency_ticks < 0:
            raise InvalidInputError("latency_ticks", latency_ticks, "an integer >= 0")
        self.pointing = pointing
        self.law = law
        self.limits = limits
        self.latency_ticks = latency_ticks
        self._buffer: deque[ArmCommand] = deque()
        #: ``(t, tau_pan, tau_tilt)`` decided at each tick since the last
        #: reset [s, N m, N m]: before the latency delays it.
        self.decided: list[tuple[float, float, float]] = []
        self._q = np.zeros(5)
        self._v = np.zeros(5)
        self._a = np.zeros(3)

    def reset(self) -> None:
        """Forget the latency buffer and the decisions (before a new run)."""
        self._buffer.clear()
        self.decided.clear()

    def step(
        self, t: float, measurement: ArmMeasurement, platform: PlatformState
    ) -> ArmCommand:
        """One tick.

        Args:
            t: Tick time [s] (the measurement's time).
            measurement: The arm's measured angles and rates.
            platform: The platform's state as the robot knows it.

        Returns:
            The command to apply from now to the next tick (computed
            ``latency_ticks`` ticks ago); its errors are those the
            controller saw then.
        """
        reference = clamp_reference(self.pointing.reference(platform), self.limits)
        vx, vy, ax, ay = motion_in_world(
            platform.heading, platform.speed, platform.yaw_rate, platform.acceleration
        )
        q, v, a = self._q, self._v, self._a
        q[0], q[1], q[2] = platform.x, platform.y, platform.heading
        q[3], q[4] = measurement.pan, measurement.tilt
        v[0], v[1], v[2] = vx, vy, platform.yaw_rate
        v[3], v[4] = measurement.pan_rate, measurement.tilt_rate
        a[0], a[1], a[2] = ax, ay, platform.yaw_acceleration
        command = self.law.command(t, q, v, a, reference)
        self.decided.append((t, command.tau_pan, command.tau_tilt))
        if self.latency_ticks == 0:
            return command
        buffer = self._buffer
        if not buffer:
            buffer.extend([command] * self.latency_ticks)
        buffer.append(command)
        return buffer.popleft()
