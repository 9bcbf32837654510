"""The base's attitude (roll, pitch, heave) on top of a planar route.

A planar route (:class:`~.platform.PlatformTrajectory`) gives x, y and the
heading; an attitude adds roll, pitch and heave: a ship's deck, rough ground.
:func:`spatial_motion` joins the two into the base's full spatial motion
(:class:`~.base_motion.BaseMotion`), exactly, with no finite differences.
Three attitudes: :class:`NoAttitude` (level), :class:`WaveAttitude`
(sinusoids) and ``RecordedAttitude`` (an IMU-style log, smoothed like a
recorded route: ``motion.recorded_attitude``). Conventions:
``docs/motion.md``, "Base attitude".
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple, Protocol

import numpy as np

from ..errors import InvalidInputError
from .attitude_formulas import (
    offset_point_motion,
    sinusoid,
    zyx_angular_motion,
    zyx_rotation,
)
from .base_motion import BaseMotion
from .formulas import motion_in_world
from .platform import PlatformState

__all__ = [
    "LEVEL",
    "MAX_TILT",
    "Attitude",
    "AttitudeState",
    "NoAttitude",
    "WaveAttitude",
    "spatial_motion",
]

#: Roll and pitch stay below this in magnitude [rad]: at a quarter turn the
#: deck stands on its edge (and pitch meets the Z-Y-X angles' singularity).
MAX_TILT = 0.5 * math.pi
#: Scenario key the attitude's values are reported under.
DEFAULT_KEY = "platform.attitude"
_INF = math.inf


class AttitudeState(NamedTuple):
    """Roll, pitch and heave of the base, with their rates and accelerations.

    Attributes:
        roll: phi, about the base's forward axis [rad].
        pitch: theta, about the heading-turned y axis [rad].
        heave: Height of the rotation centre above its level position [m].
        roll_rate: d(roll)/dt [rad/s].
        pitch_rate: d(pitch)/dt [rad/s].
        heave_rate: d(heave)/dt [m/s].
        roll_acc: d^2(roll)/dt^2 [rad/s^2].
        pitch_acc: d^2(pitch)/dt^2 [rad/s^2].
        heave_acc: d^2(heave)/dt^2 [m/s^2].
    """

    roll: float
    pitch: float
    heave: float
    roll_rate: float
    pitch_rate: float
    heave_rate: float
    roll_acc: float
    pitch_acc: float
    heave_acc: float

    @classmethod
    def of_channels(
        cls,
        roll: Sequence[float],
        pitch: Sequence[float],
        heave: Sequence[float],
    ) -> AttitudeState:
        """The state from each channel's ``(value, rate, acceleration)``."""
        return cls(*itertools.chain.from_iterable(zip(roll, pitch, heave, strict=True)))


#: The level attitude: every field zero.
LEVEL = AttitudeState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


class Attitude(Protocol):
    """A source of base attitude in time."""

    @property
    def centre_height(self) -> float:
        """Height of the rotation centre above the level base origin [m]."""
        ...

    def at(self, t: float) -> AttitudeState:
        """Roll, pitch, heave and their derivatives at time t >= 0 [s]."""
        ...


def _checked(
    name: str,
    value: Any,
    valid: str,
    accept: Callable[[float], bool] | None = None,
) -> float:
    """``value`` as a finite float (that ``accept`` takes), else the error."""
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidInputError(name, value, valid) from None
    if not math.isfinite(number) or (accept is not None and not accept(number)):
        raise InvalidInputError(name, value, valid)
    return number


def checked_height(key: str, value: Any) -> float:
    """``centre_height`` checked finite, reported as ``{key}.centre_height``."""
    return _checked(f"{key}.centre_height", value, "a finite height [m]")


def _wave(
    key: str, channel: str, amplitude: Any, period: Any, phase: Any
) -> tuple[float, float, float]:
    """A channel's checked ``(amplitude, period, phase)``."""
    if channel == "heave":
        valid, bound = "a finite amplitude >= 0 m", _INF
    else:
        valid = f"an amplitude >= 0 rad and below pi/2 = {MAX_TILT:.6g} rad"
        bound = MAX_TILT
    return (
        _checked(
            f"{key}.{channel}_amplitude", amplitude, valid, lambda a: 0.0 <= a < bound
        ),
        _checked(
            f"{key}.{channel}_period", period, "a finite period > 0 s", lambda p: p > 0
        ),
        _checked(f"{key}.{channel}_phase", phase, "a finite phase [rad]"),
    )


def require_time(t: float) -> None:
    """Refuse a time that is negative or not finite [s]."""
    if not 0.0 <= t < _INF:
        raise InvalidInputError("t", t, "a finite time >= 0 s")


class NoAttitude:
    """A level base: zero roll, pitch and heave at all times.

    Args:
        centre_height: Height of the rotation centre [m] (no effect here).
        key: Scenario key the values are reported under.

    Raises:
        InvalidInputError: For a non-finite ``centre_height``.
    """

    def __init__(self, centre_height: float = 0.0, *, key: str = DEFAULT_KEY) -> None:
        self.centre_height = checked_height(key, centre_height)

    def at(self, t: float) -> AttitudeState:
        """All zeros, for any time t >= 0 [s]."""
        require_time(t)
        return LEVEL


class WaveAttitude:
    """Roll, pitch and heave, each a sinusoid ``A sin(2 pi t / T + phase)``.

    Rates and accelerations are the sinusoids' exact derivatives.

    Args:
        roll_amplitude: [rad], >= 0 and below ``MAX_TILT``.
        roll_period: [s], > 0.
        roll_phase: At t = 0 [rad].
        pitch_amplitude: [rad], >= 0 and below ``MAX_TILT``.
        pitch_period: [s], > 0.
        pitch_phase: At t = 0 [rad].
        heave_amplitude: [m], >= 0.
        heave_period: [s], > 0.
        heave_phase: At t = 0 [rad].
        centre_height: Height of the rotation centre above the level base
            origin [m].
        key: Scenario key the values are reported under.

    Attributes:
        roll: ``(amplitude, period, phase)`` of the roll [rad, s, rad].
        pitch: The same for the pitch.
        heave: The same for the heave [m, s, rad].

    Raises:
        InvalidInputError: Naming the key (``platform.attitude.roll_period``),
            the value and the valid range.
    """

    def __init__(
        self,
        roll_amplitude: float = 0.0,
        roll_period: float = 1.0,
        roll_phase: float = 0.0,
        pitch_amplitude: float = 0.0,
        pitch_period: float = 1.0,
        pitch_phase: float = 0.0,
        heave_amplitude: float = 0.0,
        heave_period: float = 1.0,
        heave_phase: float = 0.0,
        centre_height: float = 0.0,
        *,
        key: str = DEFAULT_KEY,
    ) -> None:
        self.roll = _wave(key, "roll", roll_amplitude, roll_period, roll_phase)
        self.pitch = _wave(key, "pitch", pitch_amplitude, pitch_period, pitch_phase)
        self.heave = _wave(key, "heave", heave_amplitude, heave_period, heave_phase)
        self.centre_height = checked_height(key, centre_height)

    def at(self, t: float) -> AttitudeState:
        """The three sinusoids and their derivatives at time t >= 0 [s]."""
        require_time(t)
        return AttitudeState.of_channels(
            sinusoid(*self.roll, t), sinusoid(*self.pitch, t), sinusoid(*self.heave, t)
        )


def spatial_motion(
    platform: PlatformState, attitude: AttitudeState, centre_height: float
) -> BaseMotion:
    """The base's spatial motion: a planar state with an attitude on it.

    ``R = Rz(heading) Ry(pitch) Rx(roll)``; the base turns about the centre
    ``C = (x, y, centre_height + heave)``, so its origin is
    ``p = C - R (0, 0, centre_height)``. ``omega = yaw_rate e_z + pitch_rate
    Rz e_y + roll_rate Rz Ry e_x``; every derivative is exact. A level
    attitude gives the planar motion back: ``R = Rz(heading)``,
    ``p = (x, y, 0)``, ``omega = (0, 0, yaw_rate)``.

    Args:
        platform: The planar route's state; its heading is the yaw.
        attitude: Roll, pitch, heave and their derivatives at the same time.
        centre_height: Height of the rotation centre above the level base
            origin [m], finite.

    Returns:
        Pose, velocities and accelerations of the base frame, world frame.

    Raises:
        InvalidInputError: For a non-finite ``centre_height``.
    """
    if not math.isfinite(centre_height):
        raise InvalidInputError("centre_height", centre_height, "a finite height [m]")
    heading, pitch, h = platform.heading, attitude.pitch, centre_height
    rows = zyx_rotation(heading, pitch, attitude.roll)
    omega, alpha = zyx_angular_motion(
        heading,
        pitch,
        (platform.yaw_rate, attitude.pitch_rate, attitude.roll_rate),
        (platform.yaw_acceleration, attitude.pitch_acc, attitude.roll_acc),
    )
    vx, vy, ax, ay = motion_in_world(
        heading, platform.speed, platform.yaw_rate, platform.acceleration
    )
    centre = (
        (platform.x, platform.y, h + attitude.heave),
        (vx, vy, attitude.heave_rate),
        (ax, ay, attitude.heave_acc),
    )
    offset = (-rows[0][2] * h, -rows[1][2] * h, -rows[2][2] * h)
    position, velocity, acceleration = offset_point_motion(centre, offset, omega, alpha)
    return BaseMotion(
        platform.time,
        np.array(rows),
        np.array(position),
        np.array(velocity),
        np.array(omega),
        np.array(acceleration),
        np.array(alpha),
    )
