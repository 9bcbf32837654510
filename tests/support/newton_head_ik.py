"""Today's (before issue 23) pointing IK for any pan/tilt head, kept as the oracle:

The pointing frame's axis passes through the target when the target,
written in that frame (``p = R^T (target - o)``), has no component across
the axis: two equations in (pan, tilt), solved by Newton's method to 1e-12
with Pinocchio's frame Jacobian. Rates and accelerations follow by implicit
differentiation: with ``B = S (skew(p) J_w - J_v)`` on the arm columns (LOCAL
frame Jacobian, S the two rows across the axis), ``B q'_arm = -S p'|_(arm
still)`` and ``B q''_arm = -S p''|_(arm acceleration 0)``, the latter from
Pinocchio's frame acceleration. Branch: the solution nearest the previous
one (warm start), the first from the pan axis's azimuth and elevation
towards the target, with the axis pointing towards the target (not away).
See ``docs/derivations.md``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from mobile_pointer.errors import PointingSingularityError
from mobile_pointer.motion import (
    FixedTarget,
    PlatformState,
    TargetTrajectory,
    motion_in_world,
)
from mobile_pointer.pointing.ik import PointingReference, wrap_angle
from mobile_pointer.robot import Robot
from mobile_pointer.values import Joints

__all__ = ["NewtonHeadIK"]

_LOCAL = pin.ReferenceFrame.LOCAL
_TOLERANCE = 1e-12  # [rad] of the pointing axis
_MAX_ITERATIONS = 30


def _skew(p: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A x b for 3-vectors (numpy's cross is slow on small arrays)."""
    return np.array(
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    )


class NewtonHeadIK:
    """Desired pan and tilt of a real head, by Newton's method and Pinocchio.

    Args:
        robot: The robot (its pointing frame and axis).
        target: A target trajectory or a fixed ``(x, y, z)`` [m].

    Raises:
        InvalidInputError: For a fixed target that is not 3 finite numbers.
    """

    def __init__(
        self, robot: Robot, target: TargetTrajectory | Sequence[float]
    ) -> None:
        if not hasattr(target, "at"):
            target = FixedTarget(list(target))
        self.target: TargetTrajectory = target
        self.robot = robot
        self.model = pin.Model(robot.model)
        self.data = self.model.createData()
        self.frame = self.model.getFrameId(robot.pointing_frame)
        axis = np.asarray(robot.pointing_axis, dtype=float)
        self.axis = axis / np.linalg.norm(axis)
        # Two unit vectors across the axis: the rows of S.
        helper = np.eye(3)[int(np.argmin(np.abs(self.axis)))]
        first = _cross(self.axis, helper)
        first /= np.linalg.norm(first)
        self.across = np.vstack([first, _cross(self.axis, first)])
        self._pan_joint = self.model.getJointId(self.model.names[4])
        self._last: Joints[float] | None = None
        self._tilt_up = self._tilt_sign()
        self._pan_sign, self._pan_offset = self._pan_layout()
        self._q = np.zeros(5)

    def _frame(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Target in the pointing frame and the LOCAL frame Jacobian (6 x 5)."""
        qp = self.robot.to_pinocchio(q)
        pin.forwardKinematics(self.model, self.data, qp)
        pin.updateFramePlacement(self.model, self.data, self.frame)
        pose = self.data.oMf[self.frame]
        jacobian = pin.computeFrameJacobian(
            self.model, self.data, qp, self.frame, _LOCAL
        )
        return pose.rotation, pose.translation, jacobian

    def _tilt_sign(self) -> float:
        """+1 if a positive tilt raises the pointing axis, -1 if it lowers it."""
        q = np.zeros(5)
        raised = []
        for tilt in (-1e-3, 1e-3):
            q[4] = tilt
            rotation, _, _ = self._frame(q)
            raised.append(float((rotation @ self.axis)[2]))
        return 1.0 if raised[1] > raised[0] else -1.0

    def _pan_layout(self) -> tuple[float, float]:
        """How pan turns the pointing axis: its sense, and its azimuth at 0.

        +1 if a positive pan turns the axis counter-clockwise (a pan axis
        along +z), -1 if clockwise (along -z); the axis's azimuth at pan 0
        (0 for a head that looks ahead at rest).
        """
        q = np.zeros(5)
        azimuths = []
        for pan in (0.0, 1e-3):
            q[3] = pan
            rotation, _, _ = self._frame(q)
            direction = rotation @ self.axis
            azimuths.append(math.atan2(direction[1], direction[0]))
        turned = wrap_angle(azimuths[1] - azimuths[0])
        offset = azimuths[0] if abs(azimuths[0]) > 1e-9 else 0.0
        return (1.0 if turned >= 0.0 else -1.0), offset

    def _initial_guess(self, q: np.ndarray, target: np.ndarray) -> tuple[float, float]:
        """Azimuth and elevation of the target seen from the pan joint."""
        qp = self.robot.to_pinocchio(q)
        pin.forwardKinematics(self.model, self.data, qp)
        pan_frame = self.data.oMi[self._pan_joint]
        d = target - pan_frame.translation
        heading = q[2]
        azimuth = math.atan2(d[1], d[0]) - heading
        if self._pan_offset or self._pan_sign < 0.0:  # a head not looking ahead
            azimuth = self._pan_sign * (azimuth - self._pan_offset)
        return (
            wrap_angle(azimuth),
            self._tilt_up * math.atan2(d[2], math.hypot(d[0], d[1])),
        )

    def solve(self, platform: PlatformState, target: np.ndarray) -> np.ndarray:
        """Pan and tilt that point the axis at the target (Newton's method).

        Warm-started from the previous solution; if that fails, started again
        from the target's azimuth and elevation.

        Raises:
            PointingSingularityError: If Newton's method does not converge
                (the target on, or too close to, the pan axis).
        """
        q = self._q
        q[0], q[1], q[2] = platform.x, platform.y, platform.heading
        for warm in (True, False):
            start = self._last if warm else self._initial_guess(q, target)
            if start is None:
                continue
            q[3], q[4] = start
            if self._newton(q, target):
                self._last = Joints(float(q[3]), float(q[4]))
                return q
        self._last = None
        raise PointingSingularityError(
            "target_in_world",
            tuple(float(v) for v in target),
            "a target the pointing axis can reach (off the pan axis)",
            "Newton's method found no pan and tilt",
        )

    def _newton(self, q: np.ndarray, target: np.ndarray) -> bool:
        """Iterate on ``q[3:5]`` in place; True once the axis hits the target."""
        flipped = False
        for _ in range(_MAX_ITERATIONS):
            rotation, origin, jacobian = self._frame(q)
            p = rotation.T @ (target - origin)
            distance = float(np.linalg.norm(p))
            residual = self.across @ p
            if (
                distance > 0
                and float(np.linalg.norm(residual)) <= _TOLERANCE * distance
            ):
                if p @ self.axis > 0.0:
                    return True
                if flipped:  # pointing away on both branches
                    return False
                q[3] += math.pi  # the axis points away: the other branch
                q[4] = -q[4]  # (pan + pi, -tilt) reverses the axis
                flipped = True
                continue
            b = self.across @ (_skew(p) @ jacobian[3:, 3:5] - jacobian[:3, 3:5])
            try:
                step = np.linalg.solve(b, -residual)
            except np.linalg.LinAlgError:
                return False
            # Damped: no step longer than 0.5 rad (Newton overshoots far away).
            scale = min(1.0, 0.5 / max(float(np.abs(step).max()), 1e-300))
            q[3] += scale * step[0]
            q[4] += scale * step[1]
        return False

    def _out_of_reach(
        self, platform: PlatformState, target: np.ndarray
    ) -> PointingReference:
        """A reference where no pan and tilt point at the target.

        On the pan axis, say: hold the last pan and ask for the target's
        elevation, at rest; the simulation clamps that to the limits and
        reports the time out of reach.
        """
        q = self._q
        q[0], q[1], q[2] = platform.x, platform.y, platform.heading
        pan, tilt = self._initial_guess(q, target)
        if self._last is not None:
            pan = self._last[0]
        return PointingReference(wrap_angle(pan), tilt, 0.0, 0.0, 0.0, 0.0)

    def reference(self, platform: PlatformState) -> PointingReference:
        """The desired arm trajectory at the platform's state (any target)."""
        t = platform.time
        tx, ty, tz, tvx, tvy, tvz, tax, tay, taz = self.target.at(t)
        target = np.array([tx, ty, tz])
        try:
            q = self.solve(platform, target)
        except PointingSingularityError:
            return self._out_of_reach(platform, target)
        pan, tilt = float(q[3]), float(q[4])
        vx, vy, ax, ay = motion_in_world(
            platform.heading, platform.speed, platform.yaw_rate, platform.acceleration
        )
        rotation, origin, jacobian = self._frame(q)
        p = rotation.T @ (target - origin)
        b = self.across @ (_skew(p) @ jacobian[3:, 3:5] - jacobian[:3, 3:5])
        # Rates: the target's and the platform's motion, the arm still.
        v = np.array([vx, vy, platform.yaw_rate, 0.0, 0.0])
        twist = jacobian @ v
        rate_still = _skew(p) @ twist[3:] - twist[:3] + rotation.T @ [tvx, tvy, tvz]
        arm_rate = np.linalg.solve(b, -self.across @ rate_still)
        # Accelerations: Pinocchio's frame acceleration with the arm's rates
        # and zero arm acceleration, then the linear part in q''_arm.
        v[3:] = arm_rate
        a = np.array([ax, ay, platform.yaw_acceleration, 0.0, 0.0])
        pin.forwardKinematics(self.model, self.data, self.robot.to_pinocchio(q), v, a)
        velocity = pin.getFrameVelocity(self.model, self.data, self.frame, _LOCAL)
        spatial = pin.getFrameAcceleration(self.model, self.data, self.frame, _LOCAL)
        omega, linear = velocity.angular, velocity.linear
        classical = spatial.linear + _cross(omega, linear)
        target_rate = rotation.T @ [tvx, tvy, tvz]
        p_rate = -_cross(omega, p) - linear + target_rate
        p_acc = (
            -_cross(spatial.angular, p)
            - _cross(omega, p_rate)
            + _cross(omega, linear)
            - classical
            - _cross(omega, target_rate)
            + rotation.T @ [tax, tay, taz]
        )
        arm_acc = np.linalg.solve(b, -self.across @ p_acc)
        return PointingReference(
            wrap_angle(pan),
            tilt,
            float(arm_rate[0]),
            float(arm_rate[1]),
            float(arm_acc[0]),
            float(arm_acc[1]),
        )
