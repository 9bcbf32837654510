"""Scenario sections for perception in the loop (``docs/perception.md``).

``[camera]`` (a pinhole camera on the pointing frame) and ``[estimator]``
(what the controller believes of the target). Defaults: no camera
(``camera.rate = 0``) and the oracle estimator, so a scenario without these
sections runs exactly the loop without perception, bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, get_args

from ..errors import ScenarioError
from ..keys import Bound, Choice, Flag, Integer, Real, Reals, key
from .conditions import ControllerConfig, SensorsConfig

__all__ = [
    "ESTIMATOR_KINDS",
    "CameraConfig",
    "EstimatorConfig",
    "EstimatorKind",
    "check_perception",
]

#: Values of ``estimator.kind``.
EstimatorKind = Literal["oracle", "constant_velocity", "constant_acceleration"]
ESTIMATOR_KINDS: tuple[EstimatorKind, ...] = get_args(EstimatorKind)

#: Camera rate and controller rate must be whole multiples within this [-].
RATIO_TOLERANCE = 1e-9


@dataclass(frozen=True)
class CameraConfig:
    """``[camera]``: a pinhole camera on the pointing frame (its axis)."""

    rate: float = key(
        0.0,
        Real(Bound(1.0, 1000.0, "Hz", zero=True)),
        "frame rate [Hz]; 0 = no camera (the controller knows the target)",
    )
    latency: float = key(
        0.0, Real(Bound(0.0, 1.0, "s")), "capture to detection available [s]"
    )
    image_size: tuple[float, ...] = key(
        (640.0, 480.0),
        Reals(Bound(1.0, 100_000.0, "px"), ("width", "height"), rule="integers"),
        "image width and height [px]",
    )
    focal_length: float = key(
        525.0,
        Real(Bound(1.0, 1e6, "px")),
        "f [px] (the field of view is 2 atan(width / 2f))",
    )
    pixel_noise: float = key(0.0, Real(Bound(0.0, 1000.0, "px")), "std of u, v [px]")
    depth_noise: float = key(
        0.0,
        Real(Bound(0.0, 10.0, "1/m")),
        "k of the depth's std k z^2 [1/m] (bearing-only, inf, is not supported)",
    )
    dropout: float = key(
        0.0, Real(Bound(0.0, 1.0)), "probability a frame has no detection"
    )
    seed: int = key(0, Integer(Bound(0.0, 1e9)), "camera noise generator seed")


@dataclass(frozen=True)
class EstimatorConfig:
    """``[estimator]``: the target the controller points at."""

    kind: EstimatorKind = key(
        "oracle",
        Choice(ESTIMATOR_KINDS),
        "'oracle' (the exact target) or a Kalman filter on the camera",
    )
    acceleration_noise: float = key(
        1.0,
        Real(Bound(0.0, 1e6)),
        "process noise q: white acceleration [m^2/s^3] (constant_velocity) "
        "or white jerk [m^2/s^5] (constant_acceleration)",
    )
    position_std: float = key(
        0.0, Real(Bound(0.0, 100.0, "m")), "added to the first detection's std [m]"
    )
    velocity_std: float = key(
        1.0, Real(Bound(0.0, 100.0, "m/s")), "initial velocity std [m/s]"
    )
    acceleration_std: float = key(
        1.0,
        Real(Bound(0.0, 1000.0, "m/s^2")),
        "initial acceleration std [m/s^2] (constant_acceleration)",
    )
    max_coast: float = key(
        0.5,
        Real(Bound(1e-3, 3600.0, "s")),
        "prediction without detections before the target is lost [s]",
    )
    feedforward: bool = key(
        True,
        Flag(),
        "the estimate's velocity and acceleration in the IK (false: position only)",
    )


def check_perception(
    camera: CameraConfig,
    estimator: EstimatorConfig,
    controller: ControllerConfig,
    sensors: SensorsConfig,
) -> None:
    """Checks across the perception keys (each names the key to change).

    Raises:
        ScenarioError: A camera, an estimator or differentiated rates
            without a controller rate (they act at its ticks); an estimator
            without a camera; a camera rate that does not divide the
            controller's (frames are captured at ticks); an image size that
            is not whole pixels; measured rate noise with differentiated
            rates.
    """
    ticking = "set controller.rate > 0 (it acts at the controller's ticks)"
    if controller.rate == 0.0:
        for name, value, valid in (
            ("estimator.kind", estimator.kind, "oracle"),
            ("camera.rate", camera.rate, 0.0),
            ("sensors.rates", sensors.rates, "measured"),
        ):
            if value != valid:
                raise ScenarioError(
                    name,
                    value,
                    f"{valid!r} while controller.rate = 0 (continuous control); "
                    + ticking,
                )
    if estimator.kind != "oracle" and camera.rate == 0.0:
        raise ScenarioError(
            "estimator.kind",
            estimator.kind,
            "'oracle' while camera.rate = 0 (no camera); set camera.rate in "
            "[1, 1000] Hz (and controller.rate > 0) for an estimator",
        )
    if camera.rate > 0.0:
        ratio = controller.rate / camera.rate
        if abs(ratio - round(ratio)) > RATIO_TOLERANCE * ratio or round(ratio) < 1:
            raise ScenarioError(
                "camera.rate",
                camera.rate,
                f"controller.rate = {controller.rate:g} Hz divided by a whole "
                "number (frames are captured at the controller's ticks)",
            )
    for k, size in enumerate(camera.image_size):
        if size != math.floor(size):
            raise ScenarioError(
                f"camera.image_size[{k}]", size, "a whole number of pixels >= 1"
            )
    if sensors.rates == "differentiated" and sensors.rate_noise != 0.0:
        raise ScenarioError(
            "sensors.rate_noise",
            sensors.rate_noise,
            "0 when sensors.rates = 'differentiated' (the rates come from "
            "the noisy encoder angles)",
        )
