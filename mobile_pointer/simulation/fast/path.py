"""One run on the fast path: what it covers, the integration, the output rows.

The rows come from the steps' dense output (the state) and one compiled
loop evaluation per output time (the desired angles, torques and errors at
exactly that time, as the reference path gives them), in one pass.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...control import DiscreteController, GainSchedule, controller_for_law
from ...dynamics import PinocchioArmDynamics
from ...errors import PointingSingularityError, ScenarioError
from ...pointing import HeadPointingIK
from ...robot import PaperRobot
from ..closed_loop import saturate_pair
from ..conditions import Sensors
from ..parts import LoopParts
from ..perceived import PerceptionLog, perception_for
from ..piecewise import unstable_loop
from ..run import PanAxisCrossingError, uniform_times
from ..samples import COLUMN, HeldCommand, Sampled, sampled_run
from .cache import cache_folder, compile_notice
from .coverage import uncovered
from .driver import DivergedError, FastLoop
from .tables import loop_table

__all__ = ["FastPath"]


class FastPath:
    """The compiled loop (``simulation.method = "RK45-fast"``)."""

    def require_covered(self, parts: LoopParts, schedule: GainSchedule) -> None:
        """Refuse what the compiled loop does not cover (``coverage.COVERAGE``)."""
        lacking = uncovered(parts, schedule)
        if lacking is not None:
            raise ScenarioError(
                "simulation.method",
                parts.scenario.simulation.method,
                "'RK45', 'Radau' or 'LSODA' here: 'RK45-fast' covers every robot, "
                "with computed torque on a Pinocchio model and constant "
                "gains, or with any law, model and gains at a controller rate",
                f"it does not cover {lacking}",
            )

    def run(
        self, parts: LoopParts, schedule: GainSchedule, times: np.ndarray
    ) -> Sampled:
        """The run, compiled (``IntegrationPath.run``).

        The first run on a cold cache compiles the loop, and says so on
        stderr (``cache.compile_notice``).
        """
        with compile_notice(cache_folder()):
            return self._run(parts, schedule, times)

    def _run(
        self, parts: LoopParts, schedule: GainSchedule, times: np.ndarray
    ) -> Sampled:
        sc = parts.scenario
        robot = parts.robot
        # A real head's IK from its chain; the paper robot's Eq. 6.
        pointing = parts.pointing
        head = pointing.chain if isinstance(pointing, HeadPointingIK) else None
        table = loop_table(
            parts.platform,
            parts.target,
            robot.pivot_height if isinstance(robot, PaperRobot) else 0.0,
            schedule.at(0.0),
            parts.limits,
            parts.torque_limits,
            (
                sc.disturbance.yaw_acceleration,
                2.0 * math.pi * sc.disturbance.yaw_frequency,
            ),
            head,
        )
        dynamics = parts.controller_dynamics
        plant_model = parts.plant.model
        loop = FastLoop(
            dynamics.model
            if isinstance(dynamics, PinocchioArmDynamics)
            else plant_model,
            plant_model,
        )
        y0 = np.array([*sc.arm.initial_position, *sc.arm.initial_velocity], dtype=float)
        sample_times = np.append(times, sc.gains.horizon)
        ticks, tick = None, None
        if sc.controller.rate > 0.0:
            ticks = uniform_times(sc.simulation.duration, sc.controller.rate)
            tick = _Ticks(parts, schedule)
        start = time.perf_counter()
        try:
            solution = loop.integrate(
                table,
                sc.simulation.duration,
                y0,
                sc.simulation.rtol,
                sc.simulation.atol,
                ticks,
                tick,
                table.limits if sc.arm.joint_stops else None,
            )
        except PointingSingularityError as exc:  # raised at a tick
            assert tick is not None
            raise PanAxisCrossingError(tick.last_time) from exc
        except DivergedError as exc:
            assert tick is not None
            raise unstable_loop(
                sc.controller.rate, exc.time, tick.controller.latency_ticks
            ) from None
        wall_time = time.perf_counter() - start
        # The rows and t_f in time order, a real head's IK branch followed
        # from t = 0 (as on the reference path).
        order = np.argsort(sample_times, kind="stable")
        held = None
        if tick is not None and ticks is not None:
            held = tick.held_at(ticks, sample_times[order])
        rows = np.empty((sample_times.size, len(COLUMN)))
        rows[order] = loop.sample(table, solution, sample_times[order], held)
        return sampled_run(
            times,
            rows[:-1],
            rows[-1],
            (robot.wheel_radius, robot.track, robot.wheel_speed_limit),
            solution.rhs_evaluations,
            wall_time,
            solution,
            None if tick is None else np.array(tick.controller.decided, dtype=float),
            solution.at_stop(times),
            solution.record(sc.simulation.duration),
        )._replace(perception=None if tick is None else tick.log())


class _Ticks:
    """The discrete controller at each tick, as ``run_discrete`` runs it.

    Sensors, perception (camera, estimator), pointing IK, control law and
    latency in Python, from the reference path's own classes; the torque is
    held and saturated.
    """

    def __init__(self, parts: LoopParts, schedule: GainSchedule) -> None:
        sc = parts.scenario
        law = controller_for_law(sc.controller.law, parts.controller_dynamics, schedule)
        latency = math.ceil(sc.controller.latency * sc.controller.rate - 1e-9)
        pointing, self.perception = perception_for(parts)
        self.controller = DiscreteController(pointing, law, parts.limits, latency)
        self.controller.reset()
        self.sensors = Sensors(sc.sensors, sc.controller.rate)
        self.platform = parts.platform
        self.torque_limits = parts.torque_limits
        self.held: list[HeldCommand] = []
        self.last_time = 0.0

    def __call__(self, t: float, state: np.ndarray) -> tuple[float, float]:
        self.last_time = t
        measured = self.sensors.measure(*state.tolist())
        nominal = self.platform.state(t)
        seen = self.sensors.platform(nominal)
        if self.perception is not None:
            self.perception.tick(t, state, measured, seen, nominal)
        command = self.controller.step(t, measured, seen)
        self.held.append(
            HeldCommand(command.tau_pan, command.tau_tilt, measured.pan, measured.tilt)
        )
        torque = command.tau_pan, command.tau_tilt
        if self.torque_limits is not None:
            torque = saturate_pair(*torque, self.torque_limits)
        return torque

    def log(self) -> PerceptionLog | None:
        """What perception did (None: no camera)."""
        return None if self.perception is None else self.perception.log()

    def held_at(self, ticks: np.ndarray, times: np.ndarray) -> np.ndarray:
        """The held command and its measured angles at each time, (n, 4)."""
        k = np.searchsorted(ticks, times, side="right") - 1
        k = np.clip(k, 0, len(self.held) - 1)
        return np.array(self.held, dtype=float)[k]
