"""The fast path's Python side: the Pinocchio calls between compiled stages.

Per right-hand side the compiled generator (:mod:`.dp5`) leaves Pinocchio's
inputs in place and yields; the driver makes three calls on the same arrays
(the controller's RNEA, the plant's CRBA and RNEA), whose results the
generator reads through views of ``data.tau`` and ``data.M``: nothing is
converted or allocated per evaluation.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin

from ..run import PanAxisCrossingError
from ..samples import COLUMN, LoopSample
from ..segments import held_time
from ..stops import (
    MAX_STOP_EVENTS,
    StopChatterError,
    StopEvent,
    StopRecord,
    stop_record,
)
from .dp5 import integrate
from .events import EVENT_COLUMNS, KIND_NAMES
from .layout import (
    PROGRESS,
    SLOT,
    LoopArrays,
    Progress,
    Request,
    Scratch,
    Status,
    loop_ref,
)
from .rows import FIRST_COLUMN, SIDE_COLUMN, STEP_COLUMNS, dense, modes, sample
from .tables import LoopTable

__all__ = ["DivergedError", "FastLoop", "FastSolution"]

_CHUNK = 1024  # accepted steps kept per chunk


class FastSolution:
    """Accepted steps with scipy's dense output between them.

    Attributes:
        steps: One row per step: ``t, h, y (4), Q (16)``, the plant's mode
            and a segment's start (``rows.STEP_COLUMNS``).
        rhs_evaluations: Right-hand-side evaluations.
        events: The stop events, one ``(time, joint, kind, speed)`` row each.
    """

    def __init__(
        self,
        steps: np.ndarray,
        rhs_evaluations: int,
        events: np.ndarray | None = None,
    ) -> None:
        self.steps = steps
        self.rhs_evaluations = rhs_evaluations
        self.events = np.zeros((0, EVENT_COLUMNS)) if events is None else events

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """The state at t (shape (4,)) or at each of several times (4, n)."""
        times = np.atleast_1d(np.asarray(t, dtype=float))
        states = dense(self.steps, times)
        return states[:, 0] if np.ndim(t) == 0 else states

    def at_stop(self, times: np.ndarray) -> np.ndarray:
        """1.0 where a joint is held at a stop, else 0.0: shape (n, 2).

        A run in which no joint was held needs no look-up: nor does a new
        process load the compiled one for it.
        """
        times = np.asarray(times, dtype=float)
        if not self.steps[:, SIDE_COLUMN : SIDE_COLUMN + 2].any():
            return np.zeros((times.shape[0], 2))
        return (modes(self.steps, times) != 0.0).astype(float)

    def record(self, end: float) -> StopRecord:
        """The stops' metrics of the run up to ``end`` [s]."""
        first = self.steps[:, FIRST_COLUMN] == 1.0
        sides = self.steps[first, SIDE_COLUMN : SIDE_COLUMN + 2] != 0.0
        held = [(bool(pan), bool(tilt)) for pan, tilt in sides]
        events = [
            StopEvent(float(t), int(joint), KIND_NAMES[int(kind)], float(speed))
            for t, joint, kind, speed in self.events
        ]
        return stop_record(events, held_time(self.steps[first, 0].tolist(), held, end))


class FastLoop:
    """Pinocchio's models and data for the compiled loop (one run at a time).

    Args:
        model: The controller's Pinocchio model.
        plant_model: The plant's (the controller's if None).
    """

    def __init__(self, model: pin.Model, plant_model: pin.Model | None = None) -> None:
        self.model = model
        self.plant_model = model if plant_model is None else plant_model
        for m in (model, self.plant_model):
            if m.nq not in (6, 7) or m.nv != 5:
                raise ValueError(
                    f"the fast path takes the paper's layout (nq 7, or 6 for a "
                    f"pan with limits; nv 5), not nq {m.nq}, nv {m.nv}"
                )
        self.controller = model.createData()
        self.plant = self.plant_model.createData()
        nq, nv = model.nq, model.nv
        self.arrays = LoopArrays(
            q=np.zeros(nq),
            v=np.zeros(nv),
            a=np.zeros(nv),
            q_plant=np.zeros(nq),
            v_plant=np.zeros(nv),
            a_plant=np.zeros(nv),
            tau=self.controller.tau,  # views: Pinocchio writes, numba reads
            mass=self.plant.M,
            bias=self.plant.tau,
            sample=np.zeros(len(LoopSample._fields)),
            scratch=np.zeros(len(Scratch._fields)),
            progress=np.zeros(len(Progress._fields), dtype=np.int64),
        )
        self._check_views()

    def _check_views(self) -> None:
        """The compiled code reads Pinocchio's results through these views."""
        arrays = self.arrays
        q = pin.neutral(self.model)
        ones = np.ones(self.model.nv)
        expected = pin.rnea(self.model, self.controller, q, ones, ones)
        expected_mass = pin.crba(self.plant_model, self.plant, q)
        expected_bias = pin.rnea(self.plant_model, self.plant, q, ones, ones)
        for view, value in (
            (arrays.tau, expected),
            (arrays.mass, expected_mass),
            (arrays.bias, expected_bias),
        ):
            if not np.array_equal(view, value):  # pragma: no cover - a binding change
                raise RuntimeError("Pinocchio's data.tau / data.M are no views here")

    def integrate(
        self,
        table: LoopTable,
        duration: float,
        y0: np.ndarray,
        rtol: float,
        atol: float,
        ticks: np.ndarray | None = None,
        on_tick: Callable[[float, np.ndarray], tuple[float, float]] | None = None,
        stops: np.ndarray | None = None,
    ) -> FastSolution:
        """Integrate from 0 to ``duration`` [s] from the state y0.

        Args:
            table: The run's constants.
            duration: [s].
            y0: ``(pan, tilt, pan_rate, tilt_rate)`` at t = 0.
            rtol: Relative tolerance.
            atol: Absolute tolerance.
            ticks: Controller tick times [s], for discrete control.
            on_tick: ``(t, state) -> (pan, tilt)`` torques [N m] applied
                (held and saturated) until the next tick.
            stops: ``(pan_lower, pan_upper, tilt_lower, tilt_upper)`` [rad],
                the plant's stops (None: none).

        Raises:
            PanAxisCrossingError: If the target comes onto the pan axis.
            DivergedError: If an arm rate passes ``DIVERGED_RATE`` (ticks).
            RuntimeError: If the step size underflows.
            StopChatterError: If the joints chatter on their stops.
        """
        arrays = self.arrays
        scratch, progress = arrays.scratch, arrays.progress
        chunk = np.empty((_CHUNK, STEP_COLUMNS))
        kept: list[np.ndarray] = []
        model, controller = self.model, self.controller
        plant_model, plant = self.plant_model, self.plant
        q, v, a = arrays.q, arrays.v, arrays.a
        q_plant, v_plant, a_plant = arrays.q_plant, arrays.v_plant, arrays.a_plant
        rnea, crba = pin.rnea, pin.crba
        y = np.asarray(y0, dtype=float)
        tick_times = np.zeros(0) if ticks is None else np.asarray(ticks, dtype=float)
        ref = loop_ref(table, arrays)
        limits = np.zeros(0) if stops is None else np.asarray(stops, dtype=float)
        events = np.empty((MAX_STOP_EVENTS + 1, EVENT_COLUMNS))
        steps = integrate(
            0.0, duration, y, rtol, atol, ref, chunk, tick_times, limits, events
        )
        # Plain ints in the loop: an enum member's look-up costs 0.1 us.
        need_loop, need_plant = Request.NEED_LOOP.value, Request.NEED_PLANT.value
        need_tick = Request.NEED_TICK.value
        for request in steps:
            if request == need_loop:
                rnea(model, controller, q, v, a)
                crba(plant_model, plant, q_plant)
                rnea(plant_model, plant, q_plant, v_plant, a_plant)
            elif request == need_plant:  # between ticks: the plant alone
                crba(plant_model, plant, q_plant)
                rnea(plant_model, plant, q_plant, v_plant, a_plant)
            elif request == need_tick:
                assert on_tick is not None
                state = arrays.sample[COLUMN.pan : COLUMN.tilt_rate + 1].copy()
                scratch[SLOT.held_pan], scratch[SLOT.held_tilt] = on_tick(
                    float(scratch[SLOT.time]), state
                )
            elif request == Request.CHUNK_FULL:
                kept.append(chunk.copy())
        self._raise_on(arrays)
        kept.append(chunk[: progress[PROGRESS.steps_in_chunk]].copy())
        return FastSolution(
            np.concatenate(kept),
            int(progress[PROGRESS.evaluations]),
            events[: progress[PROGRESS.stop_events]].copy(),
        )

    def sample(
        self,
        table: LoopTable,
        solution: FastSolution,
        times: np.ndarray,
        held: np.ndarray | None = None,
    ) -> np.ndarray:
        """The loop at each time: one ``LoopSample`` row per time.

        Args:
            table: The run's constants.
            solution: The integration.
            times: Output times [s].
            held: For discrete control, one row per time: the commanded pan
                and tilt torques in force [N m] and the angles measured at
                their tick [rad].

        Raises:
            PanAxisCrossingError: If the target is on the pan axis at a time.
        """
        arrays = self.arrays
        rows = np.empty((times.shape[0], len(LoopSample._fields)))
        model, controller = self.model, self.controller
        plant_model, plant = self.plant_model, self.plant
        q, v, a = arrays.q, arrays.v, arrays.a
        q_plant, v_plant, a_plant = arrays.q_plant, arrays.v_plant, arrays.a_plant
        rnea, crba = pin.rnea, pin.crba
        held_rows = np.zeros((0, 4)) if held is None else np.asarray(held, dtype=float)
        ref = loop_ref(table, arrays)
        arrays.scratch[SLOT.has_previous] = 0.0  # a head's IK: from t = 0 again
        for _ in sample(
            np.asarray(times, dtype=float), solution.steps, ref, rows, held_rows
        ):
            rnea(model, controller, q, v, a)
            crba(plant_model, plant, q_plant)
            rnea(plant_model, plant, q_plant, v_plant, a_plant)
        self._raise_on(arrays)
        return rows

    @staticmethod
    def _raise_on(arrays: LoopArrays) -> None:
        time = float(arrays.scratch[SLOT.time])
        status = arrays.progress[PROGRESS.status]
        if status == Status.ON_PAN_AXIS:
            raise PanAxisCrossingError(time)
        if status == Status.STEP_TOO_SMALL:
            raise RuntimeError(f"step size too small at t = {time}")
        if status == Status.DIVERGED:
            raise DivergedError(time)
        if status == Status.CHATTER:
            raise StopChatterError(time)


class DivergedError(Exception):
    """An arm rate passed ``DIVERGED_RATE`` by ``time`` [s] (a tick's end)."""

    def __init__(self, time: float) -> None:
        super().__init__(f"the arm's rate diverged by t = {time:.4g} s")
        self.time = time
