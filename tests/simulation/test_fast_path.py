"""simulation.method = "RK45-fast": the same Dormand-Prince on a fused loop,
against scipy's solve_ivp RK45 on the reference loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import mobile_pointer as mp
from mobile_pointer.simulation.dopri import dopri5


def test_dopri5_takes_scipys_steps_on_a_linear_system():
    """A damped oscillator: the same evaluations, the analytic solution."""

    def rhs(t, x, y, vx, vy):
        return vx, vy, -4.0 * x - 0.4 * vx, -9.0 * y - 0.2 * vy

    y0 = [1.0, -0.5, 0.0, 2.0]
    ours = dopri5(rhs, 0.0, 10.0, y0, 1e-8, 1e-10)
    theirs = solve_ivp(
        lambda t, s: rhs(t, *s),
        (0.0, 10.0),
        y0,
        rtol=1e-8,
        atol=1e-10,
        dense_output=True,
    )
    assert ours.rhs_evaluations == theirs.nfev
    assert len(ours.times) == len(theirs.t)
    times = np.linspace(0.0, 10.0, 501)
    np.testing.assert_allclose(ours(times), theirs.sol(times), rtol=0, atol=1e-12)
    # x'' + 0.4 x' + 4 x = 0 from x = 1, x' = 0.
    w = math.sqrt(4.0 - 0.04)
    exact = np.exp(-0.2 * times) * (np.cos(w * times) + 0.2 / w * np.sin(w * times))
    np.testing.assert_allclose(ours(times)[0], exact, atol=1e-7)


@pytest.mark.parametrize("gains", ["optimal", "riccati"])
def test_the_fast_path_gives_the_reference_trajectory(robot, gains):
    runs = {}
    for method in ("RK45", "RK45-fast"):
        scenario = mp.load_scenario({"simulation": {"method": method}})
        runs[method] = mp.simulate(robot, scenario, gains)
    reference, fast = runs["RK45"], runs["RK45-fast"]
    assert fast.rhs_evaluations == reference.rhs_evaluations
    # Steps agree to the error estimate's rounding; the trajectories to well
    # within the integration tolerance (rtol 1e-7): measured 4.5e-9 rad.
    for column in ("pan", "tilt"):
        difference = np.max(np.abs(fast.columns[column] - reference.columns[column]))
        assert difference < 2e-8, column
    for joint in ("pan", "tilt"):
        assert getattr(fast.error_at_tf, joint) == pytest.approx(
            getattr(reference.error_at_tf, joint), abs=2e-8
        )


def test_the_fast_path_refuses_what_it_does_not_cover(robot):
    scenario = mp.load_scenario(
        {"simulation": {"method": "RK45-fast"}, "actuators": {"limits": "urdf"}}
    )
    with pytest.raises(mp.ScenarioError) as info:
        mp.simulate(robot, scenario)
    assert info.value.name == "simulation.method"
    assert "'RK45'" in str(info.value)
