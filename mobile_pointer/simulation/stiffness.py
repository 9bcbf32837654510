"""Stiff loops found before they run: RK45's cost from the fastest pole.

After feedback linearisation each error obeys ``e'' + K_v e' + K_p e = 0``
(Eq. 22), whose fastest pole s bounds an explicit Runge-Kutta step to about
``RK45_STABILITY / |s|``: a run estimated past ``MAX_RHS_EVALUATIONS``
right-hand sides is refused before it starts (``simulation.method``), or
run on Radau by ``"auto"``. Accuracy sets a floor of its own
(:func:`rk45_evaluations`), which ``"auto"`` weighs too.
"""

from __future__ import annotations

import math

from ..control import FiniteHorizonGains, GainSchedule, fastest_pole

__all__ = ["RK45_STABILITY", "rk45_estimate", "rk45_evaluations"]

#: |h s| at which Dormand-Prince 5(4) stops being stable on the negative
#: real axis (Hairer & Wanner, Solving ODEs II, Fig. IV.2.1: about 3.3).
RK45_STABILITY = 3.3
#: Right-hand sides per simulated second that accuracy alone takes at rtol
#: 1e-7 (the paper run: 1904 in 10 s; routes that keep turning take up to
#: 246), and their growth as rtol falls: a fifth-order method's steps scale
#: as rtol^(-1/5) (benchmarks/README.md: 878 at rtol 1e-5, 6932 at 1e-10).
ACCURACY_EVALUATIONS = 190.0
ACCURACY_ORDER = 5.0


def rk45_estimate(schedule: GainSchedule, duration: float) -> tuple[float, int]:
    """The fastest pole of the error dynamics, and RK45's cost from it.

    Args:
        schedule: Both joints' gains (finite-horizon ones count with their
            infinite-horizon limit, the largest they reach).
        duration: Simulated time [s].

    Returns:
        ``(|s| [1/s], right-hand sides)``: 6 per step (FSAL) of at most
        ``RK45_STABILITY / |s|``; accuracy may need more, never fewer.
    """
    poles = [
        fastest_pole(g.steady if isinstance(g, FiniteHorizonGains) else g)
        for g in (schedule.pan, schedule.tilt)
    ]
    pole = max(poles)
    return pole, math.ceil(6.0 * duration * pole / RK45_STABILITY)


def rk45_evaluations(schedule: GainSchedule, duration: float, rtol: float) -> int:
    """RK45's right-hand sides for a run: what stability or accuracy needs.

    Args:
        schedule: Both joints' gains.
        duration: Simulated time [s].
        rtol: The integrator's relative tolerance.

    Returns:
        The larger of :func:`rk45_estimate`'s and ``ACCURACY_EVALUATIONS``
        per second scaled to ``rtol``: a floor (the paper's Riccati run,
        near the stability limit, takes 5708 where this says 1900).
    """
    accuracy = ACCURACY_EVALUATIONS * duration * (1e-7 / rtol) ** (1 / ACCURACY_ORDER)
    return max(rk45_estimate(schedule, duration)[1], math.ceil(accuracy))
