"""Finite-horizon Riccati gains continue with the infinite-horizon ones after t_f."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.control import FiniteHorizonGains, GainWeights
from mobile_pointer.scenario import resolve_scenario


def _closed_form(w: GainWeights) -> tuple[float, float]:
    """Infinite-horizon LQR of e'' = w, in closed form (not the CARE solver)."""
    q1, q2, r = w.q_position, w.q_rate, w.r_input
    return math.sqrt(q1 / r), math.sqrt((q2 + 2.0 * math.sqrt(q1 * r)) / r)


@pytest.mark.parametrize("weights", [(3.0, 1.0, 1.0), (2.0, 1.0, 1.0), (1.0, 5.0, 0.1)])
def test_gains_after_the_horizon_are_the_infinite_horizon_ones(weights):
    w = GainWeights.from_tolerances(0.005, 0.01, *weights)
    finite = FiniteHorizonGains(w, 1.0)
    kp, kv = _closed_form(w)
    for t in (1.0 + 1e-9, 1.5, 10.0, 3600.0):
        g = finite.at(t)
        assert g.kp == pytest.approx(kp, rel=1e-9)
        assert g.kv == pytest.approx(kv, rel=1e-9)
    # Up to t_f the schedule is the Riccati equation's: zero at t_f itself,
    # and growing towards the infinite-horizon gains going back in time.
    assert finite.at(1.0).kp == 0.0
    before = [finite.at(t).kv for t in np.linspace(0.0, 1.0, 11)]
    assert all(a >= b for a, b in itertools.pairwise(before))
    assert before[0] < kv


def test_finite_horizon_run_keeps_pointing_after_the_horizon(robot):
    """With zero gains after t_f the error drifted off (up to 1.85 rad in
    random runs); with the continuation it stays under E_max to the end."""
    scenario = resolve_scenario({"simulation": {"duration": 4.0, "output_rate": 20}})
    run = mp.simulate(robot, scenario, gains="riccati_finite")
    t = run.columns["t"]
    late = t > 2.0
    e_max = scenario.gains.pan.e_max
    assert np.abs(run.columns["pan_error"][late]).max() < e_max
    assert np.abs(run.columns["tilt_error"][late]).max() < e_max
