"""One closed-loop run: its sampled trajectory and its summary metrics."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from ..control import GainSchedule
from ..motion import PlatformDemands
from ..robot import ARM_JOINTS, JointLimits

__all__ = ["JointPair", "PanAxisCrossingError", "Run", "uniform_times"]


class JointPair(NamedTuple):
    """One value per arm joint.

    Attributes:
        pan: The pan joint's value.
        tilt: The tilt joint's value.
    """

    pan: float
    tilt: float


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


@dataclass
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
        unreachable_time: Time the target was out of the tilt range (the
            desired tilt clamped to it) [s], from the output samples.
    """

    name: str
    schedule: GainSchedule
    columns: dict[str, np.ndarray]
    horizon: float
    error_at_tf: JointPair
    e_max: JointPair
    rhs_evaluations: int
    wall_time_s: float
    configuration: Callable[[float], np.ndarray] = field(repr=False)
    target: Callable[[float], np.ndarray] | None = field(repr=False, default=None)
    limits: dict[str, JointLimits] = field(default_factory=dict)
    torque_limited: bool = False
    unreachable_time: float = 0.0
    integration_tolerance: JointPair | None = None
    platform: PlatformDemands | None = None

    def warnings(self) -> list[str]:
        """What a user should know: missed tolerance, limits exceeded."""
        out = []
        for joint in ARM_JOINTS:
            error, e_max = (
                abs(getattr(self.error_at_tf, joint)),
                getattr(self.e_max, joint),
            )
            if error > e_max:
                out.append(
                    f"{self.name} gains: |{joint} error| at t_f = {self.horizon:g} s "
                    f"is {error:.3g} rad, over the admissible {e_max:g} rad"
                )
        for joint, limit in self.limits.items():
            for what, column, most, unit in (
                ("torque", f"tau_{joint}", limit.effort, "N m"),
                ("rate", f"{joint}_rate", limit.velocity, "rad/s"),
            ):
                peak = float(np.max(np.abs(self.columns[column])))
                if peak > most and not (what == "torque" and self.torque_limited):
                    out.append(
                        f"{self.name} gains: peak {joint} {what} {peak:.3g} {unit} "
                        f"exceeds the URDF limit {most:g} {unit} (the controller "
                        "does not saturate)"
                    )
        return out

    def summary(self) -> dict[str, Any]:
        """The run's entry of ``summary.json``."""
        c = self.columns
        after = c["t"] >= self.horizon
        gains = self.schedule.at(0.0)

        def peak(column: str) -> float:
            return float(np.max(np.abs(c[column])))

        return {
            "gains": {
                "pan": {"kp": gains.kp_pan, "kv": gains.kv_pan},
                "tilt": {"kp": gains.kp_tilt, "kv": gains.kv_tilt},
            },
            "time_varying_gains": self.schedule.time_varying,
            "tf": self.horizon,
            "error_at_tf": {j: abs(getattr(self.error_at_tf, j)) for j in ARM_JOINTS},
            "e_max": self.e_max._asdict(),
            "tolerance_met_at_tf": all(
                abs(getattr(self.error_at_tf, j)) <= getattr(self.e_max, j)
                for j in ARM_JOINTS
            ),
            "max_abs_error_after_tf": {
                j: float(np.max(np.abs(c[f"{j}_error"][after])))
                if after.any()
                else None
                for j in ARM_JOINTS
            },
            "peak_torque": {j: peak(f"tau_{j}") for j in ARM_JOINTS},
            "initial_torque": {j: float(c[f"tau_{j}"][0]) for j in ARM_JOINTS},
            "effort_limit": {j: lim.effort for j, lim in self.limits.items()},
            "over_effort_limit": {
                j: peak(f"tau_{j}") > lim.effort for j, lim in self.limits.items()
            },
            "peak_rate": {j: peak(f"{j}_rate") for j in ARM_JOINTS},
            "velocity_limit": {j: lim.velocity for j, lim in self.limits.items()},
            "over_velocity_limit": {
                j: peak(f"{j}_rate") > lim.velocity for j, lim in self.limits.items()
            },
            **self.condition_metrics(),
            "platform": self.platform.to_json() if self.platform else {},
            "warnings": self.warnings(),
            "rhs_evaluations": self.rhs_evaluations,
            "wall_time_s": self.wall_time_s,
        }

    def condition_metrics(self) -> dict[str, Any]:
        """Summary entries on real-world conditions, from the output samples.

        ``saturated_fraction``: share of samples whose commanded torque is
        beyond the effort limit (0 unless torques are limited);
        ``settling_time``: time of the last sample with ``|e| > e_max`` (0 if
        none, None if that is the last sample); ``tolerance_met``: ``|e| <=
        e_max`` at every sample from t_f on, on both joints.
        """
        c = self.columns
        after = c["t"] >= self.horizon
        out: dict[str, Any] = {
            "applied_peak_torque": {},
            "saturated_fraction": {},
            "rms_error_after_tf": {},
            "settling_time": {},
        }
        met = True
        for j in ARM_JOINTS:
            applied = np.abs(c[f"tau_{j}_applied"])
            out["applied_peak_torque"][j] = float(np.max(applied))
            over = np.abs(c[f"tau_{j}"]) > self.limits[j].effort
            limited = self.torque_limited and j in self.limits
            out["saturated_fraction"][j] = float(np.mean(over)) if limited else 0.0
            error = np.abs(c[f"{j}_error"])
            late = error[after]
            out["rms_error_after_tf"][j] = (
                float(np.sqrt(np.mean(late * late))) if after.any() else None
            )
            outside = np.flatnonzero(error > getattr(self.e_max, j))
            if outside.size == 0:
                out["settling_time"][j] = 0.0
            elif outside[-1] == error.size - 1:
                out["settling_time"][j] = None
            else:
                out["settling_time"][j] = float(c["t"][outside[-1]])
            met = met and bool(np.all(late <= getattr(self.e_max, j)))
        out["tolerance_met"] = met
        out["unreachable_time"] = self.unreachable_time
        return out
