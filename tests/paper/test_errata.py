"""Evidence for docs/errata.md: the paper's Eqs. 4-17 against the mechanics.

Each test shows one discrepancy (printed form vs correct form, the correct
one confirmed by Pinocchio), or confirms an equation that is right.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest
from support.arm import arm_matrices

import mobile_pointer as mp
from mobile_pointer.dynamics import PinocchioArmDynamics, hand_derived_terms
from mobile_pointer.motion import PathState, world_state_from_path
from mobile_pointer.paper.dh import WORLD_FROM_DH_BASE, dh_table, dh_transform
from mobile_pointer.paper.printed import printed_arm_terms, printed_kinetic_energy
from mobile_pointer.robot import to_pinocchio

TARGET = (100.0, 100.0, 10.0)  # Table 2


def _random_path_states(count, seed):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield PathState(
            *rng.uniform(-math.pi, math.pi, 2),
            rng.uniform(-0.5, 1.5),
            *rng.uniform(-5, 5, 6),
        )


def _pinocchio(robot, state):
    q, v, a = world_state_from_path(state, 3.0, -2.0)
    return q, v, a, arm_matrices(robot, q, v, a)


# --- Kinematics: Table 1, Eqs. 4-6 ------------------------------------------


def test_table_1_needs_the_pivot_height(robot, params):
    """Table 1 prints d_3 = 0: the pivot lands on the ground, h too low."""
    q = np.array([1.0, 2.0, 0.5, 0.3, 0.2])
    rows = dh_table(q, params)
    rows[2] = (rows[2][0], rows[2][1], 0.0, rows[2][3])  # as printed
    printed = WORLD_FROM_DH_BASE.copy()
    for row in rows:
        printed = printed @ dh_transform(*row)
    tip = robot.frame_in_world(q, "arm_tip")[:3, 3]
    np.testing.assert_allclose(
        tip - printed[:3, 3], [0, 0, params.pivot_height], atol=1e-12
    )


def test_eq_3_and_4_map_the_target_into_the_tool_frame(params):
    """Eq. 4 prints (D - C, 0, 0); the tool frame is at the tip: D - l."""
    from mobile_pointer.paper.dh import dh_end_effector_in_world

    target = np.array(TARGET)
    state = mp.PlatformState(0.0, 3.0, -2.0, 0.4, 0.0, 0.0, 0.0, 0.0)
    ref = mp.PointingIK(target, params.pivot_height).reference(state)
    pose = dh_end_effector_in_world(
        np.array([3.0, -2.0, 0.4, ref.pan, ref.tilt]), params
    )
    distance = np.linalg.norm(target - [3.0, -2.0, params.pivot_height])
    corrected = pose @ [distance - params.arm_length, 0.0, 0.0, 1.0]
    printed = pose @ [distance - params.arm_com_distance, 0.0, 0.0, 1.0]
    np.testing.assert_allclose(corrected[:3], target, rtol=0, atol=1e-10)
    miss = np.linalg.norm(printed[:3] - target)
    assert miss == pytest.approx(params.arm_length - params.arm_com_distance, rel=1e-9)


def test_eq_6_tilt_drops_the_pivot_height(robot, params):
    """arcsin(z_tp / D), D from the ground point: at the start of the paper's
    scenario the printed tilt mispoints by over 60 % of the admissible error."""
    state = mp.PlatformState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ref = mp.PointingIK(TARGET, params.pivot_height).reference(state)
    printed = math.asin(TARGET[2] / math.dist(TARGET, (0.0, 0.0, 0.0)))

    def mispointing(tilt):
        q = np.array([0.0, 0.0, 0.0, ref.pan, tilt])
        axis = robot.frame_in_world(q, "arm_tip")[:3, 0]
        to_target = np.array(TARGET) - robot.frame_in_world(q, "arm")[:3, 3]
        sin = np.linalg.norm(np.cross(axis, to_target)) / np.linalg.norm(to_target)
        return math.asin(sin)

    assert mispointing(ref.tilt) < 1e-12
    assert mispointing(printed) == pytest.approx(printed - ref.tilt, abs=1e-12)
    assert mispointing(printed) > 0.6 * 0.005


def test_eq_6_pan_needs_atan2(params):
    """arctan of the ratio is off by pi whenever the target is behind."""
    x_tp, y_tp = -10.0, 1.0
    state = mp.PlatformState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ref = mp.PointingIK((x_tp, y_tp, 0.45), params.pivot_height).reference(state)
    printed = math.atan(y_tp / x_tp)
    assert abs(mp.wrap_angle(ref.pan - printed)) == pytest.approx(math.pi, abs=1e-12)


# --- Velocities and energies: Eqs. 8-11 ---------------------------------------


def _corrected_kinetic_energy(p, s):
    """Eq. 10 with the corrections of docs/errata.md (E6-E8)."""
    psi = s.yaw_rate + s.pan_rate
    c2, s2 = math.cos(s.pan), math.sin(s.pan)
    c3, s3 = math.cos(s.tilt), math.sin(s.tilt)
    m_total = p.platform_mass + p.pan_link_mass + p.arm_mass
    c = p.arm_com_distance
    return (
        0.5 * m_total * s.speed**2
        + 0.5 * p.platform_yaw_inertia * s.yaw_rate**2
        + 0.5 * p.pan_link_yaw_inertia * psi**2
        + 0.5
        * p.arm_mass
        * (
            c * c * (c3 * c3 * psi**2 + s.tilt_rate**2)
            - 2 * c * s.speed * (c3 * s2 * psi + s3 * c2 * s.tilt_rate)
        )
        + 0.5
        * (p.arm_transverse_inertia * c3 * c3 + p.arm_axial_inertia * s3 * s3)
        * psi**2
        + 0.5 * p.arm_transverse_inertia * s.tilt_rate**2
    )


def _pinocchio_kinetic_energy(robot, state):
    q, v, _ = world_state_from_path(state)
    return pin.computeKineticEnergy(robot.model, robot.data, to_pinocchio(q), v)


def test_corrected_eq_10_is_pinocchio_kinetic_energy(robot, params):
    for state in _random_path_states(300, 1):
        assert _corrected_kinetic_energy(params, state) == pytest.approx(
            _pinocchio_kinetic_energy(robot, state), rel=1e-12
        )


def test_eq_10_k1_squares_the_rates_separately(robot, params):
    """K_1 prints 1/2 I_1 (th1'^2 + th2'^2): the turret spins at th1' + th2'."""
    state = PathState(0.3, 0.7, 0.0, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0)  # tilt, tilt rate 0
    error = printed_kinetic_energy(params, state) - _pinocchio_kinetic_energy(
        robot, state
    )
    assert error == pytest.approx(-params.pan_link_yaw_inertia * 2.0 * 3.0, rel=1e-12)


def test_eq_10_k2_has_an_angle_for_a_rate(robot, params):
    """K_2 prints theta_3^2 cos^2 theta_3 C^2 where theta_3'^2 belongs."""
    state = PathState(0.3, 0.7, 0.6, 1.0, 0.0, 0.0, 2.0, 0.0, 0.0)  # no pan motion
    error = printed_kinetic_energy(params, state) - _pinocchio_kinetic_energy(
        robot, state
    )
    expected = (
        0.5
        * params.arm_mass
        * params.arm_com_distance**2
        * math.cos(0.6) ** 2
        * (0.6**2 - 2.0**2)
    )
    assert error == pytest.approx(expected, rel=1e-12)


def test_eq_9_link_2_velocities_are_right(robot, params):
    """v_2 (centre of mass) and omega_2 (arm axes) of Eq. 9 as printed."""
    for s in _random_path_states(100, 2):
        q, v, _ = world_state_from_path(s)
        data = robot.model.createData()
        pin.forwardKinematics(robot.model, data, to_pinocchio(q), v)
        arm = robot.model.getJointId("tilt")
        com = robot.model.inertias[arm].lever
        v_com = data.oMi[arm].rotation @ (
            data.v[arm].linear + np.cross(data.v[arm].angular, com)
        )
        c1, s1 = math.cos(s.heading), math.sin(s.heading)
        c12, s12 = math.cos(s.heading + s.pan), math.sin(s.heading + s.pan)
        c3, s3 = math.cos(s.tilt), math.sin(s.tilt)
        c, d1, d2, d3 = params.arm_com_distance, s.yaw_rate, s.pan_rate, s.tilt_rate
        printed_v = [
            c1 * s.speed - c * (s12 * c3 * d1 + s12 * c3 * d2 + c12 * s3 * d3),
            s1 * s.speed + c * (c12 * c3 * d1 + c12 * c3 * d2 - s12 * s3 * d3),
            d3 * c3 * c,
        ]
        np.testing.assert_allclose(v_com, printed_v, atol=1e-12)
        # omega_2 along (arm axis, transverse up, tilt axis) of the arm frame.
        w = data.v[arm].angular
        np.testing.assert_allclose(
            [w[0], w[2], -w[1]], [s3 * (d1 + d2), c3 * (d1 + d2), d3], atol=1e-12
        )


def test_eq_11_potential_energy_is_right_up_to_a_constant(robot, params):
    values = []
    for tilt in (-0.4, 0.0, 0.7, 1.4):
        q = to_pinocchio([0.0, 0.0, 0.0, 0.0, tilt])
        pinocchio_v = pin.computePotentialEnergy(robot.model, robot.data, q)
        printed_v2 = (
            params.arm_mass
            * params.gravity
            * params.arm_com_distance
            * (math.sin(tilt))
        )
        values.append(pinocchio_v - printed_v2)
    assert np.ptp(values) < 1e-12  # same up to the pivot-height constant


# --- Eqs. 16-17, term by term -------------------------------------------------

#: The terms of Eqs. 16-17 that are misprinted (the rest hold with I_axial = 0).
MISPRINTED = ("h_pan.path_acceleration", "h_pan.centripetal", "h_tilt.speed_tilt_rate")


def _hybrid(printed, correct, wrong):
    """Printed terms with all but ``wrong`` corrected; return total h."""
    h = []
    for row in ("h_pan", "h_tilt"):
        h.append(
            sum(
                (getattr(printed if f"{row}.{t}" == wrong else correct, row)[t])
                for t in getattr(correct, row)
            )
        )
    return np.array(h)


@pytest.mark.parametrize("wrong", MISPRINTED)
def test_each_misprinted_term_alone_breaks_h(robot, params, wrong):
    """Correct every term but one: the residual against Pinocchio is exactly
    that term's error, and it is not small."""
    worst = 0.0
    for state in _random_path_states(200, 3):
        pan_acc = 4.0
        *_, (_, h_pin) = _pinocchio(robot, state)
        printed = printed_arm_terms(params, state, pan_acc)
        correct = hand_derived_terms(params, state)
        np.testing.assert_allclose(_hybrid(printed, correct, None), h_pin, atol=1e-12)
        row, term = wrong.split(".")
        error = getattr(printed, row)[term] - getattr(correct, row)[term]
        residual = _hybrid(printed, correct, wrong) - h_pin
        np.testing.assert_allclose(
            residual[0 if row == "h_pan" else 1], error, atol=1e-12
        )
        worst = max(worst, abs(error))
    assert worst > 1.0  # [N m]


def test_printed_path_acceleration_term_is_right_with_s_acc(params):
    """h_11's second term holds with s'' in place of the printed theta_2''."""
    for state in _random_path_states(50, 4):
        printed = printed_arm_terms(params, state, pan_acceleration=state.acceleration)
        correct = hand_derived_terms(params, state)
        assert printed.h_pan["path_acceleration"] == pytest.approx(
            correct.h_pan["path_acceleration"], abs=1e-12
        )


def test_printed_centripetal_term_is_right_with_minus_yaw_rate(params):
    """h_11's fourth term holds with -theta_1' in place of theta_2'."""
    for state in _random_path_states(50, 5):
        swapped = state._replace(pan_rate=-state.yaw_rate)
        printed = printed_arm_terms(params, swapped, 0.0)
        correct = hand_derived_terms(params, state)
        assert printed.h_pan["centripetal"] == pytest.approx(
            correct.h_pan["centripetal"], abs=1e-12
        )


def test_other_printed_terms_hold_without_axial_inertia(robot, params):
    """M_M, and every other h term, are right for an arm with no axial inertia
    (the paper's "symmetric cross section" neglects it)."""
    flat = dataclasses.replace(params, arm_axial_inertia=0.0)
    model = pin.Model(robot.model)
    arm = model.getJointId("tilt")
    old = model.inertias[arm]
    inertia = old.inertia.copy()
    inertia[0, 0] = 0.0
    model.inertias[arm] = pin.Inertia(old.mass, old.lever, inertia)
    dynamics = PinocchioArmDynamics(model)
    for state in _random_path_states(200, 6):
        printed = printed_arm_terms(flat, state, 0.0)
        correct = hand_derived_terms(flat, state)
        q, v, a = world_state_from_path(state)
        m_pin = dynamics(q, v, a).mass_matrix
        np.testing.assert_allclose(
            [[printed.m11, 0], [0, printed.m22]], m_pin, atol=1e-14
        )
        for row in ("h_pan", "h_tilt"):
            for term, value in getattr(correct, row).items():
                if f"{row}.{term}" not in MISPRINTED:
                    assert getattr(printed, row)[term] == pytest.approx(
                        value, abs=1e-12
                    )


def test_axial_inertia_changes_m11_by_its_sin_squared(robot, params):
    for state in _random_path_states(50, 7):
        *_, (m_pin, _) = _pinocchio(robot, state)
        printed = printed_arm_terms(params, state, 0.0)
        assert m_pin[0, 0] - printed.m11 == pytest.approx(
            params.arm_axial_inertia * math.sin(state.tilt) ** 2, abs=1e-14
        )
