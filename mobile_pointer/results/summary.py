"""A run's summary (``summary.json``): the metrics a user reads first.

:func:`summarize` computes them from the run's samples; :class:`RunSummary`
holds them, named and frozen, and writes the JSON entry. The keys and their
meaning are the README's (its "summary.json" paragraph).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..control import PDGains
from ..motion import PlatformDemands
from ..simulation import Run
from ..values import ARM_JOINTS, Joints, to_json
from .perception import PerceptionSummary, summarize_perception

__all__ = ["RunSummary", "summarize", "summary_document", "warnings"]


@dataclass(frozen=True)
class RunSummary:
    """One run's entry of ``summary.json`` (SI units, radians).

    Attributes:
        gains: The gains at t = 0.
        time_varying_gains: Whether the gains change in time.
        tf: t_f [s].
        error_at_tf: |e| at t_f [rad].
        e_max: Admissible |e| at t_f [rad].
        tolerance_met_at_tf: |e(t_f)| <= e_max on both joints.
        max_abs_error_after_tf: Largest |e| from t_f on (None: no sample).
        peak_torque: Largest |commanded torque| [N m].
        initial_torque: Commanded torque at t = 0 [N m].
        effort_limit: The URDF's effort limits [N m].
        over_effort_limit: Whether the peak torque exceeds it.
        peak_rate: Largest |joint rate| [rad/s].
        velocity_limit: The URDF's velocity limits [rad/s].
        over_velocity_limit: Whether the peak rate exceeds it.
        applied_peak_torque: Largest |torque the plant got| [N m].
        saturated_fraction: Share of samples whose commanded torque is beyond
            the effort limit (0 unless torques are limited).
        rms_error_after_tf: RMS of e from t_f on [rad] (None: no sample).
        settling_time: Time of the last sample with |e| > e_max [s] (0 if
            none, None if that is the last sample).
        tolerance_met: |e| <= e_max at every sample from t_f on, both joints.
        unreachable_time: How long the target was out of the joint ranges [s].
        time_at_stop: How long each joint was held at a stop [s].
        stop_impacts: How many times each joint hit a stop.
        max_impact_speed: Each joint's largest rate at an impact [rad/s] (0
            without impacts).
        max_line_of_sight_error_after_tf: Largest angle between the pointing
            axis and the line to the target from t_f on [rad] (None: no sample).
        rms_line_of_sight_error_after_tf: Its RMS from t_f on [rad].
        platform: What the path demands of the base.
        warnings: What a user should know (missed tolerance, limits).
        rhs_evaluations: Right-hand-side evaluations.
        wall_time_s: Integration wall time [s] (the integration alone).
        method: ``simulation.method`` as asked (``"auto"`` by default).
        method_run: The integrator that ran (``"auto"`` resolved).
        method_reason: Why that one, in a few words.
        cache_load_s: Importing and loading the compiled path in this
            process before the run [s] (0: none, or loaded already).
        perception: The camera's and estimator's metrics (None, and no
            key in the JSON, without a camera: ``docs/perception.md``).
        attitude: ``platform.attitude.kind`` on a rolling base (None, and
            no entry in ``summary.json``: a level base).
    """

    gains: Joints[PDGains]
    time_varying_gains: bool
    tf: float
    error_at_tf: Joints[float]
    e_max: Joints[float]
    tolerance_met_at_tf: bool
    max_abs_error_after_tf: Joints[float | None]
    peak_torque: Joints[float]
    initial_torque: Joints[float]
    effort_limit: Joints[float]
    over_effort_limit: Joints[bool]
    peak_rate: Joints[float]
    velocity_limit: Joints[float]
    over_velocity_limit: Joints[bool]
    applied_peak_torque: Joints[float]
    saturated_fraction: Joints[float]
    rms_error_after_tf: Joints[float | None]
    settling_time: Joints[float | None]
    tolerance_met: bool
    unreachable_time: float
    time_at_stop: Joints[float]
    stop_impacts: Joints[int]
    max_impact_speed: Joints[float]
    max_line_of_sight_error_after_tf: float | None
    rms_line_of_sight_error_after_tf: float | None
    platform: PlatformDemands
    warnings: tuple[str, ...]
    rhs_evaluations: int
    wall_time_s: float
    method: str
    method_run: str
    method_reason: str
    cache_load_s: float
    perception: PerceptionSummary | None = None
    attitude: str | None = None

    def to_json(self) -> dict[str, Any]:
        """The entry as ``summary.json`` holds it.

        No ``perception`` without a camera, no ``attitude`` on a level base.
        """
        return {
            f.name: to_json(getattr(self, f.name))
            for f in fields(self)
            if f.name not in ("perception", "attitude")
            or getattr(self, f.name) is not None
        }


def warnings(run: Run) -> tuple[str, ...]:
    """What a user should know: missed tolerance, limits, a target out of reach."""
    out = []
    if run.unreachable_time > 0.0:
        c = run.columns
        missed = float(
            np.max(c["line_of_sight_error"][c["t"] >= run.horizon], initial=0)
        )
        out.append(
            f"{run.name} gains: the target was out of the joints' reach for "
            f"{run.unreachable_time:.3g} s of {c['t'][-1]:g} s (the arm waited at "
            f"a limit); the line of sight missed it by up to {missed:.3g} rad "
            "after t_f (line_of_sight_error)"
        )
    for joint in ARM_JOINTS:
        error, e_max = abs(getattr(run.error_at_tf, joint)), getattr(run.e_max, joint)
        if error > e_max:
            out.append(
                f"{run.name} gains: |{joint} error| at t_f = {run.horizon:g} s "
                f"is {error:.3g} rad, over the admissible {e_max:g} rad"
            )
    for joint, limit in zip(ARM_JOINTS, run.limits, strict=True):
        for what, column, most, unit in (
            ("torque", f"tau_{joint}", limit.effort, "N m"),
            ("rate", f"{joint}_rate", limit.velocity, "rad/s"),
        ):
            peak = float(np.max(np.abs(run.columns[column])))
            if peak > most and not (what == "torque" and run.torque_limited):
                out.append(
                    f"{run.name} gains: peak {joint} {what} {peak:.3g} {unit} "
                    f"exceeds the URDF limit {most:g} {unit} (the controller "
                    "does not saturate)"
                )
    return tuple(out)


def _per_joint(function: Any) -> Joints[Any]:
    return Joints(*(function(joint) for joint in ARM_JOINTS))


def summarize(run: Run) -> RunSummary:
    """The run's summary metrics, from its output samples.

    On a rolling base ``attitude`` names the kind (the run's line of sight
    is that base's).
    """
    c = run.columns
    kind = None if run.scenario is None else run.scenario.platform.attitude.kind
    after = c["t"] >= run.horizon
    gains = run.schedule.at(0.0)

    def peak(column: str) -> float:
        return float(np.max(np.abs(c[column])))

    def late_errors(joint: str) -> np.ndarray:
        return np.abs(c[f"{joint}_error"][after])

    def settling(joint: str) -> float | None:
        outside = np.flatnonzero(
            np.abs(c[f"{joint}_error"]) > getattr(run.e_max, joint)
        )
        if outside.size == 0:
            return 0.0
        if outside[-1] == c["t"].size - 1:
            return None
        return float(c["t"][outside[-1]])

    def saturated(joint: str) -> float:
        if not run.torque_limited:
            return 0.0
        effort = getattr(run.limits, joint).effort
        return float(np.mean(np.abs(c[f"tau_{joint}"]) > effort))

    error_at_tf = Joints(abs(run.error_at_tf.pan), abs(run.error_at_tf.tilt))
    sight = c["line_of_sight_error"]
    return RunSummary(
        gains=gains,
        time_varying_gains=run.schedule.time_varying,
        tf=run.horizon,
        error_at_tf=error_at_tf,
        e_max=run.e_max,
        tolerance_met_at_tf=all(
            e <= m for e, m in zip(error_at_tf, run.e_max, strict=True)
        ),
        max_abs_error_after_tf=_per_joint(
            lambda j: float(np.max(late_errors(j))) if after.any() else None
        ),
        peak_torque=_per_joint(lambda j: peak(f"tau_{j}")),
        initial_torque=_per_joint(lambda j: float(c[f"tau_{j}"][0])),
        effort_limit=Joints(run.limits.pan.effort, run.limits.tilt.effort),
        over_effort_limit=_per_joint(
            lambda j: peak(f"tau_{j}") > getattr(run.limits, j).effort
        ),
        peak_rate=_per_joint(lambda j: peak(f"{j}_rate")),
        velocity_limit=Joints(run.limits.pan.velocity, run.limits.tilt.velocity),
        over_velocity_limit=_per_joint(
            lambda j: peak(f"{j}_rate") > getattr(run.limits, j).velocity
        ),
        applied_peak_torque=_per_joint(lambda j: peak(f"tau_{j}_applied")),
        saturated_fraction=_per_joint(saturated),
        rms_error_after_tf=_per_joint(
            lambda j: _rms(late_errors(j)) if after.any() else None
        ),
        settling_time=_per_joint(settling),
        tolerance_met=all(
            bool(np.all(late_errors(j) <= getattr(run.e_max, j))) for j in ARM_JOINTS
        ),
        unreachable_time=run.unreachable_time,
        time_at_stop=run.stops.time_at_stop,
        stop_impacts=run.stops.stop_impacts,
        max_impact_speed=run.stops.max_impact_speed,
        max_line_of_sight_error_after_tf=(
            float(np.max(sight[after])) if after.any() else None
        ),
        rms_line_of_sight_error_after_tf=_rms(sight[after]) if after.any() else None,
        platform=run.platform,
        warnings=warnings(run),
        rhs_evaluations=run.rhs_evaluations,
        wall_time_s=run.wall_time_s,
        method=run.method if run.scenario is None else run.scenario.simulation.method,
        method_run=run.method,
        method_reason=run.method_reason,
        cache_load_s=run.cache_load_s,
        perception=summarize_perception(run),
        attitude=None if kind == "none" else kind,
    )


def summary_document(
    scenario: Mapping[str, Any], summaries: Mapping[str, RunSummary]
) -> dict[str, Any]:
    """The ``summary.json`` document: the scenario, each run, their comparison."""
    document: dict[str, Any] = {
        "scenario": dict(scenario),
        "runs": {name: summary.to_json() for name, summary in summaries.items()},
    }
    if "optimal" in summaries and "riccati" in summaries:
        optimal, riccati = summaries["optimal"], summaries["riccati"]
        document["comparison"] = {
            f"{key}_ratio_riccati_to_optimal": {
                joint: _ratio(
                    getattr(getattr(riccati, key), joint),
                    getattr(getattr(optimal, key), joint),
                )
                for joint in ARM_JOINTS
            }
            for key in ("initial_torque", "peak_torque")
        }
    return document


def _rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(values * values)))


def _ratio(numerator: float, denominator: float) -> float | None:
    """|numerator / denominator|, or None (JSON null) for a zero denominator."""
    return abs(numerator / denominator) if denominator != 0.0 else None
