"""The fast path's Python side: the Pinocchio calls between compiled stages.

Per right-hand side the compiled generator (:mod:`.dp5`) leaves Pinocchio's
inputs in place and yields; the driver makes three calls on the same arrays
(the controller's RNEA, the plant's CRBA and RNEA), whose results the
generator reads through views of ``data.tau`` and ``data.M``: nothing is
converted or allocated per evaluation.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..run import PanAxisCrossingError
from .dp5 import S_COUNT, S_ERROR, S_EVALUATIONS, STEP_COLUMNS, integrate
from .kernels import W_HELD, W_TICK_STATE, W_TIME, WORK_SIZE
from .rows import dense, sample
from .tables import LoopTable

__all__ = ["DivergedError", "FastLoop", "FastSolution", "SampleColumns"]

_CHUNK = 1024  # accepted steps kept per chunk
#: Columns of :meth:`FastLoop.sample`'s rows after ``LoopSample``'s 21.
SampleColumns = (
    "pan",
    "tilt",
    "pan_rate",
    "tilt_rate",
    "target_x",
    "target_y",
    "target_z",
    "reached",
    "acceleration",
    "yaw_acceleration",
)


class _Workspace(NamedTuple):
    """Pinocchio's inputs and outputs, shared with the compiled code."""

    io: tuple[np.ndarray, ...]
    status: np.ndarray


class FastSolution:
    """Accepted steps with scipy's dense output between them.

    Attributes:
        steps: One row per step: ``t, h, y (4), Q (16)``.
        rhs_evaluations: Right-hand-side evaluations.
    """

    def __init__(self, steps: np.ndarray, rhs_evaluations: int) -> None:
        self.steps = steps
        self.rhs_evaluations = rhs_evaluations

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """The state at t (shape (4,)) or at each of several times (4, n)."""
        times = np.atleast_1d(np.asarray(t, dtype=float))
        states = dense(self.steps, times)
        return states[:, 0] if np.ndim(t) == 0 else states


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
            if (m.nq, m.nv) != (7, 5):
                raise ValueError(
                    f"the fast path takes the paper's layout (nq 7, nv 5), "
                    f"not nq {m.nq}, nv {m.nv}"
                )
        self.controller = model.createData()
        self.plant = self.plant_model.createData()
        nq, nv = model.nq, model.nv
        self.qp, self.v, self.a = np.zeros(nq), np.zeros(nv), np.zeros(nv)
        self.qp_plant, self.v_plant = np.zeros(nq), np.zeros(nv)
        self.a0 = np.zeros(nv)
        self._space = _Workspace(
            (
                self.qp,
                self.v,
                self.a,
                self.qp_plant,
                self.v_plant,
                self.a0,
                self.controller.tau,  # views: Pinocchio writes, numba reads
                self.plant.M,
                self.plant.tau,
                np.zeros(WORK_SIZE),
                np.zeros(9),
            ),
            np.zeros(3, dtype=np.int64),
        )
        self._check_views()

    def _check_views(self) -> None:
        """The compiled code reads Pinocchio's results through these views."""
        io = self._space.io
        tau, mass, bias = io[6], io[7], io[8]
        q = pin.neutral(self.model)
        ones = np.ones(self.model.nv)
        expected = pin.rnea(self.model, self.controller, q, ones, ones)
        expected_mass = pin.crba(self.plant_model, self.plant, q)
        expected_bias = pin.rnea(self.plant_model, self.plant, q, ones, ones)
        for view, value in (
            (tau, expected),
            (mass, expected_mass),
            (bias, expected_bias),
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

        Raises:
            PanAxisCrossingError: If the target comes onto the pan axis.
            DivergedError: If an arm rate passes ``DIVERGED_RATE`` (ticks).
            RuntimeError: If the step size underflows.
        """
        io, status = self._space
        work = io[9]
        chunk = np.empty((_CHUNK, STEP_COLUMNS))
        kept: list[np.ndarray] = []
        model, controller = self.model, self.controller
        plant_model, plant = self.plant_model, self.plant
        qp, v, a, a0 = self.qp, self.v, self.a, self.a0
        qpp, vp = self.qp_plant, self.v_plant
        rnea, crba = pin.rnea, pin.crba
        y = np.asarray(y0, dtype=float)
        tick_times = np.zeros(0) if ticks is None else np.asarray(ticks, dtype=float)
        steps = integrate(
            0.0, duration, y, rtol, atol, table, io, chunk, status, tick_times
        )
        for code in steps:
            if code == 0:
                rnea(model, controller, qp, v, a)
                crba(plant_model, plant, qpp)
                rnea(plant_model, plant, qpp, vp, a0)
            elif code == 3:  # between ticks: the plant alone
                crba(plant_model, plant, qpp)
                rnea(plant_model, plant, qpp, vp, a0)
            elif code == 2:
                assert on_tick is not None
                state = work[W_TICK_STATE : W_TICK_STATE + 4].copy()
                work[W_HELD], work[W_HELD + 1] = on_tick(float(work[W_TIME]), state)
            else:
                kept.append(chunk.copy())
        self._raise_on(status, work)
        kept.append(chunk[: status[S_COUNT]].copy())
        return FastSolution(np.concatenate(kept), int(status[S_EVALUATIONS]))

    def sample(
        self,
        table: LoopTable,
        solution: FastSolution,
        times: np.ndarray,
        held: np.ndarray | None = None,
    ) -> np.ndarray:
        """The loop at each time: shape (n, 21 + len(SampleColumns)).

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
        io, status = self._space
        rows = np.empty((times.shape[0], 21 + len(SampleColumns)))
        model, controller = self.model, self.controller
        plant_model, plant = self.plant_model, self.plant
        qp, v, a, a0 = self.qp, self.v, self.a, self.a0
        qpp, vp = self.qp_plant, self.v_plant
        rnea, crba = pin.rnea, pin.crba
        held_rows = np.zeros((0, 4)) if held is None else np.asarray(held, dtype=float)
        for _ in sample(
            np.asarray(times, dtype=float),
            solution.steps,
            table,
            io,
            rows,
            status,
            held_rows,
        ):
            rnea(model, controller, qp, v, a)
            crba(plant_model, plant, qpp)
            rnea(plant_model, plant, qpp, vp, a0)
        self._raise_on(status, io[9])
        return rows

    @staticmethod
    def _raise_on(status: np.ndarray, work: np.ndarray) -> None:
        if status[S_ERROR] == 1:
            raise PanAxisCrossingError(float(work[W_TIME]))
        if status[S_ERROR] == 2:
            raise RuntimeError(f"step size too small at t = {work[W_TIME]}")
        if status[S_ERROR] == 3:
            raise DivergedError(float(work[W_TIME]))


class DivergedError(Exception):
    """An arm rate passed ``DIVERGED_RATE`` by ``time`` [s] (a tick's end)."""

    def __init__(self, time: float) -> None:
        super().__init__(f"the arm's rate diverged by t = {time:.4g} s")
        self.time = time
