"""Figures of a simulation (the paper's Figs. 4-6, plus the errors).

Figures are drawn on ``matplotlib.figure.Figure`` objects directly, never
through pyplot: no window, no display, a user's backend left alone.
:func:`draw_figures` returns them (for inspection), :func:`save_figures`
writes them. One module per figure: :mod:`.path_plot`, :mod:`.state_plot`,
:mod:`.torque_plot`, :mod:`.error_plot`; :mod:`.plot_style` has what they
share.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..simulation import Run
from .error_plot import draw_errors
from .path_plot import draw_path, target_moves
from .perception_plot import draw_perception
from .state_plot import draw_states
from .torque_plot import EARLY, draw_torques

__all__ = ["EARLY", "FIGURES", "PERCEPTION_FIGURE", "draw_figures", "save_figures"]

#: File names written by :func:`save_figures`.
FIGURES = ("path.png", "states.png", "torques.png", "errors.png")
#: Written besides them when the camera is on (:mod:`.perception_plot`).
PERCEPTION_FIGURE = "perception.png"


def draw_figures(
    runs: Mapping[str, Run] | Run, target: tuple[float, ...] | None = None
) -> dict[str, Any]:
    """The four figures by file name (``FIGURES``), and ``perception.png``.

    Args:
        runs: Runs by gain-set name (the same platform path), or one run.
        target: Target position [m] for a run that does not log its target
            (the runs' own target columns win; None: the target at t = 0).

    Returns:
        ``matplotlib.figure.Figure`` objects; each axes is labelled
        (``Axes.get_label()``): ``"pan"``, ``"tilt"``; in ``states.png`` also
        ``"pan rate"``, ``"tilt rate"``; in ``torques.png`` the start-up
        panels ``"pan, first 0.3 s"``; in ``errors.png`` ``"line of
        sight"``; a moving target adds the ``"target"`` panel to
        ``states.png``; ``PERCEPTION_FIGURE`` only when the camera is on.
    """
    if isinstance(runs, Run):
        runs = {runs.name: runs}
    first = next(iter(runs.values()))
    if target is None:
        target = tuple(float(v) for v in first.target(0.0))
    horizon = first.horizon
    figures = {
        "path.png": draw_path(first, target),
        "states.png": draw_states(runs, horizon, target_moves(first)),
        "torques.png": draw_torques(runs, horizon),
        "errors.png": draw_errors(runs, horizon),
    }
    if all(run.perception is not None for run in runs.values()):
        figures[PERCEPTION_FIGURE] = draw_perception(runs, horizon)
    return figures


def save_figures(
    runs: Mapping[str, Run] | Run,
    target: tuple[float, ...] | None,
    out_dir: Path,
) -> list[Path]:
    """Write the figures of :func:`draw_figures` into ``out_dir``.

    Args:
        runs: Runs by gain-set name (the same platform path), or one run.
        target: Target position [m] (None: the runs' own).
        out_dir: Existing directory.

    Returns:
        The paths written, in ``FIGURES`` order (then ``PERCEPTION_FIGURE``).
    """
    figures = draw_figures(runs, target)
    paths = [out_dir / name for name in figures]
    for name, path in zip(figures, paths, strict=True):
        figures[name].savefig(path, dpi=110)
    return paths
