"""The package's formulas made callable from compiled code: numba wraps them.

Every function listed in a formulas module's ``__all__`` (``FORMULAS``) is
registered with :func:`numba.extending.register_jitable`: Python code keeps
calling the plain function, and a compiled kernel that calls it compiles
that same function. Nothing is re-typed here. numba has no ``math.fmod``
(which :func:`~mobile_pointer.pointing.formulas.wrap_angle` uses, being
exact); it is given one here: LLVM's ``frem``, C's ``fmod``, exact too.
"""

from __future__ import annotations

import math
from types import ModuleType
from typing import Any

from numba import types
from numba.extending import intrinsic, overload, register_jitable

from ...control import formulas as control_formulas
from ...dynamics import stop_formulas
from ...motion import curve_formulas
from ...motion import formulas as motion_formulas
from ...pointing import formulas as pointing_formulas
from ...pointing import head_chain_formulas, head_formulas
from ...robot import formulas as robot_formulas

__all__ = ["FORMULAS"]

#: The modules whose functions the compiled loop calls.
FORMULAS: tuple[ModuleType, ...] = (
    robot_formulas,
    motion_formulas,
    curve_formulas,
    pointing_formulas,
    head_chain_formulas,
    head_formulas,
    control_formulas,
    stop_formulas,
)


@intrinsic
def _frem(typingctx: Any, x: Any, y: Any) -> Any:  # pragma: no cover - compiled
    """``x fmod y`` as LLVM's ``frem`` (exact, as C's ``fmod``)."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.frem(*args)

    return types.float64(types.float64, types.float64), codegen


@overload(math.fmod)
def _fmod(x, y):  # numba matches the signatures: none annotated
    def implementation(x, y):  # pragma: no cover - compiled
        return _frem(float(x), float(y))  # type: ignore[call-arg]

    return implementation


for _module in FORMULAS:
    for _name in _module.__all__:
        _value = getattr(_module, _name)
        if callable(_value):
            register_jitable(_value)
