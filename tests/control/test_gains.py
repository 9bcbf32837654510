"""Gains: Table 3 reproduced by computation, and the claims of Section 4.2."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.polynomial import Polynomial
from scipy.integrate import quad, solve_ivp
from scipy.linalg import solve_continuous_are
from scipy.optimize import brentq, minimize_scalar

from mobile_pointer.control import (
    FiniteHorizonGains,
    GainWeights,
    critically_damped_cost,
    critically_damped_cost_derivative,
    critically_damped_gains,
    riccati_gains,
)

# Table 3 as printed: (K_p, K_v).
TABLE_3_OPTIMAL = {
    "pan": (58.93047120, 15.35323695),
    "tilt": (39.36845645, 12.54885755),
}
TABLE_3_RICCATI = {
    "pan": (346.4101615, 103.4060942),
    "tilt": (282.8427125, 102.7895200),
}
# Eq. 28 numerators and Table 2 tolerances; e_rate_max = 0.01 rad/s is not
# printed: the Riccati columns imply it (test below).
POSITION_WEIGHT = {"pan": 3.0, "tilt": 2.0}
E_MAX, E_RATE_MAX, HORIZON = 0.005, 0.01, 1.0


def _weights(joint):
    return GainWeights.from_tolerances(E_MAX, E_RATE_MAX, POSITION_WEIGHT[joint])


def _significant_digits(value, reference):
    return -math.log10(abs(value - reference) / abs(reference))


def _pd_cost(weights, kp, kv, e0=math.pi, de0=0.0):
    """J of Eq. 23 for any PD pair: e'' = -K_v e' - K_p e integrated with
    the cost as a third state (no assumption on the damping)."""

    def rhs(_, x):
        u = -kp * x[0] - kv * x[1]
        return [
            x[1],
            u,
            weights.q_position * x[0] ** 2
            + weights.q_rate * x[1] ** 2
            + weights.r_input * u * u,
        ]

    solution = solve_ivp(
        rhs, (0.0, HORIZON), [e0, de0, 0.0], method="DOP853", rtol=1e-13, atol=1e-12
    )
    assert solution.success
    return solution.y[2, -1]


def _own_optimal_kv(weights, e0, de0):
    """K_v = 2 lam minimising J on the critically damped family, written here
    independently of the package: e = (e0 + (de0 + lam e0) t) exp(-lam t)
    (Eq. 26), u = -2 lam e' - lam^2 e, the integrand (A + B t + C t^2)
    exp(-2 lam t) with A, B, C polynomials in lam, the moments
    int_0^T t^n exp(-2 lam t) dt = n!/(2 lam)^(n+1) (1 - exp(-x) sum_k<=n x^k/k!),
    x = 2 lam T, and dJ/dlam = 0 solved by bisection."""
    lam = Polynomial([0.0, 1.0])
    p0, p1 = Polynomial([e0]), de0 + lam * e0  # e
    d0, d1 = p1 - lam * p0, -lam * p1  # e'
    u0, u1 = -2 * lam * d0 - lam**2 * p0, -2 * lam * d1 - lam**2 * p1  # e''
    q1, q2, r = weights.q_position, weights.q_rate, weights.r_input
    a = q1 * p0**2 + q2 * d0**2 + r * u0**2
    b = 2 * (q1 * p0 * p1 + q2 * d0 * d1 + r * u0 * u1)
    c = q1 * p1**2 + q2 * d1**2 + r * u1**2

    def moments(x_lam):
        x = 2 * x_lam * HORIZON
        return [
            math.factorial(n)
            / (2 * x_lam) ** (n + 1)
            * (1 - math.exp(-x) * sum(x**k / math.factorial(k) for k in range(n + 1)))
            for n in range(4)
        ]

    def dj(x_lam):
        i = moments(x_lam)
        return (
            a.deriv()(x_lam) * i[0]
            + b.deriv()(x_lam) * i[1]
            + c.deriv()(x_lam) * i[2]
            - 2 * (a(x_lam) * i[1] + b(x_lam) * i[2] + c(x_lam) * i[3])
        )

    root = brentq(dj, 3.0, 15.0, xtol=1e-300, rtol=4 * np.finfo(float).eps)
    return 2 * root


@pytest.mark.parametrize("joint", ["pan", "tilt"])
def test_optimal_gains_reproduce_table_3(joint):
    """>= 8 significant digits, e_0 = pi ("pointing in opposition"), at rest."""
    gains = critically_damped_gains(_weights(joint), HORIZON, math.pi, 0.0)
    kp, kv = TABLE_3_OPTIMAL[joint]
    assert _significant_digits(gains.kp, kp) >= 8.5
    assert _significant_digits(gains.kv, kv) >= 8.5


@pytest.mark.parametrize("joint", ["pan", "tilt"])
def test_riccati_gains_reproduce_table_3(joint):
    gains = riccati_gains(_weights(joint))
    kp, kv = TABLE_3_RICCATI[joint]
    assert _significant_digits(gains.kp, kp) >= 9.5
    assert _significant_digits(gains.kv, kv) >= 9.5


@pytest.mark.parametrize("joint", ["pan", "tilt"])
def test_riccati_matches_the_closed_form(joint):
    w = _weights(joint)
    gains = riccati_gains(w)
    assert gains.kp == pytest.approx(math.sqrt(w.q_position / w.r_input), rel=1e-13)
    assert gains.kv == pytest.approx(
        math.sqrt((w.q_rate + 2 * math.sqrt(w.q_position * w.r_input)) / w.r_input),
        rel=1e-13,
    )


def test_table_3_riccati_columns_imply_the_unstated_rate_tolerance():
    """K_v^2 - 2 K_p = q_2 = 1 / e_rate_max^2 for both joints."""
    for kp, kv in TABLE_3_RICCATI.values():
        assert 1.0 / math.sqrt(kv**2 - 2 * kp) == pytest.approx(E_RATE_MAX, rel=1e-7)


@pytest.mark.parametrize(("e0", "de0"), [(math.pi, 0.0), (0.7, -2.0), (-0.2, 3.0)])
def test_cost_closed_form_matches_quadrature(e0, de0):
    w = _weights("pan")
    for lam in (0.5, 7.68, 40.0):
        kv, kp = 2 * lam, lam * lam

        def integrand(t, lam=lam, kv=kv, kp=kp):
            e = (e0 + (de0 + lam * e0) * t) * math.exp(-lam * t)  # Eq. 26
            de = (de0 - lam * (de0 + lam * e0) * t) * math.exp(-lam * t)
            u = -kv * de - kp * e
            return w.q_position * e * e + w.q_rate * de * de + w.r_input * u * u

        reference, _ = quad(integrand, 0.0, HORIZON, epsabs=0, epsrel=1e-13, limit=200)
        assert critically_damped_cost(lam, w, HORIZON, e0, de0) == pytest.approx(
            reference, rel=1e-11
        )


def test_eq_26_solves_eq_24_with_critical_damping():
    lam, e0, de0 = 5.0, 0.4, -1.3
    solution = solve_ivp(
        lambda t, x: [x[1], -2 * lam * x[1] - lam**2 * x[0]],
        (0, 2),
        [e0, de0],
        rtol=1e-12,
        atol=1e-14,
        dense_output=True,
    )
    for t in np.linspace(0, 2, 11):
        assert solution.sol(t)[0] == pytest.approx(
            (e0 + (de0 + lam * e0) * t) * math.exp(-lam * t), abs=1e-10
        )


def test_cost_derivative_matches_finite_differences():
    w = _weights("tilt")
    for lam, e0, de0 in ((3.0, 1.0, 0.0), (6.27, math.pi, 0.5), (20.0, -0.3, 2.0)):
        h = 1e-5 * lam
        fd = (
            critically_damped_cost(lam + h, w, HORIZON, e0, de0)
            - critically_damped_cost(lam - h, w, HORIZON, e0, de0)
        ) / (2 * h)
        exact = critically_damped_cost_derivative(lam, w, HORIZON, e0, de0)
        assert exact == pytest.approx(fd, rel=1e-6)


def test_optimum_is_a_minimum_and_beats_its_neighbours():
    w = _weights("pan")
    gains = critically_damped_gains(w, HORIZON, math.pi)
    lam = gains.kv / 2
    best = critically_damped_cost(lam, w, HORIZON, math.pi)
    for factor in (0.9, 0.99, 1.01, 1.1):
        assert critically_damped_cost(lam * factor, w, HORIZON, math.pi) > best


def test_cost_is_not_quadratic_in_the_gains():
    """Section 4.2 says J is quadratic in the gains. It grows like K_v^3 (and
    like K_p^1.5): doubling large gains multiplies J by 8, not 4."""
    w = _weights("pan")
    for lam in (1e5, 1e6):
        ratio = critically_damped_cost(
            2 * lam, w, HORIZON, 1.0
        ) / critically_damped_cost(lam, w, HORIZON, 1.0)
        assert ratio == pytest.approx(8.0, rel=2e-3)
    # And a quadratic through three points mispredicts a fourth.
    lams = np.array([4.0, 7.0, 10.0])
    values = [critically_damped_cost(x, w, HORIZON, 1.0) for x in lams]
    fit = np.polyfit(2 * lams, values, 2)
    predicted = np.polyval(fit, 2 * 14.0)
    assert abs(predicted / critically_damped_cost(14.0, w, HORIZON, 1.0) - 1) > 0.05


def test_optimal_gains_do_not_depend_on_the_initial_error_at_rest():
    w = _weights("pan")
    reference = critically_damped_gains(w, HORIZON, math.pi)
    for e0 in (1e-3, 0.785, -2.0, 10.0):
        assert critically_damped_gains(w, HORIZON, e0).kv == pytest.approx(
            reference.kv, rel=1e-13
        )
    # With an initial error rate they do (the paper's "sensitivity analysis"):
    # K_v grows by 0.15254479841756..., from the test's own closed form.
    moving = critically_damped_gains(w, HORIZON, math.pi, de0=0.1 * math.pi)
    expected = _own_optimal_kv(w, math.pi, 0.1 * math.pi) - _own_optimal_kv(
        w, math.pi, 0.0
    )
    assert expected == pytest.approx(0.1525447984, abs=1e-10)
    assert moving.kv - reference.kv == pytest.approx(expected, abs=1e-12)
    assert reference.kv == pytest.approx(_own_optimal_kv(w, math.pi, 0.0), rel=1e-14)


@pytest.mark.parametrize("joint", ["pan", "tilt"])
def test_optimal_gains_are_critically_damped_by_their_cost(joint):
    """Eq. 25 seen through J: the cost of the returned pair, integrated as a
    general PD loop, is the critically damped closed form (a pair with K_p
    off by 1e-8 would move it by 1e-9, 1000 times the tolerance), and the
    best lam on the family, found by a minimiser on that general cost, is
    the returned one."""
    w = _weights(joint)
    gains = critically_damped_gains(w, HORIZON, math.pi)
    lam = gains.kv / 2
    cost = _pd_cost(w, gains.kp, gains.kv)
    assert cost == pytest.approx(
        critically_damped_cost(lam, w, HORIZON, math.pi), rel=1e-12
    )
    off_family = _pd_cost(w, gains.kp * (1 + 1e-8), gains.kv)
    assert abs(off_family / cost - 1) > 1e-10
    best = minimize_scalar(
        lambda x: _pd_cost(w, x * x, 2 * x),
        bracket=(0.7 * lam, lam, 1.3 * lam),
        tol=1e-10,
    )
    assert best.x == pytest.approx(lam, rel=1e-7)


def test_critical_damping_is_a_restriction_not_the_pd_optimum():
    """Over all PD pairs J is not smallest on the critically damped family:
    keeping K_v and lowering K_p by 10 % (an overdamped pair) costs 0.5 %
    less. Eq. 25 is the paper's design choice, not a property of Eq. 23."""
    w = _weights("pan")
    gains = critically_damped_gains(w, HORIZON, math.pi)
    cost = _pd_cost(w, gains.kp, gains.kv)
    assert _pd_cost(w, 0.9 * gains.kp, gains.kv) < (1 - 0.004) * cost


def test_finite_horizon_gains_solve_the_riccati_differential_equation():
    w = _weights("pan")
    finite = FiniteHorizonGains(w, HORIZON)
    q, r = w.matrices()
    a = np.array([[0.0, 1.0], [0.0, 0.0]])
    b = np.array([[0.0], [1.0]])
    h = 1e-6
    for t in (0.1, 0.5, 0.9, 0.99):
        p = finite.riccati(t)
        dp = (finite.riccati(t + h) - finite.riccati(t - h)) / (2 * h)
        residual = dp + a.T @ p + p @ a - p @ b @ np.linalg.solve(r, b.T) @ p + q
        assert np.abs(residual).max() < 1e-6 * np.abs(q).max()
    assert finite.at(HORIZON).kp == 0.0 and finite.at(HORIZON).kv == 0.0
    # A long horizon approaches the algebraic solution at its start.
    long = FiniteHorizonGains(w, 20.0)
    p_inf = solve_continuous_are(a, b, q, r)
    np.testing.assert_allclose(long.riccati(0.0), p_inf, rtol=1e-8)


def test_finite_horizon_gains_are_optimal_for_every_initial_condition():
    """Section 4.2 says finite-horizon gains depend on the initial conditions.
    One schedule K(t), computed without them, attains the optimal cost
    x0^T P(0) x0 from every x0."""
    w = _weights("tilt")
    finite = FiniteHorizonGains(w, HORIZON)

    def closed_loop(t, x):
        g = finite.at(t)
        u = -g.kp * x[0] - g.kv * x[1]
        cost = w.q_position * x[0] ** 2 + w.q_rate * x[1] ** 2 + w.r_input * u * u
        return [x[1], u, cost]

    for x0 in ([math.pi, 0.0], [0.1, -2.0], [-0.5, 1.0]):
        sol = solve_ivp(
            closed_loop,
            (0, HORIZON),
            [*x0, 0.0],
            method="DOP853",
            rtol=1e-11,
            atol=1e-12,
        )
        optimal = np.array(x0) @ finite.riccati(0.0) @ np.array(x0)
        assert sol.y[2, -1] == pytest.approx(optimal, rel=1e-6)


def test_bad_weights_and_horizons_are_named():
    from mobile_pointer.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="e_max = 0"):
        GainWeights.from_tolerances(0.0, 0.01)
    with pytest.raises(InvalidInputError, match="horizon = -1"):
        critically_damped_gains(_weights("pan"), -1.0, 1.0)
    with pytest.raises(InvalidInputError, match="not both zero"):
        critically_damped_gains(_weights("pan"), 1.0, 0.0, 0.0)
    with pytest.raises(InvalidInputError, match="q_rate = nan"):
        GainWeights(1.0, math.nan, 1.0)


def test_an_unknown_law_is_refused_by_the_public_api(robot):
    """A typo used to become pd_gravity; now it names the law and the choices."""
    import mobile_pointer as mp
    from mobile_pointer.control import CONTROL_LAWS, controller_for_law
    from mobile_pointer.scenario import design_gains

    schedule = design_gains(mp.load_scenario(), "optimal")
    with pytest.raises(mp.InvalidInputError) as info:
        controller_for_law("pd_gravty", mp.arm_dynamics(robot), schedule)
    assert info.value.name == "law"
    assert all(law in info.value.valid for law in CONTROL_LAWS)
