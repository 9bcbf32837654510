"""``perception.png``: drawn only with the camera on, its panels and lines."""

from __future__ import annotations

import numpy as np

import mobile_pointer as mp
from mobile_pointer.views import draw_figures, save_figures
from mobile_pointer.views.plots import FIGURES, PERCEPTION_FIGURE

SEEN = {
    "simulation": {"duration": 1.0, "output_rate": 50.0, "gains": "optimal"},
    "gains": {"horizon": 0.5},
    "controller": {"rate": 300.0},
    "target": {"kind": "velocity", "position": [5.0, 3.0, 2.0], "velocity": [0, 9, 0]},
    "arm": {"initial_position": [0.5404195002705842, 0.2598143905440296]},
    "camera": {"rate": 30.0, "pixel_noise": 1.0, "depth_noise": 0.001},
    "estimator": {"kind": "constant_velocity", "max_coast": 0.1},
}


def test_the_figure_shows_the_pixel_error_its_limits_and_the_estimate(robot, tmp_path):
    run = mp.simulate(robot, mp.load_scenario(SEEN))
    figures = draw_figures(run)
    assert list(figures) == [*FIGURES, PERCEPTION_FIGURE]
    axes = {ax.get_label(): ax for ax in figures[PERCEPTION_FIGURE].axes}
    assert {"pixel error", "position", "velocity"} <= set(axes)
    pixel = axes["pixel error"]
    levels = {float(line.get_ydata()[0]) for line in pixel.get_lines()[1:]}
    assert {320.0, 240.0} <= levels  # the image's half-width and half-height
    drawn = pixel.get_lines()[0].get_ydata()
    finite = np.isfinite(run.columns["pixel_error"])
    np.testing.assert_allclose(
        drawn[finite], np.maximum(run.columns["pixel_error"][finite], 1e-3)
    )
    assert len(axes["position"].get_lines()) >= 6  # true and estimated x, y, z
    paths = save_figures(run, None, tmp_path)
    assert (tmp_path / PERCEPTION_FIGURE) in paths


def test_no_camera_no_figure(robot):
    run = mp.simulate(
        robot,
        mp.load_scenario(
            {
                "simulation": {"duration": 0.5, "gains": "optimal"},
                "gains": {"horizon": 0.2},
            }
        ),
    )
    assert list(draw_figures(run)) == list(FIGURES)
