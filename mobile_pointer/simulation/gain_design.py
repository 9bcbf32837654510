"""The gains of a scenario: its Q, R, t_f and design initial condition."""

from __future__ import annotations

from typing import Any

from ..control import (
    GAIN_SETS,
    FiniteHorizonGains,
    GainSchedule,
    GainWeights,
    design_joint_gains,
)
from ..errors import InvalidInputError, ScenarioError
from ..robot import ARM_JOINTS
from .schema import Scenario

__all__ = ["design_gains", "gain_report", "gain_weights"]


def gain_weights(scenario: Scenario, joint: str) -> GainWeights:
    """Q and R of one joint (Eq. 28) from ``gains.<joint>``."""
    config = scenario.joint_gains(joint)
    return GainWeights.from_tolerances(
        config.e_max,
        config.e_rate_max,
        config.position_weight,
        config.rate_weight,
        config.input_weight,
    )


def design_gains(scenario: Scenario, name: str) -> GainSchedule:
    """The gain set ``name`` for a scenario.

    Args:
        scenario: The resolved scenario.
        name: One of ``GAIN_SETS``.

    Returns:
        Both joints' gains.

    Raises:
        InvalidInputError: For an unknown gain set, naming the valid ones.
        ScenarioError: If the weights have no interior optimum.
    """
    if name not in GAIN_SETS:
        raise InvalidInputError("gains", name, f"one of {GAIN_SETS}")
    per_joint = []
    for k, joint in enumerate(ARM_JOINTS):
        try:
            per_joint.append(
                design_joint_gains(
                    name,
                    gain_weights(scenario, joint),
                    scenario.gains.horizon,
                    scenario.gains.design_initial_error[k],
                    scenario.gains.design_initial_error_rate[k],
                )
            )
        except InvalidInputError as exc:  # name the scenario's keys
            raise ScenarioError(
                f"gains.{joint}",
                scenario.as_dict()["gains"][joint],
                f"weights and tolerances with an interior optimum, {exc.valid}",
                exc.detail,
            ) from None
    return GainSchedule(*per_joint)


def gain_report(scenario: Scenario) -> dict[str, Any]:
    """Table 3, computed: all gain sets and the assumptions behind them."""
    horizon = scenario.gains.horizon
    report: dict[str, Any] = {}
    for name in GAIN_SETS:
        schedule = design_gains(scenario, name)
        joints = zip(ARM_JOINTS, (schedule.pan, schedule.tilt), strict=True)
        if name == "riccati_finite":
            times = [horizon * k / 10 for k in range(11)]
            report[name] = {"times": times}
            for joint, gains in joints:
                assert isinstance(gains, FiniteHorizonGains)
                sampled = gains.sample(times)
                report[name][joint] = {
                    "kp": [g.kp for g in sampled],
                    "kv": [g.kv for g in sampled],
                }
        else:
            report[name] = {
                joint: {"kp": g.kp, "kv": g.kv}  # type: ignore[union-attr]
                for joint, g in joints
            }
    assumptions: dict[str, Any] = {"horizon": horizon}
    for k, joint in enumerate(ARM_JOINTS):
        q, r = gain_weights(scenario, joint).matrices()
        config = scenario.joint_gains(joint)
        assumptions[joint] = {
            "e_max": config.e_max,
            "e_rate_max": config.e_rate_max,
            "design_initial_error": scenario.gains.design_initial_error[k],
            "design_initial_error_rate": scenario.gains.design_initial_error_rate[k],
            "Q": q.tolist(),
            "R": r.tolist(),
        }
    report["assumptions"] = assumptions
    return report
