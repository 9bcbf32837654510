"""The arrays the compiled loop shares with Pinocchio, and its named codes.

:class:`LoopArrays` holds Pinocchio's inputs (written by the compiled code),
views of its outputs (``data.tau``, ``data.M``: read by the compiled code),
the current sample (``COLUMN`` layout), scratch slots (``SLOT``) and
counters (``PROGRESS``). One run's
table and the arrays travel together as a :class:`LoopRef`, a numba
structure passed by reference: one pointer per call, and a small state for
the compiled generators (a generator holding the tables by value takes
tens of seconds to compile). The compiled generators stop with a
:class:`Request` for the driver, and leave a :class:`Status` when they end.
"""

from __future__ import annotations

from enum import IntEnum
from typing import Any, Generic, NamedTuple, TypeVar

import numba
import numpy as np
from numba import njit, types
from numba.experimental import structref

from .tables import LoopTable, example_table

__all__ = [
    "PROGRESS",
    "SLOT",
    "LoopArrays",
    "LoopRef",
    "Progress",
    "Request",
    "Scratch",
    "Status",
    "loop_ref",
]

T = TypeVar("T")


class Request(IntEnum):
    """What a compiled generator asks of the driver when it stops.

    The compiled code yields the member's ``.value`` (an int: numba would
    box a member per yield, about 2 us).
    """

    #: The three Pinocchio calls: the controller's RNEA, the plant's CRBA, RNEA.
    NEED_LOOP = 0
    #: Keep the full chunk of accepted steps.
    CHUNK_FULL = 1
    #: Run the controller's tick (in Python) and hold its torque.
    NEED_TICK = 2
    #: The plant's CRBA and RNEA only (a held torque between ticks).
    NEED_PLANT = 3


class Status(IntEnum):
    """How the compiled code ended (``PROGRESS.status``)."""

    OK = 0
    #: The target came onto the pan axis (the time is in ``SLOT.time``).
    ON_PAN_AXIS = 1
    #: The step size underflowed.
    STEP_TOO_SMALL = 2
    #: An arm rate passed ``DIVERGED_RATE`` at a tick's end (discrete control).
    DIVERGED = 3
    #: More stop events than ``stops.MAX_STOP_EVENTS`` (a joint chattering).
    CHATTER = 4


class Progress(NamedTuple, Generic[T]):
    """Counters the compiled code keeps (an int64 array).

    Attributes:
        steps_in_chunk: Accepted steps in the current chunk.
        evaluations: Right-hand-side evaluations so far.
        status: A :class:`Status`.
        stop_events: Rows of the stop events' array filled.
    """

    steps_in_chunk: T
    evaluations: T
    status: T
    stop_events: T


#: The progress array's slots.
PROGRESS: Progress[int] = Progress._make(range(len(Progress._fields)))


class Scratch(NamedTuple, Generic[T]):
    """Values the compiled code and the driver exchange (a float array).

    At a controller tick the state is in the sample's ``pan`` ... ``tilt_rate``
    columns.

    Attributes:
        time: The time of the last evaluation, of a tick, or of a failure [s].
        heading_offset: The yaw disturbance's heading offset [rad].
        held_pan: The held (applied) pan torque between ticks [N m].
        held_tilt: The held tilt torque [N m].
        previous_pan: A real head's last IK solution [rad] (its branch).
        previous_tilt: Its tilt [rad].
        has_previous: 1.0 once there is one.
        side_pan: The pan's mode: 0 free, +1 held at its upper stop, -1 at
            its lower one.
        side_tilt: The tilt's.
        holding_pan: A held pan's ``holding`` (Eq. S5) [rad/s^2], at the
            last evaluation.
        holding_tilt: A held tilt's.
    """

    time: T
    heading_offset: T
    held_pan: T
    held_tilt: T
    previous_pan: T
    previous_tilt: T
    has_previous: T
    side_pan: T
    side_tilt: T
    holding_pan: T
    holding_tilt: T


#: The scratch array's slots.
SLOT: Scratch[int] = Scratch._make(range(len(Scratch._fields)))


class LoopArrays(NamedTuple):
    """Pinocchio's inputs and outputs, shared with the compiled code.

    Attributes:
        q: The controller's configuration (Pinocchio's q).
        v: The velocity, platform and arm.
        a: The platform's acceleration and the commanded arm accelerations:
            the controller's RNEA gives the computed torque (Eqs. 18, 20).
        q_plant: The plant's configuration (its platform may be disturbed).
        v_plant: The plant's velocity.
        a_plant: The plant's platform acceleration, the arm's at zero.
        tau: View of the controller's ``data.tau``.
        mass: View of the plant's ``data.M``.
        bias: View of the plant's ``data.tau``: h_M with zero arm acceleration.
        sample: The loop at the current evaluation (``COLUMN`` layout).
        scratch: ``SLOT`` layout.
        progress: ``PROGRESS`` layout (int64).
    """

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    q_plant: np.ndarray
    v_plant: np.ndarray
    a_plant: np.ndarray
    tau: np.ndarray
    mass: np.ndarray
    bias: np.ndarray
    sample: np.ndarray
    scratch: np.ndarray
    progress: np.ndarray


@structref.register
class _LoopRefType(types.StructRef):
    """numba's type of :class:`LoopRef` (its fields' types fixed below)."""

    def preprocess_fields(self, fields: Any) -> Any:
        return tuple((name, types.unliteral(kind)) for name, kind in fields)


class LoopRef(structref.StructRefProxy):
    """One run's :class:`~.tables.LoopTable` and the :class:`LoopArrays`.

    Made by :func:`loop_ref`; the compiled code reads ``ref.table`` and
    ``ref.arrays``.
    """


def _example_types() -> tuple[Any, Any]:
    """Numba's types of a loop table and of the arrays (any run's are alike)."""
    table = example_table()
    vector = np.zeros(1)
    arrays = LoopArrays(
        *(vector,) * 7,
        np.zeros((2, 2), order="F"),
        vector,
        vector,
        vector,
        np.zeros(1, dtype=np.int64),
    )
    return numba.typeof(table), numba.typeof(arrays)


TABLE_TYPE, ARRAYS_TYPE = _example_types()
_REF_TYPE = _LoopRefType([("table", TABLE_TYPE), ("arrays", ARRAYS_TYPE)])
structref.define_boxing(_LoopRefType, LoopRef)


@njit(cache=True)
def _new_ref(table, arrays):
    ref = structref.new(_REF_TYPE)  # type: ignore[call-arg,var-annotated]
    ref.table = table
    ref.arrays = arrays
    return ref


def loop_ref(table: LoopTable, arrays: LoopArrays) -> LoopRef:
    """The run's table and the arrays, for the compiled code.

    The first call in a process checks the layout against the one the
    compiled code was built for (``numba.typeof``, about 1 ms); later calls
    only check that numba did not need a new specialisation, which a
    changed layout would make it compile.

    Raises:
        TypeError: If an array is not of the layout the compiled code was
            built for (float64, C-ordered; ``mass`` Fortran-ordered).
    """
    known = len(_new_ref.overloads)
    if not known:
        _check_layout(table, arrays)
    try:
        ref = _new_ref(table, arrays)
    except Exception:  # numba could not type it: say which part differs
        _check_layout(table, arrays)
        raise
    if len(_new_ref.overloads) > known > 0:
        _check_layout(table, arrays)
    return ref


def _check_layout(table: LoopTable, arrays: LoopArrays) -> None:
    for given, expected, what in (
        (numba.typeof(table), TABLE_TYPE, "table"),
        (numba.typeof(arrays), ARRAYS_TYPE, "arrays"),
    ):
        if given != expected:
            raise TypeError(f"the loop's {what} is {given}, expected {expected}")
