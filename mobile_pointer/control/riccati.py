"""LQR gains of the error dynamics: the Riccati solutions (Section 4.2).

* :func:`riccati_gains`: the infinite-horizon LQR of the double integrator
  ``e'' = w`` (Table 3's Riccati columns); the closed form
  ``K_p = sqrt(q_1 / r)``, ``K_v = sqrt((q_2 + 2 sqrt(q_1 r)) / r)`` is a test.
* :class:`FiniteHorizonGains`: the time-varying LQR gains from the Riccati
  differential equation on [0, t_f] with no terminal weight, which the paper
  mentions and rejects. They do not depend on the initial conditions (the
  paper says they do). After t_f they continue with the infinite-horizon
  gains (our choice: the criterion ends at t_f, the pointing does not).

The equations and the closed-loop poles: ``docs/derivations.md``.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence

import numpy as np

from ..errors import InvalidInputError, require_finite
from .optimal import GainWeights, PDGains

__all__ = ["STIFF_RICCATI", "FiniteHorizonGains", "fastest_pole", "riccati_gains"]

#: Above this 2 |s_fast| t_f the Riccati equation is integrated by Radau.
STIFF_RICCATI = 1e3

_DOUBLE_INTEGRATOR_A = np.array([[0.0, 1.0], [0.0, 0.0]])
_DOUBLE_INTEGRATOR_B = np.array([[0.0], [1.0]])


def riccati_gains(weights: GainWeights) -> PDGains:
    """Infinite-horizon LQR gains of the double integrator (Table 3, Riccati).

    Solved with ``scipy.linalg.solve_continuous_are``; the closed form
    ``K_p = sqrt(q_1/r)``, ``K_v = sqrt((q_2 + 2 sqrt(q_1 r))/r)`` is a test.
    """
    from scipy.linalg import solve_continuous_are

    q, r = weights.matrices()
    p = solve_continuous_are(_DOUBLE_INTEGRATOR_A, _DOUBLE_INTEGRATOR_B, q, r)
    k = np.linalg.solve(r, _DOUBLE_INTEGRATOR_B.T @ p)
    return PDGains(kp=float(k[0, 0]), kv=float(k[0, 1]))


def fastest_pole(gains: PDGains) -> float:
    """Largest |s| of the error dynamics' poles, the roots of s^2 + K_v s + K_p.

    Args:
        gains: Constant PD gains (Eq. 20's K_p, K_v), both >= 0.

    Returns:
        The fastest pole's magnitude [1/s] (a complex pair: sqrt(K_p)).
    """
    discriminant = gains.kv * gains.kv - 4.0 * gains.kp
    if discriminant < 0.0:
        return float(np.sqrt(gains.kp))
    return 0.5 * (abs(gains.kv) + float(np.sqrt(discriminant)))


class FiniteHorizonGains:
    """Time-varying LQR gains on [0, t_f] (Riccati differential equation).

    ``-P' = A^T P + P A - P B R^-1 B^T P + Q``, ``P(t_f) = 0``, gains
    ``[K_p(t), K_v(t)] = R^-1 B^T P(t)``. Integrated backwards once (DOP853,
    tolerance 1e-12; Radau with the exact Jacobian when the equation is
    stiff, 2 |s_fast| t_f > ``STIFF_RICCATI`` with s_fast the fastest pole
    of the infinite-horizon loop) and tabulated at nodes that crowd towards
    t_f, where P changes fastest (spacing 1e-4 s at t_f, or 0.1 / (2 |s_fast|)
    if stiff, growing by 1 % per node); between
    nodes :meth:`at` interpolates (P, P') by cubic Hermite, exact to about
    1e-9 relative and cheap enough for the integrator's hot loop. After t_f
    the criterion says nothing, and its final gains K(t_f) = 0 would leave
    the arm uncontrolled: from t_f on the gains are the infinite-horizon
    ones (:func:`riccati_gains`, the limit of K(t) as t_f grows).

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
        #: The gains after t_f (infinite-horizon LQR).
        self.steady = riccati_gains(weights)
        rate = 2.0 * fastest_pole(self.steady)  # of P near P_inf [1/s]
        stiff = rate * horizon > STIFF_RICCATI
        from scipy.integrate import solve_ivp

        solution = solve_ivp(
            self._rate,
            (horizon, 0.0),
            [0.0, 0.0, 0.0],
            method="Radau" if stiff else "DOP853",
            rtol=1e-12,
            atol=1e-12,
            dense_output=True,
            **({"jac": self._jacobian} if stiff else {}),
        )
        if not solution.success:  # pragma: no cover - smooth, bounded problem
            raise RuntimeError(f"Riccati integration failed: {solution.message}")
        # Nodes in time-to-go tau = t_f - t: 0, 1e-4, ... growing 1 % a step.
        to_go, step = [0.0], (0.1 / rate if stiff else 1e-4)
        while to_go[-1] < horizon:
            to_go.append(min(to_go[-1] + step, horizon))
            step *= 1.01
        self._times = [horizon - tau for tau in reversed(to_go)]
        self._values = [tuple(float(v) for v in solution.sol(t)) for t in self._times]
        self._rates = [tuple(self._rate(0.0, p)) for p in self._values]

    def _rate(self, _: float, p: Sequence[float]) -> list[float]:
        """dP/dt for P = (P11, P12, P22)."""
        q1, q2, r = self.weights.q_position, self.weights.q_rate, self.weights.r_input
        p11, p12, p22 = p
        return [
            -(q1 - p12 * p12 / r),
            -(p11 - p12 * p22 / r),
            -(2.0 * p12 + q2 - p22 * p22 / r),
        ]

    def _jacobian(self, _: float, p: Sequence[float]) -> np.ndarray:
        """d(dP/dt)/dP, for the implicit (Radau) integration."""
        r = self.weights.r_input
        _, p12, p22 = p
        return np.array(
            [
                [0.0, 2.0 * p12 / r, 0.0],
                [-1.0, p22 / r, p12 / r],
                [0.0, -2.0, 2.0 * p22 / r],
            ]
        )

    def _interpolate(self, t: float) -> tuple[float, float, float]:
        t = min(max(t, 0.0), self.horizon)
        times = self._times
        k = min(bisect.bisect_right(times, t), len(times) - 1) - 1
        h = times[k + 1] - times[k]
        u = (t - times[k]) / h
        u2, u3 = u * u, u * u * u
        h00, h10 = 2 * u3 - 3 * u2 + 1, (u3 - 2 * u2 + u) * h
        h01, h11 = -2 * u3 + 3 * u2, (u3 - u2) * h
        p0, p1, d0, d1 = (
            self._values[k],
            self._values[k + 1],
            self._rates[k],
            (self._rates[k + 1]),
        )
        p11, p12, p22 = (
            h00 * p0[i] + h10 * d0[i] + h01 * p1[i] + h11 * d1[i] for i in range(3)
        )
        return p11, p12, p22

    def riccati(self, t: float) -> np.ndarray:
        """P(t), shape (2, 2), for 0 <= t <= t_f."""
        p11, p12, p22 = self._interpolate(t)
        return np.array([[p11, p12], [p12, p22]])

    def at(self, t: float) -> PDGains:
        """Gains at time t [s]: K(t) up to t_f, the infinite-horizon ones after."""
        if t > self.horizon:
            return self.steady
        _, p12, p22 = self._interpolate(t)
        r = self.weights.r_input
        return PDGains(kp=p12 / r, kv=p22 / r)

    def sample(self, times: Sequence[float]) -> list[PDGains]:
        """Gains at several times."""
        return [self.at(t) for t in times]
