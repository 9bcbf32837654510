"""Stiff loops found before they run: RK45's cost from the fastest pole.

After feedback linearisation each error obeys ``e'' + K_v e' + K_p e = 0``
(Eq. 22), whose fastest pole s bounds an explicit Runge-Kutta step to about
``RK45_STABILITY / |s|``: a run estimated past ``MAX_RHS_EVALUATIONS``
right-hand sides is refused before it starts (``simulation.method``).
"""

from __future__ import annotations

import math

from ..control import FiniteHorizonGains, GainSchedule, fastest_pole

__all__ = ["RK45_STABILITY", "rk45_estimate"]

#: |h s| at which Dormand-Prince 5(4) stops being stable on the negative
#: real axis (Hairer & Wanner, Solving ODEs II, Fig. IV.2.1: about 3.3).
RK45_STABILITY = 3.3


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
