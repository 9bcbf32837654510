"""The scenario schema: every key, its default (the paper's), its valid range.

Sections and keys mirror ``examples/paper.toml``. Each key has a default, a
human-readable description of the valid values (used in error messages) and
a check.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .wheel_speeds import default_wheel_speed_profile

__all__ = [
    "GAIN_CHOICES",
    "GAIN_SETS",
    "MAX_FRAMES",
    "MAX_SAMPLES",
    "MAX_TIME",
    "MAX_WHEEL_SPEED",
    "SCHEMA",
    "Key",
]

#: Gain sets a run can use.
GAIN_SETS = ("optimal", "riccati", "riccati_finite")
#: Values of ``simulation.gains`` (and of ``--gains``).
GAIN_CHOICES = (*GAIN_SETS, "both", "all")
_DYNAMICS = ("pinocchio", "analytic")
#: Longest run and latest knot [s].
MAX_TIME = 3600.0
#: Fastest wheel [rad/s] (100 m/s on a 0.1 m wheel: far past any platform).
MAX_WHEEL_SPEED = 1000.0
#: Largest distance from the world origin [m] (target, start pose).
MAX_DISTANCE = 1e6
#: Fastest initial arm rate [rad/s].
MAX_ARM_RATE = 100.0
#: Most output samples (CSV rows) and recording frames of a run.
MAX_SAMPLES = 1_000_000
MAX_FRAMES = 15_000  # about 10 MB of animation.html
_DEFAULT_PROFILE = default_wheel_speed_profile()


@dataclass(frozen=True)
class Key:
    """One scenario key: default, description of valid values, check, kind."""

    default: Any
    valid: str
    check: Callable[[Any], bool]
    kind: str = "number"  # number | numbers | text


def _numbers(count: int | None, check: Callable[[float], bool] = math.isfinite):
    def ok(values):
        return (count is None or len(values) == count) and all(check(v) for v in values)

    return ok


def _positive(x: float) -> bool:
    return math.isfinite(x) and x > 0.0


def _within(low: float, high: float) -> Callable[[float], bool]:
    return lambda x: low <= x <= high


def _magnitude(most: float) -> Callable[[float], bool]:
    return lambda x: abs(x) <= most


# Bounds keep every derived quantity finite (Q = weight / tolerance^2, the
# Riccati solution, the integrator's steps): far beyond any real robot.
_WEIGHT = _within(1e-6, 1e6)
_JOINT_GAIN_KEYS = {
    "e_max": Key(0.005, "an admissible error in [1e-6, 10] rad", _within(1e-6, 10.0)),
    "e_rate_max": Key(
        0.01, "an admissible error rate in [1e-6, 100] rad/s", _within(1e-6, 100.0)
    ),
    "rate_weight": Key(1.0, "a weight in [1e-6, 1e6]", _WEIGHT),
    "input_weight": Key(1.0, "a weight in [1e-6, 1e6]", _WEIGHT),
}

#: The schema: section -> key -> _Key. Values in SI units, angles in radians.
SCHEMA: dict[str, dict[str, Key]] = {
    "target": {
        "position": Key(
            [100.0, 100.0, 10.0],
            f"3 numbers (x, y, z), each within +-{MAX_DISTANCE:g} m",
            _numbers(3, _magnitude(MAX_DISTANCE)),
            "numbers",
        ),
    },
    "platform": {
        "initial_pose": Key(
            [0.0, 0.0, 0.0],
            f"3 numbers (x, y within +-{MAX_DISTANCE:g} m, heading within +-1000 rad)",
            lambda v: (
                len(v) == 3
                and abs(v[0]) <= MAX_DISTANCE
                and abs(v[1]) <= MAX_DISTANCE
                and abs(v[2]) <= 1000.0
            ),
            "numbers",
        ),
        "knot_times": Key(
            list(_DEFAULT_PROFILE.times),
            f"increasing times in s, starting at 0, at most {MAX_TIME:g}",
            _numbers(None, lambda t: 0.0 <= t <= MAX_TIME),
            "numbers",
        ),
        "right_wheel_speeds": Key(
            list(_DEFAULT_PROFILE.right),
            f"one speed per knot, |speed| <= {MAX_WHEEL_SPEED:g} rad/s",
            _numbers(None, lambda w: abs(w) <= MAX_WHEEL_SPEED),
            "numbers",
        ),
        "left_wheel_speeds": Key(
            list(_DEFAULT_PROFILE.left),
            f"one speed per knot, |speed| <= {MAX_WHEEL_SPEED:g} rad/s",
            _numbers(None, lambda w: abs(w) <= MAX_WHEEL_SPEED),
            "numbers",
        ),
    },
    "arm": {
        "initial_position": Key(
            [0.0, 0.0],
            "2 angles (pan, tilt) within +-1000 rad",
            _numbers(2, _magnitude(1000.0)),
            "numbers",
        ),
        "initial_velocity": Key(
            [0.0, 0.0],
            f"2 rates within +-{MAX_ARM_RATE:g} rad/s",
            _numbers(2, _magnitude(MAX_ARM_RATE)),
            "numbers",
        ),
        "controller_model": Key(
            "pinocchio", f"one of {_DYNAMICS}", lambda v: v in _DYNAMICS, "text"
        ),
    },
    "gains": {
        "horizon": Key(1.0, f"t_f in [0.01, {MAX_TIME:g}] s", _within(0.01, MAX_TIME)),
        "design_initial_error": Key(
            [math.pi, math.pi],
            "2 errors, each 0 or 1e-6 <= |e| <= 10 rad, not 0 with a zero rate",
            _numbers(2, lambda e: e == 0.0 or 1e-6 <= abs(e) <= 10.0),
            "numbers",
        ),
        "design_initial_error_rate": Key(
            [0.0, 0.0],
            f"2 rates, each 0 or 1e-6 <= |rate| <= {MAX_ARM_RATE:g} rad/s",
            _numbers(2, lambda r: r == 0.0 or 1e-6 <= abs(r) <= MAX_ARM_RATE),
            "numbers",
        ),
    },
    "gains.pan": {
        **_JOINT_GAIN_KEYS,
        "position_weight": Key(3.0, "a weight in [1e-6, 1e6]", _WEIGHT),
    },
    "gains.tilt": {
        **_JOINT_GAIN_KEYS,
        "position_weight": Key(2.0, "a weight in [1e-6, 1e6]", _WEIGHT),
    },
    "simulation": {
        "gains": Key(
            "both", f"one of {GAIN_CHOICES}", lambda v: v in GAIN_CHOICES, "text"
        ),
        "duration": Key(
            10.0,
            f"a duration in s, 0 < duration <= {MAX_TIME:g}",
            lambda v: _positive(v) and v <= MAX_TIME,
        ),
        "rtol": Key(
            1e-7,
            "a relative tolerance, 1e-13 <= rtol <= 1e-3",
            lambda v: 1e-13 <= v <= 1e-3,
        ),
        "atol": Key(
            1e-9,
            "an absolute tolerance, 1e-15 <= atol <= 1e-3",
            lambda v: 1e-15 <= v <= 1e-3,
        ),
        "output_rate": Key(
            100.0,
            "a sample rate in Hz, 1 <= rate <= 10000",
            lambda v: 1.0 <= v <= 10000.0,
        ),
    },
    "animation": {
        "gains": Key(
            "optimal", f"one of {GAIN_SETS}", lambda v: v in GAIN_SETS, "text"
        ),
        "frame_rate": Key(
            25.0, "frames per second, 1 <= rate <= 60", lambda v: 1.0 <= v <= 60.0
        ),
    },
}
