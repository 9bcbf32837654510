"""The paper's ideal closed loop as one fused right-hand side on floats.

Computed torque needs one inverse-dynamics call, not two: ``M_M v + h_M``
(Eqs. 18, 20) is the arm rows of ``rnea(q, q', (a_platform, v))``, with v
the commanded arm acceleration. The plant is unchanged (ABA and the M^-1
recursion on its own model). Used by ``simulation.solver = "fast"`` with
:func:`~mobile_pointer.simulation.dopri.dopri5`; it covers the continuous,
ideal loop (computed torque on the controller's Pinocchio model, constant
gains, no limits, sensors or disturbance). The trajectory equals the
reference path's to the integration tolerance (a test measures it).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..control import ArmRange, GainSchedule, clamp_reference
from ..dynamics import PinocchioArmDynamics, PrescribedPlatformPlant
from ..errors import ScenarioError
from ..motion import PlatformTrajectory
from ..pointing import Pointing
from ..robot import Configuration

if TYPE_CHECKING:
    from .runner import PointingSimulation

__all__ = ["FastLoop", "fused_loop"]


class FastLoop:
    """Platform, pointing IK, computed torque by one RNEA, and the plant.

    Args:
        platform: The prescribed motion.
        pointing: The pointing IK.
        schedule: Constant gains (the finite-horizon set is not covered).
        model: The controller's Pinocchio model.
        configuration: ``robot.to_pinocchio``.
        plant: The plant.
        limits: Joint position limits: desired angles are clamped to them.
    """

    def __init__(
        self,
        platform: PlatformTrajectory,
        pointing: Pointing,
        schedule: GainSchedule,
        model: pin.Model,
        configuration: Configuration,
        plant: PrescribedPlatformPlant,
        limits: ArmRange,
    ) -> None:
        if schedule.time_varying:
            raise ValueError("the fast loop takes constant gains")
        self.platform = platform
        self.pointing = pointing
        self.gains = schedule.at(0.0)
        self.model = model
        self.data = model.createData()
        self.configuration = configuration
        self.plant = plant
        self.limits = limits
        self._qp = np.zeros(model.nq)
        self._q = np.zeros(5)
        self._v = np.zeros(5)
        self._a = np.zeros(5)

    def rhs(
        self, t: float, pan: float, tilt: float, pan_rate: float, tilt_rate: float
    ) -> tuple[float, float, float, float]:
        """d/dt of ``(pan, tilt, pan_rate, tilt_rate)`` at time t [s]."""
        p = self.platform.state(t)
        _, x, y, heading, speed, yaw_rate, acc, yaw_acc, _ = p
        reference = self.pointing.reference(p)
        if not self.limits.reaches(reference):
            reference = clamp_reference(reference, self.limits)
        pan_des, tilt_des, pan_rate_des, tilt_rate_des, pan_acc_des, tilt_acc_des = (
            reference
        )
        kp_pan, kv_pan, kp_tilt, kv_tilt = self.gains
        pan_error = math.remainder(pan - pan_des, math.tau)
        if pan_error == -math.pi:
            pan_error = math.pi
        pan_cmd = pan_acc_des - kv_pan * (pan_rate - pan_rate_des) - kp_pan * pan_error
        tilt_cmd = (
            tilt_acc_des
            - kv_tilt * (tilt_rate - tilt_rate_des)
            - kp_tilt * (tilt - tilt_des)
        )
        c, s = math.cos(heading), math.sin(heading)
        centripetal = speed * yaw_rate
        q, v, a = self._q, self._v, self._a
        q[0], q[1], q[2], q[3], q[4] = x, y, heading, pan, tilt
        v[0], v[1], v[2], v[3], v[4] = (
            speed * c,
            speed * s,
            yaw_rate,
            pan_rate,
            tilt_rate,
        )
        a[0] = acc * c - centripetal * s
        a[1] = acc * s + centripetal * c
        a[2], a[3], a[4] = yaw_acc, pan_cmd, tilt_cmd
        tau = pin.rnea(self.model, self.data, self.configuration(q, self._qp), v, a)
        pan_acc, tilt_acc = self.plant.arm_acceleration(
            q, v, a, (tau.item(3), tau.item(4))
        )
        return pan_rate, tilt_rate, pan_acc, tilt_acc


def fused_loop(simulation: PointingSimulation, schedule: GainSchedule) -> FastLoop:
    """The fused loop of a simulation, for the ideal continuous case it covers.

    Raises:
        ScenarioError: Naming ``simulation.method`` if the scenario needs
            more than the fused loop has.
    """
    sc = simulation.scenario
    dynamics = simulation.controller_dynamics
    ideal = (
        sc.controller.law == "computed_torque"
        and sc.actuators.limits == "none"
        and simulation.disturbance is None
        and not schedule.time_varying
        and isinstance(dynamics, PinocchioArmDynamics)
        and dynamics.model is simulation.robot.model
    )
    if not ideal:
        raise ScenarioError(
            "simulation.method",
            sc.simulation.method,
            "'RK45', 'Radau' or 'LSODA' here: 'RK45-fast' covers the ideal "
            "continuous loop (computed torque on the URDF's Pinocchio model, "
            "constant gains, no limits, model error or disturbance)",
        )
    return FastLoop(
        simulation.platform,
        simulation.pointing,
        schedule,
        simulation.robot.model,
        simulation.robot.to_pinocchio,
        simulation.plant,
        simulation.limits,
    )
