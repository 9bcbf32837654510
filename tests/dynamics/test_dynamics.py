"""Arm dynamics: Pinocchio CRBA/RNEA against the hand-derived Eqs. 14-17."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from support.arm import arm_matrices
from support.states import random_states

import mobile_pointer as mp
from mobile_pointer.dynamics import PrescribedPlatformPlant
from mobile_pointer.motion import path_state_from_world, validate_state
from mobile_pointer.robot import to_pinocchio


def test_pinocchio_and_hand_derived_agree(robot):
    """1500 seeded states, fast platforms included. Measured worst: 4.4e-16
    (M, relative to its largest entry) and 2.8e-14 (h, relative to 1 + its
    largest entry); tested with a 10x margin."""
    rng = np.random.default_rng(2024)
    worst_m = worst_h = 0.0
    for q, v, a in random_states(rng, 1500):
        m_pin, h_pin = arm_matrices(robot, q, v, a)
        m_hand, h_hand = arm_matrices(robot, q, v, a, method="analytic")
        worst_m = max(worst_m, np.abs(m_pin - m_hand).max() / np.abs(m_pin).max())
        worst_h = max(worst_h, np.abs(h_pin - h_hand).max() / (1 + np.abs(h_pin).max()))
    assert worst_m < 5e-15
    assert worst_h < 3e-13


def test_crba_mass_matrix_is_symmetric_positive_definite(robot):
    """On Pinocchio's raw CRBA output (all five joints), both triangles: the
    lower one is really filled (platform-arm couplings are not zero), equal
    to the upper one, and the matrix is positive definite. The arm block
    read by the package is the lower triangle's too."""
    import pinocchio as pin

    data = robot.model.createData()
    rng = np.random.default_rng(7)
    for q, v, a in random_states(rng, 300):
        mass = pin.crba(robot.model, data, to_pinocchio(q)).copy()
        lower, upper = np.tril(mass, -1), np.triu(mass, 1)
        assert np.abs(lower).max() > 0.05
        np.testing.assert_allclose(lower, upper.T, rtol=0, atol=1e-15)
        assert np.all(np.linalg.eigvalsh(mass) > 0.0)
        m, _ = arm_matrices(robot, q, v, a)
        np.testing.assert_array_equal(m, mass[3:, 3:].T)


def test_no_pan_tilt_inertial_coupling_as_eq_15_says(robot, params):
    """Symmetric cross-section: M_M is diagonal (Eq. 15), in Pinocchio's CRBA
    as well as in the hand-derived model."""
    rng = np.random.default_rng(8)
    for q, v, a in random_states(rng, 200):
        m_pin, _ = arm_matrices(robot, q, v, a)
        m_hand, _ = arm_matrices(robot, q, v, a, method="analytic")
        assert abs(m_pin[0, 1]) < 1e-15 * abs(m_pin[0, 0])
        np.testing.assert_allclose(m_hand, m_pin, atol=1e-15)


def test_torque_through_forward_dynamics_returns_the_acceleration(robot):
    """tau = M a + h, fed to ABA with the platform prescribed, gives a back."""
    plant = PrescribedPlatformPlant(robot.model)
    rng = np.random.default_rng(11)
    for q, v, a in random_states(rng, 300):
        arm_acc = rng.uniform(-50, 50, 2)
        m, h = arm_matrices(robot, q, v, a)
        tau = m @ arm_acc + h
        recovered = plant.arm_acceleration(q, v, a, tau)
        np.testing.assert_allclose(
            recovered, arm_acc, rtol=1e-10, atol=1e-10 * (1 + np.abs(arm_acc).max())
        )


@pytest.mark.parametrize("method", ["pinocchio", "analytic"])
def test_energy_is_conserved_without_torque_on_a_still_platform(robot, params, method):
    """tau = 0, platform at rest: kinetic + potential energy stays constant.

    A sign error in any velocity term of h_M breaks this.
    """
    platform_acc = np.zeros(3)
    x0 = np.array([0.3, 1.2, 3.0, -2.0])  # pan, tilt, pan_rate, tilt_rate

    def rhs(_, state):
        q = np.array([0.0, 0.0, 0.4, state[0], state[1]])
        v = np.array([0.0, 0.0, 0.0, state[2], state[3]])
        m, h = arm_matrices(robot, q, v, platform_acc, method=method)
        return np.concatenate([state[2:], np.linalg.solve(m, -h)])

    def energy(state):
        q = np.array([0.0, 0.0, 0.4, state[0], state[1]])
        v = np.array([0.0, 0.0, 0.0, state[2], state[3]])
        m, _ = arm_matrices(robot, q, v, platform_acc, method=method)
        kinetic = 0.5 * state[2:] @ m @ state[2:]
        potential = (
            params.arm_mass
            * params.gravity
            * params.arm_com_distance
            * (math.sin(state[1]))
        )
        return kinetic + potential

    solution = solve_ivp(
        rhs, (0.0, 3.0), x0, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True
    )
    assert solution.success
    energies = [energy(solution.sol(t)) for t in np.linspace(0.0, 3.0, 61)]
    swing = max(energies) - min(energies)
    assert swing <= 1e-8 * abs(energies[0])
    # The motion is not trivial: the tilt swings through a wide arc.
    assert np.ptp(solution.sol(np.linspace(0, 3, 61))[1]) > 1.0


def test_kinetic_energy_from_terms_matches_pinocchio(robot, params):
    """1/2 v_arm^T M_M v_arm + (the rest) = Pinocchio's kinetic energy, with
    the platform still: a check of M_M that does not use CRBA."""
    import pinocchio as pin

    rng = np.random.default_rng(3)
    for q, v, _ in random_states(rng, 100):
        v = v.copy()
        v[:3] = 0.0
        m, _ = arm_matrices(robot, q, v, np.zeros(3), method="analytic")
        kinetic = pin.computeKineticEnergy(robot.model, robot.data, to_pinocchio(q), v)
        assert 0.5 * v[3:] @ m @ v[3:] == pytest.approx(kinetic, rel=1e-12)


def test_side_slip_is_refused_by_the_hand_model(robot):
    q = np.array([0.0, 0.0, 0.0, 0.1, 0.2])
    sliding = np.array([1.0, 0.2, 0.0, 0.0, 0.0])  # heading 0, moving +y too
    with pytest.raises(mp.NonholonomicConstraintError, match="lateral speed 0.2"):
        arm_matrices(robot, q, sliding, np.zeros(3), method="analytic")
    turning = np.array([1.0, 0.0, 0.5, 0.0, 0.0])
    wrong_acc = np.array([0.0, 0.0, 0.0])  # should be speed*yaw_rate = 0.5 sideways
    with pytest.raises(
        mp.NonholonomicConstraintError, match="speed \\* yaw_rate = 0.5"
    ):
        arm_matrices(robot, q, turning, wrong_acc, method="analytic")
    # Pinocchio needs no constraint. Sliding at a constant velocity without
    # turning is an inertial frame: the arm's M and h are those at rest.
    m_slide, h_slide = arm_matrices(robot, q, sliding, np.zeros(3))
    m_rest, h_rest = arm_matrices(robot, q, np.zeros(5), np.zeros(3))
    np.testing.assert_allclose(m_slide, m_rest, rtol=0, atol=1e-15)
    np.testing.assert_allclose(h_slide, h_rest, rtol=0, atol=1e-14)
    assert abs(h_rest[1]) > 1.0  # gravity on the tilt: a real bias to compare


def test_path_state_conversion_round_trip():
    heading, speed, yaw_rate, acc = 0.9, 1.5, -0.4, 0.3
    c, s = math.cos(heading), math.sin(heading)
    q = np.array([1.0, 2.0, heading, 0.1, 0.2])
    v = np.array([speed * c, speed * s, yaw_rate, 0.3, 0.4])
    a = np.array([acc * c - speed * yaw_rate * s, acc * s + speed * yaw_rate * c, 0.7])
    state = path_state_from_world(q, v, a)
    assert state.speed == pytest.approx(speed, abs=1e-15)
    assert state.acceleration == pytest.approx(acc, abs=1e-15)
    # The fields copied across must land in the right places.
    assert (state.heading, state.yaw_rate, state.yaw_acceleration) == (
        heading,
        yaw_rate,
        0.7,
    )
    assert (state.pan, state.tilt, state.pan_rate, state.tilt_rate) == (
        0.1,
        0.2,
        0.3,
        0.4,
    )
    # Reversing: a negative speed is a platform backing up, not a heading flip.
    backwards = path_state_from_world(q, -v, a)
    assert backwards.speed == pytest.approx(-speed, abs=1e-15)
    assert backwards.heading == heading


@pytest.mark.parametrize(
    ("q", "v", "a", "match"),
    [
        (np.zeros(4), np.zeros(5), np.zeros(3), r"q = .*shape \(5,\)"),
        (
            np.zeros(5),
            np.zeros(5),
            np.zeros(2),
            r"platform_acceleration = .*shape \(3,\)",
        ),
        (np.array([0, 0, 0, math.nan, 0]), np.zeros(5), np.zeros(3), "q = .*finite"),
        (np.zeros(5), np.array([0, 0, math.inf, 0, 0]), np.zeros(3), "v = .*finite"),
    ],
)
def test_bad_states_are_named(q, v, a, match):
    with pytest.raises(mp.InvalidInputError, match=match):
        validate_state(q, v, a)


def test_unknown_method_lists_the_choices(robot):
    with pytest.raises(mp.InvalidInputError, match="pinocchio.*analytic"):
        mp.arm_dynamics(robot, "symbolic")
