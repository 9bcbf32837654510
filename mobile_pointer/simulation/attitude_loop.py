"""The closed loop on a base that rolls, pitches and heaves (reference path).

With ``[platform.attitude]`` set, the loop's parts keep their planar
interfaces and compute on the base's spatial motion
(:func:`~mobile_pointer.motion.spatial_motion` of the route and the
attitude): the IK is ``SpatialPointingIK``, the plant and the controller's
model ``SpatialArmDynamics`` on their own models. One :class:`BaseNow` per
scenario holds the base at the loop's current time: the IK sets it (it is
asked first at every instant, the loop's or a tick's), the model and the
plant read it, :class:`AttitudeClosedLoop` sets it between ticks.
``controller.base_rotation_feedforward`` and what each law's model sees:
``docs/motion.md``. ``kind = "none"`` builds none of this. With the IMU keys
of ``[sensors]`` set, the controller's attitude is :class:`AttitudeImu`'s
measurement (the plant's stays true).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from ..control import ArmController, ArmRange, ControlLaw
from ..dynamics import (
    ArmMatrices,
    PinocchioArmDynamics,
    PrescribedPlatformPlant,
    SpatialArmDynamics,
)
from ..motion import (
    Attitude,
    AttitudeState,
    BaseMotion,
    PlatformState,
    PlatformTrajectory,
    spatial_motion,
)
from ..motion.attitude import LEVEL
from ..pointing import PointingReference, SpatialPointingIK
from ..robot import Robot
from ..scenario.conditions import IMU_KEYS, BaseRotationFeedforward, SensorsConfig
from ..values import Joints
from .closed_loop import ClosedLoop
from .samples import HeldCommand, LoopSample

__all__ = [
    "ATTITUDE_COLUMNS",
    "AttitudeArmModel",
    "AttitudeClosedLoop",
    "AttitudeImu",
    "AttitudePlant",
    "AttitudePointing",
    "BaseNow",
    "attitude_columns",
    "attitude_imu",
    "pose_only",
]

_ZERO = np.zeros(3)
_ZERO.setflags(write=False)


def pose_only(attitude: AttitudeState) -> AttitudeState:
    """The attitude's roll, pitch and heave, with zero rates and accelerations."""
    return LEVEL._replace(
        roll=attitude.roll, pitch=attitude.pitch, heave=attitude.heave
    )


#: The IMU's noise stream: ``default_rng([sensors.seed, IMU_STREAM])``, apart
#: from the encoders' ``default_rng(sensors.seed)`` (not the same normals).
IMU_STREAM = 26


class AttitudeImu:
    """The base's IMU: the attitude the controller reads, sampled and noisy.

    Sample k is taken at ``t_k = k / rate`` (``sensors.imu_rate``; 0: at
    the controller's ticks, ``controller.rate``) and held until the next:
    the controller at time t reads the last sample at or before t. Each
    sample adds white noise, five normals drawn in a fixed order (roll,
    pitch, heave, roll rate, pitch rate) from one generator seeded once,
    sample by sample in index order whatever the order of the reads: the
    same seed gives the same run bit for bit. Noise: ``attitude_noise`` on
    roll and pitch, ``heave_noise`` on heave, ``gyro_noise`` on the roll
    and pitch rates. The heave rate and the three accelerations (which an
    IMU does not give directly) are the attitude's at the sample time,
    exact, held with it.

    Args:
        attitude: The true attitude.
        config: ``[sensors]``.
        rate: The sample rate [Hz] (> 0).

    Attributes:
        samples: Every sample taken: index -> ``(t_k, measured)``.
    """

    def __init__(self, attitude: Attitude, config: SensorsConfig, rate: float) -> None:
        self.attitude = attitude
        self.rate = rate
        self.sigma = np.array(
            [
                config.attitude_noise,
                config.attitude_noise,
                config.heave_noise,
                config.gyro_noise,
                config.gyro_noise,
            ]
        )
        self.rng = np.random.default_rng([config.seed, IMU_STREAM])
        self._draws = np.zeros((0, 5))
        self.samples: dict[int, tuple[float, AttitudeState]] = {}

    def index(self, t: float) -> int:
        """The sample held at time t [s] (the last at or before it)."""
        return max(math.floor(t * self.rate + 1e-9), 0)

    def _noise(self, k: int) -> np.ndarray:
        """Sample k's noise (drawn in index order, 1024 samples at a time)."""
        draws = self._draws
        while k >= len(draws):
            draws = np.vstack([draws, self.rng.standard_normal((1024, 5))])
        self._draws = draws
        return draws[k] * self.sigma

    def at(self, t: float) -> AttitudeState:
        """The measured attitude the controller holds at time t [s]."""
        k = self.index(t)
        sample = self.samples.get(k)
        if sample is None:
            time = k / self.rate
            true = self.attitude.at(time)
            n = self._noise(k)
            measured = true._replace(
                roll=true.roll + n[0],
                pitch=true.pitch + n[1],
                heave=true.heave + n[2],
                roll_rate=true.roll_rate + n[3],
                pitch_rate=true.pitch_rate + n[4],
            )
            sample = self.samples[k] = (time, measured)
        return sample[1]


def attitude_imu(
    attitude: Attitude, config: SensorsConfig, controller_rate: float
) -> AttitudeImu | None:
    """The IMU of ``[sensors]``, or None with its keys at their defaults.

    None: the controller knows the attitude exactly (the loop is then
    today's, bit for bit). The scenario refuses the IMU keys without a
    ``controller.rate`` (as the other sensor keys: they act at the ticks).
    """
    if all(getattr(config, name) == 0.0 for name in IMU_KEYS):
        return None
    rate = config.imu_rate or controller_rate
    if rate <= 0.0:
        raise ValueError("the IMU needs sensors.imu_rate or controller.rate > 0")
    return AttitudeImu(attitude, config, rate)


class BaseNow:
    """The base's spatial motion at the loop's current time, three ways.

    ``feedforward = "full"``: the controller knows the attitude's pose,
    rates and accelerations; ``"none"``: its pose only (roll, pitch and
    heave with zero rates and accelerations: what a planar model fed the
    deck's angles would feed forward), in the IK's desired rates and in
    the model's h_M alike. A law that treats the platform as still
    (``computed_torque_fixed_platform``, ``pd_gravity``) gives its model
    the pose at rest (gravity tilted, no motion terms) whatever the key.

    Args:
        attitude: The attitude riding on the route.
        feedforward: ``controller.base_rotation_feedforward``.
        still: Whether the controller's law treats the platform as still
            (its model then gets the pose at rest).

    Attributes:
        true: The base's motion (the plant's).
        known: What the controller's IK and its computed torque use.
        model: What the controller's model uses (``known``, or the pose at
            rest for a law that treats the platform as still).
    """

    def __init__(
        self,
        attitude: Attitude,
        feedforward: BaseRotationFeedforward,
        still: bool,
        imu: AttitudeImu | None = None,
    ) -> None:
        self.attitude = attitude
        self.imu = imu
        self.sensing = True
        self.centre_height = attitude.centre_height
        self.full = feedforward == "full"
        self.still = still
        level = spatial_motion(
            PlatformState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), LEVEL, 0.0
        )
        self.true = self.known = self.model = level

    def update(self, platform: PlatformState) -> BaseMotion:
        """Set the base at ``platform.time``; return the controller's view.

        Args:
            platform: The route's state (as the controller knows it: at a
                discrete controller's tick, its odometry).

        Returns:
            ``known``: the base the pointing IK is to take.
        """
        attitude = self.attitude.at(platform.time)
        true = spatial_motion(platform, attitude, self.centre_height)
        if self.imu is not None and self.sensing:
            seen = self.imu.at(platform.time)
            seen = seen if self.full else pose_only(seen)
            known = spatial_motion(platform, seen, self.centre_height)
        else:
            known = (
                true
                if self.full
                else spatial_motion(platform, pose_only(attitude), self.centre_height)
            )
        self.true, self.known = true, known
        if self.still:
            self.model = known._replace(
                velocity=_ZERO,
                angular_velocity=_ZERO,
                acceleration=_ZERO,
                angular_acceleration=_ZERO,
            )
        else:
            self.model = known
        return known

    def update_true(self, platform: PlatformState) -> None:
        """Set only the plant's base (the controller is not asked here)."""
        attitude = self.attitude.at(platform.time)
        self.true = spatial_motion(platform, attitude, self.centre_height)


class AttitudePointing:
    """The spatial IK with the planar IK's interface (``Pointing``).

    ``reference(platform)`` sets the base at the platform's time
    (:meth:`BaseNow.update`) and solves on the base the controller knows.

    Args:
        ik: The spatial IK.
        now: The scenario's base holder.
    """

    def __init__(self, ik: SpatialPointingIK, now: BaseNow) -> None:
        self.ik = ik
        self.now = now
        self.target = ik.target

    def reference(self, platform: PlatformState) -> PointingReference:
        """The desired arm trajectory, the attitude at ``platform.time`` on."""
        return self.ik.reference(self.now.update(platform))

    def reset(self) -> None:
        """Forget the branch followed so far (a real head's)."""
        self.ik.reset()


class AttitudeArmModel(PinocchioArmDynamics):
    """The controller's M_M and h_M on the base it knows (``BaseNow.model``).

    Called as the planar model is, ``(q, v, a)``; only the arm's part of q
    and v is read: the base's motion is the holder's, chosen once by the
    law and the feedforward key (no check per call). A subclass of the
    planar model only to keep its interface (its planar tables go unused).

    Args:
        robot: The robot.
        model: The controller's planar model (scaled if ``model_error``
            scales it).
        now: The scenario's base holder.
    """

    def __init__(self, robot: Robot, model: pin.Model, now: BaseNow) -> None:
        super().__init__(model, robot.to_pinocchio)
        self.spatial = SpatialArmDynamics(robot, model)
        self.now = now

    def __call__(
        self, q: np.ndarray, v: np.ndarray, platform_acceleration: np.ndarray
    ) -> ArmMatrices:
        """M_M and h_M at the arm's ``q[3:5]``, ``v[3:5]`` on ``now.model``."""
        return self.spatial(self.now.model, q[3:5], v[3:5])


class AttitudePlant(PrescribedPlatformPlant):
    """The arm's forward dynamics with the true base motion imposed.

    ``M_M q_a'' + h_M = tau`` with M_M, h_M of the free-flyer model moved as
    ``BaseNow.true`` prescribes: the base's motion is imposed in full (six
    coordinates), so the accelerations are ``M_M^-1 (tau - h_M)``. The arm
    block of the mass matrix (``arm_mass``, for the joint stops) does not
    depend on the base's pose: the planar plant's.

    Args:
        robot: The robot.
        model: The plant's planar model (with any payload).
        now: The scenario's base holder.
    """

    def __init__(self, robot: Robot, model: pin.Model, now: BaseNow) -> None:
        super().__init__(model, robot.to_pinocchio)
        self.spatial = SpatialArmDynamics(robot, self.model)
        self.now = now

    def arm_acceleration(
        self,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        arm_torque: tuple[float, float],
    ) -> tuple[float, float]:
        """Pan and tilt accelerations under the torques, on ``now.true``."""
        m11, m12, m22, h1, h2 = self.spatial(self.now.true, q[3:5], v[3:5])
        r1, r2 = arm_torque[0] - h1, arm_torque[1] - h2
        det = m11 * m22 - m12 * m12
        return (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det


class AttitudeClosedLoop(ClosedLoop):
    """The closed loop with a base attitude: the plant's base kept current.

    The IK sets the base at every instant it is asked; between a discrete
    controller's ticks the plant runs alone, so its base is set here.

    Args:
        now: The scenario's base holder.
        platform: The route (the attitude rides on it).
        pointing: The spatial IK, as :class:`AttitudePointing`.
        controller: The controller (on an :class:`AttitudeArmModel`).
        plant: The :class:`AttitudePlant`.
        limits: As :class:`ClosedLoop`'s.
        torque_limits: As :class:`ClosedLoop`'s.
    """

    def __init__(
        self,
        now: BaseNow,
        platform: PlatformTrajectory,
        pointing: AttitudePointing,
        controller: ArmController,
        plant: PrescribedPlatformPlant,
        limits: ArmRange | None = None,
        torque_limits: Joints[float] | None = None,
    ) -> None:
        super().__init__(platform, pointing, controller, plant, limits, torque_limits)
        self.now = now

    def sample(
        self, t: float, state: np.ndarray, held: HeldCommand | None = None
    ) -> LoopSample[float]:
        """The row at time t, its reference on the true base (no IMU)."""
        sensing, self.now.sensing = self.now.sensing, False
        try:
            return super().sample(t, state, held)
        finally:
            self.now.sensing = sensing

    def plant_rhs(
        self, t: float, state: np.ndarray, torque: tuple[float, float]
    ) -> tuple[float, float, float, float]:
        """d/dt of the arm state under a held torque, the base at time t."""
        self.now.update_true(self.platform.state(t))
        return super().plant_rhs(t, state, torque)


def still_law(law: ControlLaw) -> bool:
    """Whether the law's model treats the platform as still."""
    return law != "computed_torque"


#: The columns a run on a rolling base adds to its CSV, after the others.
ATTITUDE_COLUMNS: tuple[str, ...] = ("roll", "pitch", "heave")


def attitude_columns(
    robot: Robot, attitude: Attitude, columns: Mapping[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """Roll, pitch, heave and the line-of-sight error on the rolling base.

    The planar ``line_of_sight_error`` places the pointing frame on a level
    base; here the frame (the robot's FK at the row's pan and tilt, the base
    at the origin) is carried by the base's pose at the row's time
    (:func:`~mobile_pointer.motion.spatial_motion`).

    Args:
        robot: The robot (its pointing frame and axis).
        attitude: The run's attitude.
        columns: The run's columns (``t``, ``x``, ``y``, ``heading``,
            ``pan``, ``tilt``, ``target_x``, ``target_y``, ``target_z``).

    Returns:
        ``roll`` [rad], ``pitch`` [rad], ``heave`` [m] and
        ``line_of_sight_error`` [rad] per row.
    """
    t = np.asarray(columns["t"], dtype=float)
    n = t.size
    states = [attitude.at(float(time)) for time in t]
    local = np.zeros((n, 5))
    local[:, 3], local[:, 4] = columns["pan"], columns["tilt"]
    frames = robot.pointing_frames(local)
    origins, axes = np.zeros((n, 3)), np.zeros((n, 3))
    axis = np.asarray(robot.pointing_axis, dtype=float)
    for k in range(n):
        platform = PlatformState(
            float(t[k]),
            float(columns["x"][k]),
            float(columns["y"][k]),
            float(columns["heading"][k]),
            0.0,
            0.0,
            0.0,
            0.0,
        )
        base = spatial_motion(platform, states[k], attitude.centre_height)
        origins[k] = base.position + base.rotation @ frames.origin[k]
        axes[k] = base.rotation @ frames.rotation[k] @ axis
    targets = np.column_stack([columns[f"target_{a}"] for a in "xyz"])
    to_target = targets - origins
    across = np.linalg.norm(np.cross(axes, to_target), axis=1)
    along = np.einsum("ij,ij->i", axes, to_target)
    return {
        "roll": np.array([s.roll for s in states]),
        "pitch": np.array([s.pitch for s in states]),
        "heave": np.array([s.heave for s in states]),
        "line_of_sight_error": np.arctan2(across, along),
    }
