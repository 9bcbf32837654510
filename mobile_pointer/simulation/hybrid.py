"""The plant with its joint stops: free and held modes, switched at events.

The run is integrated in segments. In each, every joint is free or held at
a stop (:mod:`.stops`, Eqs. S1-S4 of ``docs/derivations.md``) and the
right-hand side is smooth; ``solve_ivp``'s terminal events end a segment
where a free joint reaches a stop moving into it (``q_i - stop`` crossing
zero) or where a held joint's reaction would have to pull (``-side *
lambda_i`` crossing zero), located to the integrator's event search (the
dense output's root, to machine precision in time). At an impact the
joint is put on its stop and its rate to zero (Eq. S4); the next segment
starts there. Without stops (``arm.joint_stops = false``, or a run whose
joints never reach one) this is one ``solve_ivp`` call, as before.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..dynamics.stop_formulas import contact_depth
from .closed_loop import ClosedLoop
from .segments import Segments
from .stops import (
    IMPACT_SPEED,
    MAX_STOP_EVENTS,
    RELEASE_TOLERANCE,
    JointStops,
    StopChatterError,
    StopEvent,
    StopRecord,
    holding,
    impact_rates,
    stop_record,
)

__all__ = ["HybridPlant"]

Rhs = Callable[..., Any]


class HybridPlant:
    """Integrates a loop's plant through its stops' modes.

    Args:
        loop: The closed loop; its ``locked`` joints are the mode.
        stops: The stops, or None (``arm.joint_stops = false``).
    """

    def __init__(self, loop: ClosedLoop, stops: JointStops | None) -> None:
        self.loop = loop
        self.stops = stops
        self.segments = Segments()
        self.events: list[StopEvent] = []
        self.evaluations = 0  # right-hand sides outside the solver's count
        self.depth = 0.0  # the contact events' depth past the stop [rad]
        loop.locked = {}

    def start(self, t: float, y: np.ndarray, fun: Rhs, args: tuple[Any, ...]) -> None:
        """Hold a joint that starts at a stop, at rest or moving into it."""
        if self.stops is None:
            return
        for joint in (0, 1):
            for side, limit in self.stops.sides(joint):
                if side * (y[joint] - limit) >= 0.0 and side * y[2 + joint] >= 0.0:
                    self._impact(t, y, joint, side, limit)
        self._settle(t, y, fun, args, None)

    def integrate(
        self,
        fun: Rhs,
        span: tuple[float, float],
        y0: np.ndarray,
        args: tuple[Any, ...] = (),
        first_step: float | None = None,
        **options: Any,
    ) -> np.ndarray:
        """From ``span[0]`` to ``span[1]``, segment by segment; the end state.

        Args:
            fun: ``(t, y, *args) -> dy/dt`` (``loop.rhs`` or
                ``loop.plant_rhs``); it reads the loop's mode.
            span: ``(t0, t1)`` [s].
            y0: ``(pan, tilt, pan_rate, tilt_rate)`` at t0.
            args: ``fun``'s extra arguments (a held torque).
            first_step: The first segment's first step (later ones: the
                time left).
            **options: ``solve_ivp``'s method, rtol, atol.

        Raises:
            RuntimeError: If scipy fails.
            StopChatterError: If the joints chatter on a stop (more than
                ``MAX_STOP_EVENTS`` events).
        """
        from scipy.integrate import solve_ivp

        t, t1 = span
        self.depth = contact_depth(float(options["atol"]))
        y = np.array(y0, dtype=float)
        if self.stops is not None:
            self._settle(t, y, fun, args, None)
        while True:
            events = self._events(fun, args)
            step = {} if first_step is None else {"first_step": first_step}
            solution = solve_ivp(
                fun,
                (t, t1),
                y,
                dense_output=True,
                events=[e for e, _ in events] or None,
                args=args or None,
                **options,
                **step,
            )
            if not solution.success:
                raise RuntimeError(f"integration failed: {solution.message}")
            self.evaluations += int(solution.nfev)
            self.segments.append(t, solution.sol, self.loop.locked)
            y = solution.y[:, -1].copy()
            if solution.status != 1:
                return y
            t = float(solution.t[-1])
            k = next(k for k, at in enumerate(solution.t_events) if at.size)
            self._switch(t, y, events[k][1], fun, args)
            if len(self.events) > MAX_STOP_EVENTS:
                raise StopChatterError(t)
            if t >= t1:
                return y
            first_step = None if first_step is None else t1 - t

    def record(self, end: float) -> StopRecord:
        """The stops' metrics of the run up to ``end`` [s]."""
        return stop_record(self.events, self.segments.time_at_stop(end))

    def _events(self, fun: Rhs, args: tuple[Any, ...]) -> list[tuple[Any, tuple]]:
        """The mode's events, each with ``(joint, side, limit)``."""
        if self.stops is None:
            return []
        out: list[tuple[Any, tuple]] = []
        locked = self.loop.locked
        for joint in (0, 1):
            if joint in locked:
                out.append((self._leaving(joint, fun), (joint, 0.0, 0.0)))
                continue
            for side, limit in self.stops.sides(joint):
                event = _reaching(joint, side, limit, self.depth)
                out.append((event, (joint, side, limit)))
        return out

    def _leaving(self, joint: int, fun: Rhs) -> Any:
        """Eq. S5's ``holding`` plus the tolerance: falling through zero."""
        loop = self.loop

        def event(t: float, y: np.ndarray, *args: Any) -> float:
            fun(t, y, *args)
            self.evaluations += 1
            mass = loop.plant.arm_mass(float(y[0]), float(y[1]))
            holds = holding(mass, loop.reaction, loop.locked)
            return holds[joint] + RELEASE_TOLERANCE

        event.terminal = True  # type: ignore[attr-defined]
        event.direction = -1.0  # type: ignore[attr-defined]
        return event

    def _switch(
        self, t: float, y: np.ndarray, what: tuple, fun: Rhs, args: tuple[Any, ...]
    ) -> None:
        joint, side, limit = what
        if side == 0.0:
            del self.loop.locked[joint]
            self.events.append(StopEvent(t, joint, "release", 0.0))
        else:
            self._impact(t, y, joint, side, limit)
        self._settle(t, y, fun, args, joint if side == 0.0 else None)

    def _settle(
        self,
        t: float,
        y: np.ndarray,
        fun: Rhs,
        args: tuple[Any, ...],
        released: int | None,
    ) -> None:
        """The modes consistent at t: held joints pushed, resting ones held.

        A held joint whose stop would pull is freed (``_release``); a free
        joint resting exactly on its stop (freed at this instant, as when
        two held joints' reactions change together) whose acceleration
        points into it is held again without an impact: otherwise rounding
        would make it touch its stop again at once. ``released``, the joint
        the event just freed, is not held again (its event said so).
        """
        assert self.stops is not None
        for _ in range(4):
            self._release(t, y, fun, args)
            resting = [
                (joint, side)
                for joint in (0, 1)
                if joint not in self.loop.locked and joint != released
                for side, limit in self.stops.sides(joint)
                if y[joint] == limit and y[2 + joint] == 0.0
            ]
            held = False
            for joint, side in resting:
                self.evaluations += 1
                if side * fun(t, y, *args)[2 + joint] > 0.0:
                    self.loop.locked[joint] = side
                    self.events.append(StopEvent(t, joint, "contact", 0.0))
                    held = True
            if not held:
                return

    def _impact(
        self, t: float, y: np.ndarray, joint: int, side: float, limit: float
    ) -> None:
        """Put the joint on its stop, its rate to zero (Eq. S4), and hold it.

        Slower than ``IMPACT_SPEED`` it is a resting contact, not an impact.
        """
        speed = abs(float(y[2 + joint]))
        y[joint] = limit
        mass = self.loop.plant.arm_mass(float(y[0]), float(y[1]))
        y[2], y[3] = impact_rates(mass, (y[2], y[3]), joint, self.loop.locked)
        self.loop.locked[joint] = side
        kind = "impact" if speed >= IMPACT_SPEED else "contact"
        self.events.append(StopEvent(t, joint, kind, speed))

    def _release(
        self, t: float, y: np.ndarray, fun: Rhs, args: tuple[Any, ...]
    ) -> None:
        """Free, one at a time, the held joints whose stop would have to pull."""
        locked = self.loop.locked
        while locked:
            fun(t, y, *args)
            self.evaluations += 1
            mass = self.loop.plant.arm_mass(float(y[0]), float(y[1]))
            holds = holding(mass, self.loop.reaction, locked)
            joint = min(holds, key=lambda j: holds[j])
            if holds[joint] >= -RELEASE_TOLERANCE:
                return
            del locked[joint]
            self.events.append(StopEvent(t, joint, "release", 0.0))


def _reaching(joint: int, side: float, limit: float, depth: float) -> Any:
    """``q_i - stop - side * depth``, crossing zero into the stop (+1: rising)."""

    def event(t: float, y: np.ndarray, *args: Any) -> float:
        return float(y[joint] - limit - side * depth)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = side  # type: ignore[attr-defined]
    return event
