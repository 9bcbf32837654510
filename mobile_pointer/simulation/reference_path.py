"""The reference integration path: scipy's solve_ivp on the reference loop.

:class:`~mobile_pointer.simulation.closed_loop.ClosedLoop` (CRBA + RNEA for
the computed torque, ABA + M^-1 for the plant) as ``solve_ivp``'s
right-hand side (``simulation.method`` RK45, Radau or LSODA), or the
discrete controller between ticks (:mod:`.piecewise`); then each output
row re-evaluated on the loop at its time from the dense output.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.integrate import solve_ivp

from ..control import DiscreteController, GainSchedule, controller_for_law
from ..errors import PointingSingularityError
from .closed_loop import ClosedLoop, HeldCommand, LoopSample
from .conditions import Sensors
from .demands import platform_demands
from .piecewise import run_discrete
from .run import JointPair, PanAxisCrossingError, Sampled

if TYPE_CHECKING:
    from .runner import PointingSimulation

__all__ = ["run_reference"]


def run_reference(
    simulation: PointingSimulation,
    name: str,
    schedule: GainSchedule,
    times: np.ndarray,
) -> Sampled:
    """Integrate and sample one run on the reference loop.

    Args:
        simulation: The simulation.
        name: The gain set's name (for messages).
        schedule: Its gains.
        times: Output times [s].

    Raises:
        PanAxisCrossingError: If the target comes onto the pan axis.
        RuntimeError: If the integrator fails.
    """
    sc = simulation.scenario
    law = controller_for_law(
        sc.controller.law, simulation.controller_dynamics, schedule
    )
    loop = ClosedLoop(
        simulation.platform,
        simulation.pointing,
        law,
        simulation.plant,
        simulation.limits,
        simulation.torque_limits,
        simulation.disturbance,
    )
    duration = sc.simulation.duration
    x0 = [*sc.arm.initial_position, *sc.arm.initial_velocity]
    rate = sc.controller.rate
    start = time.perf_counter()
    held: Callable[[float], HeldCommand | None] = _no_hold
    dense: Any
    try:
        if rate > 0.0:
            ticks = math.ceil(sc.controller.latency * rate - 1e-9)
            discrete = DiscreteController(
                simulation.pointing, law, simulation.limits, ticks
            )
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
                raise RuntimeError(f"integration failed ({name}): {solution.message}")
            dense, nfev = solution.sol, int(solution.nfev)
    except PointingSingularityError as exc:
        raise PanAxisCrossingError(loop.last_time) from exc
    wall_time = time.perf_counter() - start
    states = dense(times)
    tf = sc.gains.horizon
    try:
        rows = [_sample(loop, t, states[:, k], held(t)) for k, t in enumerate(times)]
        at_tf = _sample(loop, tf, dense(tf), held(tf))
    except PointingSingularityError as exc:
        raise PanAxisCrossingError(loop.last_time) from exc
    table = np.array(rows, dtype=float)
    columns = {name: table[:, k] for k, name in enumerate(LoopSample._fields)}
    columns.update(
        t=times,
        pan=states[0],
        tilt=states[1],
        pan_rate=states[2],
        tilt_rate=states[3],
    )
    unreachable = [
        not simulation.limits.reaches(
            simulation.pointing.reference(simulation.platform.state(t))
        )
        for t in times
    ]
    targets = np.array([simulation.target.at(float(t))[:3] for t in times])
    columns.update(
        target_x=targets[:, 0], target_y=targets[:, 1], target_z=targets[:, 2]
    )
    demands = platform_demands(
        simulation.platform,
        times.tolist(),
        simulation.robot.wheel_radius,
        simulation.robot.track,
        simulation.robot.wheel_speed_limit,
    )
    return Sampled(
        columns,
        JointPair(float(at_tf.pan_error), float(at_tf.tilt_error)),
        nfev,
        wall_time,
        dense,
        sum(unreachable),
        demands,
    )


def _sample(
    loop: ClosedLoop, t: float, state: np.ndarray, held: HeldCommand | None
) -> LoopSample:
    pan, tilt, pan_rate, tilt_rate = state.tolist()
    return loop.sample(t, pan, tilt, pan_rate, tilt_rate, held)


def _no_hold(t: float) -> None:
    """Continuous control: nothing is held."""
    return None
