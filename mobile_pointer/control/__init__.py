"""Control: gain design (Eqs. 23-28) and computed torque (Eqs. 18-22)."""

from .controller import (
    GAIN_SETS,
    ArmCommand,
    ComputedTorqueController,
    GainSchedule,
    GainValues,
    design_joint_gains,
)
from .optimal import (
    GainWeights,
    PDGains,
    critically_damped_cost,
    critically_damped_cost_derivative,
    critically_damped_gains,
)
from .riccati import FiniteHorizonGains, fastest_pole, riccati_gains

__all__ = [
    "GAIN_SETS",
    "ArmCommand",
    "ComputedTorqueController",
    "FiniteHorizonGains",
    "GainSchedule",
    "GainValues",
    "GainWeights",
    "PDGains",
    "critically_damped_cost",
    "critically_damped_cost_derivative",
    "critically_damped_gains",
    "design_joint_gains",
    "fastest_pole",
    "riccati_gains",
]
