"""The arm's dynamics with the base's 3-D motion imposed (``dynamics.spatial``).

Checked against what it must reduce to and against a model built another
way: a level base gives today's planar M_M, h_M (Pinocchio and the
hand-derived Eqs. 16-17) and reactions; a chain of six one-axis joints
(x, y, z, then Z-Y-X angles, built with ``appendModel``) driven by the angle
rates gives the same M_M, h_M and wrench as the free-flyer for any motion;
a pitched, still base is a level one in tilted gravity.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from support.heads import mast_urdf
from support.states import random_states

import mobile_pointer as mp
from mobile_pointer.dynamics import (
    AnalyticArmDynamics,
    BaseWrench,
    PinocchioArmDynamics,
    SpatialArmDynamics,
    base_velocity_and_acceleration,
    platform_reactions,
)
from mobile_pointer.errors import RobotDescriptionError
from mobile_pointer.motion.base_motion import BaseMotion
from mobile_pointer.robot.spatial_model import free_flyer_model

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = ("paper", "tiago", "pr2", "mast", "tilted_mast")
EZ = np.array([0.0, 0.0, 1.0])
GRAVITY = np.array([0.0, 0.0, -9.81])


@pytest.fixture(scope="module")
def robots(tmp_path_factory):
    cache: dict[str, mp.Robot] = {}

    def load(name: str) -> mp.Robot:
        if name not in cache:
            if name == "mast":
                cache[name] = mp.load_robot(ROOT / "examples" / "mast" / "mast.toml")
            elif name == "tilted_mast":  # pan 10 degrees off the vertical
                folder = tmp_path_factory.mktemp("tilted_mast")
                tilt = math.radians(10.0)
                config = mast_urdf(
                    folder,
                    pan_axis=(math.sin(tilt), 0.0, math.cos(tilt)),
                    tilt_axis=(0.0, -1.0, 0.0),
                    tilt_offset=(0.07, 0.03, 0.1),
                )
                cache[name] = mp.load_robot(config)
            else:
                cache[name] = mp.load_robot(name)
        return cache[name]

    return load


def _rz(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ry(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rx(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _level(q, v, a):
    """The planar state's base motion: R = Rz(heading), on the ground."""
    return BaseMotion(
        time=0.0,
        rotation=_rz(q[2]),
        position=np.array([q[0], q[1], 0.0]),
        velocity=np.array([v[0], v[1], 0.0]),
        angular_velocity=np.array([0.0, 0.0, v[2]]),
        acceleration=np.array([a[0], a[1], 0.0]),
        angular_acceleration=np.array([0.0, 0.0, a[2]]),
    )


def _euler_motion(angles, rates, accelerations, position, velocity, acceleration):
    """A base motion from Z-Y-X angles (yaw, pitch, roll) and their rates.

    R = Rz(yaw) Ry(pitch) Rx(roll); omega and alpha by hand: each angle
    turns about its axis as carried by the angles before it.
    """
    yaw, pitch, roll = angles
    d_yaw, d_pitch, d_roll = rates
    dd_yaw, dd_pitch, dd_roll = accelerations
    rz, rzy = _rz(yaw), _rz(yaw) @ _ry(pitch)
    y_axis, x_axis = rz[:, 1], rzy[:, 0]
    omega_zy = d_yaw * EZ + d_pitch * y_axis
    omega = omega_zy + d_roll * x_axis
    alpha = (
        dd_yaw * EZ
        + dd_pitch * y_axis
        + d_pitch * np.cross(d_yaw * EZ, y_axis)
        + dd_roll * x_axis
        + d_roll * np.cross(omega_zy, x_axis)
    )
    return BaseMotion(
        0.0,
        rzy @ _rx(roll),
        np.asarray(position, float),
        np.asarray(velocity, float),
        omega,
        np.asarray(acceleration, float),
        alpha,
    )


def _random_euler(rng):
    """Random Z-Y-X angles, rates, accelerations and the base's translation."""
    angles = (
        rng.uniform(-math.pi, math.pi),
        rng.uniform(-0.49 * math.pi, 0.49 * math.pi),
        rng.uniform(-math.pi, math.pi),
    )
    return (
        angles,
        rng.uniform(-3, 3, 3),  # angle rates [rad/s]
        rng.uniform(-20, 20, 3),  # angle accelerations [rad/s^2]
        rng.uniform(-100, 100, 3),  # origin [m]
        rng.uniform(-5, 5, 3),  # its velocity [m/s]
        rng.uniform(-20, 20, 3),  # its acceleration [m/s^2]
    )


def _arm_state(rng, robot):
    """Pan and tilt inside both limits, their rates and accelerations."""
    lows = [max(lim.lower, -2.0) for lim in robot.arm_limits]
    highs = [min(lim.upper, 2.0) for lim in robot.arm_limits]
    return (
        rng.uniform(lows, highs),
        rng.uniform(-10, 10, 2),
        rng.uniform(-50, 50, 2),
    )


def _chain(robot):
    """Px, Py, Pz, Rz, Ry, Rx, then the robot's whole planar model on it.

    ``appendModel`` puts ``Robot.model`` on the Rx joint; its x, y, heading
    joints are then held at zero (the heading joint's frame is the root's
    last), and the platform's own body is removed (the arm alone loads the
    base). Arm velocities are entries 9 and 10.
    """
    chain = pin.Model()
    parent = 0
    for name, joint in (
        ("px", pin.JointModelPX()),
        ("py", pin.JointModelPY()),
        ("pz", pin.JointModelPZ()),
        ("rz", pin.JointModelRZ()),
        ("ry", pin.JointModelRY()),
        ("rx", pin.JointModelRX()),
    ):
        parent = chain.addJoint(parent, joint, pin.SE3.Identity(), name)
    frame = chain.addFrame(
        pin.Frame("deck", parent, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME)
    )
    model = pin.appendModel(chain, robot.model, frame, pin.SE3.Identity())
    model.inertias[9] = pin.Inertia.Zero()  # the platform_heading joint's body
    assert model.nv == 11 and list(model.names[7:]) == list(robot.model.names[1:])
    return model


def _chain_state(robot, motion_parts, arm_q, arm_v, arm_a):
    angles, rates, accelerations, position, velocity, acceleration = motion_parts
    planar_q = robot.to_pinocchio([0.0, 0.0, 0.0, *arm_q])
    still = np.zeros(3)
    q = np.concatenate([position, angles, planar_q])
    v = np.concatenate([velocity, rates, still, arm_v])
    a = np.concatenate([acceleration, accelerations, still, arm_a])
    return q, v, a


def _relative(got, want):
    return float(np.abs(np.subtract(got, want)).max() / np.abs(want).max())


@pytest.mark.parametrize("name", ROBOTS)
def test_level_base_gives_todays_planar_model(robots, name):
    """R = Rz(heading), planar motion: today's PinocchioArmDynamics, over
    400 seeded states. Measured worst over the five robots: 0 (M_M) and
    1.3e-14 (h_M), relative to the largest entry."""
    robot = robots(name)
    spatial, planar = SpatialArmDynamics(robot), mp.arm_dynamics(robot)
    rng = np.random.default_rng(31)
    worst_m = worst_h = 0.0
    for q, v, a in random_states(rng, 400):
        q[3:], v[3:], _ = _arm_state(rng, robot)
        got, want = spatial(_level(q, v, a), q[3:], v[3:]), planar(q, v, a)
        worst_m = max(worst_m, _relative(got.mass_matrix, want.mass_matrix))
        worst_h = max(worst_h, _relative(got.bias, want.bias))
    assert worst_m < 1e-12
    assert worst_h < 1e-12


def test_level_base_gives_the_hand_derived_model(robot):
    """The paper robot's corrected Eqs. 16-17, from path coordinates.
    Measured worst: 4.2e-16 (M_M), 3.9e-14 (h_M)."""
    spatial, analytic = SpatialArmDynamics(robot), AnalyticArmDynamics(robot)
    rng = np.random.default_rng(32)
    worst_m = worst_h = 0.0
    for q, v, a in random_states(rng, 400):
        got, want = spatial(_level(q, v, a), q[3:], v[3:]), analytic(q, v, a)
        worst_m = max(worst_m, _relative(got.mass_matrix, want.mass_matrix))
        worst_h = max(worst_h, _relative(got.bias, want.bias))
    assert worst_m < 1e-12
    assert worst_h < 1e-12


@pytest.mark.parametrize("name", ROBOTS)
def test_free_flyer_equals_a_chain_driven_by_euler_angle_rates(robots, name):
    """Any 3-D motion: the chain's CRBA and RNEA, its joint rates the angle
    rates (no free-flyer convention involved), 300 seeded states. Measured
    worst over the five robots: 0 (M_M), 3.9e-14 (h_M), 4.2e-15 (force),
    1.3e-14 (moment)."""
    robot = robots(name)
    spatial = SpatialArmDynamics(robot)
    chain = _chain(robot)
    data = chain.createData()
    rng = np.random.default_rng(33)
    worst = dict.fromkeys(("m", "h", "force", "moment"), 0.0)
    for _ in range(300):
        parts = _random_euler(rng)
        base = _euler_motion(*parts)
        arm_q, arm_v, arm_a = _arm_state(rng, robot)
        q, v, a = _chain_state(robot, parts, arm_q, arm_v, arm_a)
        mass = pin.crba(chain, data, q)[9:, 9:]
        tau = pin.rnea(chain, data, q, v, np.concatenate([a[:9], [0.0, 0.0]]))
        got = spatial(base, arm_q, arm_v)
        worst["m"] = max(worst["m"], _relative(got.mass_matrix, mass))
        worst["h"] = max(worst["h"], _relative(got.bias, tau[9:]))
        # Chain: tau_x,y,z is the world force the root supplies; tau_rz,ry,rx
        # the moment about the base origin along the three rotation axes.
        tau = pin.rnea(chain, data, q, v, a)
        rot = base.rotation
        yaw, pitch = parts[0][0], parts[0][1]
        axes = np.column_stack([EZ, _rz(yaw)[:, 1], (_rz(yaw) @ _ry(pitch))[:, 0]])
        moment = np.linalg.solve(axes.T, tau[3:6])
        wrench = spatial.wrench(base, arm_q, arm_v, arm_a).in_world(rot)
        worst["force"] = max(worst["force"], _relative(-wrench.force, tau[:3]))
        worst["moment"] = max(worst["moment"], _relative(-wrench.moment, moment))
    assert max(worst.values()) < 1e-9, worst


@pytest.mark.parametrize("name", ["paper", "tiago", "tilted_mast"])
def test_half_turns_convert_to_the_same_model(robots, name):
    """Rotations near half a turn about each axis (every branch of the
    matrix-to-quaternion conversion) against the chain."""
    robot = robots(name)
    spatial, chain = SpatialArmDynamics(robot), _chain(robot)
    data = chain.createData()
    rng = np.random.default_rng(34)
    near = math.pi - 1e-3
    for angles in [(near, 0, 0), (0, 0, near), (near, 0.3, near), (0, 1.4, near)]:
        parts = (angles, *_random_euler(rng)[1:])
        arm_q, arm_v, _ = _arm_state(rng, robot)
        q, v, a = _chain_state(robot, parts, arm_q, arm_v, np.zeros(2))
        got = spatial(_euler_motion(*parts), arm_q, arm_v)
        tau = pin.rnea(chain, data, q, v, a)
        assert _relative(got.bias, tau[9:]) < 1e-12


@pytest.mark.parametrize("name", ["paper", "tiago", "pr2", "tilted_mast"])
def test_a_pitched_still_base_is_a_level_base_in_tilted_gravity(robots, name):
    """Base rolled and pitched, at rest: the planar model (heading 0, at
    rest) whose model.gravity is the world's gravity seen from the base.
    Arm rates random. Measured worst: 1.3e-15."""
    robot = robots(name)
    spatial = SpatialArmDynamics(robot)
    tilted = robot.model.copy()
    rng = np.random.default_rng(35)
    worst = 0.0
    for _ in range(100):
        pitch, roll = rng.uniform(-0.6, 0.6, 2)
        rot = _ry(pitch) @ _rx(roll)
        tilted.gravity = pin.Motion(np.concatenate([rot.T @ GRAVITY, np.zeros(3)]))
        level = PinocchioArmDynamics(tilted, robot.to_pinocchio)
        zero = np.zeros(3)
        base = BaseMotion(0.0, rot, rng.uniform(-9, 9, 3), zero, zero, zero, zero)
        arm_q, arm_v, _ = _arm_state(rng, robot)
        got = spatial(base, arm_q, arm_v)
        want = level(np.array([0, 0, 0, *arm_q]), np.array([0, 0, 0, *arm_v]), zero)
        worst = max(worst, _relative(got.bias, want.bias))
        np.testing.assert_allclose(got.mass_matrix, want.mass_matrix, rtol=1e-14)
    assert worst < 1e-12
    # and gravity does tilt: the level base's torques differ
    flat = spatial(base._replace(rotation=np.eye(3)), arm_q, arm_v)
    assert np.abs(got.bias - flat.bias).max() > 1e-3


@pytest.mark.parametrize("name", ["paper", "tiago", "pr2"])
def test_level_wrench_is_todays_reactions_of_the_arm(robots, name):
    """Level base, planar motion: minus the wrench, in world axes, is
    platform_reactions' force (x, y) and yaw torque of the same robot with
    a massless platform. Measured worst: 2.3e-15."""
    robot = robots(name)
    spatial = SpatialArmDynamics(robot)
    arm_only = copy.copy(robot)
    arm_only.model = robot.model.copy()
    arm_only.model.inertias[3] = pin.Inertia.Zero()
    arm_only.data = arm_only.model.createData()
    rng = np.random.default_rng(36)
    worst = 0.0
    for q, v, a in random_states(rng, 200):
        q[3:], v[3:], arm_a = _arm_state(rng, robot)
        base = _level(q, v, a)
        reactions = platform_reactions(arm_only, q, v, a, arm_a)
        wrench = spatial.wrench(base, q[3:], v[3:], arm_a).in_world(base.rotation)
        want = [*reactions.world_force, reactions.yaw_torque]
        got = [-wrench.force[0], -wrench.force[1], -wrench.moment[2]]
        worst = max(worst, _relative(got, want))
    assert worst < 1e-12


@pytest.mark.parametrize("name", ["paper", "tiago"])
def test_still_wrench_is_the_arms_weight_at_its_centre_of_mass(robots, name):
    """Base and arm at rest, base tilted: force = m g, moment = c x m g,
    about the base origin (c: the arm's centre of mass)."""
    robot = robots(name)
    spatial = SpatialArmDynamics(robot)
    mass = sum(robot.model.inertias[j].mass for j in (4, 5))
    rng = np.random.default_rng(37)
    zero = np.zeros(3)
    for _ in range(20):
        rot = _rz(rng.uniform(-3, 3)) @ _ry(rng.uniform(-0.5, 0.5))
        origin = rng.uniform(-5, 5, 3)
        base = BaseMotion(0.0, rot, origin, zero, zero, zero, zero)
        arm_q, _, _ = _arm_state(rng, robot)
        q = robot.to_pinocchio([0.0, 0.0, 0.0, *arm_q])
        pin.forwardKinematics(robot.model, robot.data, q)
        centre = (
            sum(
                robot.model.inertias[j].mass
                * robot.data.oMi[j].act(robot.model.inertias[j].lever)
                for j in (4, 5)
            )
            / mass
        )  # in the base frame (heading 0 at the origin)
        wrench = spatial.wrench(base, arm_q, np.zeros(2), np.zeros(2)).in_world(rot)
        weight = mass * GRAVITY
        np.testing.assert_allclose(wrench.force, weight, rtol=0, atol=1e-12 * mass)
        np.testing.assert_allclose(
            wrench.moment, np.cross(rot @ centre, weight), rtol=0, atol=1e-12 * mass
        )


def test_free_flyer_velocity_convention(robot):
    """base_velocity_and_acceleration: the local twist, and its time
    derivative (central differences along a smooth Euler-angle motion);
    Pinocchio's forward kinematics reads them back as the origin's world
    velocity and classical acceleration, omega and alpha."""
    rng = np.random.default_rng(38)
    spatial = SpatialArmDynamics(robot)
    model, data = spatial.model, spatial.model.createData()
    for _ in range(20):
        a0, r0, d0, p0, v0, acc = (np.asarray(p, float) for p in _random_euler(rng))

        def motion(t, a0=a0, r0=r0, d0=d0, p0=p0, v0=v0, acc=acc):
            return _euler_motion(
                a0 + r0 * t + 0.5 * d0 * t * t,
                r0 + d0 * t,
                d0,
                p0 + v0 * t + 0.5 * acc * t * t,
                v0 + acc * t,
                acc,
            )

        base = motion(0.0)
        v, a = base_velocity_and_acceleration(base)
        step = 1e-5
        difference = (
            base_velocity_and_acceleration(motion(step))[0]
            - base_velocity_and_acceleration(motion(-step))[0]
        ) / (2 * step)
        np.testing.assert_allclose(
            difference, a, rtol=0, atol=1e-6 * (1 + abs(a).max())
        )
        quaternion = pin.Quaternion(base.rotation).coeffs()
        q = np.concatenate([base.position, quaternion, pin.neutral(model)[7:]])
        pin.forwardKinematics(model, data, q, np.r_[v, 0, 0], np.r_[a, 0, 0])
        frame = pin.LOCAL_WORLD_ALIGNED
        twist = pin.getVelocity(model, data, 1, frame)
        classical = pin.getClassicalAcceleration(model, data, 1, frame)
        np.testing.assert_allclose(data.oMi[1].rotation, base.rotation, atol=1e-14)
        for got, want in (
            (twist.linear, base.velocity),
            (twist.angular, base.angular_velocity),
            (classical.linear, base.acceleration),
            (classical.angular, base.angular_acceleration),
        ):
            np.testing.assert_allclose(
                got, want, rtol=0, atol=1e-12 * (1 + abs(want).max())
            )


def test_a_call_is_rnea_on_the_documented_velocity_and_acceleration(robots):
    """The hot path's hand-written products equal the plain helper's."""
    robot = robots("tiago")
    spatial = SpatialArmDynamics(robot)
    model, data = spatial.model, spatial.model.createData()
    rng = np.random.default_rng(39)
    for _ in range(50):
        base = _euler_motion(*_random_euler(rng))
        arm_q, arm_v, arm_a = _arm_state(rng, robot)
        v, a = base_velocity_and_acceleration(base)
        quaternion = pin.Quaternion(base.rotation).coeffs()
        q = np.concatenate([base.position, quaternion, arm_q])
        tau = pin.rnea(model, data, q, np.r_[v, arm_v], np.r_[a, arm_a])
        wrench = spatial.wrench(base, arm_q, arm_v, arm_a)
        np.testing.assert_allclose(-wrench.force, tau[:3], rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(-wrench.moment, tau[3:6], rtol=1e-13, atol=1e-13)
        bias = pin.rnea(model, data, q, np.r_[v, arm_v], np.r_[a, 0, 0])[6:]
        np.testing.assert_allclose(spatial(base, arm_q, arm_v).bias, bias, rtol=1e-13)


def test_free_flyer_model_copies_the_arm(robots):
    """Same joint models, placements, inertias, limits; the pointing frame
    where it was relative to the base, for a tilted base; no mass on it."""
    for name in ("paper", "tiago"):
        robot = robots(name)
        model = free_flyer_model(robot.model)
        assert (
            model.names[1] == "base"
            and model.joints[1].shortname() == "JointModelFreeFlyer"
        )
        assert model.inertias[1].mass == 0.0
        for new, old in ((2, 4), (3, 5)):
            assert model.names[new] == robot.model.names[old]
            assert model.jointPlacements[new] == robot.model.jointPlacements[old]
            assert model.inertias[new] == robot.model.inertias[old]
            assert model.effortLimit[6 + new - 2] == robot.model.effortLimit[old - 1]
        data = model.createData()
        rng = np.random.default_rng(40)
        arm_q, _, _ = _arm_state(rng, robot)
        pose = pin.SE3(_rz(0.7) @ _ry(0.3) @ _rx(-0.2), rng.uniform(-5, 5, 3))
        planar_q = robot.to_pinocchio([0.0, 0.0, 0.0, *arm_q])
        q = np.concatenate(
            [
                pose.translation,
                pin.Quaternion(pose.rotation).coeffs(),
                planar_q[robot.model.joints[4].idx_q :],
            ]
        )
        pin.framesForwardKinematics(model, data, q)
        got = data.oMf[model.getFrameId(robot.pointing_frame)].homogeneous
        want = pose.homogeneous @ robot.frame_in_world(
            np.array([0.0, 0.0, 0.0, *arm_q])
        )
        np.testing.assert_allclose(got, want, atol=1e-13)


def test_refuses_a_model_not_laid_out_as_a_robots():
    with pytest.raises(RobotDescriptionError):
        free_flyer_model(pin.buildSampleModelManipulator())


def test_wrench_in_world_rotates_both_vectors():
    rot = _rz(0.4) @ _rx(0.3)
    wrench = BaseWrench(np.array([1.0, 2.0, 3.0]), np.array([-1.0, 0.5, 2.0]))
    world = wrench.in_world(rot)
    np.testing.assert_allclose(world.force, rot @ wrench.force)
    np.testing.assert_allclose(world.moment, rot @ wrench.moment)
