"""Dormand-Prince 5(4) on plain floats: scipy's RK45, without its overhead.

The same Butcher tableau, error estimate (RMS norm, ``atol + rtol max(|y|,
|y_new|)``), step-size control (safety 0.9, factors 0.2 to 10, exponent
-1/5), initial step (Hairer, Norsett & Wanner's rule, as scipy's
``select_initial_step``) and 4th-order dense output as
``scipy.integrate.solve_ivp(method="RK45")``, written for a 4-dimensional
state of floats so that a step costs no array operations. scipy's path
stays the reference (``simulation.solver = "scipy"``); a test checks the
two agree.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["DopriSolution", "dopri5"]

State = tuple[float, float, float, float]
Rhs = Callable[[float, float, float, float, float], State]

_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0)
_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
)
_B = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84)
_E = (-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40)
_P = np.array(
    [
        [
            1,
            -8048581381 / 2820520608,
            8663915743 / 2820520608,
            -12715105075 / 11282082432,
        ],
        [0, 0, 0, 0],
        [
            0,
            131558114200 / 32700410799,
            -68118460800 / 10900136933,
            87487479700 / 32700410799,
        ],
        [
            0,
            -1754552775 / 470086768,
            14199869525 / 1410260304,
            -10690763975 / 1880347072,
        ],
        [
            0,
            127303824393 / 49829197408,
            -318862633887 / 49829197408,
            701980252875 / 199316789632,
        ],
        [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)
_E_ARRAY = np.array(_E)
_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0
_EXPONENT = -1.0 / 5.0


def _combine(
    y: State, h: float, stages: tuple[State, ...], weights: Sequence[float]
) -> State:
    """``y + h * sum(w_j k_j)``, component by component, on floats."""
    s0 = s1 = s2 = s3 = 0.0
    for k, w in zip(stages, weights, strict=False):
        s0 += k[0] * w
        s1 += k[1] * w
        s2 += k[2] * w
        s3 += k[3] * w
    return (y[0] + s0 * h, y[1] + s1 * h, y[2] + s2 * h, y[3] + s3 * h)


def _rms(values: Sequence[float]) -> float:
    return math.sqrt(sum(v * v for v in values) / len(values))


class DopriSolution:
    """Accepted steps and the dense output between them.

    Attributes:
        times: Step start times, then the final time [s].
        rhs_evaluations: Right-hand-side evaluations used.
    """

    def __init__(self) -> None:
        self.times: list[float] = []
        self._steps: list[tuple[float, float, np.ndarray, np.ndarray]] = []
        self.rhs_evaluations = 0

    def add(self, t: float, h: float, y: State, stages: list[State]) -> None:
        """Keep one accepted step (its start, size, state and stages)."""
        self.times.append(t)
        q = np.array(stages).T @ _P  # (4, 4): the interpolant's coefficients
        self._steps.append((t, h, np.array(y), q))

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """The state at t (a float) or at each of several times (shape (4, n))."""
        if np.ndim(t) == 0:
            return self._one(float(t))
        return np.column_stack([self._one(float(s)) for s in t])  # type: ignore[union-attr]

    def _one(self, t: float) -> np.ndarray:
        k = min(max(bisect.bisect_right(self.times, t) - 1, 0), len(self._steps) - 1)
        t_old, h, y_old, q = self._steps[k]
        x = (t - t_old) / h
        powers = np.cumprod(np.full(4, x))
        return y_old + h * (q @ powers)


def dopri5(
    rhs: Rhs, t0: float, t1: float, y0: Sequence[float], rtol: float, atol: float
) -> DopriSolution:
    """Integrate ``y' = rhs(t, *y)`` from t0 to t1 as scipy's RK45 does.

    Args:
        rhs: ``(t, y0, y1, y2, y3) -> (y0', y1', y2', y3')`` on floats.
        t0: Start time [s].
        t1: End time [s], > t0.
        y0: Initial state (4 numbers).
        rtol: Relative tolerance.
        atol: Absolute tolerance.

    Returns:
        The solution with its dense output.
    """
    solution = DopriSolution()
    y: State = tuple(float(v) for v in y0)  # type: ignore[assignment]
    f = rhs(t0, *y)
    evaluations = 1
    # Initial step (scipy's select_initial_step, order 4 + 1 = 5).
    scale = [atol + abs(v) * rtol for v in y]
    d0 = _rms([v / s for v, s in zip(y, scale, strict=True)])
    d1 = _rms([v / s for v, s in zip(f, scale, strict=True)])
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, t1 - t0)
    y1 = [v + h0 * d for v, d in zip(y, f, strict=True)]
    f1 = rhs(t0 + h0, *y1)
    evaluations += 1
    d2 = _rms([(a - b) / s for a, b, s in zip(f1, f, scale, strict=True)]) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1 / 5)
    h_abs = min(100 * h0, h1, t1 - t0)
    t = t0
    while t < t1:
        min_step = 10 * abs(math.nextafter(t, math.inf) - t)
        h_abs = max(h_abs, min_step)
        rejected = False
        while True:
            if h_abs < min_step:
                raise RuntimeError(f"step size too small at t = {t}")
            t_new = min(t + h_abs, t1)
            h = t_new - t
            h_abs = abs(h)
            k1 = f
            k2 = rhs(t + _C[1] * h, *_combine(y, h, (k1,), _A[1]))
            k3 = rhs(t + _C[2] * h, *_combine(y, h, (k1, k2), _A[2]))
            k4 = rhs(t + _C[3] * h, *_combine(y, h, (k1, k2, k3), _A[3]))
            k5 = rhs(t + _C[4] * h, *_combine(y, h, (k1, k2, k3, k4), _A[4]))
            k6 = rhs(t + _C[5] * h, *_combine(y, h, (k1, k2, k3, k4, k5), _A[5]))
            y_new = _combine(y, h, (k1, k2, k3, k4, k5, k6), _B)
            f_new = rhs(t + h, *y_new)
            stages = [k1, k2, k3, k4, k5, k6, f_new]
            evaluations += 6
            # The error estimate cancels to ~1e-7 of the stages: computed by
            # numpy's dot, as scipy's is.
            scale_new = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
            error = float(
                np.linalg.norm(np.dot(np.array(stages).T, _E_ARRAY) * h / scale_new)
                / 2.0
            )
            if error < 1:
                factor = (
                    _MAX_FACTOR
                    if error == 0
                    else min(_MAX_FACTOR, _SAFETY * error**_EXPONENT)
                )
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(_MIN_FACTOR, _SAFETY * error**_EXPONENT)
            rejected = True
        solution.add(t, h, y, stages)
        t, y, f = t_new, y_new, f_new
    solution.times.append(t1)
    solution.rhs_evaluations = evaluations
    return solution
