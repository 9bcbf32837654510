"""Scenarios: the schema, its keys and bounds, reading, and the gains of one.

A scenario is a TOML file (or a table) whose every key has a default (the
paper's) and a bound (:mod:`~mobile_pointer.keys`). Above the control layer
(it designs a scenario's gains), below the simulation (which runs it); see
``docs/`` and ``examples/paper.toml`` for every key.
"""

from .conditions import ACTUATOR_LIMITS, ActuatorLimits
from .dotted import get_dotted, set_dotted, set_many
from .gains import (
    LAM_TF_RANGE,
    GainReport,
    design_gains,
    gain_report,
    gain_weights,
)
from .loading import load_scenario, require_output_limits, resolve_scenario
from .motion import PLATFORM_KINDS, TARGET_KINDS, PlatformKind, TargetKind
from .robots import robot_for, robot_source
from .schema import (
    GAIN_CHOICES,
    MAX_FRAMES,
    MAX_RHS_EVALUATIONS,
    MAX_SAMPLES,
    METHODS,
    GainChoice,
    Integrator,
    Method,
    Scenario,
)

__all__ = [
    "ACTUATOR_LIMITS",
    "GAIN_CHOICES",
    "LAM_TF_RANGE",
    "MAX_FRAMES",
    "MAX_RHS_EVALUATIONS",
    "MAX_SAMPLES",
    "METHODS",
    "PLATFORM_KINDS",
    "TARGET_KINDS",
    "ActuatorLimits",
    "GainChoice",
    "GainReport",
    "Integrator",
    "Method",
    "PlatformKind",
    "Scenario",
    "TargetKind",
    "design_gains",
    "gain_report",
    "gain_weights",
    "get_dotted",
    "load_scenario",
    "require_output_limits",
    "resolve_scenario",
    "robot_for",
    "robot_source",
    "set_dotted",
    "set_many",
]
