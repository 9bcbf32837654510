"""Perception in the loop: the camera's frames, the estimate, the IK's target.

At each controller tick (both paths run :class:`Perception` in Python): a
frame every ``controller.rate / camera.rate`` ticks, through the **true**
camera pose (the plant's platform and angles); its detection goes to the
world through the **measured** pose (odometry, sensed angles) and is
available ``camera.latency`` later; each tick fuses what is available at
its capture time and hands the estimate at the tick to the IK
(:class:`PerceivedPointing`). Lost (never seen, or no detection for
``estimator.max_coast``): the head holds still, the reference the last one
computed while tracking (the measured angles if never tracked) at zero rate
and acceleration. The oracle keeps the exact target (the camera only
observes). The rows' columns: :mod:`.perceived_rows`.
"""

from __future__ import annotations

import copy
import math
from collections import deque
from collections.abc import Iterable
from typing import NamedTuple

import numpy as np

from ..control import ArmMeasurement
from ..errors import PointingSingularityError
from ..motion import PlatformState, TargetTrajectory
from ..perception import CameraModel, EstimatorModel, TargetEstimator, mounting
from ..perception.detection import WorldDetection
from ..pointing import Pointing, PointingReference, wrap_angle
from ..pointing.estimated import EstimatedTarget
from ..robot import Robot
from ..scenario import Scenario
from .closed_loop import Disturbance
from .parts import LoopParts

__all__ = [
    "PerceivedPointing",
    "Perception",
    "PerceptionLog",
    "camera_model",
    "perception_for",
]

#: Slack on "a detection is available at this tick" [s] (times from sums).
AVAILABLE_SLACK = 1e-9


def camera_model(robot: Robot, scenario: Scenario) -> CameraModel:
    """``[camera]`` as the core's camera, mounted on ``robot``'s pointing frame."""
    c = scenario.camera
    width, height = (int(v) for v in c.image_size)
    return CameraModel(
        rate=c.rate,
        latency=c.latency,
        image_size=(width, height),
        focal_length=c.focal_length,
        pixel_noise=c.pixel_noise,
        depth_noise=c.depth_noise,
        dropout=c.dropout,
        mounting=mounting(robot),
    )


class PerceptionLog(NamedTuple):
    """What perception did in one run.

    Attributes:
        camera: The camera.
        ticks: The controller's tick times [s], (n,).
        estimates: Per tick: the IK's target position [m] and velocity
            [m/s] (the estimate, the truth for the oracle), and 1.0 where
            lost, (n, 7).
        frames: Per frame: capture time [s], u, v [px] (nan if none), 1.0
            if detected, (m, 4).
        reacquisitions: Restarts of the estimator after the target was lost.
        period: The controller's tick [s].
    """

    camera: CameraModel
    ticks: np.ndarray
    estimates: np.ndarray
    frames: np.ndarray
    reacquisitions: int
    period: float


class Perception:
    """The camera and the estimator, run at each controller tick.

    Args:
        robot: The robot (its pointing frame is the camera's).
        scenario: ``[camera]``, ``[estimator]``, ``controller.rate``.
        target: The true target.
        disturbance: The plant's yaw disturbance (None: none).

    Attributes:
        target: The IK's target while tracking (the estimate at the tick).
        lost: Whether the target is lost at the last tick (never, oracle).
    """

    def __init__(
        self,
        robot: Robot,
        scenario: Scenario,
        target: TargetTrajectory,
        disturbance: Disturbance | None,
    ) -> None:
        self.robot = robot
        self.camera = camera_model(robot, scenario)
        rate = scenario.controller.rate
        self.every = max(round(rate / scenario.camera.rate), 1)
        self.period = 1.0 / rate
        self.rng = np.random.default_rng(scenario.camera.seed)
        e = scenario.estimator
        self.estimator = (
            None
            if e.kind == "oracle"
            else TargetEstimator(
                EstimatorModel(
                    e.kind,
                    e.acceleration_noise,
                    e.position_std,
                    e.velocity_std,
                    e.acceleration_std,
                    e.max_coast,
                )
            )
        )
        self.target = EstimatedTarget(e.feedforward)
        self.truth = target
        self.disturbance = disturbance
        self.lost = self.estimator is not None
        self.measured: ArmMeasurement | None = None
        self._pending: deque[tuple[float, float, WorldDetection]] = deque()
        self._ticks: list[float] = []
        self._estimates: list[tuple[float, ...]] = []
        self._frames: list[tuple[float, float, float, float]] = []
        self._count = 0

    def tick(
        self,
        t: float,
        state: np.ndarray,
        measured: ArmMeasurement,
        seen: PlatformState,
        platform: PlatformState,
    ) -> None:
        """One controller tick: capture (if due), fuse, estimate.

        Args:
            t: The tick [s].
            state: The plant's ``(pan, tilt, pan_rate, tilt_rate)``.
            measured: What the sensors report at the tick.
            seen: The platform as the robot knows it (its odometry).
            platform: The nominal platform (the plant's, less any
                disturbance).
        """
        self.measured = measured
        if self._count % self.every == 0:
            self._capture(t, state, measured, seen, platform)
        self._count += 1
        estimator = self.estimator
        if estimator is None:
            truth = self.truth.at(t)
            self._log(t, truth[:3], truth[3:6], False)
            return
        pending = self._pending
        while pending and pending[0][0] <= t + AVAILABLE_SLACK:
            _, capture, detection = pending.popleft()
            estimator.fuse(detection, capture)
        estimate = estimator.estimate(max(t, estimator.time))
        self.lost = estimate.lost
        self.target.set(estimate.position, estimate.velocity, estimate.acceleration)
        self._log(t, estimate.position, estimate.velocity, estimate.lost)

    def _capture(
        self,
        t: float,
        state: np.ndarray,
        measured: ArmMeasurement,
        seen: PlatformState,
        platform: PlatformState,
    ) -> None:
        heading = platform.heading
        if self.disturbance is not None:
            heading += self.disturbance(t)[0]
        true = [platform.x, platform.y, heading, float(state[0]), float(state[1])]
        sensed = [seen.x, seen.y, seen.heading, measured.pan, measured.tilt]
        frames = self.robot.pointing_frames(np.array([true, sensed]))
        target = np.array(self.truth.at(t)[:3])
        detection = self.camera.detect(
            frames.origin[0], frames.rotation[0], target, self.rng
        )
        if detection is None:
            self._frames.append((t, math.nan, math.nan, 0.0))
            return
        self._frames.append((t, detection.u, detection.v, 1.0))
        if self.estimator is not None:
            world = self.camera.to_world(
                detection, frames.origin[1], frames.rotation[1]
            )
            self._pending.append((t + self.camera.latency, t, world))

    def _log(
        self, t: float, position: Iterable[float], velocity: Iterable[float], lost: bool
    ) -> None:
        self._ticks.append(t)
        self._estimates.append((*position, *velocity, float(lost)))

    def log(self) -> PerceptionLog:
        """What happened, tick by tick and frame by frame."""
        return PerceptionLog(
            self.camera,
            np.array(self._ticks, dtype=float),
            np.array(self._estimates, dtype=float).reshape(-1, 7),
            np.array(self._frames, dtype=float).reshape(-1, 4),
            0 if self.estimator is None else self.estimator.reacquisitions,
            self.period,
        )


class PerceivedPointing:
    """The controller's pointing IK on the estimate; still while lost.

    Args:
        pointing: An IK of the robot whose target is ``perception.target``.
        perception: The tick's perception (its ``lost`` and ``measured``).
    """

    def __init__(self, pointing: Pointing, perception: Perception) -> None:
        self.pointing = pointing
        self.target: TargetTrajectory = perception.target
        self.perception = perception
        self._hold: tuple[float, float] | None = None

    def reset(self) -> None:
        """Forget the branch and the held angles."""
        self.pointing.reset()
        self._hold = None

    def reference(self, platform: PlatformState) -> PointingReference:
        """The IK on the estimate, or the held angles at rest while lost."""
        if not self.perception.lost:
            try:
                reference = self.pointing.reference(platform)
            except PointingSingularityError:  # the estimate on the pan axis
                reference = None
            if reference is not None and all(map(math.isfinite, reference)):
                self._hold = (reference.pan, reference.tilt)
                return reference
        if self._hold is None:
            measured = self.perception.measured
            assert measured is not None  # a tick always measures first
            self._hold = (wrap_angle(measured.pan), measured.tilt)
        return PointingReference(*self._hold, 0.0, 0.0, 0.0, 0.0)


def perception_for(parts: LoopParts) -> tuple[Pointing, Perception | None]:
    """The controller's pointing IK and the run's perception (None: no camera).

    The oracle keeps ``parts.pointing`` (the exact target); an estimator
    gets a copy of it aimed at the estimate, held still while lost.
    """
    sc = parts.scenario
    if sc.camera.rate == 0.0:
        return parts.pointing, None
    perception = Perception(parts.robot, sc, parts.target, parts.disturbance)
    if perception.estimator is None:
        return parts.pointing, perception
    ik = copy.copy(parts.pointing)
    ik.target = perception.target
    ik.reset()
    return PerceivedPointing(ik, perception), perception
