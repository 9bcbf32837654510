"""The motion models' closed forms against Van Loan's matrix exponential."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from mobile_pointer.errors import InvalidInputError
from mobile_pointer.perception import (
    KINDS,
    EstimatorModel,
    process_noise,
    state_size,
    transition,
)


def _van_loan(order: int, dt: float, q: float) -> tuple[np.ndarray, np.ndarray]:
    """F and Q of a chain of ``order`` integrators driven by white noise q.

    Van Loan (1978): exp([[-A, G q Gᵀ], [0, Aᵀ]] dt) = [[., F⁻¹ Q], [0, Fᵀ]].
    """
    a = np.diag(np.ones(order - 1), 1)  # per axis
    g = np.zeros((order, 1))
    g[-1, 0] = 1.0
    a3, g3 = np.kron(a, np.eye(3)), np.kron(g, np.eye(3))
    n = 3 * order
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -a3
    block[:n, n:] = q * g3 @ g3.T
    block[n:, n:] = a3.T
    e = expm(block * dt)
    f = e[n:, n:].T
    return f, f @ e[:n, n:]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("dt", [1 / 30, 0.1, 1.0, 2.5])
def test_closed_forms_are_the_exact_discretisation(kind, dt):
    order = state_size(kind) // 3
    q = 0.7
    f, noise = _van_loan(order, dt, q)
    np.testing.assert_allclose(transition(kind, dt), f, rtol=0, atol=1e-12)
    scale = np.abs(noise).max()
    np.testing.assert_allclose(
        process_noise(kind, dt, q), noise, rtol=0, atol=1e-12 * scale
    )


def test_the_state_is_stacked_by_derivative():
    f = transition("constant_acceleration", 0.5)
    x = np.concatenate([[1.0, 2.0, 3.0], [0.1, 0.2, 0.3], [1.0, -2.0, 4.0]])
    moved = f @ x
    np.testing.assert_allclose(moved[:3], x[:3] + 0.5 * x[3:6] + 0.125 * x[6:])
    np.testing.assert_allclose(moved[3:6], x[3:6] + 0.5 * x[6:])


@pytest.mark.parametrize(
    ("key", "value", "valid"),
    [
        ("kind", "kalman", "one of"),
        ("acceleration_noise", -1.0, ">= 0 m²/s³"),
        ("acceleration_noise", math.nan, ">= 0 m²/s³"),
        ("position_std", math.inf, ">= 0 m"),
        ("velocity_std", -0.1, ">= 0 m/s"),
        ("acceleration_std", -0.1, ">= 0 m/s²"),
        ("max_coast", 0.0, "> 0 s"),
    ],
)
def test_a_bad_estimator_setting_is_named(key, value, valid):
    with pytest.raises(InvalidInputError) as caught:
        EstimatorModel(**{key: value})
    assert caught.value.name == key
    assert valid in str(caught.value)


def test_the_jerk_density_has_its_own_unit():
    with pytest.raises(InvalidInputError, match="m²/s⁵"):
        EstimatorModel(kind="constant_acceleration", acceleration_noise=-1.0)
