"""Closed-loop simulation: prescribed platform, computed-torque arm (Section 5).

State ``(pan, tilt, pan_rate, tilt_rate)``, integrated by Dormand-Prince 5(4)
(``solve_ivp(method="RK45")``) with :class:`~mobile_pointer.closed_loop.ClosedLoop`
as right-hand side, then sampled on a uniform grid from the dense output.
Each run records its right-hand-side evaluations and integration wall time.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from .closed_loop import SAMPLE_FIELDS, ClosedLoop
from .configuration import ARM_JOINTS
from .control import ComputedTorqueController, GainSchedule
from .errors import PointingSingularityError, ScenarioError
from .plant import PrescribedPlatformPlant
from .platform import PlatformTrajectory
from .pointing import pointing_reference
from .robot import Robot
from .scenario import Scenario, wheel_speed_profile
from .scenario_gains import design_gains

__all__ = ["CSV_COLUMNS", "PointingSimulation", "Run", "uniform_times"]

#: Trajectory CSV columns, in order (SI units, radians).
CSV_COLUMNS = (
    "t",
    *SAMPLE_FIELDS[:5],
    "pan",
    "tilt",
    "pan_rate",
    "tilt_rate",
    *SAMPLE_FIELDS[5:],
)


@dataclass
class Run:
    """One closed-loop run.

    Attributes:
        name: Gain set (``"optimal"``, ``"riccati"`` or ``"riccati_finite"``).
        schedule: The gains used.
        columns: Sampled trajectory, ``CSV_COLUMNS`` -> array.
        horizon: t_f [s].
        error_at_tf: ``(pan, tilt)`` errors at exactly t_f [rad].
        rhs_evaluations: Right-hand-side evaluations of the integration.
        wall_time_s: Integration wall time [s].
        configuration: ``t -> (x, y, heading, pan, tilt)`` at any time of the
            run, from the integrator's dense output (for animations).
        effort_limits: URDF effort limits ``{"pan": ..., "tilt": ...}`` [N m]
            (reported against the torques; the controller does not saturate).
    """

    name: str
    schedule: GainSchedule
    columns: dict[str, np.ndarray]
    horizon: float
    error_at_tf: tuple[float, float]
    rhs_evaluations: int
    wall_time_s: float
    configuration: Callable[[float], np.ndarray] = field(repr=False, default=None)
    effort_limits: dict[str, float] = field(default_factory=dict)

    def summary(self) -> dict[str, Any]:
        """The run's entry of ``summary.json``."""
        t = self.columns["t"]
        after = t >= self.horizon
        gains = self.schedule.at(0.0)
        out: dict[str, Any] = {
            "gains": {
                "pan": {"kp": gains[0], "kv": gains[1]},
                "tilt": {"kp": gains[2], "kv": gains[3]},
            },
            "time_varying_gains": self.schedule.time_varying,
            "tf": self.horizon,
            "error_at_tf": dict(
                zip(ARM_JOINTS, map(abs, self.error_at_tf), strict=True)
            ),
            "max_abs_error_after_tf": {
                j: float(np.max(np.abs(self.columns[f"{j}_error"][after])))
                if after.any()
                else None
                for j in ARM_JOINTS
            },
            "peak_torque": {
                j: float(np.max(np.abs(self.columns[f"tau_{j}"]))) for j in ARM_JOINTS
            },
            "initial_torque": {
                j: float(self.columns[f"tau_{j}"][0]) for j in ARM_JOINTS
            },
            "effort_limit": dict(self.effort_limits),
            "over_effort_limit": {
                j: bool(np.max(np.abs(self.columns[f"tau_{j}"])) > limit)
                for j, limit in self.effort_limits.items()
            },
            "rhs_evaluations": self.rhs_evaluations,
            "wall_time_s": self.wall_time_s,
        }
        return out


def uniform_times(duration: float, rate: float) -> np.ndarray:
    """Times ``k / rate`` [s] for k = 0, 1, ... while ``k / rate <= duration``."""
    count = math.floor(duration * rate + 1e-9) + 1
    return np.arange(count) / rate


class PointingSimulation:
    """The paper's closed loop for one scenario.

    Args:
        robot: The robot (its URDF gives every physical parameter).
        scenario: The resolved scenario.

    Raises:
        ScenarioError: If the initial tilt is outside the joint limits, or
            the target lies on the pan axis or out of the tilt range at t = 0.
    """

    def __init__(self, robot: Robot, scenario: Scenario) -> None:
        self.robot = robot
        self.scenario = scenario
        params = robot.parameters
        self.platform = PlatformTrajectory(
            wheel_speed_profile(scenario),
            params.wheel_radius,
            params.track,
            scenario["platform.initial_pose"],
        )
        self.target = scenario["target.position"]
        self.pivot_height = params.pivot_height
        self.plant = PrescribedPlatformPlant(robot.model)
        self.controller_dynamics = robot.arm_dynamics_function(
            scenario["arm.controller_model"]
        )
        tilt0 = scenario["arm.initial_position"][1]
        limits = robot.arm_limits["tilt"]
        if not limits.lower <= tilt0 <= limits.upper:
            raise ScenarioError(
                "arm.initial_position[1]",
                tilt0,
                f"a tilt in [{limits.lower}, {limits.upper}] rad (URDF joint limits)",
            )
        self.tilt_limits = (limits.lower, limits.upper)
        try:
            reference = pointing_reference(
                self.target, self.platform.state(0.0), self.pivot_height
            )
        except PointingSingularityError as exc:
            raise ScenarioError(
                "target.position",
                list(self.target),
                "a target off the pan axis",
                str(exc),
            ) from None
        self._check_reachable(np.zeros(1), np.array([reference.tilt]))

    def run(self, name: str) -> Run:
        """Simulate with gain set ``name`` (one of ``GAIN_SETS``).

        Raises:
            ScenarioError: If the pan axis passes through the target during
                the run (pan undefined), or the desired tilt leaves the URDF's
                tilt limits.
        """
        sc = self.scenario
        schedule = design_gains(sc, name)
        loop = ClosedLoop(
            self.platform,
            self.target,
            self.pivot_height,
            ComputedTorqueController(self.controller_dynamics, schedule),
            self.plant,
        )
        duration = sc["simulation.duration"]
        x0 = [*sc["arm.initial_position"], *sc["arm.initial_velocity"]]
        start = time.perf_counter()
        try:
            solution = solve_ivp(
                loop.rhs,
                (0.0, duration),
                x0,
                method="RK45",
                rtol=sc["simulation.rtol"],
                atol=sc["simulation.atol"],
                dense_output=True,
            )
        except PointingSingularityError as exc:
            raise ScenarioError(
                "target.position",
                list(self.target),
                "a target the pan axis never passes through",
                f"at t = {loop.last_time:.6g} s: {exc}",
            ) from None
        wall_time = time.perf_counter() - start
        if not solution.success:
            raise RuntimeError(f"integration failed ({name}): {solution.message}")
        dense = solution.sol
        rate = sc["simulation.output_rate"]
        times = uniform_times(duration, rate)
        states = dense(times)
        rows = [loop.sample(t, *states[:, k]) for k, t in enumerate(times)]
        table = np.array(rows, dtype=float)
        columns = {name: table[:, k] for k, name in enumerate(SAMPLE_FIELDS)}
        columns.update(
            t=times,
            pan=states[0],
            tilt=states[1],
            pan_rate=states[2],
            tilt_rate=states[3],
        )
        horizon = sc["gains.horizon"]
        at_tf = dict(
            zip(SAMPLE_FIELDS, loop.sample(horizon, *dense(horizon)), strict=True)
        )

        def configuration(t: float) -> np.ndarray:
            x, y, heading, *_ = self.platform.kinematics(t)
            pan, tilt, _, _ = dense(t)
            return np.array([x, y, heading, pan, tilt])

        self._check_reachable(times, columns["tilt_des"])
        return Run(
            name,
            schedule,
            {k: columns[k] for k in CSV_COLUMNS},
            horizon,
            (at_tf["pan_error"], at_tf["tilt_error"]),
            int(solution.nfev),
            wall_time,
            configuration,
            {j: self.robot.arm_limits[j].effort for j in ARM_JOINTS},
        )

    def _check_reachable(self, times: np.ndarray, tilt_des: np.ndarray) -> None:
        """The desired tilt must stay within the URDF's tilt limits."""
        lower, upper = self.tilt_limits
        outside = (tilt_des < lower) | (tilt_des > upper)
        if outside.any():
            k = int(np.argmax(outside))
            raise ScenarioError(
                "target.position",
                list(self.target),
                f"a target the arm can point at: tilt within [{lower:g}, {upper:g}] "
                "rad (URDF limits)",
                f"the desired tilt is {tilt_des[k]:.4g} rad at t = {times[k]:.4g} s",
            )
