"""Random robot states that respect the no-side-slip constraint."""

from __future__ import annotations

import math

import numpy as np


def random_states(
    rng: np.random.Generator,
    count: int,
    speed: float = 20.0,
    yaw_rate: float = 10.0,
    arm_rate: float = 10.0,
    accel: float = 20.0,
):
    """Yield ``(q, v, platform_acceleration)`` with platform motion along its
    heading and the centripetal lateral acceleration."""
    for _ in range(count):
        heading, pan = rng.uniform(-math.pi, math.pi, 2) * 2
        tilt = rng.uniform(-0.5, 0.5 * math.pi)
        s_rate = rng.uniform(-speed, speed)
        heading_rate = rng.uniform(-yaw_rate, yaw_rate)
        pan_rate, tilt_rate = rng.uniform(-arm_rate, arm_rate, 2)
        s_acc, heading_acc = rng.uniform(-accel, accel, 2)
        c, s = math.cos(heading), math.sin(heading)
        q = np.array([*rng.uniform(-100, 100, 2), heading, pan, tilt])
        v = np.array([s_rate * c, s_rate * s, heading_rate, pan_rate, tilt_rate])
        centripetal = s_rate * heading_rate
        a = np.array(
            [s_acc * c - centripetal * s, s_acc * s + centripetal * c, heading_acc]
        )
        yield q, v, a
