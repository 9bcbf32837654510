"""Dynamics cross-check: Pinocchio, our hand-derived model, the paper as printed.

Behind ``mobile-pointer check``. Random states in path coordinates (the
platform never slides sideways) are fed to the three models; the report
gives the largest discrepancies of M_M and h_M, and for the printed Eqs.
16-17 the error of every term, so each erratum shows with its size in N m.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..choices import MAX_CHECK_SAMPLES
from ..dynamics import arm_dynamics, hand_derived_terms
from ..errors import InvalidInputError
from ..motion import PathState, world_state_from_path
from ..robot import PaperRobot, Robot
from .printed import printed_arm_terms

__all__ = [
    "MAX_SAMPLES",
    "SAMPLE_RANGES",
    "TYPICAL_PAN_ACCELERATION",
    "TYPICAL_STATE",
    "cross_check",
]

#: Most random states of one check (:data:`~mobile_pointer.choices.MAX_CHECK_SAMPLES`).
MAX_SAMPLES = MAX_CHECK_SAMPLES
#: Half-widths of the uniform sampling ranges (SI units).
SAMPLE_RANGES = {
    "speed": 5.0,
    "yaw_rate": 3.0,
    "arm_rate": 5.0,
    "acceleration": 5.0,
    "yaw_acceleration": 5.0,
    "pan_acceleration": 20.0,
}
#: A state of the kind the paper's scenario goes through, for "typical" sizes.
TYPICAL_STATE = PathState(
    heading=0.6,
    pan=0.8,
    tilt=0.5,
    speed=1.0,
    yaw_rate=1.0,
    pan_rate=2.0,
    tilt_rate=1.0,
    acceleration=0.5,
    yaw_acceleration=1.0,
)
#: Pan acceleration [rad/s^2] at the typical state (the printed h_11 uses it).
TYPICAL_PAN_ACCELERATION = 5.0


def _sample(rng: np.random.Generator) -> tuple[PathState, float]:
    r = SAMPLE_RANGES
    state = PathState(
        heading=rng.uniform(-math.pi, math.pi),
        pan=rng.uniform(-math.pi, math.pi),
        tilt=rng.uniform(-0.5, 0.5 * math.pi),
        speed=rng.uniform(-r["speed"], r["speed"]),
        yaw_rate=rng.uniform(-r["yaw_rate"], r["yaw_rate"]),
        pan_rate=rng.uniform(-r["arm_rate"], r["arm_rate"]),
        tilt_rate=rng.uniform(-r["arm_rate"], r["arm_rate"]),
        acceleration=rng.uniform(-r["acceleration"], r["acceleration"]),
        yaw_acceleration=rng.uniform(-r["yaw_acceleration"], r["yaw_acceleration"]),
    )
    return state, rng.uniform(-r["pan_acceleration"], r["pan_acceleration"])


def _term_errors(
    robot: PaperRobot, state: PathState, pan_acc: float
) -> dict[str, float]:
    """Printed minus correct, entry by entry and term by term."""
    params = robot.parameters
    correct = hand_derived_terms(params, state)
    printed = printed_arm_terms(params, state, pan_acc)
    errors = {
        name: getattr(printed, name) - getattr(correct, name)
        for name in ("m11", "m22", "m12")
    }
    for row in ("h_pan", "h_tilt"):
        for term, value in getattr(correct, row).items():
            errors[f"{row}.{term}"] = getattr(printed, row)[term] - value
    return errors


def cross_check(robot: Robot, samples: int = 1000, seed: int = 0) -> dict[str, Any]:
    """Compare the three models of the arm dynamics at random states.

    Args:
        robot: The robot (its URDF must satisfy the hand-derived model).
        samples: Number of random states, 1 to ``MAX_SAMPLES``.
        seed: Seed of the random generator.

    Returns:
        A JSON-ready report (see ``mobile-pointer check --json``).

    Raises:
        InvalidInputError: If ``samples`` is outside 1..MAX_SAMPLES.
        ModelAssumptionError: If the robot is not laid out as the paper's.
    """
    if not isinstance(samples, int) or not 1 <= samples <= MAX_SAMPLES:
        raise InvalidInputError("samples", samples, f"an integer in 1..{MAX_SAMPLES}")
    robot.require_hand_model()
    if not isinstance(robot, PaperRobot):  # pragma: no cover - refused above
        raise TypeError("the paper's robot is needed")
    pinocchio = arm_dynamics(robot, "pinocchio")
    rng = np.random.default_rng(seed)
    stats = {
        key: [0.0, 0.0]
        for key in ("analytic.M", "analytic.h", "printed.M", "printed.h")
    }
    term_max: dict[str, float] = {}
    for _ in range(samples):
        state, pan_acc = _sample(rng)
        q, v, a = world_state_from_path(state, *rng.uniform(-100.0, 100.0, 2))
        reference = pinocchio(q, v, a)
        models = {
            "analytic": hand_derived_terms(robot.parameters, state).matrices(),
            "printed": printed_arm_terms(robot.parameters, state, pan_acc).matrices(),
        }
        for name, terms in models.items():
            for key, got, ref in (
                ("M", terms.mass_matrix, reference.mass_matrix),
                ("h", terms.bias, reference.bias),
            ):
                diff = float(np.abs(got - ref).max())
                entry = stats[f"{name}.{key}"]
                entry[0] = max(entry[0], diff)
                entry[1] = max(entry[1], diff / float(np.abs(ref).max()))
        for term, error in _term_errors(robot, state, pan_acc).items():
            term_max[term] = max(term_max.get(term, 0.0), abs(error))
    typical = _term_errors(robot, TYPICAL_STATE, TYPICAL_PAN_ACCELERATION)

    def pair(key: str) -> dict[str, float]:
        return {"max_abs": stats[key][0], "max_rel": stats[key][1]}

    return {
        "samples": samples,
        "seed": seed,
        "ranges": dict(SAMPLE_RANGES),
        "analytic_vs_pinocchio": {"M": pair("analytic.M"), "h": pair("analytic.h")},
        "printed_vs_pinocchio": {"M": pair("printed.M"), "h": pair("printed.h")},
        "printed_terms": [
            {
                "term": term,
                "unit": "kg m^2" if term.startswith("m") else "N m",
                "max_abs_error": term_max[term],
                "typical_error": typical[term],
            }
            for term in typical
        ],
        "typical_state": {
            **TYPICAL_STATE._asdict(),
            "pan_acceleration": TYPICAL_PAN_ACCELERATION,
        },
    }


def format_report(report: dict[str, Any]) -> str:
    """Human-readable table of a :func:`cross_check` report."""
    lines = [
        f"Dynamics cross-check, {report['samples']} random states "
        f"(seed {report['seed']})",
        "",
    ]
    lines.append(f"{'comparison':32s} {'max abs':>12s} {'max rel':>12s}")
    for name in ("analytic_vs_pinocchio", "printed_vs_pinocchio"):
        for key, value in report[name].items():
            label = f"{name.replace('_', ' ')} {key}"
            lines.append(
                f"{label:32s} {value['max_abs']:12.3e} {value['max_rel']:12.3e}"
            )
    lines += [
        "",
        "Paper as printed (Eqs. 16-17) minus correct, term by term:",
        f"{'term':32s} {'max |error|':>12s} {'typical':>12s}  unit",
    ]
    for row in report["printed_terms"]:
        lines.append(
            f"{row['term']:32s} {row['max_abs_error']:12.3e} "
            f"{row['typical_error']:12.3e}  {row['unit']}"
        )
    return "\n".join(lines)
