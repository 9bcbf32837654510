"""Perception: the target seen by a camera on the pointing frame, and estimated.

A layer between :mod:`~mobile_pointer.control` and
:mod:`~mobile_pointer.dynamics`: it uses the robot's pointing frames and
nothing of the simulation. :class:`CameraModel` (``camera``) projects the
target into a pinhole image and draws noisy, late, sometimes missing
detections; :func:`mounting` (``mounting``) places its image upright on a
robot's pointing frame; :class:`TargetEstimator` (``estimator``) fuses the
detections, taken into the world through the robot's measured pose, in a
constant-velocity or constant-acceleration Kalman filter (``models``) and
predicts the target's position, velocity and acceleration to any instant.
"""

from .camera import OPTICAL, CameraModel
from .detection import Detection, WorldDetection
from .estimator import Estimate, Innovation, TargetEstimator
from .models import KINDS, EstimatorModel, process_noise, state_size, transition
from .mounting import mounting

__all__ = [
    "KINDS",
    "OPTICAL",
    "CameraModel",
    "Detection",
    "Estimate",
    "EstimatorModel",
    "Innovation",
    "TargetEstimator",
    "WorldDetection",
    "mounting",
    "process_noise",
    "state_size",
    "transition",
]
