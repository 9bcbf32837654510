"""What the compiled loop covers: a decision for every scenario key.

``COVERAGE`` names every leaf key of the scenario with a check: None if the
compiled loop covers the key's value in this scenario, else what it lacks. A
key without an entry is refused when it differs from its default, so a key
added to the scenario later never runs on the compiled path unread; the test
``tests/simulation/test_fast_coverage.py`` fails until the key has an entry,
and compares both paths (or the refusal) for every key.
"""

from __future__ import annotations

from collections.abc import Callable

from ...control import GainSchedule
from ...dynamics import PinocchioArmDynamics
from ...keys import leaf_keys
from ...scenario import Scenario
from ...scenario.conditions import IMU_KEYS
from ..parts import LoopParts

__all__ = ["COVERAGE", "Check", "uncovered"]

#: ``(parts, schedule) -> None`` if covered, else what the compiled loop lacks.
Check = Callable[[LoopParts, GainSchedule], "str | None"]


def covered(parts: LoopParts, schedule: GainSchedule) -> str | None:
    """The compiled loop reads the key (its tables or its settings)."""
    return None


def not_the_loops(parts: LoopParts, schedule: GainSchedule) -> str | None:
    """The key is not the loop's (the recording reads it): nothing to cover."""
    return None


def _continuous(parts: LoopParts) -> bool:
    """Whether the law is compiled (with ticks it runs in Python: any law)."""
    return parts.scenario.controller.rate == 0.0


def _law(parts: LoopParts, schedule: GainSchedule) -> str | None:
    law = parts.scenario.controller.law
    if not _continuous(parts) or law == "computed_torque":
        return None
    return f"controller.law = {law!r} with no controller.rate"


def _controller_model(parts: LoopParts, schedule: GainSchedule) -> str | None:
    if not _continuous(parts) or isinstance(
        parts.controller_dynamics, PinocchioArmDynamics
    ):
        return None
    model = parts.scenario.arm.controller_model
    return f"arm.controller_model = {model!r} with no controller.rate"


def _constant_gains(parts: LoopParts, schedule: GainSchedule) -> str | None:
    if not _continuous(parts) or not schedule.time_varying:
        return None
    return "finite-horizon gains (riccati_finite) with no controller.rate"


def _level(parts: LoopParts, schedule: GainSchedule) -> str | None:
    """The compiled loop's base is level: no ``[platform.attitude]`` yet."""
    kind = parts.scenario.platform.attitude.kind
    if kind == "none":
        return None
    return f"platform.attitude.kind = {kind!r} (a rolling base: RK45 runs it)"


def _keys(*names: str, check: Check = covered) -> dict[str, Check]:
    return dict.fromkeys(names, check)


#: Every scenario key, with the compiled loop's decision for it.
COVERAGE: dict[str, Check] = {
    "robot.config": covered,  # a real head's IK compiled from its chain
    **_keys(
        "target.kind",
        "target.position",
        "target.velocity",
        "target.orbit_centre",
        "target.orbit_radius",
        "target.orbit_height",
        "target.orbit_angular_speed",
        "target.orbit_phase",
        "target.waypoints",
        "target.csv",
    ),
    **_keys(
        "platform.kind",
        "platform.initial_pose",
        "platform.knot_times",
        "platform.right_wheel_speeds",
        "platform.left_wheel_speeds",
        "platform.waypoints",
        "platform.top_speed",
        "platform.acceleration_limit",
        "platform.lateral_acceleration_limit",
        "platform.csv",
        "platform.max_side_slip",
    ),
    **_keys(
        "platform.attitude.kind",
        *(
            f"platform.attitude.{channel}_{name}"
            for channel in ("roll", "pitch", "heave")
            for name in ("amplitude", "period", "phase")
        ),
        "platform.attitude.centre_height",
        "platform.attitude.csv",
        "controller.base_rotation_feedforward",
        # The base's IMU is read only with an attitude (the scenario refuses
        # it on a level base): the compiled loop refuses it with the attitude.
        *(f"sensors.{name}" for name in IMU_KEYS),
        check=_level,
    ),
    **_keys("arm.initial_position", "arm.initial_velocity"),
    # Stops are checked after the run (``path.FastPath``): a run in which a
    # joint goes beyond one is refused; where none binds, the loop is the same.
    "arm.joint_stops": covered,
    "arm.controller_model": _controller_model,
    **_keys(
        "gains.horizon",
        "gains.design_initial_error",
        "gains.design_initial_error_rate",
        *(
            f"gains.{joint}.{name}"
            for joint in ("pan", "tilt")
            for name in (
                "e_max",
                "e_rate_max",
                "position_weight",
                "rate_weight",
                "input_weight",
            )
        ),
    ),
    "simulation.gains": _constant_gains,
    **_keys(
        "simulation.duration",
        "simulation.method",
        "simulation.rtol",
        "simulation.atol",
        "simulation.output_rate",
    ),
    **_keys("animation.gains", "animation.frame_rate", check=not_the_loops),
    "actuators.limits": covered,
    "controller.law": _law,
    **_keys("controller.rate", "controller.latency"),
    **_keys(
        "sensors.seed",
        "sensors.encoder_counts",
        "sensors.angle_noise",
        "sensors.rate_noise",
        "sensors.platform_noise",
        "sensors.rates",
        "sensors.rate_cutoff",
    ),
    # Perception runs at the controller's ticks (the scenario refuses it
    # without a rate), in the Python tick code both paths share.
    **_keys(
        *(
            f"camera.{name}"
            for name in (
                "rate",
                "latency",
                "image_size",
                "focal_length",
                "pixel_noise",
                "depth_noise",
                "dropout",
                "seed",
            )
        ),
        *(
            f"estimator.{name}"
            for name in (
                "kind",
                "acceleration_noise",
                "position_std",
                "velocity_std",
                "acceleration_std",
                "max_coast",
                "feedforward",
            )
        ),
    ),
    **_keys(
        "model_error.mass_scale",
        "model_error.inertia_scale",
        "model_error.payload_mass",
        "model_error.payload_distance",
    ),
    **_keys("disturbance.yaw_acceleration", "disturbance.yaw_frequency"),
}


def uncovered(parts: LoopParts, schedule: GainSchedule) -> str | None:
    """What the compiled loop lacks for this scenario and gains, or None.

    A key with no decision in ``COVERAGE`` is lacking unless it keeps its
    default.
    """
    defaults = leaf_keys(Scenario())
    for name, (_, value) in leaf_keys(parts.scenario).items():
        check = COVERAGE.get(name)
        if check is None:
            if value != defaults[name][1]:
                return f"{name} = {value!r} (no decision for this key yet)"
            continue
        lacking = check(parts, schedule)
        if lacking is not None:
            return lacking
    return None
