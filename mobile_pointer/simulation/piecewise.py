"""Discrete control: the plant integrated piecewise between controller ticks.

At each tick ``t_k = k / rate`` the sensors measure the true state, the
:class:`~mobile_pointer.control.discrete.DiscreteController` returns the
torque, which (saturated if limited) is held until the next tick. Each
interval ``[t_k, t_k+1]`` is one Dormand-Prince integration with that
constant torque, so the integrator never steps across a torque jump: the
result is the held-torque solution to the tolerances, and reproducible.
A joint reaching its stop within an interval splits it at the event
(:mod:`.hybrid`); the joints held at a stop stay held across ticks unless
the new torque pulls them off.
"""

from __future__ import annotations

import math

import numpy as np

from ..control import DiscreteController
from ..errors import UnstableLoopError
from .closed_loop import ClosedLoop, HeldCommand, saturate_pair
from .conditions import Sensors
from .hybrid import HybridPlant
from .perceived import Perception
from .run import uniform_times
from .segments import Segments
from .stops import JointStops

__all__ = [
    "DIVERGED_RATE",
    "DiscreteTrajectory",
    "run_discrete",
    "unstable_loop",
]

#: Arm rate [rad/s] (100 times the URDF's velocity limit) beyond which the
#: discrete loop is taken to be unstable and the run stops.
DIVERGED_RATE = 1000.0


class DiscreteTrajectory:
    """The piecewise solution: state and held command at any time.

    Attributes:
        ticks: Controller tick times [s].
        held: The command held from each tick on.
        rhs_evaluations: Right-hand-side evaluations, all intervals.
        segments: The state's pieces (one per interval, split at the stops'
            events).
        hybrid: The plant with its stops (their record).
    """

    def __init__(self, ticks: np.ndarray, hybrid: HybridPlant) -> None:
        self.ticks = ticks
        self.held: list[HeldCommand] = []
        self.hybrid = hybrid
        self.segments: Segments = hybrid.segments
        self.rhs_evaluations = 0

    def _index(self, t: float) -> int:
        return int(np.searchsorted(self.ticks, t, side="right")) - 1

    def state(self, t: float) -> np.ndarray:
        """``(pan, tilt, pan_rate, tilt_rate)`` at time t [s]."""
        segments = self.segments
        return segments.solutions[int(segments.index(t))](t)

    def held_at(self, t: float) -> HeldCommand:
        """The command in force at time t [s] (the last tick's at or before)."""
        return self.held[min(max(self._index(t), 0), len(self.held) - 1)]

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """States at one time (shape (4,)) or many (shape (4, n))."""
        if np.ndim(t) == 0:
            return self.state(float(t))
        return np.array([self.state(float(s)) for s in t]).T  # type: ignore[union-attr]


def run_discrete(
    loop: ClosedLoop,
    controller: DiscreteController,
    sensors: Sensors,
    rate: float,
    duration: float,
    x0: list[float],
    rtol: float,
    atol: float,
    stops: JointStops | None = None,
    perception: Perception | None = None,
) -> DiscreteTrajectory:
    """Integrate the loop with the controller running at ``rate`` [Hz].

    Args:
        loop: The closed loop (its plant, platform and limits are used).
        controller: The discrete controller (its buffer is reset first).
        sensors: What the controller sees.
        rate: Controller rate [Hz].
        duration: Simulated time [s].
        x0: Initial ``(pan, tilt, pan_rate, tilt_rate)``.
        rtol: Dormand-Prince relative tolerance.
        atol: Absolute tolerance.
        stops: The joints' stops (None: none, ``arm.joint_stops = false``).
        perception: The camera and estimator, run at each tick before the
            controller (None: no camera).

    Returns:
        The piecewise trajectory.

    Raises:
        UnstableLoopError: If an arm rate passes ``DIVERGED_RATE``.
    """
    ticks = uniform_times(duration, rate)
    hybrid = HybridPlant(loop, stops)
    out = DiscreteTrajectory(ticks, hybrid)
    controller.reset()
    state = np.array(x0, dtype=float)
    limits = loop.torque_limits
    for k, t0 in enumerate(ticks):
        loop.last_time = float(t0)
        measured = sensors.measure(*state.tolist())
        nominal = loop.platform.state(float(t0))
        seen = sensors.platform(nominal)
        if perception is not None:
            perception.tick(float(t0), state, measured, seen, nominal)
        command = controller.step(float(t0), measured, seen)
        out.held.append(
            HeldCommand(command.tau_pan, command.tau_tilt, measured.pan, measured.tilt)
        )
        t1 = float(ticks[k + 1]) if k + 1 < len(ticks) else duration
        if t1 <= t0 and out.segments.starts:
            break
        t1 = max(t1, math.nextafter(float(t0), math.inf))
        torque = (command.tau_pan, command.tau_tilt)
        if limits is not None:
            torque = saturate_pair(*torque, limits)
        if k == 0:
            hybrid.start(float(t0), state, loop.plant_rhs, (torque,))
        state = hybrid.integrate(
            loop.plant_rhs,
            (float(t0), t1),
            state,
            (torque,),
            first_step=t1 - float(t0),
            method="RK45",
            rtol=rtol,
            atol=atol,
        )
        out.rhs_evaluations = hybrid.evaluations
        if not np.all(np.abs(state[2:]) < DIVERGED_RATE):
            raise unstable_loop(rate, t1, controller.latency_ticks)
    return out


def unstable_loop(rate: float, time: float, latency_ticks: int) -> UnstableLoopError:
    """The error for an arm rate past ``DIVERGED_RATE`` by ``time`` [s]."""
    return UnstableLoopError(
        "controller.rate",
        rate,
        "a rate (and latency) at which the closed loop is stable",
        f"the arm's rate passed {DIVERGED_RATE:g} rad/s at t = {time:.4g} s "
        f"(latency {latency_ticks} ticks)",
    )
