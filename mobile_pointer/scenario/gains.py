"""The gains of a scenario: its Q, R, t_f and design initial condition."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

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
from ..values import ARM_JOINTS, Joints, to_json
from .schema import Scenario

__all__ = [
    "LAM_TF_RANGE",
    "FiniteHorizonReport",
    "GainAssumptions",
    "GainReport",
    "GainSeries",
    "JointDesign",
    "design_gains",
    "gain_report",
    "gain_weights",
]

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
    from scipy.optimize import brentq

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


@dataclass(frozen=True)
class GainSeries:
    """A joint's time-varying gains at given times.

    Attributes:
        kp: K_p at each time [1/s^2].
        kv: K_v at each time [1/s].
    """

    kp: tuple[float, ...]
    kv: tuple[float, ...]


@dataclass(frozen=True)
class FiniteHorizonReport:
    """The finite-horizon Riccati gains K(t) on [0, t_f].

    Attributes:
        times: Where they are given [s] (t_f / 10 apart).
        pan: The pan gains there.
        tilt: The tilt gains there.
    """

    times: tuple[float, ...]
    pan: GainSeries
    tilt: GainSeries


@dataclass(frozen=True)
class JointDesign:
    """What one joint's gains are designed for (Eqs. 23, 28).

    Attributes:
        e_max: Admissible error [rad].
        e_rate_max: Admissible error rate [rad/s].
        design_initial_error: e0 [rad].
        design_initial_error_rate: de0 [rad/s].
        Q: The criterion's Q (2 x 2).
        R: Its R (1 x 1).
    """

    e_max: float
    e_rate_max: float
    design_initial_error: float
    design_initial_error_rate: float
    Q: tuple[tuple[float, ...], ...]
    R: tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class GainAssumptions:
    """The assumptions behind a gain report.

    Attributes:
        horizon: t_f [s].
        pan: Pan's design.
        tilt: Tilt's design.
        robot: The robot's name (its URDF is not used by the gains; noted).
    """

    horizon: float
    pan: JointDesign
    tilt: JointDesign
    robot: str


@dataclass(frozen=True)
class GainReport:
    """Table 3, computed: every gain set and the assumptions behind them.

    Attributes:
        optimal: The critically damped optimum (Eqs. 25-27).
        riccati: The infinite-horizon Riccati gains.
        riccati_finite: The finite-horizon Riccati gains over [0, t_f].
        assumptions: Horizon, tolerances, design state, Q and R.
    """

    optimal: Joints[PDGains]
    riccati: Joints[PDGains]
    riccati_finite: FiniteHorizonReport
    assumptions: GainAssumptions

    def to_json(self) -> dict[str, Any]:
        """The report as ``mobile-pointer gains --json`` prints it."""
        return {f.name: to_json(getattr(self, f.name)) for f in fields(self)}


def gain_report(scenario: Scenario, robot: str = "paper") -> GainReport:
    """Table 3, computed: all gain sets and the assumptions behind them.

    Args:
        scenario: The scenario (its ``[gains]``).
        robot: The robot's name, noted in the assumptions.
    """
    horizon = scenario.gains.horizon
    optimal, riccati, finite = (design_gains(scenario, name) for name in GAIN_SETS)
    times = tuple(horizon * k / 10 for k in range(11))
    series = []
    for gains in (finite.pan, finite.tilt):
        if not isinstance(gains, FiniteHorizonGains):  # pragma: no cover
            raise TypeError("riccati_finite gains are time-varying")
        sampled = gains.sample(list(times))
        series.append(
            GainSeries(tuple(g.kp for g in sampled), tuple(g.kv for g in sampled))
        )
    designs = []
    for k, joint in enumerate(ARM_JOINTS):
        q, r = gain_weights(scenario, joint).matrices()
        config = scenario.joint_gains(joint)
        designs.append(
            JointDesign(
                e_max=config.e_max,
                e_rate_max=config.e_rate_max,
                design_initial_error=scenario.gains.design_initial_error[k],
                design_initial_error_rate=scenario.gains.design_initial_error_rate[k],
                Q=tuple(tuple(row) for row in q.tolist()),
                R=tuple(tuple(row) for row in r.tolist()),
            )
        )
    return GainReport(
        optimal=Joints(*_constant(optimal)),
        riccati=Joints(*_constant(riccati)),
        riccati_finite=FiniteHorizonReport(times, series[0], series[1]),
        assumptions=GainAssumptions(horizon, designs[0], designs[1], robot),
    )


def _constant(schedule: GainSchedule) -> tuple[PDGains, PDGains]:
    pan, tilt = schedule.pan, schedule.tilt
    if not (isinstance(pan, PDGains) and isinstance(tilt, PDGains)):  # pragma: no cover
        raise TypeError("constant gains expected")
    return pan, tilt
