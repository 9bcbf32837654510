"""The reference integration path: scipy's solve_ivp on the reference loop.

:class:`~mobile_pointer.simulation.closed_loop.ClosedLoop` (CRBA + RNEA for
the computed torque, ABA + M^-1 for the plant) as ``solve_ivp``'s
right-hand side (``simulation.method`` RK45, Radau or LSODA), or the
discrete controller between ticks (:mod:`.piecewise`); then each output
row evaluated on the loop at its time from the dense output.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..control import DiscreteController, GainSchedule, controller_for_law
from ..errors import PointingSingularityError
from .closed_loop import ClosedLoop
from .conditions import Sensors
from .parts import LoopParts
from .piecewise import run_discrete
from .run import PanAxisCrossingError
from .samples import HeldCommand, Sampled, sampled_run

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
        from scipy.integrate import solve_ivp

        sc = parts.scenario
        law = controller_for_law(sc.controller.law, parts.controller_dynamics, schedule)
        loop = ClosedLoop(
            parts.platform,
            parts.pointing,
            law,
            parts.plant,
            parts.limits,
            parts.torque_limits,
            parts.disturbance,
        )
        duration = sc.simulation.duration
        x0 = [*sc.arm.initial_position, *sc.arm.initial_velocity]
        rate = sc.controller.rate
        start = time.perf_counter()
        held: Callable[[float], HeldCommand | None] = _no_hold
        decided = None
        dense: Any
        try:
            if rate > 0.0:
                ticks = math.ceil(sc.controller.latency * rate - 1e-9)
                discrete = DiscreteController(parts.pointing, law, parts.limits, ticks)
                dense = run_discrete(
                    loop,
                    discrete,
                    Sensors(sc.sensors),
                    rate,
                    duration,
                    x0,
                    sc.simulation.rtol,
                    sc.simulation.atol,
                )
                held, nfev = dense.held_at, dense.rhs_evaluations
                decided = np.array(discrete.decided, dtype=float)
            else:
                solution = solve_ivp(
                    loop.rhs,
                    (0.0, duration),
                    x0,
                    method=sc.simulation.method,
                    rtol=sc.simulation.rtol,
                    atol=sc.simulation.atol,
                    dense_output=True,
                )
                if not solution.success:
                    raise RuntimeError(f"integration failed: {solution.message}")
                dense, nfev = solution.sol, int(solution.nfev)
        except PointingSingularityError as exc:
            raise PanAxisCrossingError(loop.last_time) from exc
        wall_time = time.perf_counter() - start
        states = dense(times)
        tf = sc.gains.horizon
        try:
            rows = [
                loop.sample(float(t), states[:, k], held(t))
                for k, t in enumerate(times)
            ]
            at_tf = loop.sample(tf, dense(tf), held(tf))
        except PointingSingularityError as exc:
            raise PanAxisCrossingError(loop.last_time) from exc
        robot = parts.robot
        return sampled_run(
            times,
            np.array(rows, dtype=float),
            np.array(at_tf, dtype=float),
            (robot.wheel_radius, robot.track, robot.wheel_speed_limit),
            nfev,
            wall_time,
            dense,
            decided,
        )


def _no_hold(t: float) -> None:
    """Continuous control: nothing is held."""
    return None
