"""Pointing from a base that rolls, pitches and heaves (``pointing.spatial``).

Independent checks: a level base gives today's planar IK; the relative motion
and the IK's rates and accelerations equal central finite differences along
smooth random trajectories; the IK's pan and tilt, put on the tilted base by
Pinocchio's forward kinematics (and the paper's D-H chain), point the axis
through the target.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mobile_pointer.errors import InvalidInputError, PointingSingularityError
from mobile_pointer.motion import (
    ConstantVelocityTarget,
    OrbitTarget,
    PlatformState,
    TargetState,
)
from mobile_pointer.motion.base_motion import BaseMotion
from mobile_pointer.paper.dh import tip_in_world_from_dh
from mobile_pointer.pointing import (
    HeadPointingIK,
    PointingIK,
    SpatialPointingIK,
    target_in_base,
    wrap_angle,
)
from mobile_pointer.pointing.head_chain_formulas import (
    A1,
    HEAD_SIZE,
    P0,
    R0,
    head_guess,
    head_target,
)
from mobile_pointer.robot.head import load_head_robot

HEADS = {name: load_head_robot(name) for name in ("tiago", "pr2")}
E_X, E_Y, E_Z = np.eye(3)


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def level_base(state: PlatformState) -> BaseMotion:
    """A level base from a planar platform state, written out by hand."""
    c, s = math.cos(state.heading), math.sin(state.heading)
    v, w, a = state.speed, state.yaw_rate, state.acceleration
    return BaseMotion(
        time=state.time,
        rotation=rot_z(state.heading),
        position=np.array([state.x, state.y, 0.0]),
        velocity=np.array([v * c, v * s, 0.0]),
        angular_velocity=np.array([0.0, 0.0, w]),
        acceleration=np.array([a * c - v * w * s, a * s + v * w * c, 0.0]),
        angular_acceleration=np.array([0.0, 0.0, state.yaw_acceleration]),
    )


class Wave:
    """``c0 + c1 t + sum A sin(f t + phase)``, with exact derivatives."""

    def __init__(self, rng, offset, drift, amplitude, frequency=(0.3, 1.5)):
        self.c0, self.c1 = offset, drift
        self.amplitude = rng.uniform(-amplitude, amplitude, 2)
        self.frequency = rng.uniform(*frequency, 2)
        self.phase = rng.uniform(-math.pi, math.pi, 2)

    def __call__(self, t):
        arg = self.frequency * t + self.phase
        a, f = self.amplitude, self.frequency
        return (
            self.c0 + self.c1 * t + float(a @ np.sin(arg)),
            self.c1 + float((a * f) @ np.cos(arg)),
            -float((a * f * f) @ np.sin(arg)),
        )


class TiltedBase:
    """A base that drives, turns, rolls, pitches and heaves smoothly.

    ``R = Rz(yaw) Ry(pitch) Rx(roll)``; omega and alpha from the Z-Y-X angles'
    rates by hand (and checked against differences of R below).
    """

    def __init__(self, rng, tilt=0.35):
        self.x = Wave(rng, rng.uniform(-2, 2), rng.uniform(-0.5, 0.5), 0.8)
        self.y = Wave(rng, rng.uniform(-2, 2), rng.uniform(-0.5, 0.5), 0.8)
        self.z = Wave(rng, 0.0, 0.0, 0.3, (1.0, 3.0))  # heave
        self.yaw = Wave(rng, rng.uniform(-math.pi, math.pi), rng.uniform(-0.3, 0.3), 1)
        self.pitch = Wave(rng, rng.uniform(-0.1, 0.1), 0.0, tilt, (0.5, 2.5))
        self.roll = Wave(rng, rng.uniform(-0.1, 0.1), 0.0, tilt, (0.5, 2.5))

    def rotation(self, t):
        return rot_z(self.yaw(t)[0]) @ rot_y(self.pitch(t)[0]) @ rot_x(self.roll(t)[0])

    def at(self, t) -> BaseMotion:
        (psi, dpsi, ddpsi), (th, dth, ddth) = self.yaw(t), self.pitch(t)
        (ph, dph, ddph) = self.roll(t)
        rz, ry = rot_z(psi), rot_y(th)
        y1 = rz @ E_Y  # the pitch axis, in the world
        x2 = rz @ ry @ E_X  # the roll axis, in the world
        # omega = psi' z + theta' Rz y + phi' Rz Ry x; each axis turns with
        # the rotations before it: d(Rz y)/dt = psi' z x Rz y, and
        # d(Rz Ry x)/dt = (psi' z + theta' Rz y) x Rz Ry x.
        outer = dpsi * E_Z + dth * y1
        omega = outer + dph * x2
        alpha = (
            ddpsi * E_Z
            + ddth * y1
            + dth * np.cross(dpsi * E_Z, y1)
            + ddph * x2
            + dph * np.cross(outer, x2)
        )
        px, py, pz = self.x(t), self.y(t), self.z(t)
        return BaseMotion(
            time=t,
            rotation=rz @ ry @ rot_x(ph),
            position=np.array([px[0], py[0], pz[0]]),
            velocity=np.array([px[1], py[1], pz[1]]),
            angular_velocity=omega,
            acceleration=np.array([px[2], py[2], pz[2]]),
            angular_acceleration=alpha,
        )


class BobbingTarget:
    """A target on a wobbly, climbing and sinking loop: all 9 derivatives."""

    def __init__(self, rng, radius=(6.0, 14.0), height=(0.5, 3.0)):
        self.x = Wave(rng, 0.0, 0.0, 0.5)
        self.y = Wave(rng, 0.0, 0.0, 0.5)
        self.z = Wave(rng, rng.uniform(*height), 0.0, 0.6)
        self.radius = rng.uniform(*radius)
        self.rate = rng.uniform(-0.4, 0.4)
        self.phase = rng.uniform(-math.pi, math.pi)

    def at(self, t) -> TargetState:
        a = self.phase + self.rate * t
        r, w = self.radius, self.rate
        (x, vx, ax), (y, vy, ay), (z, vz, az) = self.x(t), self.y(t), self.z(t)
        return TargetState(
            x + r * math.cos(a),
            y + r * math.sin(a),
            z,
            vx - r * w * math.sin(a),
            vy + r * w * math.cos(a),
            vz,
            ax - r * w * w * math.cos(a),
            ay - r * w * w * math.sin(a),
            az,
        )


def _in_base_by_hand(base: BaseMotion, point) -> np.ndarray:
    return base.rotation.T @ (np.asarray(point[:3], dtype=float) - base.position)


def _axis_miss(pose: np.ndarray, axis: np.ndarray, target) -> tuple[float, float]:
    """Distance of the target from the pointing line [m], and along it [m]."""
    direction = pose[:3, :3] @ axis
    to_target = np.asarray(target[:3], dtype=float) - pose[:3, 3]
    return float(np.linalg.norm(np.cross(direction, to_target))), float(
        direction @ to_target
    )


def _base_pose(base: BaseMotion) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = base.rotation, base.position
    return pose


# --- the test's own base motion, checked against differences of R ----------


def test_the_test_bases_angular_velocity_and_acceleration_are_right():
    rng = np.random.default_rng(7)
    h = 1e-5
    for _ in range(5):
        base = TiltedBase(rng)
        for t in np.linspace(0.0, 8.0, 9):
            now, before, after = base.at(t), base.at(t - h), base.at(t + h)
            rate = (after.rotation - before.rotation) / (2 * h)
            skew = rate @ now.rotation.T  # [omega]x
            assert skew + skew.T == pytest.approx(np.zeros((3, 3)), abs=1e-9)
            omega = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
            np.testing.assert_allclose(now.angular_velocity, omega, atol=1e-9)
            alpha = (after.angular_velocity - before.angular_velocity) / (2 * h)
            np.testing.assert_allclose(now.angular_acceleration, alpha, atol=1e-8)
            np.testing.assert_allclose(
                now.velocity, (after.position - before.position) / (2 * h), atol=1e-9
            )
            np.testing.assert_allclose(
                now.acceleration,
                (after.velocity - before.velocity) / (2 * h),
                atol=1e-8,
            )


# --- the relative motion -----------------------------------------------------


def test_target_in_base_matches_finite_differences_of_r_transpose_d():
    rng = np.random.default_rng(11)
    h = 1e-3
    worst = [0.0, 0.0, 0.0]
    for _ in range(10):
        base, target = TiltedBase(rng, tilt=0.5), BobbingTarget(rng)
        for t in np.linspace(0.0, 10.0, 11):
            r = [
                _in_base_by_hand(base.at(s), target.at(s))
                for s in (t - 2 * h, t - h, t, t + h, t + 2 * h)
            ]
            got = target_in_base(base.at(t), target.at(t))
            # Fourth-order central differences of r = R^T (p_t - p).
            rate = (r[0] - 8 * r[1] + 8 * r[3] - r[4]) / (12 * h)
            acc = (-r[0] + 16 * r[1] - 30 * r[2] + 16 * r[3] - r[4]) / (12 * h * h)
            for k, (want, have) in enumerate(
                ((r[2], got[0:3]), (rate, got[3:6]), (acc, got[6:9]))
            ):
                worst[k] = max(worst[k], float(np.max(np.abs(np.array(have) - want))))
    assert worst[0] < 1e-13
    assert worst[1] < 1e-9
    assert worst[2] < 2e-7


def test_target_in_base_of_a_level_base_is_the_planar_turning_frame():
    """On a level base: the head IK's turning platform frame (``head_target``)."""
    identity = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    chain = identity + (0.0,) * (HEAD_SIZE - 9)  # R0 = I, p0 = 0
    rng = np.random.default_rng(13)
    for _ in range(50):
        state = PlatformState(*rng.uniform(-3.0, 3.0, 8))
        target = TargetState(*rng.uniform(-10.0, 10.0, 9))
        got = target_in_base(level_base(state), target)
        want = head_target(chain, tuple(target), tuple(state[1:8]))
        np.testing.assert_allclose(got, np.concatenate(want), rtol=0, atol=1e-12)
        assert (got.z, got.vz, got.az) == (target.z, target.vz, target.az)


# --- a level base: today's planar IK ---------------------------------------


PLANAR_TARGETS = [
    (100.0, 100.0, 10.0),
    ConstantVelocityTarget((6.0, 2.0, 1.5), (-0.4, 0.3, 0.05)),
    OrbitTarget((0.5, 0.5), 5.0, 1.4, 0.3),
]


@pytest.mark.parametrize("which", range(len(PLANAR_TARGETS)))
def test_a_level_base_gives_the_paper_robots_planar_ik(
    default_path, params, robot, which
):
    target = PLANAR_TARGETS[which]
    planar = PointingIK(target, params.pivot_height)
    spatial = SpatialPointingIK(PointingIK(target, params.pivot_height))
    built = SpatialPointingIK(robot, target)  # the robot picks the closed form
    assert isinstance(built.planar, PointingIK)
    worst = 0.0
    for t in np.linspace(0.0, 10.0, 201):
        state = default_path.state(t)
        want = np.array(planar.reference(state))
        for ik in (spatial, built):
            got = np.array(ik.reference(level_base(state)))
            got[0] = want[0] + wrap_angle(got[0] - want[0])
            worst = max(worst, float(np.max(np.abs(got - want))))
    assert worst < 1e-12


@pytest.mark.parametrize("name", sorted(HEADS))
@pytest.mark.parametrize("which", range(len(PLANAR_TARGETS)))
def test_a_level_base_gives_a_real_heads_planar_ik(default_path, name, which):
    robot, target = HEADS[name], PLANAR_TARGETS[which]
    planar = HeadPointingIK(robot, target)
    spatial = SpatialPointingIK(robot, target)
    assert isinstance(spatial.planar, HeadPointingIK)
    worst = 0.0
    for t in np.linspace(0.0, 10.0, 201):
        state = default_path.state(t)
        want = np.array(planar.reference(state))
        got = np.array(spatial.reference(level_base(state)))
        got[0] = want[0] + wrap_angle(got[0] - want[0])
        worst = max(worst, float(np.max(np.abs(got - want))))
    assert worst < 1e-12


# --- a tilted, moving base: rates and accelerations by differences -----------


@pytest.mark.parametrize("name", ["paper", "tiago", "pr2"])
def test_rates_and_accelerations_match_finite_differences_on_a_tilted_base(robot, name):
    model = robot if name == "paper" else HEADS[name]
    rng = np.random.default_rng({"paper": 1, "tiago": 2, "pr2": 3}[name])
    h = 1e-4
    worst_rate = worst_acc = 0.0
    for _ in range(8):
        base, target = TiltedBase(rng), BobbingTarget(rng)
        ik = SpatialPointingIK(model, target)
        for t in np.linspace(0.0, 10.0, 11):
            refs = [ik.reference(base.at(s)) for s in (t - h, t, t + h)]
            before, now, after = (np.array(r) for r in refs)
            d_pan = wrap_angle(after[0] - before[0])
            dd_pan = wrap_angle(after[0] - now[0]) - wrap_angle(now[0] - before[0])
            rates = np.array([d_pan, after[1] - before[1]]) / (2 * h)
            accs = np.array([dd_pan, after[1] - 2 * now[1] + before[1]]) / h**2
            worst_rate = max(worst_rate, float(np.max(np.abs(rates - now[2:4]))))
            worst_acc = max(worst_acc, float(np.max(np.abs(accs - now[4:6]))))
    assert worst_rate < 1e-7
    assert worst_acc < 2e-6


# --- forward kinematics of the result on the tilted base ---------------------


def _pan_tilt_on_tilted_bases(model, seed, count=40):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        base_path, target_path = TiltedBase(rng, tilt=0.5), BobbingTarget(rng)
        ik = SpatialPointingIK(model, target_path)
        t = float(rng.uniform(0.0, 10.0))
        base = base_path.at(t)
        yield base, target_path.at(t), ik.reference(base)


def test_fk_of_the_paper_robots_result_passes_through_the_target(robot, params):
    worst = 0.0
    for base, target, ref in _pan_tilt_on_tilted_bases(robot, 21):
        q = np.array([0.0, 0.0, 0.0, ref.pan, ref.tilt])  # in the base frame
        by_pinocchio = _base_pose(base) @ robot.frame_in_world(q)
        by_dh = _base_pose(base) @ tip_in_world_from_dh(q, params)
        for pose in (by_pinocchio, by_dh):
            miss, along = _axis_miss(pose, robot.pointing_axis, target)
            assert along > 0.0
            worst = max(worst, miss)
    assert worst < 1e-12  # measured 5e-15 m


@pytest.mark.parametrize("name", sorted(HEADS))
def test_fk_of_a_real_heads_result_passes_through_the_target(name):
    robot = HEADS[name]
    worst = 0.0
    for base, target, ref in _pan_tilt_on_tilted_bases(robot, 31):
        q = np.array([0.0, 0.0, 0.0, ref.pan, ref.tilt])
        pose = _base_pose(base) @ robot.frame_in_world(q)
        miss, along = _axis_miss(pose, robot.pointing_axis, target)
        assert along > 0.0
        worst = max(worst, miss)
    assert worst < 1e-12  # measured 6e-15 m


def test_the_tilt_matters(robot):
    """The level IK's answer misses a target seen from a tilted base."""
    base = TiltedBase(np.random.default_rng(5), tilt=0.3).at(1.0)
    target = (8.0, 3.0, 1.0)
    ref = SpatialPointingIK(robot, target).reference(base)
    heading = math.atan2(base.rotation[1, 0], base.rotation[0, 0])
    level = PointingIK(target, robot.pivot_height).reference(
        PlatformState(0.0, base.position[0], base.position[1], heading, 0, 0, 0, 0)
    )
    assert abs(ref.tilt - level.tilt) + abs(wrap_angle(ref.pan - level.pan)) > 1e-2


# --- the pan axis, branches, arguments --------------------------------------


def test_a_target_on_the_tilted_pan_axis_is_refused_for_the_closed_form(robot):
    base = TiltedBase(np.random.default_rng(3), tilt=0.4).at(2.0)
    on_axis = base.position + base.rotation @ np.array([0.0, 0.0, 5.0])
    ik = SpatialPointingIK(robot, tuple(on_axis))
    with pytest.raises(PointingSingularityError, match="pan is undefined"):
        ik.reference(base)
    with pytest.raises(PointingSingularityError, match="target_in_base"):
        ik.reference_in_base(target_in_base(base, ik.target.at(2.0)))
    # The world's vertical through the pivot is not the pan axis any more.
    above = base.position + np.array([0.0, 0.0, 5.0])
    assert np.all(np.isfinite(SpatialPointingIK(robot, tuple(above)).reference(base)))


def test_a_real_head_on_its_tilted_pan_axis_holds_as_the_planar_head_ik_does():
    """No solution: the guess's pan, the target's elevation, standing still."""
    robot = HEADS["tiago"]
    ik = SpatialPointingIK(robot, (0.0, 0.0, 0.0))
    chain = ik.planar.chain
    base = TiltedBase(np.random.default_rng(4), tilt=0.4).at(2.0)
    # A point 30 m up the pan joint's axis, in the base frame, then the world.
    r0 = np.reshape(chain[R0 : R0 + 9], (3, 3))
    on_axis = np.array(chain[P0 : P0 + 3]) + 30.0 * r0 @ np.array(chain[A1 : A1 + 3])
    ik = SpatialPointingIK(robot, tuple(base.position + base.rotation @ on_axis))
    ref = ik.reference(base)
    assert tuple(ref[2:]) == (0.0, 0.0, 0.0, 0.0)
    guess = head_guess(chain, tuple(r0.T @ (on_axis - chain[P0 : P0 + 3])))
    assert (ref.pan, ref.tilt) == pytest.approx(guess, abs=1e-9)
    assert ik._last is None  # nothing solved: no branch to follow


def test_a_real_head_follows_its_branch_and_reset_forgets_it():
    robot = HEADS["pr2"]
    rng = np.random.default_rng(9)
    base, target = TiltedBase(rng), BobbingTarget(rng)
    ik = SpatialPointingIK(robot, target)
    first = [ik.reference(base.at(t)) for t in np.linspace(0.0, 5.0, 51)]
    assert ik._last is not None
    ik.reset()
    assert ik._last is None
    again = [ik.reference(base.at(t)) for t in np.linspace(0.0, 5.0, 51)]
    np.testing.assert_array_equal(np.array(first), np.array(again))
    pans = np.unwrap([r.pan for r in first])
    assert np.max(np.abs(np.diff(pans))) < 0.2  # continuous, no branch jumps


def test_arguments_are_checked(robot, params):
    with pytest.raises(InvalidInputError, match="target"):
        SpatialPointingIK(robot)
    with pytest.raises(InvalidInputError, match="planar IK"):
        SpatialPointingIK(PointingIK((1.0, 2.0, 3.0), params.pivot_height), (1, 2, 3))
    with pytest.raises(InvalidInputError):
        SpatialPointingIK(robot, (1.0, 2.0))
