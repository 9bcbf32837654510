"""The gains of a scenario: its Q, R, t_f and design initial condition."""

from __future__ import annotations

from typing import Any

from .configuration import ARM_JOINTS
from .control import GainSchedule
from .errors import InvalidInputError, ScenarioError
from .gains import GainWeights, critically_damped_gains
from .riccati import FiniteHorizonGains, riccati_gains
from .scenario import GAIN_SETS, Scenario

__all__ = ["design_gains", "gain_report"]


def _weights(scenario: Scenario, joint: str) -> GainWeights:
    section = f"gains.{joint}"
    return GainWeights.from_tolerances(
        scenario[f"{section}.e_max"],
        scenario[f"{section}.e_rate_max"],
        scenario[f"{section}.position_weight"],
        scenario[f"{section}.rate_weight"],
        scenario[f"{section}.input_weight"],
    )


def design_gains(scenario: Scenario, name: str) -> GainSchedule:
    """The gain set ``name`` (one of ``GAIN_SETS``) for a scenario."""
    horizon = scenario["gains.horizon"]
    per_joint = []
    for k, joint in enumerate(ARM_JOINTS):
        weights = _weights(scenario, joint)
        if name == "optimal":
            try:
                gains = critically_damped_gains(
                    weights,
                    horizon,
                    scenario["gains.design_initial_error"][k],
                    scenario["gains.design_initial_error_rate"][k],
                )
            except InvalidInputError as exc:  # name the scenario's keys
                raise ScenarioError(
                    f"gains.{joint}",
                    dict(scenario.values[f"gains.{joint}"]),
                    f"weights and tolerances with an interior optimum, {exc.valid}",
                    exc.detail,
                ) from None
            per_joint.append(gains)
        elif name == "riccati":
            per_joint.append(riccati_gains(weights))
        else:
            per_joint.append(FiniteHorizonGains(weights, horizon))
    return GainSchedule(*per_joint)


def gain_report(scenario: Scenario) -> dict[str, Any]:
    """Table 3, computed: all gain sets and the assumptions behind them."""
    horizon = scenario["gains.horizon"]
    report: dict[str, Any] = {}
    for name in GAIN_SETS:
        schedule = design_gains(scenario, name)
        joints = zip(ARM_JOINTS, (schedule.pan, schedule.tilt), strict=True)
        if name == "riccati_finite":
            times = [horizon * k / 10 for k in range(11)]
            report[name] = {
                "times": times,
                **{
                    joint: {
                        "kp": [g.kp for g in gains.sample(times)],
                        "kv": [g.kv for g in gains.sample(times)],
                    }
                    for joint, gains in joints
                },
            }
        else:
            report[name] = {joint: {"kp": g.kp, "kv": g.kv} for joint, g in joints}
    assumptions: dict[str, Any] = {"horizon": horizon}
    for k, joint in enumerate(ARM_JOINTS):
        q, r = _weights(scenario, joint).matrices()
        assumptions[joint] = {
            "e_max": scenario[f"gains.{joint}.e_max"],
            "e_rate_max": scenario[f"gains.{joint}.e_rate_max"],
            "design_initial_error": scenario["gains.design_initial_error"][k],
            "design_initial_error_rate": scenario["gains.design_initial_error_rate"][k],
            "Q": q.tolist(),
            "R": r.tolist(),
        }
    report["assumptions"] = assumptions
    return report
