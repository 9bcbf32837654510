"""LQR gains of the error dynamics: the Riccati solutions (Section 4.2).

* :func:`riccati_gains`: the infinite-horizon LQR of the double integrator
  ``e'' = w`` (Table 3's Riccati columns); the closed form
  ``K_p = sqrt(q_1 / r)``, ``K_v = sqrt((q_2 + 2 sqrt(q_1 r)) / r)`` is a test.
* :class:`FiniteHorizonGains`: the time-varying LQR gains from the Riccati
  differential equation on [0, t_f] with no terminal weight, which the paper
  mentions and rejects. They do not depend on the initial conditions (the
  paper says they do).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import solve_continuous_are

from .errors import InvalidInputError, require_finite
from .gains import GainWeights, PDGains

__all__ = ["FiniteHorizonGains", "riccati_gains"]

_DOUBLE_INTEGRATOR_A = np.array([[0.0, 1.0], [0.0, 0.0]])
_DOUBLE_INTEGRATOR_B = np.array([[0.0], [1.0]])


def riccati_gains(weights: GainWeights) -> PDGains:
    """Infinite-horizon LQR gains of the double integrator (Table 3, Riccati).

    Solved with ``scipy.linalg.solve_continuous_are``; the closed form
    ``K_p = sqrt(q_1/r)``, ``K_v = sqrt((q_2 + 2 sqrt(q_1 r))/r)`` is a test.
    """
    q, r = weights.matrices()
    p = solve_continuous_are(_DOUBLE_INTEGRATOR_A, _DOUBLE_INTEGRATOR_B, q, r)
    k = np.linalg.solve(r, _DOUBLE_INTEGRATOR_B.T @ p)
    return PDGains(kp=float(k[0, 0]), kv=float(k[0, 1]))


class FiniteHorizonGains:
    """Time-varying LQR gains on [0, t_f] (Riccati differential equation).

    ``-P' = A^T P + P A - P B R^-1 B^T P + Q``, ``P(t_f) = 0``, gains
    ``[K_p(t), K_v(t)] = R^-1 B^T P(t)``. Integrated backwards once with a
    tight DOP853 tolerance; :meth:`at` reads its dense output. After t_f the
    problem says nothing: the gains stay at their final value, K(t_f) = 0.

    Args:
        weights: The criterion's weights.
        horizon: t_f [s], > 0.
    """

    def __init__(self, weights: GainWeights, horizon: float) -> None:
        horizon = require_finite("horizon", horizon)
        if horizon <= 0.0:
            raise InvalidInputError("horizon", horizon, "a time > 0 s")
        self.weights = weights
        self.horizon = horizon
        q1, q2, r = weights.q_position, weights.q_rate, weights.r_input

        def riccati(_, p):  # p = (P11, P12, P22); returns dP/dt
            p11, p12, p22 = p
            return [
                -(q1 - p12 * p12 / r),
                -(p11 - p12 * p22 / r),
                -(2.0 * p12 + q2 - p22 * p22 / r),
            ]

        solution = solve_ivp(
            riccati,
            (horizon, 0.0),
            [0.0, 0.0, 0.0],
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
            dense_output=True,
        )
        if not solution.success:  # pragma: no cover - smooth, bounded problem
            raise RuntimeError(f"Riccati integration failed: {solution.message}")
        self._solution = solution.sol

    def riccati(self, t: float) -> np.ndarray:
        """P(t), shape (2, 2), for 0 <= t <= t_f."""
        p11, p12, p22 = self._solution(min(max(t, 0.0), self.horizon))
        return np.array([[p11, p12], [p12, p22]])

    def at(self, t: float) -> PDGains:
        """Gains at time t [s] (t >= t_f: the final, zero, gains)."""
        _, p12, p22 = self._solution(min(max(t, 0.0), self.horizon))
        r = self.weights.r_input
        return PDGains(kp=float(p12 / r), kv=float(p22 / r))

    def sample(self, times: Sequence[float]) -> list[PDGains]:
        """Gains at several times."""
        return [self.at(t) for t in times]
