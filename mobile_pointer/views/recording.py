"""The shareable recording: ``animation.html``, a self-contained meshcat page.

Built without any server (:mod:`mobile_pointer.views.offline`): open the
file in a browser, offline; the meshcat controls (top right) play, pause and
scrub the recording.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..robot import Robot
from ..simulation import Run, uniform_times
from ._meshcat import Animation, meshcat
from .offline import offline_visualizer
from .scene import PointingScene

__all__ = ["draw_run", "recording_html", "write_recording"]


def recording_html(
    robot: Robot, target: Sequence[float], run: Run, frame_rate: float
) -> str:
    """The page of one run: robot, target, rays and path, animated.

    Args:
        robot: The robot.
        target: Target position [m] (the run's own moving target, if it
            has one, wins).
        run: The run to show.
        frame_rate: Frames per second of the recording.

    Returns:
        The HTML text.
    """
    vis = offline_visualizer(f"mobile-pointer: {run.name} gains")
    vis.set_animation(
        draw_run(vis, robot, target, run, frame_rate), play=False, repetitions=1
    )
    return vis.static_html()


def draw_run(
    vis: meshcat.Visualizer,
    robot: Robot,
    target: Sequence[float],
    run: Run,
    frame_rate: float,
) -> Animation:
    """Draw the scene of ``run`` into ``vis``, at its start; return its recording.

    Shared by the static page and the live view.
    """
    scene = PointingScene.for_run(robot, target, run)
    scene.draw(vis)
    scene.show(vis, run.configuration(0.0), 0.0)
    times = uniform_times(float(run.columns["t"][-1]), frame_rate)
    return scene.animation(vis, run.configuration, times, frame_rate)


def write_recording(
    path: Path, robot: Robot, target: Sequence[float], run: Run, frame_rate: float
) -> Path:
    """Write :func:`recording_html` to ``path``."""
    path = Path(path)
    path.write_text(recording_html(robot, target, run, frame_rate), encoding="utf-8")
    return path
