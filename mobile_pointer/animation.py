"""The shareable recording: ``animation.html``, a self-contained meshcat page.

Built without any server (:mod:`mobile_pointer.meshcat_offline`): open the
file in a browser, offline; the meshcat controls (top right) play, pause and
scrub the recording.
"""

from __future__ import annotations

from pathlib import Path

from .meshcat_offline import offline_visualizer
from .robot import Robot
from .simulation import Run, uniform_times
from .viewer import PointingScene

__all__ = ["recording_html", "write_recording"]


def recording_html(robot: Robot, target, run: Run, frame_rate: float) -> str:
    """The page of one run: robot, target, rays and path, animated.

    Args:
        robot: The robot.
        target: Target position [m].
        run: The run to show.
        frame_rate: Frames per second of the recording.

    Returns:
        The HTML text.
    """
    vis = offline_visualizer(f"mobile-pointer: {run.name} gains")
    scene = PointingScene.for_run(robot, target, run)
    scene.draw(vis)
    scene.show(vis, run.configuration(0.0))
    times = uniform_times(float(run.columns["t"][-1]), frame_rate)
    animation = scene.animation(vis, run.configuration, times, frame_rate)
    vis.set_animation(animation, play=False, repetitions=1)
    return vis.static_html()


def write_recording(
    path: Path, robot: Robot, target, run: Run, frame_rate: float
) -> Path:
    """Write :func:`recording_html` to ``path``."""
    path = Path(path)
    path.write_text(recording_html(robot, target, run, frame_rate), encoding="utf-8")
    return path
