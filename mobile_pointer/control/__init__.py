"""Control: gain design (Eqs. 23-28) and computed torque (Eqs. 18-22)."""

from .controller import (
    GAIN_SETS,
    ArmCommand,
    ComputedTorqueController,
    GainSchedule,
    GainSet,
    GainValues,
    design_joint_gains,
)
from .discrete import ArmMeasurement, DiscreteController
from .laws import (
    CONTROL_LAWS,
    ArmController,
    ArmRange,
    ControlLaw,
    SimplifiedLawController,
    clamp_reference,
    controller_for_law,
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
    "CONTROL_LAWS",
    "GAIN_SETS",
    "ArmCommand",
    "ArmController",
    "ArmMeasurement",
    "ArmRange",
    "ComputedTorqueController",
    "ControlLaw",
    "DiscreteController",
    "FiniteHorizonGains",
    "GainSchedule",
    "GainSet",
    "GainValues",
    "GainWeights",
    "PDGains",
    "SimplifiedLawController",
    "clamp_reference",
    "controller_for_law",
    "critically_damped_cost",
    "critically_damped_cost_derivative",
    "critically_damped_gains",
    "design_joint_gains",
    "fastest_pole",
    "riccati_gains",
]
