"""Closed-loop simulation: prescribed platform, computed-torque arm (Section 5).

The state ``(pan, tilt, pan_rate, tilt_rate)`` is integrated by
Dormand-Prince 5(4) and sampled on a uniform grid from the dense output:
on the reference path (:mod:`.reference_path`: ``solve_ivp`` with
:class:`~mobile_pointer.simulation.closed_loop.ClosedLoop` as right-hand
side, or Radau, LSODA, or discrete control piecewise between ticks), or on
the compiled fast path (:mod:`.fast`, ``simulation.method = "RK45-fast"``).
Stiff loops are refused before they run
(:mod:`~mobile_pointer.simulation.stiffness`); ``"auto"`` is resolved once
into one of those (:mod:`~mobile_pointer.simulation.methods`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..control import GAIN_SETS, GainSchedule, GainSet
from ..errors import InvalidInputError, PointingSingularityError, ScenarioError
from ..motion import spatial_motion
from ..pointing import line_of_sight_error
from ..robot import CONFIGURATION_NAMES, Robot
from ..scenario import MAX_RHS_EVALUATIONS, Scenario, design_gains, robot_for
from ..scenario.schema import SimulationConfig
from ..values import ARM_JOINTS, Joints
from .attitude_loop import ATTITUDE_COLUMNS, attitude_columns
from .methods import Choice, Integrators, integration_path, with_method
from .parts import loop_parts
from .perceived_rows import PERCEPTION_COLUMNS, perception_columns
from .run import PanAxisCrossingError, Run, uniform_times
from .samples import CSV_COLUMNS, Sampled
from .stiffness import RK45_STABILITY, rk45_estimate

__all__ = [
    "RK45_STABILITY",
    "PointingSimulation",
    "integration_path",
    "load_compiled",
    "rk45_estimate",
    "simulate",
]


#: The key of each target kind that places the target.
_TARGET_KEY = {
    "fixed": "position",
    "velocity": "position",
    "orbit": "orbit_centre",
    "waypoints": "waypoints",
    "csv": "csv",
}


class PointingSimulation:
    """The paper's closed loop for one scenario (checked once, run many times).

    ``simulation.method = "auto"`` is resolved here, once for the scenario's
    gain sets (a set run besides them: at its first run, by itself), into
    ``method`` for the reason ``method_reason`` (:mod:`.methods`).

    Args:
        robot: The robot (its URDF gives every physical parameter).
        scenario: The resolved scenario.

    Raises:
        ScenarioError: If the initial tilt is outside the joint limits, or
            the target lies on the pan axis at t = 0. A target out of the
            pan or tilt range is no error: the desired angles are clamped to
            it and the run reports the time out of reach.
    """

    def __init__(self, robot: Robot, scenario: Scenario) -> None:
        self.robot = robot
        self.scenario = scenario
        self.parts = loop_parts(robot, scenario)
        for k, joint in enumerate(ARM_JOINTS):
            value, limit = scenario.arm.initial_position[k], robot.arm_limits[k]
            if not limit.lower <= value <= limit.upper:
                raise ScenarioError(
                    f"arm.initial_position[{k}]",
                    value,
                    f"a {joint} angle in [{limit.lower:g}, {limit.upper:g}] rad "
                    f"(the URDF's limits of {robot.name}'s {joint} joint)",
                )
        try:
            self.parts.pointing.reference(self.parts.platform.state(0.0))
        except PointingSingularityError as exc:
            raise self._singular(exc, "at t = 0 s") from None
        self._designs: dict[str, GainSchedule] = {}
        self._schedules: dict[str, GainSchedule] = {}
        self.integrators = Integrators(lambda: self.parts, self._design)
        self.method, self.method_reason, self.path = self.integrators.resolve(
            scenario.gain_sets()
        )

    def _design(self, name: GainSet) -> GainSchedule:
        """The gains of set ``name`` (designed once)."""
        if name not in self._designs:
            self._designs[name] = design_gains(self.scenario, name)
        return self._designs[name]

    def require_affordable(self, names: tuple[GainSet, ...]) -> None:
        """Refuse, before any of them runs, gain sets too stiff for RK45.

        Raises:
            ScenarioError: Naming ``simulation.method``, with the estimate.
        """
        for name in names:
            self._schedule(name)

    def _schedule(self, name: GainSet) -> GainSchedule:
        """The gains of set ``name``, once known affordable (and covered)."""
        if name in self._schedules:
            return self._schedules[name]
        sc = self.scenario
        choice = self.integrators.of(name)
        schedule = self._design(name)
        pole, evaluations = rk45_estimate(schedule, sc.simulation.duration)
        rk45 = choice.method.startswith("RK45")
        if rk45 and evaluations > MAX_RHS_EVALUATIONS:
            raise ScenarioError(
                "simulation.method",
                sc.simulation.method,
                f"'Radau' or 'LSODA' for this loop (RK45 is refused past "
                f"{MAX_RHS_EVALUATIONS} right-hand sides, about 10 s)",
                f"the {name} gains put the fastest pole at {pole:.3g} 1/s, so "
                f"RK45 would need about {evaluations:.2g} right-hand sides",
            )
        choice.path.require_covered(with_method(self.parts, choice.method), schedule)
        self._schedules[name] = schedule
        return schedule

    def _singular(self, exc: PointingSingularityError, when: str) -> ScenarioError:
        """The error naming the key that put the target there (its kind's)."""
        target = self.scenario.target
        name = _TARGET_KEY[target.kind]
        value = getattr(target, name)
        return ScenarioError(
            f"target.{name}",
            list(value) if isinstance(value, tuple) else value,
            exc.valid,
            f"{when}: {exc.detail}",
        )

    def run(self, name: GainSet) -> Run:
        """Simulate with gain set ``name``.

        Args:
            name: One of ``GAIN_SETS``.

        Returns:
            The run.

        Raises:
            InvalidInputError: For an unknown gain set, naming the valid ones.
            ScenarioError: If RK45 would be too slow for these gains (naming
                ``simulation.method``), or if the pan axis passes through the
                target during the run (pan undefined).
        """
        if name not in GAIN_SETS:
            raise InvalidInputError("gains", name, f"one of {GAIN_SETS}")
        sc = self.scenario
        schedule = self._schedule(name)
        choice = self.integrators.of(name)
        times = uniform_times(sc.simulation.duration, sc.simulation.output_rate)
        try:
            load_s = self.integrators.load(choice, schedule)
            parts = with_method(self.parts, choice.method)
            sampled = choice.path.run(parts, schedule, times)
        except PanAxisCrossingError as crossing:
            now = self.parts.attitude  # on a rolling base: the true one, no IMU
            sensing = now is not None and now.sensing
            if now is not None:
                now.sensing = False
            try:
                self.parts.pointing.reference(self.parts.platform.state(crossing.time))
            except PointingSingularityError as exc:
                raise self._singular(exc, f"at t = {crossing.time:.6g} s") from None
            finally:
                if now is not None:
                    now.sensing = sensing
            raise
        return self._assemble(name, schedule, sampled, choice, load_s)

    def _assemble(
        self,
        name: GainSet,
        schedule: GainSchedule,
        sampled: Sampled,
        choice: Choice,
        load_s: float,
    ) -> Run:
        """The run from what its integration path sampled."""
        sc = self.scenario
        columns, dense = sampled.columns, sampled.dense
        # The desired pan on the actual pan's turn (the IK gives (-pi, pi]).
        turns = np.round((columns["pan"] - columns["pan_des"]) / (2.0 * math.pi))
        columns["pan_des"] = columns["pan_des"] + 2.0 * math.pi * turns
        columns["line_of_sight_error"] = line_of_sight_error(
            self.robot,
            np.column_stack([columns[k] for k in CONFIGURATION_NAMES]),
            np.column_stack([columns[f"target_{axis}"] for axis in "xyz"]),
        )
        names = CSV_COLUMNS
        if sampled.perception is not None:
            columns.update(perception_columns(sampled.perception, self.robot, columns))
            names = (*CSV_COLUMNS, *PERCEPTION_COLUMNS)
        if self.parts.attitude is not None:  # the line of sight on the rolling base
            attitude = self.parts.attitude.attitude
            columns.update(attitude_columns(self.robot, attitude, columns))
            names = (*names, *ATTITUDE_COLUMNS)
        platform, target = self.parts.platform, self.parts.target

        def configuration(t: float) -> np.ndarray:
            p = platform.state(t)
            pan, tilt, _, _ = dense(t)
            return np.array([p.x, p.y, p.heading, pan, tilt])

        base_pose: Callable[[float], np.ndarray] | None = None
        now = self.parts.attitude
        if now is not None:  # the rolling base's pose, for the views

            def rolling_pose(t: float) -> np.ndarray:
                motion = spatial_motion(
                    platform.state(t), now.attitude.at(t), now.centre_height
                )
                pose = np.eye(4)
                pose[:3, :3] = motion.rotation
                pose[:3, 3] = motion.position
                return pose

            base_pose = rolling_pose

        return Run(
            name=name,
            schedule=schedule,
            columns={k: columns[k] for k in names},
            horizon=sc.gains.horizon,
            error_at_tf=Joints(sampled.at_tf.pan_error, sampled.at_tf.tilt_error),
            e_max=Joints(sc.gains.pan.e_max, sc.gains.tilt.e_max),
            rhs_evaluations=sampled.rhs_evaluations,
            wall_time_s=sampled.wall_time_s,
            configuration=configuration,
            target=lambda t: np.array(target.at(t)[:3]),
            limits=self.robot.arm_limits,
            torque_limited=self.parts.torque_limits is not None,
            unreachable_time=sc.simulation.duration
            * sampled.unreachable_samples
            / columns["t"].size,
            integration_tolerance=Joints(
                *(
                    sc.simulation.atol
                    + sc.simulation.rtol * float(np.max(np.abs(columns[j])))
                    for j in ARM_JOINTS
                )
            ),
            platform=sampled.platform,
            robot_name=self.robot.name,
            scenario=sc,
            robot=self.robot,
            stops=sampled.stops,
            method=choice.method,
            method_reason=choice.reason,
            cache_load_s=load_s,
            perception=sampled.perception,
            base_pose=base_pose,
        )


def load_compiled(robot: Robot | None = None) -> float:
    """Import and load the compiled path in this process, before a run needs it.

    Once loaded, ``"auto"`` counts no load for it (a sweep's worker, a
    notebook); on a cold cache this compiles it (about 30 s of CPU).

    Args:
        robot: The robot of the warm-up run (the paper's if None).

    Returns:
        The seconds it took [s] (0 if the process had loaded it).
    """
    sc = Scenario(simulation=SimulationConfig(method="RK45-fast"))
    simulation = PointingSimulation(robot or robot_for(sc), sc)
    choice = simulation.integrators.of("optimal")
    return simulation.integrators.load(choice, simulation._schedule("optimal"))


def simulate(
    robot: Robot, scenario: Scenario | None = None, gains: GainSet = "optimal"
) -> Run:
    """Run one scenario with one gain set.

    Args:
        robot: The robot.
        scenario: The resolved scenario (the paper's if None).
        gains: One of ``GAIN_SETS``.

    Returns:
        The run.

    Raises:
        InvalidInputError: For an unknown gain set.
        ScenarioError: If the scenario cannot be run on this robot.
    """
    return PointingSimulation(robot, scenario or Scenario()).run(gains)
