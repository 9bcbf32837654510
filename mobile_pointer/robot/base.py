"""The robot family: what every robot the package runs gives the layers above.

:class:`Robot` is a pan/tilt head on a planar base with the paper robot's
layout of Pinocchio's model: v = (x', y', heading', pan', tilt'). The paper's
robot (:class:`~mobile_pointer.robot.model.PaperRobot`) and a real robot's
head (:class:`~mobile_pointer.robot.head.HeadRobot`) implement it; every
public function takes any of them (``docs/robots.md``).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

import numpy as np
import pinocchio as pin

from ..errors import RobotDescriptionError
from ..values import Joints
from .chain import Frames, PointingChain, Rays
from .parameters import JointLimits

if TYPE_CHECKING:
    import yourdfpy

__all__ = ["Robot"]


class Robot(ABC):
    """A pan/tilt head on a prescribed planar base, from one URDF.

    Attributes:
        name: Short name (``"paper"``, ``"tiago"``, a config's name).
        urdf_path: The URDF file.
        urdf: yourdfpy's view of it (structure, visuals).
        model: Pinocchio model, nv = 5: x, y, heading, pan, tilt.
        data: Pinocchio data for :attr:`model`.
        visual_model: Pinocchio visual geometry model.
        arm_joints: The names of the pan and tilt joints in :attr:`model`.
        arm_limits: Their limits, from the Pinocchio model.
        wheel_radius: R_w [m].
        track: b, distance between the drive wheels [m].
        wheel_speed_limit: The drive wheels' URDF velocity limit [rad/s]
            (None: no wheel joints).
        pointing_frame: The frame whose ``pointing_axis`` points.
        pointing_axis: Unit axis in that frame.
    """

    #: The pointing IK has the closed form of Eq. 6 (pan and tilt axes meet
    #: at a pivot straight above the platform reference point).
    closed_form_pointing: ClassVar[bool] = False

    name: str
    urdf_path: Path
    urdf: yourdfpy.URDF
    model: pin.Model
    data: pin.Data
    visual_model: pin.GeometryModel
    arm_joints: Joints[str]
    arm_limits: Joints[JointLimits]
    wheel_radius: float
    track: float
    wheel_speed_limit: float | None
    pointing_frame: str
    pointing_axis: np.ndarray

    @abstractmethod
    def to_pinocchio(
        self, q: Sequence[float] | np.ndarray, out: np.ndarray | None = None
    ) -> np.ndarray:
        """``(x, y, heading, pan, tilt)`` as this model's configuration.

        Args:
            q: Configuration, 5 numbers [m, m, rad, rad, rad].
            out: Optional array of shape (nq,) to write into.
        """

    @abstractmethod
    def require_hand_model(self) -> None:
        """Raise unless the hand-derived model (Eqs. 14-17) describes this robot.

        Raises:
            ModelAssumptionError: Naming the element and the assumption.
        """

    def frame_in_world(self, q: np.ndarray, frame: str | None = None) -> np.ndarray:
        """Pose of a URDF frame in the world, by Pinocchio forward kinematics.

        Args:
            q: Configuration ``(x, y, heading, pan, tilt)``, shape (5,).
            frame: Name of a link or joint frame (default: the pointing frame).

        Returns:
            Homogeneous transform, shape (4, 4).

        Raises:
            RobotDescriptionError: If the frame does not exist.
        """
        frame = self.pointing_frame if frame is None else frame
        if not self.model.existFrame(frame):
            names = sorted({f.name for f in self.model.frames})
            raise RobotDescriptionError(frame, f"no such frame; frames are {names}")
        frame_id = self.model.getFrameId(frame)
        pin.framesForwardKinematics(self.model, self.data, self.to_pinocchio(q))
        return self.data.oMf[frame_id].homogeneous.copy()

    @cached_property
    def _pointing_chain(self) -> PointingChain:
        return PointingChain(self.model, self.pointing_frame, self.pointing_axis)

    def pointing_rays(self, configurations: np.ndarray) -> Rays:
        """Where the pointing frame is and points, for many configurations.

        Args:
            configurations: ``(x, y, heading, pan, tilt)`` per row, shape (n, 5).

        Returns:
            Origins [m] and unit pointing axes in the world, each (n, 3); the
            same as :meth:`frame_in_world` row by row, at once.
        """
        return self._pointing_chain.rays(configurations)

    def pointing_frames(self, configurations: np.ndarray) -> Frames:
        """The pointing frame's pose, for many configurations.

        Args:
            configurations: ``(x, y, heading, pan, tilt)`` per row, shape (n, 5).

        Returns:
            Origins [m], shape (n, 3), and rotations (columns: the frame's
            axes in the world), shape (n, 3, 3): :meth:`frame_in_world` row
            by row, at once; ``rotation @ pointing_axis`` is
            :meth:`pointing_rays`' axis.
        """
        return self._pointing_chain.frames(configurations)
