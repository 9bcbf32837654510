"""Names and bounds the command line checks before any layer loads.

The bottom of the package, beside :mod:`~mobile_pointer.values`: the gain
sets, what ``simulation.gains`` may ask for, and the size bound of the
dynamics cross-check. The layers re-export them (``control.GAIN_SETS``,
``scenario.GAIN_CHOICES``, ``paper.check.MAX_SAMPLES``); the parser reads
them here, so ``mobile-pointer --help`` and a mistyped flag are answered
without importing Pinocchio or scipy.
"""

from __future__ import annotations

from typing import Literal, get_args

__all__ = ["GAIN_CHOICES", "GAIN_SETS", "MAX_CHECK_SAMPLES", "GainChoice", "GainSet"]

#: A gain set: the paper's optimum, or the Riccati gains for an infinite or a
#: finite horizon.
GainSet = Literal["optimal", "riccati", "riccati_finite"]
#: Gain sets a run can use.
GAIN_SETS: tuple[GainSet, ...] = get_args(GainSet)
#: What ``simulation.gains`` (and ``--gains``) asks for: one gain set, the
#: paper's two (``both``) or all three.
GainChoice = Literal["optimal", "riccati", "riccati_finite", "both", "all"]
#: The choices of ``simulation.gains``.
GAIN_CHOICES: tuple[GainChoice, ...] = get_args(GainChoice)
#: Most random states of one dynamics cross-check: about 9 s on one core
#: (85 µs each).
MAX_CHECK_SAMPLES = 100_000
