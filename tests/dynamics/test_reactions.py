"""Platform reactions, against a Newton-Euler balance of all bodies, and the
limits of Lagrange's equations in path coordinates (Eq. 13)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from support.states import random_states

import mobile_pointer as mp
from mobile_pointer.dynamics import platform_reactions
from mobile_pointer.robot import to_pinocchio


def _newton_euler(robot, q, v, a):
    """Ground force (world x, y) and yaw moment about the reference point,
    summed body by body from Pinocchio's kinematics only (no RNEA)."""
    model, data = robot.model, robot.model.createData()
    pin.forwardKinematics(model, data, robot.to_pinocchio(q), v, a)
    reference = np.array([q[0], q[1], 0.0])
    force = np.zeros(3)
    moment = np.zeros(3)
    for joint in range(1, model.njoints):
        body = model.inertias[joint]
        if body.mass == 0.0:
            continue
        rotation = data.oMi[joint].rotation
        omega = data.v[joint].angular
        alpha = data.a[joint].angular
        origin_acc = data.a[joint].linear + np.cross(omega, data.v[joint].linear)
        lever = body.lever
        com_acc = (
            origin_acc
            + np.cross(alpha, lever)
            + np.cross(omega, np.cross(omega, lever))
        )
        inertia = body.inertia
        spin_rate = inertia @ alpha + np.cross(omega, inertia @ omega)
        f = rotation @ (body.mass * com_acc)
        com = data.oMi[joint].act(lever)
        force += f
        moment += np.cross(com - reference, f) + rotation @ spin_rate
    return force[0], force[1], moment[2]


def test_reactions_match_newton_euler(robot):
    rng = np.random.default_rng(5)
    for q, v, a_plat in random_states(rng, 300):
        arm_acc = rng.uniform(-30, 30, 2)
        reactions = platform_reactions(robot, q, v, a_plat, arm_acc)
        fx, fy, yaw = _newton_euler(robot, q, v, np.concatenate([a_plat, arm_acc]))
        scale = 1.0 + abs(fx) + abs(fy)
        np.testing.assert_allclose(
            reactions.world_force, [fx, fy], rtol=0, atol=1e-10 * scale
        )
        assert reactions.yaw_torque == pytest.approx(yaw, abs=1e-10 * (1 + abs(yaw)))
        c, s = math.cos(q[2]), math.sin(q[2])
        assert reactions.lateral_force == pytest.approx(
            -fx * s + fy * c, abs=1e-10 * scale
        )


@pytest.mark.parametrize("name", ["tiago", "pr2"])
def test_real_heads_reactions_match_newton_euler(name):
    """Every robot of the family: the head's model, its wheels (R_w, b)."""
    head = mp.load_robot(name)
    rng = np.random.default_rng(7)
    for q, v, a_plat in random_states(rng, 40):
        q[3:] = rng.uniform(-0.5, 0.5, 2)  # within both heads' ranges
        arm_acc = rng.uniform(-30, 30, 2)
        r = platform_reactions(head, q, v, a_plat, arm_acc)
        fx, fy, yaw = _newton_euler(head, q, v, np.concatenate([a_plat, arm_acc]))
        scale = 1.0 + abs(fx) + abs(fy)
        np.testing.assert_allclose(r.world_force, [fx, fy], rtol=0, atol=1e-9 * scale)
        assert r.yaw_torque == pytest.approx(yaw, abs=1e-9 * (1 + abs(yaw)))
        right, left = (
            w / head.wheel_radius for w in (r.right_wheel_torque, r.left_wheel_torque)
        )
        assert right + left == pytest.approx(r.traction_force, rel=1e-12, abs=1e-9)
        assert (right - left) * head.track / 2 == pytest.approx(
            r.yaw_torque, rel=1e-12, abs=1e-9
        )


def test_wheel_torques_reproduce_traction_and_yaw(robot, params):
    rng = np.random.default_rng(6)
    for q, v, a_plat in random_states(rng, 50):
        r = platform_reactions(robot, q, v, a_plat, rng.uniform(-5, 5, 2))
        right, left = (
            r.right_wheel_torque / params.wheel_radius,
            (r.left_wheel_torque / params.wheel_radius),
        )
        assert right + left == pytest.approx(r.traction_force, rel=1e-12, abs=1e-9)
        assert (right - left) * params.track / 2 == pytest.approx(
            r.yaw_torque, rel=1e-12, abs=1e-9
        )


def test_platform_alone_needs_only_its_own_inertia(robot, params):
    """Arm locked at home, straight-line acceleration: F = M_total s_acc."""
    q = np.array([1.0, 2.0, 0.6, 0.0, 0.0])
    c, s = math.cos(0.6), math.sin(0.6)
    v = np.array([2.0 * c, 2.0 * s, 0.0, 0.0, 0.0])
    a = np.array([0.5 * c, 0.5 * s, 0.0])
    r = platform_reactions(robot, q, v, a, np.zeros(2))
    total = params.platform_mass + params.pan_link_mass + params.arm_mass
    assert r.traction_force == pytest.approx(total * 0.5, rel=1e-12)
    assert r.lateral_force == pytest.approx(0.0, abs=1e-12)


def _arm_motion(t):
    """A swinging arm: pan, tilt and their rates and accelerations."""
    return (
        (0.8 * math.sin(2 * t), 0.3 + 0.4 * math.sin(3 * t)),
        (1.6 * math.cos(2 * t), 1.2 * math.cos(3 * t)),
        (-3.2 * math.sin(2 * t), -3.6 * math.sin(3 * t)),
    )


def _state_at(path, t):
    p = path.state(t)
    (pan, tilt), (pan_rate, tilt_rate), arm_acc = _arm_motion(t)
    vx, vy = p.velocity_in_world
    ax, ay = p.acceleration_in_world
    q = np.array([p.x, p.y, p.heading, pan, tilt])
    v = np.array([vx, vy, p.yaw_rate, pan_rate, tilt_rate])
    return p, q, v, np.array([ax, ay, p.yaw_acceleration]), np.array(arm_acc)


def _momenta(robot, q, v):
    """Linear momentum (world) and angular momentum about the vertical through
    the platform reference point, from Pinocchio's centroidal momentum."""
    data = robot.model.createData()
    q_pin = to_pinocchio(q)
    hg = pin.computeCentroidalMomentum(robot.model, data, q_pin, v)
    com = data.com[0]
    linear = hg.linear
    about_reference = hg.angular + np.cross(com - [q[0], q[1], 0.0], linear)
    return linear, about_reference[2]


def test_lagrange_in_path_coordinates_misses_the_lateral_momentum(robot, default_path):
    """Eq. 13 written for s and heading: off by P_lat terms (docs/derivations.md).

    The corrected equations hold to the central difference's error, measured
    at 3.3e-9 (h = 1e-5 s); tested at 10 times that."""
    h = 1e-5
    worst_naive = 0.0
    for t in np.linspace(3.5, 8.5, 21):  # turning while the arm swings
        p, q, v, a_plat, arm_acc = _state_at(default_path, t)
        reactions = platform_reactions(robot, q, v, a_plat, arm_acc)
        c, s = math.cos(p.heading), math.sin(p.heading)
        lin, _ = _momenta(robot, q, v)
        lateral_momentum = -lin[0] * s + lin[1] * c

        def along_heading(dt, t=t):
            pp, qq, vv, _, _ = _state_at(default_path, t + dt)
            lin_dt, yaw_dt = _momenta(robot, qq, vv)
            return (
                lin_dt[0] * math.cos(pp.heading) + lin_dt[1] * math.sin(pp.heading),
                yaw_dt,
            )

        (fwd1, yaw1), (fwd0, yaw0) = along_heading(h), along_heading(-h)
        naive_traction, naive_yaw = (fwd1 - fwd0) / (2 * h), (yaw1 - yaw0) / (2 * h)
        corrected_traction = naive_traction - p.yaw_rate * lateral_momentum
        corrected_yaw = naive_yaw + p.speed * lateral_momentum
        assert reactions.traction_force == pytest.approx(corrected_traction, abs=3e-8)
        assert reactions.yaw_torque == pytest.approx(corrected_yaw, abs=3e-8)
        worst_naive = max(
            worst_naive,
            abs(reactions.traction_force - naive_traction),
            abs(reactions.yaw_torque - naive_yaw),
        )
    assert worst_naive > 0.1  # [N] or [N m]: the naive equations are wrong


def test_bad_arm_acceleration_is_named(robot):
    with pytest.raises(mp.InvalidInputError, match="arm_acceleration"):
        platform_reactions(robot, np.zeros(5), np.zeros(5), np.zeros(3), [0.0])


def test_default_path_feasibility_numbers(robot, params, default_path):
    """The documented peaks, against their closed forms: a smoothstep speed
    change dv over T peaks at 15/8 dv/T; at that instant (straight line, arm
    at home) each wheel pushes half of M_total a."""
    samples = [default_path.state(t) for t in np.linspace(0.0, 12.0, 24001)]
    peak_acc = max(abs(s.acceleration) for s in samples)
    assert peak_acc == pytest.approx(15 / 8 * 1.0 / 2.0, rel=1e-6)  # 0 -> 1 m/s in 2 s
    peak_yaw_acc = max(abs(s.yaw_acceleration) for s in samples)
    assert peak_yaw_acc == pytest.approx(
        15 / 8 * 2.0 / 1.0, rel=1e-6
    )  # +1 -> -1 in 1 s
    peak_lateral = max(abs(s.speed * s.yaw_rate) for s in samples)
    assert peak_lateral == pytest.approx(1.0, rel=1e-9)  # 1 m/s on a 1 m radius
    state = default_path.state(1.0)  # middle of the acceleration
    vx, vy = state.velocity_in_world
    ax, ay = state.acceleration_in_world
    r = platform_reactions(
        robot,
        np.array([state.x, state.y, 0.0, 0.0, 0.0]),
        np.array([vx, vy, 0.0, 0.0, 0.0]),
        np.array([ax, ay, 0.0]),
        np.zeros(2),
    )
    total = params.platform_mass + params.pan_link_mass + params.arm_mass
    assert r.right_wheel_torque == pytest.approx(
        params.wheel_radius * total * peak_acc / 2, rel=1e-9
    )
    assert r.left_wheel_torque == pytest.approx(r.right_wheel_torque, rel=1e-12)
