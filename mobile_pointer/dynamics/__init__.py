"""Dynamics: arm equations (planar or 3-D base), plant, reactions (Eqs. 7-17)."""

from .arm import (
    DYNAMICS_METHODS,
    AnalyticArmDynamics,
    ArmDynamics,
    DynamicsMethod,
    PinocchioArmDynamics,
    arm_dynamics,
)
from .model_error import scaled_arm_model, with_payload
from .plant import PrescribedPlatformPlant
from .reactions import PlatformReactions, platform_reactions
from .spatial import BaseWrench, SpatialArmDynamics, base_velocity_and_acceleration
from .terms import ArmMatrices, ArmTerms, hand_derived_terms

__all__ = [
    "DYNAMICS_METHODS",
    "AnalyticArmDynamics",
    "ArmDynamics",
    "ArmMatrices",
    "ArmTerms",
    "BaseWrench",
    "DynamicsMethod",
    "PinocchioArmDynamics",
    "PlatformReactions",
    "PrescribedPlatformPlant",
    "SpatialArmDynamics",
    "arm_dynamics",
    "base_velocity_and_acceleration",
    "hand_derived_terms",
    "platform_reactions",
    "scaled_arm_model",
    "with_payload",
]
