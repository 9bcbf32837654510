"""What checks the paper: D-H chain, printed equations, the dynamics cross-check.

Never used for control.
"""

from .check import SAMPLE_RANGES, cross_check, format_report
from .dh import (
    TIP_FROM_DH_TOOL,
    WORLD_FROM_DH_BASE,
    dh_end_effector_in_world,
    dh_table,
    dh_transform,
    tip_in_world_from_dh,
)
from .printed import printed_arm_terms, printed_kinetic_energy

__all__ = [
    "SAMPLE_RANGES",
    "TIP_FROM_DH_TOOL",
    "WORLD_FROM_DH_BASE",
    "cross_check",
    "dh_end_effector_in_world",
    "dh_table",
    "dh_transform",
    "format_report",
    "printed_arm_terms",
    "printed_kinetic_energy",
    "tip_in_world_from_dh",
]
