"""Closed-loop simulation: prescribed platform, computed-torque arm (Section 5).

State ``x = (pan, tilt, pan_rate, tilt_rate)``. At each right-hand-side call
the platform trajectory gives the platform's pose, velocity and acceleration;
the pointing IK gives the desired arm trajectory; the controller (its own
model: CRBA/RNEA or the hand-derived one) gives the torques; and the plant
(Pinocchio ABA on a separate model object) gives the arm accelerations.
Integrated by Dormand-Prince 5(4) (``solve_ivp(method="RK45")``) and sampled
on a uniform grid from the dense output.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from .control import ComputedTorqueController, GainSchedule
from .errors import PointingSingularityError, ScenarioError
from .gains import (
    FiniteHorizonGains,
    GainWeights,
    critically_damped_gains,
    riccati_gains,
)
from .plant import PrescribedPlatformPlant
from .platform import PlatformTrajectory
from .pointing import pointing_reference
from .robot import Robot
from .scenario import GAIN_SETS, Scenario, wheel_speed_profile

__all__ = ["CSV_COLUMNS", "PointingSimulation", "Run", "design_gains", "gain_report"]

#: Trajectory CSV columns, in order (SI units, radians).
CSV_COLUMNS = (
    "t",
    "x",
    "y",
    "heading",
    "speed",
    "yaw_rate",
    "pan",
    "tilt",
    "pan_rate",
    "tilt_rate",
    "pan_des",
    "tilt_des",
    "pan_rate_des",
    "tilt_rate_des",
    "pan_acc_des",
    "tilt_acc_des",
    "tau_pan",
    "tau_tilt",
    "pan_error",
    "tilt_error",
    "pan_acc",
    "tilt_acc",
)
_JOINTS = ("pan", "tilt")


def _weights(scenario: Scenario, joint: str) -> GainWeights:
    section = f"gains.{joint}"
    return GainWeights.from_tolerances(
        scenario[f"{section}.e_max"],
        scenario[f"{section}.e_rate_max"],
        scenario[f"{section}.position_weight"],
        scenario[f"{section}.rate_weight"],
        scenario[f"{section}.input_weight"],
    )


def design_gains(scenario: Scenario, name: str) -> GainSchedule:
    """The gain set ``name`` (one of ``GAIN_SETS``) for a scenario."""
    horizon = scenario["gains.horizon"]
    per_joint = []
    for k, joint in enumerate(_JOINTS):
        weights = _weights(scenario, joint)
        if name == "optimal":
            per_joint.append(
                critically_damped_gains(
                    weights,
                    horizon,
                    scenario["gains.design_initial_error"][k],
                    scenario["gains.design_initial_error_rate"][k],
                )
            )
        elif name == "riccati":
            per_joint.append(riccati_gains(weights))
        else:
            per_joint.append(FiniteHorizonGains(weights, horizon))
    return GainSchedule(*per_joint)


def gain_report(scenario: Scenario) -> dict[str, Any]:
    """Table 3, computed: all gain sets and the assumptions behind them."""
    horizon = scenario["gains.horizon"]
    report: dict[str, Any] = {}
    for name in GAIN_SETS:
        schedule = design_gains(scenario, name)
        if name == "riccati_finite":
            times = [horizon * k / 10 for k in range(11)]
            report[name] = {
                "times": times,
                **{
                    joint: {
                        "kp": [g.kp for g in gains.sample(times)],
                        "kv": [g.kv for g in gains.sample(times)],
                    }
                    for joint, gains in zip(
                        _JOINTS, (schedule.pan, schedule.tilt), strict=True
                    )
                },
            }
        else:
            report[name] = {
                joint: {"kp": g.kp, "kv": g.kv}
                for joint, g in zip(_JOINTS, (schedule.pan, schedule.tilt), strict=True)
            }
    assumptions: dict[str, Any] = {"horizon": horizon}
    for k, joint in enumerate(_JOINTS):
        q, r = _weights(scenario, joint).matrices()
        assumptions[joint] = {
            "e_max": scenario[f"gains.{joint}.e_max"],
            "e_rate_max": scenario[f"gains.{joint}.e_rate_max"],
            "design_initial_error": scenario["gains.design_initial_error"][k],
            "design_initial_error_rate": scenario["gains.design_initial_error_rate"][k],
            "Q": q.tolist(),
            "R": r.tolist(),
        }
    report["assumptions"] = assumptions
    return report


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
    """

    name: str
    schedule: GainSchedule
    columns: dict[str, np.ndarray]
    horizon: float
    error_at_tf: tuple[float, float]
    rhs_evaluations: int
    wall_time_s: float
    configuration: Callable[[float], np.ndarray] = field(repr=False, default=None)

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
            "error_at_tf": dict(zip(_JOINTS, map(abs, self.error_at_tf), strict=True)),
            "max_abs_error_after_tf": {
                j: float(np.max(np.abs(self.columns[f"{j}_error"][after])))
                if after.any()
                else None
                for j in _JOINTS
            },
            "peak_torque": {
                j: float(np.max(np.abs(self.columns[f"tau_{j}"]))) for j in _JOINTS
            },
            "initial_torque": {j: float(self.columns[f"tau_{j}"][0]) for j in _JOINTS},
            "rhs_evaluations": self.rhs_evaluations,
            "wall_time_s": self.wall_time_s,
        }
        return out


class PointingSimulation:
    """The paper's closed loop for one scenario.

    Args:
        robot: The robot (its URDF gives every physical parameter).
        scenario: The resolved scenario.

    Raises:
        ScenarioError: If the initial tilt is outside the joint limits or the
            target lies on the pan axis at t = 0.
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
        try:
            pointing_reference(self.target, self.platform.state(0.0), self.pivot_height)
        except PointingSingularityError as exc:
            raise ScenarioError(
                "target.position",
                list(self.target),
                "a target off the pan axis",
                str(exc),
            ) from None

    def _evaluate(
        self, controller: ComputedTorqueController, t: float, x: np.ndarray
    ) -> tuple[Any, ...]:
        """Everything at (t, x): platform, reference, torques, accelerations."""
        p = self.platform.state(t)
        try:
            ref = pointing_reference(self.target, p, self.pivot_height)
        except PointingSingularityError as exc:
            raise ScenarioError(
                "target.position",
                list(self.target),
                "a target the pan axis never passes through",
                f"at t = {t:.6g} s: {exc}",
            ) from None
        vx, vy = p.velocity_in_world
        ax, ay = p.acceleration_in_world
        q = np.array([p.x, p.y, p.heading, x[0], x[1]])
        v = np.array([vx, vy, p.yaw_rate, x[2], x[3]])
        a_plat = np.array([ax, ay, p.yaw_acceleration])
        tau, _, _, pan_error, tilt_error = controller.command(t, q, v, a_plat, ref)
        acc = self.plant.arm_acceleration(q, v, a_plat, tau)
        return p, ref, tau, acc, pan_error, tilt_error

    def run(self, name: str) -> Run:
        """Simulate with gain set ``name`` (one of ``GAIN_SETS``)."""
        sc = self.scenario
        schedule = design_gains(sc, name)
        controller = ComputedTorqueController(self.controller_dynamics, schedule)

        def rhs(t: float, x: np.ndarray) -> list[float]:
            acc = self._evaluate(controller, t, x)[3]
            return [x[2], x[3], acc[0], acc[1]]

        duration = sc["simulation.duration"]
        x0 = [*sc["arm.initial_position"], *sc["arm.initial_velocity"]]
        start = time.perf_counter()
        solution = solve_ivp(
            rhs,
            (0.0, duration),
            x0,
            method="RK45",
            rtol=sc["simulation.rtol"],
            atol=sc["simulation.atol"],
            dense_output=True,
        )
        wall_time = time.perf_counter() - start
        if not solution.success:
            raise RuntimeError(f"integration failed ({name}): {solution.message}")
        count = math.floor(duration * sc["simulation.output_rate"] + 1e-9) + 1
        times = np.linspace(0.0, (count - 1) / sc["simulation.output_rate"], count)
        columns = self._sample(controller, solution.sol, times)
        horizon = sc["gains.horizon"]
        at_tf = self._evaluate(controller, horizon, solution.sol(horizon))
        dense = solution.sol

        def configuration(t: float) -> np.ndarray:
            p, x = self.platform.state(t), dense(t)
            return np.array([p.x, p.y, p.heading, x[0], x[1]])

        return Run(
            name,
            schedule,
            columns,
            horizon,
            (at_tf[4], at_tf[5]),
            int(solution.nfev),
            wall_time,
            configuration,
        )

    def _sample(
        self, controller: ComputedTorqueController, dense, times: np.ndarray
    ) -> dict[str, np.ndarray]:
        rows = []
        for t in times:
            x = dense(t)
            p, ref, tau, acc, pan_error, tilt_error = self._evaluate(controller, t, x)
            rows.append(
                (
                    t,
                    p.x,
                    p.y,
                    p.heading,
                    p.speed,
                    p.yaw_rate,
                    *x,
                    ref.pan,
                    ref.tilt,
                    ref.pan_rate,
                    ref.tilt_rate,
                    ref.pan_acc,
                    ref.tilt_acc,
                    *tau,
                    pan_error,
                    tilt_error,
                    *acc,
                )
            )
        table = np.array(rows, dtype=float)
        return {name: table[:, k] for k, name in enumerate(CSV_COLUMNS)}
