"""One run on the fast path: what it covers, the integration, the output rows.

The rows come from the steps' dense output (the state) and one compiled
loop evaluation per output time (the desired angles, torques and errors at
exactly that time, as the reference path gives them), in one pass.
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

import numpy as np

from ...control import GainSchedule
from ...dynamics import PinocchioArmDynamics
from ...errors import ScenarioError
from ...motion import (
    ConstantVelocityTarget,
    FixedTarget,
    OrbitTarget,
    PlatformTrajectory,
    RecordedDrive,
    TargetTrajectory,
    WaypointDrive,
    WaypointTarget,
    WheelDrive,
)
from ..closed_loop import LoopSample
from ..demands import peak_demands
from ..run import JointPair, Sampled
from .driver import FastLoop, SampleColumns
from .tables import loop_table

if TYPE_CHECKING:
    from ..runner import PointingSimulation

__all__ = ["require_covered", "run_fast"]


def _motion_covered(
    platform: PlatformTrajectory, target: TargetTrajectory
) -> str | None:
    """None if the fast path covers this motion and target, else what it lacks."""
    if not isinstance(platform.drive, (WheelDrive, WaypointDrive, RecordedDrive)):
        return "a wheel-speed, waypoint or recorded platform path"
    kinds = (FixedTarget, ConstantVelocityTarget, OrbitTarget, WaypointTarget)
    if not isinstance(target, kinds):
        return "a fixed, constant-velocity, orbit or waypoint target"
    return None


def require_covered(simulation: PointingSimulation, schedule: GainSchedule) -> None:
    """Refuse a scenario the fast path does not cover.

    Raises:
        ScenarioError: Naming ``simulation.method`` and what is missing.
    """
    sc = simulation.scenario
    dynamics = simulation.controller_dynamics
    missing = _motion_covered(simulation.platform, simulation.target)
    checks = (
        (sc.controller.law == "computed_torque", "computed torque"),
        (sc.controller.rate == 0.0, "continuous control (controller.rate = 0)"),
        (not schedule.time_varying, "constant gains"),
        (
            isinstance(dynamics, PinocchioArmDynamics),
            "a Pinocchio model in the controller (arm.controller_model)",
        ),
        (simulation.robot.closed_form_pointing, "the paper's pan/tilt robot"),
    )
    for ok, need in checks:
        if not ok:
            missing = need
            break
    if missing is not None:
        raise ScenarioError(
            "simulation.method",
            sc.simulation.method,
            "'RK45', 'Radau' or 'LSODA' here: 'RK45-fast' covers continuous "
            "computed torque on the paper's robot",
            f"this scenario needs more than it has: it takes {missing}",
        )


def run_fast(
    simulation: PointingSimulation, schedule: GainSchedule, times: np.ndarray
) -> Sampled:
    """Integrate and sample one run on the fast path (covered: see above).

    Args:
        simulation: The simulation.
        schedule: Its constant gains.
        times: Output times [s] (one more row is sampled at t_f).

    Raises:
        PanAxisCrossingError: If the target comes onto the pan axis.
    """
    sc = simulation.scenario
    robot = simulation.robot
    table = loop_table(
        simulation.platform,
        simulation.target,
        robot.parameters.pivot_height,
        schedule.at(0.0),
        simulation.limits,
        simulation.torque_limits,
        (
            sc.disturbance.yaw_acceleration,
            2.0 * math.pi * sc.disturbance.yaw_frequency,
        ),
    )
    dynamics = simulation.controller_dynamics
    assert isinstance(dynamics, PinocchioArmDynamics)
    loop = FastLoop(dynamics.model, simulation.plant.model)
    y0 = np.array([*sc.arm.initial_position, *sc.arm.initial_velocity], dtype=float)
    start = time.perf_counter()
    solution = loop.integrate(
        table, sc.simulation.duration, y0, sc.simulation.rtol, sc.simulation.atol
    )
    wall_time = time.perf_counter() - start
    rows = loop.sample(table, solution, np.append(times, sc.gains.horizon))
    fields = (*LoopSample._fields, *SampleColumns)
    columns = {field: rows[:-1, k] for k, field in enumerate(fields)}
    columns["t"] = times
    at_tf = dict(zip(fields, rows[-1].tolist(), strict=True))
    demands = peak_demands(
        columns["speed"],
        columns["yaw_rate"],
        columns["acceleration"],
        columns["yaw_acceleration"],
        robot.wheel_radius,
        robot.track,
        robot.wheel_speed_limit,
    )
    return Sampled(
        columns,
        JointPair(at_tf["pan_error"], at_tf["tilt_error"]),
        solution.rhs_evaluations,
        wall_time,
        solution,
        int(np.count_nonzero(columns["reached"] == 0.0)),
        demands,
    )
