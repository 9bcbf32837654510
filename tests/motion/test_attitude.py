"""Base attitude: exact derivatives of the waves and of the smoothed logs, the
Z-Y-X rotation as scipy builds it, and the base's spatial motion checked
against finite differences on the paper's moving platform."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mobile_pointer as mp
import mobile_pointer.motion.recorded_attitude as recorded_attitude
from mobile_pointer.motion import (
    MAX_TILT,
    NoAttitude,
    RecordedAttitude,
    WaveAttitude,
    spatial_motion,
)

# Roll, pitch and heave of a deck in a swell, the rotation centre 0.8 m up.
WAVE = WaveAttitude(0.2, 5.0, 0.3, 0.15, 7.0, 1.1, 0.4, 9.0, -0.5, 0.8)
# The signal the logs are sampled from: (amplitude, period, phase) per column.
LOGGED = WaveAttitude(0.1, 4.0, 0.3, 0.05, 3.0, 1.0, 0.3, 6.0, -0.5)
LOG_START = 1000.0  # [s] an IMU's clock: the attitude counts from its first row
LOG_RATE, LOG_DURATION = 100.0, 4.0  # [Hz], [s]
NOISE = (1e-3, 1e-3, 2e-3)  # [rad, rad, m]: an IMU's attitude and heave noise
TIMES = np.linspace(0.5, 14.5, 141)  # along the paper's path (it stops at 15 s)


def _fd(f, t, h):
    """Central difference of an array-valued f at t."""
    return (np.asarray(f(t + h)) - np.asarray(f(t - h))) / (2 * h)


def _skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _write_log(path, noise=(0.0, 0.0, 0.0), seed=0, rows=None):
    rng = np.random.default_rng(seed)
    count = rows or round(LOG_DURATION * LOG_RATE) + 1
    lines = ["t,roll,pitch,heave"]
    for k in range(count):
        t = k / LOG_RATE
        s = LOGGED.at(t)
        n = [float(v) for v in rng.normal(0.0, 1.0, 3) * noise]
        lines.append(
            f"{LOG_START + t!r},{s.roll + n[0]!r},{s.pitch + n[1]!r},{s.heave + n[2]!r}"
        )
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def clean_log(tmp_path_factory):
    return RecordedAttitude(_write_log(tmp_path_factory.mktemp("imu") / "clean.csv"))


@pytest.fixture(scope="module")
def noisy_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("imu") / "noisy.csv"
    return RecordedAttitude(_write_log(path, NOISE, seed=3))


def _motion(route, attitude):
    def at(t):
        return spatial_motion(route.state(t), attitude.at(t), attitude.centre_height)

    return at


# --- the attitudes' own derivatives ---------------------------------------


def test_wave_rates_and_accelerations_are_the_derivatives():
    h = 1e-4
    # Central-difference error h^2/6 |f'''|; |f'''| <= A (2 pi / T)^3.
    waves = (WAVE.roll, WAVE.pitch, WAVE.heave)
    bound = [h * h / 6 * a * (2 * math.pi / p) ** 3 for a, p, _ in waves]
    bound_acc = [h * h / 6 * a * (2 * math.pi / p) ** 4 for a, p, _ in waves]
    worst = np.zeros(6)
    for t in np.linspace(h, 30.0, 301):
        state = np.array(WAVE.at(t))
        slope = _fd(WAVE.at, t, h)
        worst[:3] = np.maximum(worst[:3], np.abs(slope[:3] - state[3:6]))
        worst[3:] = np.maximum(worst[3:], np.abs(slope[3:6] - state[6:9]))
    # Measured 6.6e-10, 1.8e-10, 2.3e-10 rad/s or m/s against bounds of 6.6e-10,
    # 1.8e-10, 2.3e-10, and the same for the accelerations; the 1e-11 is the
    # rounding of the phase 2 pi t / T (t up to 30 s) over the 2h step.
    assert np.all(worst[:3] <= 1.01 * np.array(bound) + 1e-11), worst
    assert np.all(worst[3:] <= 1.01 * np.array(bound_acc) + 1e-11), worst


def test_a_wave_at_t_0_is_its_phase():
    state = WAVE.at(0.0)
    assert state.roll == pytest.approx(0.2 * math.sin(0.3), rel=1e-15)
    assert state.heave_rate == pytest.approx(0.4 * 2 * math.pi / 9 * math.cos(-0.5))


@pytest.mark.parametrize("log", ["clean_log", "noisy_log"])
def test_recorded_rates_and_accelerations_are_the_derivatives(request, log):
    attitude = request.getfixturevalue(log)
    h = 1e-6
    worst_rate = worst_acc = 0.0
    for t in np.linspace(h, attitude.end_time - h, 401):
        state = np.array(attitude.at(t))
        slope = _fd(attitude.at, t, h)
        worst_rate = max(worst_rate, np.abs(slope[:3] - state[3:6]).max())
        worst_acc = max(worst_acc, np.abs(slope[3:6] - state[6:9]).max())
    # Cubic pieces: the rate's difference is exact but for rounding (measured
    # 6e-11); the acceleration's is off by up to h |jump of f'''| / 2 where a
    # difference straddles a knot (measured 2e-9 clean, 3e-7 noisy).
    assert worst_rate < 1e-9
    assert worst_acc < 2e-6


def test_a_clean_log_is_recovered(clean_log):
    inner = np.linspace(0.2, LOG_DURATION - 0.2, 200)
    error = np.array([np.subtract(clean_log.at(t), LOGGED.at(t)) for t in inner])
    worst = np.abs(error).max(axis=0)
    # 100 Hz samples of swell periods (3-6 s): measured 4e-8 rad or m, 1.1e-7
    # rad/s or m/s, 1.8e-5 rad/s^2 or m/s^2. The natural ends of the smoothing
    # spline pull the accelerations to zero at either end, so 0.2 s are left.
    assert worst[:3].max() < 2e-7
    assert worst[3:6].max() < 1e-6
    assert worst[6:].max() < 1e-4
    assert clean_log.records == round(LOG_DURATION * LOG_RATE) + 1
    assert clean_log.end_time == pytest.approx(LOG_DURATION, abs=1e-9)


def test_a_noisy_log_is_recovered_within_the_noise(noisy_log):
    inner = np.linspace(0.2, LOG_DURATION - 0.2, 200)
    error = np.array([np.subtract(noisy_log.at(t), LOGGED.at(t)) for t in inner])
    rms = np.sqrt(np.mean(error**2, axis=0))
    noise = np.array(NOISE)
    # Smoothing 1 mrad / 2 mm at 100 Hz. Measured RMS: 0.16, 0.19 mrad and
    # 0.25 mm; 1.2, 1.7 mrad/s and 1.6 mm/s; 15, 27 mrad/s^2 and 15 mm/s^2.
    assert np.all(rms[:3] < noise / 3), rms
    assert np.all(rms[3:6] < 3 * noise), rms
    assert np.all(rms[6:] < 0.05), rms


def test_after_the_last_record_the_attitude_holds_still(clean_log):
    last = clean_log.at(clean_log.end_time)
    for t in (clean_log.end_time + 1e-9, clean_log.end_time + 100.0):
        after = clean_log.at(t)
        assert after[:3] == last[:3]
        assert after[3:] == (0.0,) * 6


def test_a_long_log_is_thinned_to_the_bound_with_both_ends(tmp_path, monkeypatch):
    monkeypatch.setattr(recorded_attitude, "MAX_SMOOTHED_RECORDS", 60)
    attitude = RecordedAttitude(_write_log(tmp_path / "long.csv", rows=301))
    assert attitude.records == 301
    assert len(attitude.knot_times) == 60
    assert attitude.knot_times[0] == 0.0
    assert attitude.knot_times[-1] == pytest.approx(3.0, abs=1e-9)
    # 60 of 301 rows: a record every 0.05 s still carries the swell.
    inner = np.linspace(0.2, 2.8, 50)
    error = [abs(attitude.at(t).roll - LOGGED.at(t).roll) for t in inner]
    assert max(error) < 1e-5


# --- the rotation and the base's motion -----------------------------------


def test_the_rotation_is_scipys_intrinsic_zyx(default_path):
    rng = np.random.default_rng(7)
    state = default_path.state(3.0)
    for _ in range(200):
        heading = float(rng.uniform(-math.pi, math.pi))
        pitch, roll = (float(v) for v in rng.uniform(-1.5, 1.5, 2))
        attitude = WAVE.at(0.0)._replace(roll=roll, pitch=pitch)
        rotation = spatial_motion(
            state._replace(heading=heading), attitude, 0.8
        ).rotation
        expected = Rotation.from_euler("ZYX", [heading, pitch, roll]).as_matrix()
        np.testing.assert_allclose(rotation, expected, rtol=0, atol=2e-15)


@pytest.mark.parametrize(
    ("quantity", "rate", "tolerance"),
    [
        # Measured at h = 1e-4 s: 6.6e-9 m/s, 2.9e-8 m/s^2, 1.8e-8 /s and
        # 1.0e-7 rad/s^2; at h = 1e-3 s 100 times more (ratios 99.9-100.0).
        ("position", "velocity", 2e-8),
        ("velocity", "acceleration", 1e-7),
        ("rotation", None, 6e-8),
        ("angular_velocity", "angular_acceleration", 4e-7),
    ],
)
def test_the_motion_is_its_own_derivative(default_path, quantity, rate, tolerance):
    """Central differences in time, at two steps: the gap is the FD's own."""
    at = _motion(default_path, WAVE)

    def value(t):
        return getattr(at(t), quantity)

    def exact(t):
        now = at(t)
        if rate is None:  # dR/dt = [omega]x R
            return _skew(now.angular_velocity) @ now.rotation
        return getattr(now, rate)

    gaps = []
    for h in (1e-3, 1e-4):
        gaps.append(max(np.abs(_fd(value, t, h) - exact(t)).max() for t in TIMES))
    assert gaps[1] < tolerance, gaps
    # The error is O(h^2), so it is truncation, not a wrong formula.
    assert gaps[0] / gaps[1] == pytest.approx(100.0, rel=0.05), gaps


@pytest.mark.parametrize("centre_height", [0.0, 0.8])
def test_a_level_base_moves_exactly_as_the_planar_route(default_path, centre_height):
    level = NoAttitude(centre_height)
    for t in TIMES:
        state = default_path.state(t)
        motion = spatial_motion(state, level.at(t), level.centre_height)
        c, s = math.cos(state.heading), math.sin(state.heading)
        np.testing.assert_array_equal(
            motion.rotation, [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        )
        np.testing.assert_array_equal(motion.position, [state.x, state.y, 0.0])
        np.testing.assert_array_equal(
            motion.velocity, [state.speed * c, state.speed * s, 0.0]
        )
        np.testing.assert_array_equal(
            motion.acceleration, [*state.acceleration_in_world, 0.0]
        )
        np.testing.assert_array_equal(
            motion.angular_velocity, [0.0, 0.0, state.yaw_rate]
        )
        np.testing.assert_array_equal(
            motion.angular_acceleration, [0.0, 0.0, state.yaw_acceleration]
        )
        assert motion.time == t


def test_the_base_turns_about_its_centre(default_path):
    """Whatever the roll and pitch, the centre is at (x, y, height + heave)."""
    rng = np.random.default_rng(11)
    height = 1.3
    for t in TIMES:
        state = default_path.state(t)
        roll, pitch = (float(v) for v in rng.uniform(-1.5, 1.5, 2))
        heave = float(rng.uniform(-0.5, 0.5))
        attitude = WAVE.at(t)._replace(roll=roll, pitch=pitch, heave=heave)
        motion = spatial_motion(state, attitude, height)
        centre = motion.position + motion.rotation @ [0.0, 0.0, height]
        np.testing.assert_allclose(
            centre, [state.x, state.y, height + heave], rtol=0, atol=1e-14
        )  # measured 9e-16 m
        # The base origin stays one centre height from it, at any tilt.
        assert np.linalg.norm(centre - motion.position) == pytest.approx(height)


def test_the_centre_moves_with_the_route_and_the_heave(default_path):
    """FD of the centre (a point of the base) against the route and heave."""
    at, h = _motion(default_path, WAVE), 1e-4

    def centre(t):
        motion = at(t)
        return motion.position + motion.rotation @ [0.0, 0.0, WAVE.centre_height]

    for t in TIMES[::7]:
        state = default_path.state(t)
        np.testing.assert_allclose(
            _fd(centre, t, h),
            [*state.velocity_in_world, WAVE.at(t).heave_rate],
            rtol=0,
            atol=1e-8,
        )  # measured 4e-9 m/s: the FD's h^2 error


# --- refusals ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("field", "value", "valid"),
    [
        ("roll_period", 0.0, "period > 0 s"),
        ("roll_period", -2.0, "period > 0 s"),
        ("pitch_period", math.inf, "period > 0 s"),
        ("heave_period", math.nan, "period > 0 s"),
        ("roll_amplitude", -0.1, "below pi/2"),
        ("roll_amplitude", MAX_TILT, "below pi/2"),
        ("pitch_amplitude", 2.0, "below pi/2"),
        ("pitch_amplitude", math.nan, "below pi/2"),
        ("heave_amplitude", -1.0, "amplitude >= 0 m"),
        ("heave_amplitude", math.inf, "amplitude >= 0 m"),
        ("roll_phase", math.nan, "finite phase"),
        ("centre_height", math.inf, "finite height"),
        ("centre_height", "high", "finite height"),
    ],
)
def test_bad_wave_values_name_the_key(field, value, valid):
    with pytest.raises(mp.InvalidInputError, match=valid) as info:
        WaveAttitude(**{field: value})
    assert info.value.name == f"platform.attitude.{field}"
    assert info.value.value is value
    with pytest.raises(mp.InvalidInputError) as named:
        WaveAttitude(**{field: value}, key="deck")
    assert named.value.name == f"deck.{field}"


def test_the_largest_tilt_below_the_bound_is_accepted():
    wave = WaveAttitude(roll_amplitude=math.nextafter(MAX_TILT, 0.0), roll_period=2.0)
    assert wave.at(0.5).roll == pytest.approx(MAX_TILT)


def test_a_bad_centre_height_or_time_is_refused(tmp_path, default_path):
    with pytest.raises(mp.InvalidInputError) as info:
        NoAttitude(math.nan)
    assert info.value.name == "platform.attitude.centre_height"
    with pytest.raises(mp.InvalidInputError) as info:
        RecordedAttitude(_write_log(tmp_path / "imu.csv", rows=5), math.inf)
    assert info.value.name == "platform.attitude.centre_height"
    for attitude in (NoAttitude(), WAVE):
        for t in (-1.0, math.nan, math.inf):
            with pytest.raises(mp.InvalidInputError, match="t = "):
                attitude.at(t)
    with pytest.raises(mp.InvalidInputError, match="centre_height"):
        spatial_motion(default_path.state(1.0), WAVE.at(1.0), math.nan)


HEADER = "t,roll,pitch,heave\n"
GOOD = "0,0,0,0\n1,0,0,0\n2,0,0,0\n3,0,0,0\n4,0,0,0\n"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("t,roll,pitch\n" + "0,0,0\n" * 5, r"row 1: missing column\(s\) \['heave'\]"),
        (HEADER + "0,0,0,0\n1,0,0,0\n2,0,0,0\n3,0,0,0\n", "at least 5 data rows"),
        (HEADER + "0,0,0,0\n1,nan,0,0\n" + GOOD[16:], "row 3, column 'roll'"),
        (HEADER + "0,0,0,0\n1,0,inf,0\n" + GOOD[16:], "row 3, column 'pitch'"),
        (HEADER + "0,0,0,0\n1,0,0,up\n" + GOOD[16:], "row 3, column 'heave'"),
        (HEADER + "0,0,0,0\n1,0,0,0\n1,0,0,0\n" + GOOD[16:], "row 4, column 't'"),
        (HEADER + "0,0,0,0\n2,0,0,0\n1,0,0,0\n" + GOOD[16:], "row 4, column 't'"),
        (HEADER + GOOD + "5,0,1.6,0\n", r"record 6 \(t = 5 s\), column 'pitch'"),
        (HEADER + "0,-1.5708,0,0\n" + GOOD[8:], r"record 1 \(t = 0 s\), column 'roll'"),
    ],
)
def test_bad_logs_name_the_file_the_row_and_the_column(tmp_path, text, match):
    path = tmp_path / "imu.csv"
    path.write_text(text)
    with pytest.raises(mp.InvalidInputError, match=match) as info:
        RecordedAttitude(path)
    assert "imu.csv" in str(info.value)
