"""What the loop gives at one instant, and the run's columns made from it.

One field list, :class:`LoopSample`, serves both integration paths: the
reference loop returns a ``LoopSample[float]`` per output time, the compiled
loop fills rows whose columns are ``COLUMN`` (a ``LoopSample[int]`` of the
field positions), and :func:`sampled_run` turns either's rows into the run's
columns, the platform's demands and the time out of reach.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Generic, NamedTuple, TypeVar

import numpy as np

from ..motion import PlatformDemands, peak_demands
from .stops import StopRecord

if TYPE_CHECKING:
    from .perceived import PerceptionLog

__all__ = [
    "COLUMN",
    "CSV_COLUMNS",
    "HeldCommand",
    "LoopSample",
    "Sampled",
    "sampled_run",
]

T = TypeVar("T")


class LoopSample(NamedTuple, Generic[T]):
    """Everything the loop computes at one instant (SI units, radians).

    Attributes:
        x: Platform reference point, world x [m].
        y: World y [m].
        heading: Platform heading (the plant's: with any disturbance) [rad].
        speed: Platform speed along its heading [m/s].
        yaw_rate: Platform yaw rate [rad/s].
        acceleration: Platform acceleration along its path [m/s^2].
        yaw_acceleration: Platform yaw acceleration [rad/s^2].
        pan: Pan of the arm [rad].
        tilt: Tilt [rad].
        pan_rate: Pan rate [rad/s].
        tilt_rate: Tilt rate [rad/s].
        pan_des: Desired pan, in (-pi, pi] [rad].
        tilt_des: Desired tilt [rad].
        pan_rate_des: Desired pan rate [rad/s].
        tilt_rate_des: Desired tilt rate [rad/s].
        pan_acc_des: Desired pan acceleration [rad/s^2].
        tilt_acc_des: Desired tilt acceleration [rad/s^2].
        tau_pan: Pan torque the controller commands [N m].
        tau_tilt: Tilt torque the controller commands [N m].
        pan_error: Pan pointing error, wrapped to (-pi, pi] [rad].
        tilt_error: Tilt error [rad].
        pan_acc: Pan acceleration of the plant [rad/s^2].
        tilt_acc: Tilt acceleration of the plant [rad/s^2].
        pan_measured: Pan the controller last measured [rad].
        tilt_measured: Tilt the controller last measured [rad].
        tau_pan_applied: Pan torque the plant receives (saturated) [N m].
        tau_tilt_applied: Tilt torque the plant receives [N m].
        target_x: The target's world x [m].
        target_y: Its y [m].
        target_z: Its z [m].
        reached: 1 if both desired angles are inside the joint ranges, else
            0 (the reference was clamped).
    """

    x: T
    y: T
    heading: T
    speed: T
    yaw_rate: T
    acceleration: T
    yaw_acceleration: T
    pan: T
    tilt: T
    pan_rate: T
    tilt_rate: T
    pan_des: T
    tilt_des: T
    pan_rate_des: T
    tilt_rate_des: T
    pan_acc_des: T
    tilt_acc_des: T
    tau_pan: T
    tau_tilt: T
    pan_error: T
    tilt_error: T
    pan_acc: T
    tilt_acc: T
    pan_measured: T
    tilt_measured: T
    tau_pan_applied: T
    tau_tilt_applied: T
    target_x: T
    target_y: T
    target_z: T
    reached: T


#: Each field's column in a row of samples (the compiled loop writes rows).
COLUMN: LoopSample[int] = LoopSample._make(range(len(LoopSample._fields)))

#: Trajectory CSV columns, in order (SI units, radians). ``pan_des`` is the
#: desired pan on the same turn as the actual pan (within pi of it), so the
#: two can be plotted together; the error ``pan_error`` is wrapped. The last,
#: ``line_of_sight_error``, is computed from the others after the run: the
#: angle by which the pointing axis misses the target. ``tau_pan_decided``
#: and ``tau_tilt_decided`` are what a ticking controller decided at its last
#: tick, before its latency: ``tau_pan`` is the command in force (decided
#: ``latency`` earlier); without latency, and in continuous control, they
#: are equal. ``pan_at_stop`` and ``tilt_at_stop`` are 1.0 where the joint is
#: held at a stop (``docs/derivations.md``, "Joint stops"), else 0.0.
CSV_COLUMNS: tuple[str, ...] = (
    "t",
    *(
        name
        for name in LoopSample._fields
        if name not in ("acceleration", "yaw_acceleration", "reached")
    ),
    "tau_pan_decided",
    "tau_tilt_decided",
    "pan_at_stop",
    "tilt_at_stop",
    "line_of_sight_error",
)


class HeldCommand(NamedTuple):
    """The torque held since the last controller tick, and what it saw.

    Attributes:
        tau_pan: Commanded pan torque [N m].
        tau_tilt: Commanded tilt torque [N m].
        pan_measured: The tick's measured pan [rad].
        tilt_measured: The tick's measured tilt [rad].
    """

    tau_pan: float
    tau_tilt: float
    pan_measured: float
    tilt_measured: float


class Sampled(NamedTuple):
    """What an integration path gives the run (the reference or the fast one).

    Attributes:
        columns: ``CSV_COLUMNS`` -> array, plus the other sample fields
            (``pan_des`` still in (-pi, pi]).
        at_tf: The loop at exactly t_f.
        rhs_evaluations: Right-hand-side evaluations.
        wall_time_s: Integration wall time [s].
        dense: ``t -> (pan, tilt, pan_rate, tilt_rate)`` at any time.
        unreachable_samples: Output samples with the target out of range.
        platform: The platform's demands.
        stops: What the joint stops did.
        perception: What the camera and the estimator did (None: no camera).
    """

    columns: dict[str, np.ndarray]
    at_tf: LoopSample[float]
    rhs_evaluations: int
    wall_time_s: float
    dense: Callable[[Any], np.ndarray]
    unreachable_samples: int
    platform: PlatformDemands
    stops: StopRecord = StopRecord()
    perception: PerceptionLog | None = None


def sampled_run(
    times: np.ndarray,
    rows: np.ndarray,
    at_tf: np.ndarray,
    wheels: tuple[float, float, float | None],
    rhs_evaluations: int,
    wall_time_s: float,
    dense: Callable[[Any], np.ndarray],
    decided: np.ndarray | None = None,
    at_stop: np.ndarray | None = None,
    stops: StopRecord | None = None,
) -> Sampled:
    """A path's rows as the run's columns, demands and time out of reach.

    Args:
        times: Output times [s], shape (n,).
        rows: One ``LoopSample`` per time, shape (n, len(LoopSample._fields)).
        at_tf: The loop at t_f, shape (len(LoopSample._fields),).
        wheels: ``(R_w, b, wheel speed limit or None)`` [m, m, rad/s].
        rhs_evaluations: Right-hand-side evaluations of the integration.
        wall_time_s: Its wall time [s].
        dense: The integration's dense output.
        decided: A ticking controller's decisions, ``(t, tau_pan,
            tau_tilt)`` per tick (``DiscreteController.decided``); None in
            continuous control (the decision is the command).
        at_stop: 1.0 where pan, tilt is held at a stop, shape (n, 2); None:
            never (the compiled path, which runs only where no stop binds).
        stops: The stops' record (None: none reached).
    """
    columns = {name: rows[:, k] for k, name in enumerate(LoopSample._fields)}
    columns["t"] = times
    if decided is None or len(decided) == 0:
        columns["tau_pan_decided"] = columns["tau_pan"]
        columns["tau_tilt_decided"] = columns["tau_tilt"]
    else:  # the last tick at or before each time
        tick = np.searchsorted(decided[:, 0], times, side="right") - 1
        tick = np.clip(tick, 0, len(decided) - 1)
        columns["tau_pan_decided"] = decided[tick, 1]
        columns["tau_tilt_decided"] = decided[tick, 2]
    held = np.zeros((times.size, 2)) if at_stop is None else at_stop
    columns["pan_at_stop"], columns["tilt_at_stop"] = held[:, 0], held[:, 1]
    demands = peak_demands(
        columns["speed"],
        columns["yaw_rate"],
        columns["acceleration"],
        columns["yaw_acceleration"],
        *wheels,
    )
    return Sampled(
        columns,
        LoopSample._make(at_tf.tolist()),
        rhs_evaluations,
        wall_time_s,
        dense,
        int(np.count_nonzero(columns["reached"] == 0.0)),
        demands,
        StopRecord() if stops is None else stops,
    )
