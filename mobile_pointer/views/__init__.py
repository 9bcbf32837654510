"""Views: figures, the meshcat scene, the offline recording, the live server.

The top of the data flow: nothing below imports it.
"""

from .plots import FIGURES, draw_figures, save_figures
from .recording import draw_run, recording_html, write_recording
from .scene import LINK_JOINTS, ROOT, PointingScene

__all__ = [
    "FIGURES",
    "LINK_JOINTS",
    "ROOT",
    "PointingScene",
    "draw_figures",
    "draw_run",
    "recording_html",
    "save_figures",
    "write_recording",
]
