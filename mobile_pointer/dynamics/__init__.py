"""Dynamics: arm equations (platform prescribed), plant, reactions (Eqs. 7-17)."""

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
from .terms import ArmMatrices, ArmTerms, hand_derived_terms

__all__ = [
    "DYNAMICS_METHODS",
    "AnalyticArmDynamics",
    "ArmDynamics",
    "ArmMatrices",
    "ArmTerms",
    "DynamicsMethod",
    "PinocchioArmDynamics",
    "PlatformReactions",
    "PrescribedPlatformPlant",
    "arm_dynamics",
    "hand_derived_terms",
    "platform_reactions",
    "scaled_arm_model",
    "with_payload",
]
