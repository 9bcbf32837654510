"""Fast evaluation of scipy's piecewise cubics on plain floats.

scipy builds the splines (``CubicSpline``, ``make_smoothing_spline``); their
polynomial coefficients are read once, and :meth:`PiecewiseCubic.evaluate`
gives value, first and second derivative by Horner's rule (no array calls in
the hot loop).
"""

from __future__ import annotations

import bisect
from typing import Any

import numpy as np

from .curve_formulas import cubic

__all__ = ["PiecewiseCubic"]


class PiecewiseCubic:
    """A piecewise cubic in one variable, with one or more output components.

    Args:
        spline: A scipy piecewise polynomial of degree 3 (``CubicSpline``,
            ``PPoly``, or a cubic ``BSpline``, which is converted).

    Attributes:
        breaks: The break points, increasing.
    """

    def __init__(self, spline: Any) -> None:
        from scipy.interpolate import PPoly

        poly = spline if isinstance(spline, PPoly) else PPoly.from_spline(spline)
        coefficients = np.asarray(poly.c, dtype=float)
        if coefficients.shape[0] != 4:
            raise ValueError(
                f"a cubic is needed, got degree {coefficients.shape[0] - 1}"
            )
        if coefficients.ndim == 2:
            coefficients = coefficients[:, :, None]
        self.breaks = [float(b) for b in poly.x]
        self.components = coefficients.shape[2]
        # Per interval: (c3, c2, c1, c0) per component, of (u - break)^k.
        self._segments = [
            [tuple(coefficients[k, i, :].tolist()) for k in range(4)]
            for i in range(coefficients.shape[1])
        ]

    @property
    def coefficients(self) -> np.ndarray:
        """The coefficients, shape (intervals, 4, components).

        ``(c3, c2, c1, c0)`` of each interval, in powers of ``u - break``.
        """
        return np.array(self._segments, dtype=float)

    def evaluate(self, u: float) -> tuple[list[float], list[float], list[float]]:
        """Values, first and second derivatives at u (clamped to the range).

        Args:
            u: Where to evaluate; outside the breaks the end polynomials are
                used at the end point.

        Returns:
            ``(values, derivatives, second_derivatives)``, one entry each per
            component.
        """
        breaks = self.breaks
        u = min(max(u, breaks[0]), breaks[-1])
        i = min(bisect.bisect_right(breaks, u) - 1, len(self._segments) - 1)
        h = u - breaks[i]
        c3, c2, c1, c0 = self._segments[i]
        values, firsts, seconds = [], [], []
        for j in range(self.components):
            value, first, second = cubic(c3[j], c2[j], c1[j], c0[j], h)
            values.append(value)
            firsts.append(first)
            seconds.append(second)
        return values, firsts, seconds

    def third(self, u: float) -> list[float]:
        """Third derivatives at u (constant on each interval)."""
        breaks = self.breaks
        u = min(max(u, breaks[0]), breaks[-1])
        i = min(bisect.bisect_right(breaks, u) - 1, len(self._segments) - 1)
        return [6.0 * c for c in self._segments[i][0]]
