"""M_M and h_M as arrays, for tests that compare them with references."""

from __future__ import annotations

import numpy as np

import mobile_pointer as mp


def arm_matrices(
    robot: mp.Robot, q, v, a, method: str = "pinocchio"
) -> tuple[np.ndarray, np.ndarray]:
    terms = mp.arm_dynamics(robot, method)(
        np.asarray(q, dtype=float),
        np.asarray(v, dtype=float),
        np.asarray(a, dtype=float),
    )
    return terms.mass_matrix, terms.bias
