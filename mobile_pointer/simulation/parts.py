"""The closed loop's parts for one scenario, and the interface of a path.

:func:`loop_parts` builds, once per scenario and robot, what every run of the
scenario shares: the platform's motion, the target's, the pointing IK, the
plant and the controller's model (with any model error), the joint range,
the torque limits and the yaw disturbance. An :class:`IntegrationPath` (the
reference loop, :mod:`.reference_path`, or the compiled one, :mod:`.fast`)
takes these parts and one gain schedule and returns the sampled run.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..control import ArmRange, GainSchedule
from ..dynamics import ArmDynamics, PinocchioArmDynamics, PrescribedPlatformPlant
from ..motion import Attitude, PlatformTrajectory, TargetTrajectory
from ..pointing import HeadPointingIK, Pointing, PointingIK, SpatialPointingIK
from ..robot import PaperRobot, Robot
from ..scenario import Scenario
from ..values import Joints
from .attitude_loop import (
    AttitudeArmModel,
    AttitudePlant,
    AttitudePointing,
    BaseNow,
    attitude_imu,
    still_law,
)
from .closed_loop import Disturbance
from .conditions import controller_model, plant_model, yaw_disturbance
from .samples import Sampled

__all__ = ["IntegrationPath", "LoopParts", "loop_parts"]


@dataclass(frozen=True)
class LoopParts:
    """What every run of one scenario on one robot shares.

    Attributes:
        robot: The robot (its URDF gives every physical parameter).
        scenario: The resolved scenario (its settings: duration,
            tolerances, the controller's rate, the sensors).
        platform: The platform's prescribed motion.
        target: The target's motion.
        pointing: The pointing IK (Eq. 6, or a real head's).
        plant: The arm's forward dynamics (the URDF, plus any payload).
        controller_dynamics: The controller's M_M and h_M (any model error).
        limits: The joints' position range [rad]: the references are
            clamped to it.
        torque_limits: ``(pan, tilt)`` effort limits [N m] at which the
            applied torque saturates, or None.
        disturbance: The plant's yaw disturbance, or None.
        attitude: The base's motion at the loop's current time, shared by
            the pointing, the controller's model and the plant, if
            ``[platform.attitude]`` sets one (``attitude_loop``); None:
            a level base, the planar loop.
    """

    robot: Robot
    scenario: Scenario
    platform: PlatformTrajectory
    target: TargetTrajectory
    pointing: Pointing
    plant: PrescribedPlatformPlant
    controller_dynamics: ArmDynamics
    limits: ArmRange
    torque_limits: Joints[float] | None
    disturbance: Disturbance | None
    attitude: BaseNow | None = None


def loop_parts(robot: Robot, scenario: Scenario) -> LoopParts:
    """The loop's parts of a scenario on a robot (checked by the scenario)."""
    target = scenario.target_trajectory()
    pointing: Pointing = (
        PointingIK(target, robot.pivot_height)
        if isinstance(robot, PaperRobot)
        else HeadPointingIK(robot, target)
    )
    pan, tilt = robot.arm_limits
    urdf = scenario.actuators.limits == "urdf"
    parts = LoopParts(
        robot=robot,
        scenario=scenario,
        platform=scenario.platform_trajectory(robot),
        target=target,
        pointing=pointing,
        plant=plant_model(robot, scenario.model_error),
        controller_dynamics=controller_model(
            robot, scenario.arm.controller_model, scenario.model_error
        ),
        limits=ArmRange(pan.lower, pan.upper, tilt.lower, tilt.upper),
        torque_limits=Joints(pan.effort, tilt.effort) if urdf else None,
        disturbance=yaw_disturbance(scenario.disturbance),
    )
    attitude = scenario.platform_attitude()
    if attitude is None:
        return parts
    return _on_attitude(parts, attitude)


def _on_attitude(parts: LoopParts, attitude: Attitude) -> LoopParts:
    """The parts on a rolling base (``attitude_loop``; checked by the scenario).

    The scenario refuses the analytic controller model, the disturbance and
    the camera with an attitude: the controller's model is Pinocchio's.
    """
    sc, robot = parts.scenario, parts.robot
    controller = sc.controller
    now = BaseNow(
        attitude,
        controller.base_rotation_feedforward,
        still_law(controller.law),
        attitude_imu(attitude, sc.sensors, controller.rate),
    )
    planar = parts.pointing
    assert isinstance(planar, PointingIK | HeadPointingIK)
    model = parts.controller_dynamics
    assert isinstance(model, PinocchioArmDynamics)
    return dataclasses.replace(
        parts,
        pointing=AttitudePointing(SpatialPointingIK(planar), now),
        plant=AttitudePlant(robot, parts.plant.model, now),
        controller_dynamics=AttitudeArmModel(robot, model.model, now),
        attitude=now,
    )


class IntegrationPath(Protocol):
    """A way to integrate and sample the loop: the reference or the compiled."""

    def require_covered(self, parts: LoopParts, schedule: GainSchedule) -> None:
        """Refuse, before anything runs, what this path cannot integrate.

        Raises:
            ScenarioError: Naming ``simulation.method`` and what is missing.
        """
        ...

    def run(
        self, parts: LoopParts, schedule: GainSchedule, times: np.ndarray
    ) -> Sampled:
        """Integrate from t = 0 and sample the loop at ``times`` and t_f.

        Raises:
            PanAxisCrossingError: If the target comes onto the pan axis.
            UnstableLoopError: If a discrete loop diverges.
        """
        ...
