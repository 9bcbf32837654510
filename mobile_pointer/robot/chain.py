"""The pointing frame's pose for many configurations at once.

Pinocchio's forward kinematics takes one configuration per call; a run's
samples number thousands. :class:`PointingChain` reads the five joints of a
robot's model (placement, axis, prismatic or revolute) once and composes
them in numpy for every sample (Rodrigues' formula for each rotation). It
equals ``pin.framesForwardKinematics`` to rounding
(``tests/robot/test_chain.py``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..errors import RobotDescriptionError

__all__ = ["Frames", "PointingChain", "Rays"]


class Rays(NamedTuple):
    """Where a frame is and where its axis points, per sample (world frame).

    Attributes:
        origin: The frame's origin [m], shape (n, 3).
        axis: Its pointing axis (unit), shape (n, 3).
    """

    origin: np.ndarray
    axis: np.ndarray


class Frames(NamedTuple):
    """Where a frame is and how it is turned, per sample (world frame).

    Attributes:
        origin: The frame's origin [m], shape (n, 3).
        rotation: Its rotation (columns: the frame's axes in the world),
            shape (n, 3, 3).
    """

    origin: np.ndarray
    rotation: np.ndarray


class _Joint(NamedTuple):
    rotation: np.ndarray  # of its placement in the parent joint's frame
    translation: np.ndarray
    direction: np.ndarray  # unit, in its own frame
    revolute: bool


def _rotations(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rotations by ``angles`` [rad] about the unit ``axis``, shape (n, 3, 3)."""
    k = np.array(
        [[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]]
    )
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


class PointingChain:
    """The serial chain x, y, heading, pan, tilt up to one frame.

    Args:
        model: A Pinocchio model of five one-coordinate joints in a chain, in
            the order of the configuration ``(x, y, heading, pan, tilt)``.
        frame: The frame whose pose is wanted.
        axis: The pointing axis in that frame.

    Raises:
        RobotDescriptionError: If the model is not such a chain.
    """

    def __init__(self, model: pin.Model, frame: str, axis: np.ndarray) -> None:
        if model.nv != 5 or model.njoints != 6:
            raise RobotDescriptionError(
                frame, f"needs a model of 5 joints, got nv = {model.nv}"
            )
        data = model.createData()
        pin.forwardKinematics(model, data, pin.neutral(model))
        self._joints = []
        for j in range(1, 6):
            subspace = np.asarray(data.joints[j].S).reshape(6, -1)
            linear, angular = subspace[:3, 0], subspace[3:, 0]
            revolute = bool(np.linalg.norm(angular) > 0.5)
            direction = angular if revolute else linear
            chained = model.parents[j] == j - 1 and model.joints[j].idx_v == j - 1
            if (
                not chained
                or subspace.shape[1] != 1
                or (np.linalg.norm(linear if revolute else angular) > 1e-12)
            ):
                raise RobotDescriptionError(
                    model.names[j], "must be one prismatic or revolute coordinate"
                )
            placement = model.jointPlacements[j]
            self._joints.append(
                _Joint(
                    placement.rotation.copy(),
                    placement.translation.copy(),
                    direction / np.linalg.norm(direction),
                    revolute,
                )
            )
        target = model.frames[model.getFrameId(frame)]
        self._parent = target.parentJoint
        self._frame_rotation = target.placement.rotation.copy()
        self._frame_translation = target.placement.translation.copy()
        self._axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)

    def head_geometry(self) -> tuple[float, ...]:
        """The head's chain as plain floats, for its pointing IK.

        Returns:
            45 floats: the pan joint's placement on the platform (rotation
            row-major, translation), its unit axis, the tilt joint's
            placement on the pan link and unit axis, the pointing frame's
            placement on the tilt link and its unit pointing axis
            (``pointing.head_formulas.head_chain`` packs them).

        Raises:
            RobotDescriptionError: Unless pan and tilt are revolute and the
                frame rides on the tilt joint.
        """
        pan, tilt = self._joints[3], self._joints[4]
        if not (pan.revolute and tilt.revolute) or self._parent != 5:
            raise RobotDescriptionError(
                "pointing_frame", "needs revolute pan and tilt, the frame on tilt"
            )
        parts = (
            pan.rotation,
            pan.translation,
            pan.direction,
            tilt.rotation,
            tilt.translation,
            tilt.direction,
            self._frame_rotation,
            self._frame_translation,
            self._axis,
        )
        return tuple(float(v) for part in parts for v in np.ravel(part))

    def rays(self, configurations: np.ndarray) -> Rays:
        """The frame's origin and pointing axis for each configuration.

        Args:
            configurations: ``(x, y, heading, pan, tilt)`` per row, shape (n, 5).
        """
        position, rotation = self._parent_poses(configurations)
        origin = position + rotation @ self._frame_translation
        axis = rotation @ (self._frame_rotation @ self._axis)
        return Rays(origin, axis)

    def frames(self, configurations: np.ndarray) -> Frames:
        """The frame's origin and rotation for each configuration.

        Args:
            configurations: ``(x, y, heading, pan, tilt)`` per row, shape (n, 5).

        Returns:
            Its origins [m] and rotations; ``rotation @ axis`` is
            :meth:`rays`' axis (to rounding).
        """
        position, rotation = self._parent_poses(configurations)
        origin = position + rotation @ self._frame_translation
        return Frames(origin, rotation @ self._frame_rotation)

    def _parent_poses(
        self, configurations: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The frame's parent joint's position (n, 3) and rotation (n, 3, 3)."""
        q = np.asarray(configurations, dtype=float)
        n = q.shape[0]
        rotation = np.broadcast_to(np.eye(3), (n, 3, 3))
        position = np.zeros((n, 3))
        for j, joint in enumerate(self._joints[: self._parent]):
            position = position + rotation @ joint.translation
            rotation = rotation @ joint.rotation
            if joint.revolute:
                rotation = rotation @ _rotations(joint.direction, q[:, j])
            else:
                position = position + (rotation @ joint.direction) * q[:, j, None]
        return position, rotation
