"""The reference integration path: scipy's solve_ivp on the reference loop.

:class:`~mobile_pointer.simulation.closed_loop.ClosedLoop` (CRBA + RNEA for
the computed torque, ABA + M^-1 for the plant) as ``solve_ivp``'s
right-hand side (``simulation.method`` RK45, Radau or LSODA), or the
discrete controller between ticks (:mod:`.piecewise`), the plant held at
its joint stops between events (:mod:`.hybrid`); then each output row
evaluated on the loop at its time from the dense output, in the mode
(free or held) of its time.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..control import (
    ArmController,
    DiscreteController,
    GainSchedule,
    controller_for_law,
)
from ..errors import PointingSingularityError
from .attitude_loop import AttitudeClosedLoop, AttitudePointing
from .closed_loop import ClosedLoop
from .conditions import Sensors
from .hybrid import HybridPlant
from .parts import LoopParts
from .perceived import perception_for
from .piecewise import run_discrete
from .run import PanAxisCrossingError
from .samples import HeldCommand, LoopSample, Sampled, sampled_run
from .segments import Segments
from .stops import JointStops

__all__ = ["ReferencePath"]


class ReferencePath:
    """The reference loop, integrated by scipy (any method, any scenario)."""

    def require_covered(self, parts: LoopParts, schedule: GainSchedule) -> None:
        """The reference loop covers every scenario."""

    def run(
        self, parts: LoopParts, schedule: GainSchedule, times: np.ndarray
    ) -> Sampled:
        """The run on the reference loop (``IntegrationPath.run``).

        Raises:
            RuntimeError: Besides the protocol's errors, if scipy fails.
        """
        sc = parts.scenario
        law = controller_for_law(sc.controller.law, parts.controller_dynamics, schedule)
        loop = (
            ClosedLoop(
                parts.platform,
                parts.pointing,
                law,
                parts.plant,
                parts.limits,
                parts.torque_limits,
                parts.disturbance,
            )
            if parts.attitude is None
            else _attitude_loop(parts, law)
        )
        duration = sc.simulation.duration
        x0 = [*sc.arm.initial_position, *sc.arm.initial_velocity]
        rate = sc.controller.rate
        parts.pointing.reset()  # no branch carried over from another run
        pointing, perception = perception_for(parts)
        start = time.perf_counter()
        held: Callable[[float], HeldCommand | None] = _no_hold
        decided = None
        stops = JointStops.of(parts.limits) if sc.arm.joint_stops else None
        dense: Callable[..., np.ndarray]
        try:
            if rate > 0.0:
                ticks = math.ceil(sc.controller.latency * rate - 1e-9)
                discrete = DiscreteController(pointing, law, parts.limits, ticks)
                trajectory = run_discrete(
                    loop,
                    discrete,
                    Sensors(sc.sensors, rate),
                    rate,
                    duration,
                    x0,
                    sc.simulation.rtol,
                    sc.simulation.atol,
                    stops,
                    perception,
                )
                held, nfev = trajectory.held_at, trajectory.rhs_evaluations
                hybrid, dense = trajectory.hybrid, trajectory
                decided = np.array(discrete.decided, dtype=float)
            else:
                hybrid = HybridPlant(loop, stops)
                y0 = np.array(x0, dtype=float)
                hybrid.start(0.0, y0, loop.rhs, ())
                hybrid.integrate(
                    loop.rhs,
                    (0.0, duration),
                    y0,
                    method=sc.simulation.method,
                    rtol=sc.simulation.rtol,
                    atol=sc.simulation.atol,
                )
                dense, nfev = hybrid.segments, hybrid.evaluations
        except PointingSingularityError as exc:
            raise PanAxisCrossingError(loop.last_time) from exc
        wall_time = time.perf_counter() - start
        tf = sc.gains.horizon
        segments = hybrid.segments
        # The rows and t_f in time order, the IK's branch followed from t = 0
        # (a real head's IK keeps its last solution: not the integrator's).
        every = np.append(times, tf)
        states = dense(every)
        sampled: list[Any] = [None] * every.size
        parts.pointing.reset()
        try:
            for k in np.argsort(every, kind="stable"):
                t = float(every[k])
                sampled[k] = _sampled(loop, segments, t, states[:, k], held(t))
            rows, at_tf = sampled[:-1], sampled[-1]
        except PointingSingularityError as exc:
            raise PanAxisCrossingError(loop.last_time) from exc
        robot = parts.robot
        log = None if perception is None else perception.log()
        return sampled_run(
            times,
            np.array(rows, dtype=float),
            np.array(at_tf, dtype=float),
            (robot.wheel_radius, robot.track, robot.wheel_speed_limit),
            nfev,
            wall_time,
            dense,
            decided,
            segments.at_stop(times),
            hybrid.record(duration),
        )._replace(perception=log)


def _attitude_loop(parts: LoopParts, law: ArmController) -> ClosedLoop:
    """The loop on a rolling base (``attitude_loop``; no disturbance there)."""
    assert parts.attitude is not None
    assert isinstance(parts.pointing, AttitudePointing)
    return AttitudeClosedLoop(
        parts.attitude,
        parts.platform,
        parts.pointing,
        law,
        parts.plant,
        parts.limits,
        parts.torque_limits,
    )


def _sampled(
    loop: ClosedLoop,
    segments: Segments,
    t: float,
    state: np.ndarray,
    held: HeldCommand | None,
) -> LoopSample[float]:
    """The loop at time t [s], in the plant's mode (free or held) then."""
    loop.locked = segments.mode_at(t)
    return loop.sample(t, state, held)


def _no_hold(t: float) -> None:
    """Continuous control: nothing is held."""
    return None
