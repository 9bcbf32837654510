"""The fast path's Python side: the Pinocchio calls between compiled stages.

Per right-hand side the compiled generator (:mod:`.dp5`) leaves Pinocchio's
inputs in place and yields; the driver makes three calls on the same arrays
(the controller's RNEA, the plant's CRBA and RNEA), whose results the
generator reads through views of ``data.tau`` and ``data.M``: nothing is
converted or allocated per evaluation.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..run import PanAxisCrossingError
from .dp5 import S_ERROR, S_EVALUATIONS, STEP_COLUMNS, dense, integrate, sample
from .kernels import W_TIME, WORK_SIZE
from .tables import LoopTable

__all__ = ["FastLoop", "FastSolution", "PanAxisCrossingError", "SampleColumns"]

_CHUNK = 1024  # accepted steps kept per chunk
#: Extra columns of :func:`sample_fast` after ``LoopSample``'s 21.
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

    def integrate(
        self,
        table: LoopTable,
        duration: float,
        y0: np.ndarray,
        rtol: float,
        atol: float,
    ) -> FastSolution:
        """Integrate from 0 to ``duration`` [s] from the state y0.

        Raises:
            PanAxisCrossingError: If the target comes onto the pan axis.
            RuntimeError: If the step size underflows.
        """
        io, status = self._space
        chunk = np.empty((_CHUNK, STEP_COLUMNS))
        kept: list[np.ndarray] = []
        model, controller = self.model, self.controller
        plant_model, plant = self.plant_model, self.plant
        qp, v, a, a0 = self.qp, self.v, self.a, self.a0
        qpp, vp = self.qp_plant, self.v_plant
        rnea, crba = pin.rnea, pin.crba
        y = np.asarray(y0, dtype=float)
        for code in integrate(0.0, duration, y, rtol, atol, table, io, chunk, status):
            if code:
                kept.append(chunk.copy())
            else:
                rnea(model, controller, qp, v, a)
                crba(plant_model, plant, qpp)
                rnea(plant_model, plant, qpp, vp, a0)
        self._raise_on(status, io[9])
        kept.append(chunk[: status[0]].copy())
        return FastSolution(np.concatenate(kept), int(status[S_EVALUATIONS]))

    def sample(
        self, table: LoopTable, solution: FastSolution, times: np.ndarray
    ) -> np.ndarray:
        """The loop at each time: shape (n, 21 + len(SampleColumns)).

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
        steps = solution.steps
        for _ in sample(np.asarray(times, dtype=float), steps, table, io, rows, status):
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
