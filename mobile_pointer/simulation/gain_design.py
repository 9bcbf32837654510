"""The gains of a scenario: its Q, R, t_f and design initial condition."""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.optimize import brentq

from ..control import (
    GAIN_SETS,
    FiniteHorizonGains,
    GainSchedule,
    GainWeights,
    PDGains,
    critically_damped_cost,
    critically_damped_cost_derivative,
    design_joint_gains,
)
from ..errors import InvalidInputError, ScenarioError
from ..robot import ARM_JOINTS
from .schema import Scenario

__all__ = ["LAM_TF_RANGE", "design_gains", "gain_report", "gain_weights"]

#: Where the optimal gains' lam t_f is searched for when the control layer's
#: grid (1e-3 to 1e4) misses it: every key of ``[gains.pan]`` and
#: ``[gains.tilt]`` at either end of its range, at any horizon, puts the
#: optimum between 2e-6 and 6e6.
LAM_TF_RANGE = (1e-7, 1e7)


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
        weights = gain_weights(scenario, joint)
        horizon = scenario.gains.horizon
        e0 = scenario.gains.design_initial_error[k]
        de0 = scenario.gains.design_initial_error_rate[k]
        try:
            gains = design_joint_gains(name, weights, horizon, e0, de0)
        except InvalidInputError:  # the optimum is outside the first grid
            gains = _wide_optimal_gains(scenario, joint, weights, (horizon, e0, de0))
        per_joint.append(gains)
    return GainSchedule(*per_joint)


def _wide_optimal_gains(
    scenario: Scenario,
    joint: str,
    weights: GainWeights,
    args: tuple[float, float, float],
) -> PDGains:
    """The optimal gains (Eqs. 25-27) searched for over ``LAM_TF_RANGE``.

    Raises:
        ScenarioError: Naming the joint's weights, if J is smallest at an
            end of the range (no interior optimum that can be resolved).
    """
    horizon = args[0]
    low, high = LAM_TF_RANGE
    grid = np.geomspace(low, high, 1401) / horizon
    values = [critically_damped_cost(lam, weights, *args) for lam in grid]
    best = int(np.argmin(values))
    if best in (0, len(grid) - 1):
        lam_tf = grid[best] * horizon
        heavier = (
            "the rate and input weights (rate_weight / e_rate_max^2, input_weight)"
            if best == 0
            else "the position weight (position_weight / e_max^2)"
        )
        raise ScenarioError(
            f"gains.{joint}",
            scenario.as_dict()["gains"][joint],
            f"weights and tolerances with an interior optimum of J, "
            f"{low:g} < lam t_f < {high:g}",
            f"J is smallest at lam t_f = {lam_tf:.3g}: {heavier} dominate "
            "the others too much",
        )
    try:
        lam = brentq(
            critically_damped_cost_derivative,
            grid[best - 1],
            grid[best + 1],
            args=(weights, *args),
            xtol=1e-300,
            rtol=4.0 * np.finfo(float).eps,
            maxiter=200,
        )
    except ValueError:  # dJ/dlam lost to rounding: J is flat to 1e-16 there
        lam = float(grid[best])
    return PDGains(kp=lam * lam, kv=2.0 * lam)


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
