"""The target estimator against the Riccati solution, chi-square and the truth."""

from __future__ import annotations

import numpy as np
import pytest
from perception_scenes import look_at, track
from scipy.linalg import solve_discrete_are
from scipy.stats import chi2

from mobile_pointer.errors import InvalidInputError
from mobile_pointer.perception import (
    CameraModel,
    EstimatorModel,
    TargetEstimator,
    process_noise,
    transition,
)

DT = 1.0 / 30.0
#: The RGB-D camera's measurement covariance on the world's x axis at 4 m:
#: depth σ_z = 1.6e-3 · 4² m along x, 1 px · 4 m / 525 px across [m²].
R_4M = np.diag([(1.6e-3 * 16.0) ** 2, (4.0 / 525.0) ** 2, (4.0 / 525.0) ** 2])


def _steady_state(kind: str, q: float, r: np.ndarray):
    """The prior covariance, gain and posterior covariance from the DARE."""
    f, noise = transition(kind, DT), process_noise(kind, DT, q)
    h = np.eye(3, len(f))
    prior = solve_discrete_are(f.T, h.T, noise, r)  # the filter's dual system
    gain = prior @ h.T @ np.linalg.inv(h @ prior @ h.T + r)
    return prior, gain, (np.eye(len(f)) - gain @ h) @ prior


@pytest.mark.parametrize(
    ("kind", "q"), [("constant_velocity", 0.05), ("constant_acceleration", 0.05)]
)
def test_the_steady_state_gain_is_the_riccati_solution(kind, q):
    turn = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))[0]
    r = turn @ R_4M @ turn.T  # a full covariance
    estimator = TargetEstimator(EstimatorModel(kind=kind, acceleration_noise=q))
    rng = np.random.default_rng(1)
    innovation = None
    for _ in range(3000):
        point = rng.multivariate_normal(np.zeros(3), r)
        innovation = estimator.update(point, r) or innovation
        estimator.predict(DT)
    _, gain, _ = _steady_state(kind, q, r)
    assert innovation is not None
    assert np.abs(innovation.gain - gain).max() < 1e-9


CV_START = np.array([4.0, -0.6, 1.0])  # 4 m ahead of the camera at (0, 0, 1)
CV_VELOCITY = np.array([0.0, 0.4, 0.05])  # across the line of sight [m/s]
CV_Q = 0.05  # m²/s³


def _velocity_error_at_3_s(seed: int) -> tuple[np.ndarray, np.ndarray]:
    estimator = TargetEstimator(
        EstimatorModel(acceleration_noise=CV_Q, velocity_std=2.0)
    )
    track(estimator, lambda t: CV_START + CV_VELOCITY * t, 3.0, seed)
    return estimator.estimate(3.0).velocity - CV_VELOCITY, estimator.covariance


def test_the_velocity_error_after_3_s_is_under_the_steady_state_bound():
    """The bound: e · P_vv⁻¹ · e <= chi²₃(0.999) = 16.27, P_vv the DARE's.

    P_vv is the steady-state posterior velocity covariance for a constant
    measurement covariance at 4 m on the axis (R_4M): the target stays
    4.0-4.05 m away, across the line of sight. Equivalently |e| <=
    sqrt(16.27 λ_max(P_vv)) = 0.39 m/s.
    """
    _, _, posterior = _steady_state("constant_velocity", CV_Q, R_4M)
    p_vv = posterior[3:, 3:]
    bound = chi2.ppf(0.999, 3)
    error, covariance = _velocity_error_at_3_s(0)
    # After 3 s the filter is at its steady state (within 5 %).
    ratio = np.diag(covariance[3:, 3:]) / np.diag(p_vv)
    assert np.all(np.abs(ratio - 1.0) < 0.05)
    assert error @ np.linalg.solve(p_vv, error) < bound
    assert np.linalg.norm(error) < np.sqrt(bound * np.linalg.eigvalsh(p_vv).max())
    for seed in range(1, 10):
        error, _ = _velocity_error_at_3_s(seed)
        assert error @ np.linalg.solve(p_vv, error) < bound


def _mean_nis(estimator: TargetEstimator, truth, seed: int) -> tuple[float, int]:
    frames = track(estimator, truth, 10.0, seed)
    nis = [frame.innovation.nis for frame in frames if frame.innovation is not None]
    return float(np.mean(nis)), len(nis)


def _band(count: int, runs: int = 1) -> tuple[float, float]:
    """The 95 % band of the mean of ``count * runs`` chi²₃ draws."""
    low, high = chi2.ppf([0.025, 0.975], 3 * count * runs) / (count * runs)
    return float(low), float(high)


def test_the_innovations_are_consistent_on_the_models_own_target():
    """A target whose acceleration is white noise of the filter's density q.

    Sampled exactly at the frames (x ← F x + w, w ~ N(0, Q)). Of 20 runs of
    10 s (300 detections), at least 16 inside the 95 % band (binomial(20,
    0.95): P(< 16) = 0.3 %), and the mean of all 6000 inside its own band.
    """
    f, noise = (
        transition("constant_velocity", DT),
        process_noise("constant_velocity", DT, CV_Q),
    )
    means = []
    for seed in range(20):
        rng = np.random.default_rng(100 + seed)
        states = [np.concatenate([CV_START, CV_VELOCITY])]
        for _ in range(300):
            states.append(f @ states[-1] + rng.multivariate_normal(np.zeros(6), noise))
        path = np.array(states)

        def truth(t, path=path):
            return path[round(t / DT), :3]

        estimator = TargetEstimator(
            EstimatorModel(acceleration_noise=CV_Q, velocity_std=0.5)
        )
        mean, count = _mean_nis(estimator, truth, seed)
        means.append(mean)
    low, high = _band(count)
    assert sum(low < m < high for m in means) >= 16
    pooled_low, pooled_high = _band(count, 20)
    assert pooled_low < np.mean(means) < pooled_high


def test_the_innovations_are_consistent_on_a_constant_velocity_target():
    """Exactly constant velocity, the filter's q small (1e-4 m²/s³).

    A q > 0 the truth does not have makes the filter a little conservative
    (S larger than the innovations' spread): the NIS mean stays below 3.
    """
    means = []
    for seed in range(20):
        estimator = TargetEstimator(
            EstimatorModel(acceleration_noise=1e-4, velocity_std=2.0)
        )
        mean, count = _mean_nis(estimator, lambda t: CV_START + CV_VELOCITY * t, seed)
        means.append(mean)
    low, high = _band(count)
    assert low < means[0] < high
    assert sum(low < m < high for m in means) >= 16
    assert np.mean(means) < 3.0


CA_START = np.array([4.0, -1.2, 1.0])
CA_VELOCITY = np.array([0.0, -1.0, 0.0])
CA_ACCELERATION = np.array([0.0, 0.5, 0.0])  # across the line of sight [m/s²]


def _ca_truth(t: float) -> np.ndarray:
    return CA_START + CA_VELOCITY * t + 0.5 * CA_ACCELERATION * t * t


def _mean_error(kind: str, seed: int) -> np.ndarray:
    """Mean (position, velocity) error over 3-6 s, on the constant acceleration."""
    estimator = TargetEstimator(
        EstimatorModel(kind=kind, acceleration_noise=0.05, velocity_std=2.0)
    )
    errors = [
        np.concatenate(
            [
                frame.estimate.position - _ca_truth(frame.t),
                frame.estimate.velocity - (CA_VELOCITY + CA_ACCELERATION * frame.t),
            ]
        )
        for frame in track(estimator, _ca_truth, 6.0, seed)
        if frame.t >= 3.0
    ]
    return np.mean(errors, axis=0)


def test_the_constant_velocity_filter_lags_a_constant_acceleration():
    """CV: the mean error is the steady-state lag; CA: no lag.

    The lag of the CV filter (gain K, a = 0.5 m/s² across): the error's
    mean obeys ē = (I - KH)(F ē - g), g = (a dt²/2, a dt) the step the CV
    model misses, so ē = -(I - (I - KH) F)⁻¹ (I - KH) g (K at 4.2 m).
    """
    cv = np.mean([_mean_error("constant_velocity", seed) for seed in range(3)], 0)
    ca = np.mean([_mean_error("constant_acceleration", seed) for seed in range(3)], 0)
    r = np.diag([(1.6e-3 * 4.2**2) ** 2, (4.2 / 525) ** 2, (4.2 / 525) ** 2])
    _, gain, _ = _steady_state("constant_velocity", 0.05, r)
    f = transition("constant_velocity", DT)
    keep = np.eye(6) - gain @ np.eye(3, 6)
    step = np.concatenate([0.5 * CA_ACCELERATION * DT**2, CA_ACCELERATION * DT])
    lag = -np.linalg.solve(np.eye(6) - keep @ f, keep @ step)
    assert cv[4] == pytest.approx(lag[4], rel=0.15)  # the velocity across
    assert abs(ca[4]) < 0.1 * abs(cv[4])
    assert abs(ca[1]) < abs(cv[1])  # and the position across


def test_coasting_for_max_coast_loses_the_target_and_a_detection_restarts():
    model = EstimatorModel(acceleration_noise=0.05, velocity_std=1.0, max_coast=0.5)
    estimator = TargetEstimator(model)
    before = estimator.estimate(0.0)
    assert before.lost and np.all(np.isnan(before.position))
    r = R_4M
    for k in range(30):  # 1 s of a target moving at 1 m/s along y
        estimator.update(np.array([4.0, k * DT, 1.0]), r, time=k * DT)
    seen = estimator.time
    assert not estimator.estimate(seen).lost
    for _ in range(14):  # 14 frames without detection: 0.467 s
        estimator.predict(DT)
    coasting = estimator.estimate(estimator.time)
    assert not coasting.lost and coasting.coast == pytest.approx(14 * DT)
    assert coasting.velocity[1] == pytest.approx(1.0, abs=0.2)  # still predicted
    estimator.predict(DT)  # 15 frames: 0.5 s = max_coast
    assert estimator.estimate(estimator.time).lost
    assert not estimator.lost(seen + 0.49) and estimator.lost(seen + 0.5)
    # a detection now re-initialises: position from it, velocity zero
    again = estimator.update(np.array([9.0, 2.0, 1.0]), r, time=estimator.time + DT)
    assert again is None
    assert estimator.acquisitions == 2 and estimator.reacquisitions == 1
    restart = estimator.estimate(estimator.time)
    assert not restart.lost
    np.testing.assert_array_equal(restart.position, [9.0, 2.0, 1.0])
    np.testing.assert_array_equal(restart.velocity, np.zeros(3))
    np.testing.assert_allclose(restart.covariance[:3, :3], r)
    np.testing.assert_allclose(restart.covariance[3:, 3:], np.eye(3))


def test_a_late_detection_is_fused_at_capture_and_predicted_forward():
    """Noise-free, 100 ms late: the estimate at the tick is the truth then."""
    camera = CameraModel(rate=30.0, latency=0.1)
    estimator = TargetEstimator(EstimatorModel(acceleration_noise=0.05))
    rng = np.random.default_rng(0)
    origin = np.array([0.0, 0.0, 1.0])
    rotation = look_at(origin, origin + np.array([1.0, 0.0, 0.0]))
    for k in range(60):
        tick = k * DT
        capture = tick - camera.latency
        if capture >= 0.0:
            truth = CV_START + CV_VELOCITY * capture
            seen = camera.detect(origin, rotation, truth, rng)
            assert seen is not None
            estimator.fuse(camera.to_world(seen, origin, rotation), capture)
    tick = 59 * DT
    late = estimator.estimate(tick - camera.latency)
    now = estimator.estimate(tick)
    np.testing.assert_allclose(now.position, CV_START + CV_VELOCITY * tick, atol=1e-6)
    np.testing.assert_allclose(now.velocity, CV_VELOCITY, atol=1e-5)
    assert np.linalg.norm(now.position - late.position) == pytest.approx(
        np.linalg.norm(CV_VELOCITY) * 0.1, rel=1e-4
    )


def test_time_runs_forward_only():
    estimator = TargetEstimator(EstimatorModel(), time=1.0)
    with pytest.raises(InvalidInputError, match="dt"):
        estimator.predict(-0.1)
    with pytest.raises(InvalidInputError):
        estimator.estimate(0.5)
    with pytest.raises(InvalidInputError):
        estimator.update(np.zeros(3), np.eye(3), time=0.9)
    with pytest.raises(InvalidInputError, match="point"):
        estimator.update(np.array([0.0, np.nan, 1.0]), np.eye(3))
