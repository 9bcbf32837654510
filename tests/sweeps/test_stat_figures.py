"""The convergence and sensitivity figures, read back through matplotlib."""

from __future__ import annotations

import numpy as np
import pytest

from mobile_pointer.views.sweep_convergence import convergence_figure
from mobile_pointer.views.sweep_sensitivity import sensitivity_figure
from tests.sweeps.test_reliability import _wilson
from tests.views.test_sweep_figures import _sweep, _table


def test_convergence_figure_ends_at_the_wilson_interval() -> None:
    spec = _sweep("sweep_monte_carlo.toml", samples=60)
    table = _table(
        spec, lambda x: (0.001, 0.0045 + 0.001 * x["model_error.payload_mass"])
    )
    rows = table.to_pylist()
    k = sum(1 for r in rows if r["worst_error_ratio"] > 1)
    ax = convergence_figure(table).axes[0]
    assert ax.get_xscale() == "log"
    n, estimate = ax.lines[0].get_data()
    assert n[-1] == 60 and estimate[-1] == pytest.approx(k / 60)
    band = ax.collections[0].get_paths()[0].vertices
    at_end = band[np.isclose(band[:, 0], 60.0), 1]
    assert sorted(set(np.round(at_end, 12))) == pytest.approx(_wilson(k, 60))


def test_sensitivity_bars_are_the_indices() -> None:
    indices = [
        {"input": "model_error.payload_mass", "S1": 0.6, "S1_conf": 0.05,
         "ST": 0.7, "ST_conf": 0.04},
        {"input": "controller.latency", "S1": 0.1, "S1_conf": 0.02,
         "ST": 0.2, "ST_conf": 0.03},
    ]  # fmt: skip
    result = {"indices": indices, "metric": "worst_error_ratio", "base_samples": 8,
              "cases": 32, "confidence_level": 0.95}  # fmt: skip
    ax = sensitivity_figure(result).axes[0]
    widths = [p.get_width() for p in ax.patches]
    assert widths == [0.6, 0.1, 0.7, 0.2]
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels[0].startswith("point mass on the plant's arm [kg]")
    assert "worst_error_ratio" in ax.get_title()
