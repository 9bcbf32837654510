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
    kind: str = "number"  # number | numbers | text | integer


def _numbers(count: int | None, check: Callable[[float], bool] = math.isfinite):
    def ok(values):
        return (count is None or len(values) == count) and all(check(v) for v in values)

    return ok


def _positive(x: float) -> bool:
    return math.isfinite(x) and x > 0.0


_JOINT_GAIN_KEYS = {
    "e_max": Key(0.005, "an admissible error > 0 rad", _positive),
    "e_rate_max": Key(0.01, "an admissible error rate > 0 rad/s", _positive),
    "rate_weight": Key(1.0, "a weight > 0", _positive),
    "input_weight": Key(1.0, "a weight > 0", _positive),
}

#: The schema: section -> key -> _Key. Values in SI units, angles in radians.
SCHEMA: dict[str, dict[str, Key]] = {
    "target": {
        "position": Key(
            [100.0, 100.0, 10.0],
            "3 finite numbers (x, y, z) in m",
            _numbers(3),
            "numbers",
        ),
    },
    "platform": {
        "initial_pose": Key(
            [0.0, 0.0, 0.0],
            "3 finite numbers (x [m], y [m], heading [rad])",
            _numbers(3),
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
            [0.0, 0.0], "2 finite angles (pan, tilt) in rad", _numbers(2), "numbers"
        ),
        "initial_velocity": Key(
            [0.0, 0.0], "2 finite rates in rad/s", _numbers(2), "numbers"
        ),
        "controller_model": Key(
            "pinocchio", f"one of {_DYNAMICS}", lambda v: v in _DYNAMICS, "text"
        ),
    },
    "gains": {
        "horizon": Key(1.0, "t_f > 0 s", _positive),
        "design_initial_error": Key(
            [math.pi, math.pi],
            "2 finite errors in rad, not both zero with a zero rate",
            _numbers(2),
            "numbers",
        ),
        "design_initial_error_rate": Key(
            [0.0, 0.0], "2 finite rates in rad/s", _numbers(2), "numbers"
        ),
    },
    "gains.pan": {
        **_JOINT_GAIN_KEYS,
        "position_weight": Key(3.0, "a weight > 0", _positive),
    },
    "gains.tilt": {
        **_JOINT_GAIN_KEYS,
        "position_weight": Key(2.0, "a weight > 0", _positive),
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
