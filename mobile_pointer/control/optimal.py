"""The paper's optimal gains: critically damped, J minimised (Eqs. 23-28).

After feedback linearisation each joint's error obeys ``e'' = w``; J of
Eq. 23 is written in closed form for ``K_v = 2 lam, K_p = lam^2`` (Eq. 25)
and dJ/dlam = 0 solved exactly (J is not quadratic in the gains, as the
paper says). The closed forms: ``docs/derivations.md``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError, require_finite, require_positive

__all__ = [
    "GainWeights",
    "PDGains",
    "critically_damped_cost",
    "critically_damped_cost_derivative",
    "critically_damped_gains",
]


@dataclass(frozen=True)
class GainWeights:
    """Weights of one joint's criterion (Eqs. 23, 28).

    Attributes:
        q_position: q_1, weight of e^2 [1/rad^2].
        q_rate: q_2, weight of e'^2 [s^2/rad^2].
        r_input: r, weight of w^2 [s^4/rad^2].
    """

    q_position: float
    q_rate: float
    r_input: float

    def __post_init__(self) -> None:
        for name in ("q_position", "q_rate", "r_input"):
            require_positive(name, getattr(self, name), "a weight")

    @classmethod
    def from_tolerances(
        cls,
        e_max: float,
        e_rate_max: float,
        position_weight: float = 1.0,
        rate_weight: float = 1.0,
        input_weight: float = 1.0,
    ) -> GainWeights:
        """Eq. 28: ``Q = diag(position_weight / e_max^2, rate_weight / e_rate_max^2)``.

        Args:
            e_max: Admissible error [rad].
            e_rate_max: Admissible error rate [rad/s].
            position_weight: Numerator of q_1 (3 for pan, 2 for tilt in Eq. 28).
            rate_weight: Numerator of q_2 (1 in Eq. 28).
            input_weight: r (1 in Eq. 28).
        """
        for name, value in (("e_max", e_max), ("e_rate_max", e_rate_max)):
            require_positive(name, value, "a tolerance")
        return cls(
            position_weight / e_max**2, rate_weight / e_rate_max**2, input_weight
        )

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(Q, R)``, shapes (2, 2) and (1, 1)."""
        return np.diag([self.q_position, self.q_rate]), np.array([[self.r_input]])


@dataclass(frozen=True)
class PDGains:
    """Constant gains of one joint.

    Attributes:
        kp: K_p [1/s^2].
        kv: K_v [1/s].
    """

    kp: float
    kv: float


def _moments(lam: float, horizon: float, count: int) -> list[float]:
    """I_n = integral_0^T t^n exp(-2 lam t) dt, n = 0..count-1, stable for all lam.

    ``I_n = n! / (2 lam)^(n+1) P(n+1, 2 lam T)`` with P the regularised lower
    incomplete gamma function (no cancellation for small lam T).
    """
    from scipy.special import gammainc

    x = 2.0 * lam * horizon
    return [
        math.factorial(n) / (2.0 * lam) ** (n + 1) * float(gammainc(n + 1, x))
        for n in range(count)
    ]


def _signal_factors(lam: float, e0: float, de0: float) -> list[tuple[float, ...]]:
    """e, e' and w = e'' are each (p0 + p1 t) exp(-lam t) (Eq. 26).

    Returns ``(p0, p1, dp0/dlam, dp1/dlam)`` for the three signals.
    """
    slope = de0 + lam * e0
    return [
        (e0, slope, 0.0, e0),
        (de0, -lam * slope, 0.0, -(de0 + 2.0 * lam * e0)),
        (
            -2.0 * lam * de0 - lam * lam * e0,
            lam * lam * slope,
            -2.0 * de0 - 2.0 * lam * e0,
            2.0 * lam * de0 + 3.0 * lam * lam * e0,
        ),
    ]


def _weighted_signals(
    weights: GainWeights, lam: float, e0: float, de0: float
) -> list[tuple[float, tuple[float, ...]]]:
    """Each signal of J (e, e', w) with its weight (q_1, q_2, r)."""
    return list(
        zip(
            (weights.q_position, weights.q_rate, weights.r_input),
            _signal_factors(lam, e0, de0),
            strict=True,
        )
    )


def critically_damped_cost(
    lam: float, weights: GainWeights, horizon: float, e0: float, de0: float = 0.0
) -> float:
    """J of Eq. 23 for critically damped gains K_v = 2 lam, K_p = lam^2.

    Args:
        lam: Decay rate lam = K_v / 2 [1/s], > 0.
        weights: The criterion's weights.
        horizon: t_f [s].
        e0: Initial error [rad].
        de0: Initial error rate [rad/s].

    Returns:
        J, in closed form.
    """
    moments = _moments(lam, horizon, 3)
    total = 0.0
    for weight, (p0, p1, _, _) in _weighted_signals(weights, lam, e0, de0):
        total += weight * (
            p0 * p0 * moments[0] + 2.0 * p0 * p1 * moments[1] + p1 * p1 * moments[2]
        )
    return total


def critically_damped_cost_derivative(
    lam: float, weights: GainWeights, horizon: float, e0: float, de0: float = 0.0
) -> float:
    """dJ/dlam in closed form (uses dI_n/dlam = -2 I_(n+1)); same arguments."""
    moments = _moments(lam, horizon, 4)
    total = 0.0
    for weight, (p0, p1, d0, d1) in _weighted_signals(weights, lam, e0, de0):
        total += weight * (
            2.0
            * (
                p0 * d0 * moments[0]
                + (d0 * p1 + p0 * d1) * moments[1]
                + p1 * d1 * moments[2]
            )
            - 2.0
            * (p0 * p0 * moments[1] + 2.0 * p0 * p1 * moments[2] + p1 * p1 * moments[3])
        )
    return total


@functools.lru_cache(maxsize=256)  # sweeps design the same gains many times
def critically_damped_gains(
    weights: GainWeights, horizon: float, e0: float, de0: float = 0.0
) -> PDGains:
    """The paper's optimal gains: minimise J with K_v^2 = 4 K_p (Eqs. 25-27).

    The global minimum is bracketed on a logarithmic grid of lam t_f in
    [1e-3, 1e4], then dJ/dlam = 0 is solved to machine precision. With
    ``de0 = 0`` (arm and platform at rest) the result does not depend on e0.

    Args:
        weights: The criterion's weights.
        horizon: t_f [s], > 0.
        e0: Design initial error [rad].
        de0: Design initial error rate [rad/s].

    Returns:
        ``PDGains(kp=lam^2, kv=2 lam)``.

    Raises:
        InvalidInputError: For a non-positive horizon, both initial values
            zero (J is then identically zero), or a minimum outside the grid.
    """
    horizon = require_finite("horizon", horizon)
    if horizon <= 0.0:
        raise InvalidInputError("horizon", horizon, "a time > 0 s")
    e0, de0 = require_finite("e0", e0), require_finite("de0", de0)
    if e0 == 0.0 and de0 == 0.0:
        raise InvalidInputError("(e0, de0)", (e0, de0), "not both zero (J = 0)")
    args = (weights, horizon, e0, de0)
    grid = np.geomspace(1e-3, 1e4, 701) / horizon
    values = [critically_damped_cost(lam, *args) for lam in grid]
    best = int(np.argmin(values))
    if best in (0, len(grid) - 1):
        raise InvalidInputError(
            "gain weights",
            weights,
            "weights whose optimum has 1e-3 < lam t_f < 1e4",
            f"J is smallest at lam t_f = {grid[best] * horizon:.3g}",
        )
    from scipy.optimize import brentq

    lam = brentq(
        critically_damped_cost_derivative,
        grid[best - 1],
        grid[best + 1],
        args=args,
        xtol=1e-300,
        rtol=4.0 * np.finfo(float).eps,
        maxiter=200,
    )
    return PDGains(kp=lam * lam, kv=2.0 * lam)
