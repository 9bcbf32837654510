"""Morris screening: known effects, the interval of mu*, the design of a sweep."""

from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pytest

from mobile_pointer.errors import SweepFileError
from mobile_pointer.sweeps import expand_cases, load_sweep
from mobile_pointer.sweeps.morris import morris_indices, morris_sample
from mobile_pointer.sweeps.sensitivity import CONFIDENCE, sweep_sensitivity
from mobile_pointer.sweeps.summary import sensitivity_lines
from tests.support.sweeps import write

BOUNDS = [[0.0, 2.0], [-1.0, 1.0], [5.0, 10.0]]
NAMES = ["x1", "x2", "x3"]


def _indices(y_of, bounds, trajectories, levels=4, seed=3):
    x = morris_sample(bounds, trajectories, levels, seed)
    names = [f"x{k + 1}" for k in range(len(bounds))]
    found = morris_indices(names, bounds, x, y_of(x), levels, seed, 1000, CONFIDENCE)
    return x, found


def test_a_linear_metric_has_the_coefficient_times_the_range_and_no_spread():
    coefficients = np.array([3.0, -2.0, 0.0])
    x, found = _indices(lambda x: x @ coefficients, BOUNDS, 10)
    assert x.shape == (10 * (3 + 1), 3)
    ranges = np.array([b[1] - b[0] for b in BOUNDS])
    expected = np.abs(coefficients) * ranges  # 6, 4, 0
    for entry, effect, c, r in zip(found, expected, coefficients, ranges, strict=True):
        assert entry["mu_star"] == pytest.approx(effect, rel=1e-12, abs=1e-12)
        assert entry["mu"] == pytest.approx(c * r, rel=1e-12, abs=1e-12)
        assert entry["sigma"] == pytest.approx(0.0, abs=1e-12)
        assert entry["mu_star_conf"] == pytest.approx(0.0, abs=1e-12)
    assert found[2]["mu_star"] == 0.0  # no effect: exactly none


def _effects(x, y, bounds, levels):
    """Each input's elementary effects, walked trajectory by trajectory here."""
    d = x.shape[1]
    ranges = np.array([b[1] - b[0] for b in bounds])
    effects = [[] for _ in range(d)]
    for start in range(0, len(x), d + 1):
        for k in range(start, start + d):
            step = (x[k + 1] - x[k]) / ranges
            moved = np.flatnonzero(step)
            assert moved.size == 1  # one input at a time
            i = moved[0]
            assert abs(abs(step[i]) - levels / (2 * (levels - 1))) < 1e-12
            effects[i].append((y[k + 1] - y[k]) / step[i])
    return [np.array(e) for e in effects]


def test_a_square_has_its_known_screening_within_the_interval_of_mu_star():
    """y = x1^2 on [0, 1], 4 levels: effects 2/3 and 4/3 (mu* = 1, sigma = 1/3)."""
    bounds = [[0.0, 1.0], [0.0, 1.0]]
    x, found = _indices(lambda x: x[:, 0] ** 2, bounds, 200, seed=5)
    first, second = found
    assert abs(first["mu_star"] - 1.0) <= first["mu_star_conf"] < 0.05
    assert first["sigma"] == pytest.approx(1 / 3, rel=0.1)
    assert second["mu_star"] == second["sigma"] == 0.0
    # The statistics from the effects walked here, and the interval's width
    # from the normal approximation of the mean of |EE| over r trajectories.
    y = x[:, 0] ** 2
    mine = _effects(x, y, bounds, 4)[0]
    assert set(np.round(mine, 12)) <= {round(2 / 3, 12), round(4 / 3, 12)}
    assert first["mu_star"] == pytest.approx(np.mean(np.abs(mine)), rel=1e-12)
    assert first["mu"] == pytest.approx(np.mean(mine), rel=1e-12)
    assert first["sigma"] == pytest.approx(np.std(mine, ddof=1), rel=1e-12)
    z = 1.959963984540054
    width = z * np.std(np.abs(mine)) / math.sqrt(mine.size)
    assert first["mu_star_conf"] == pytest.approx(width, rel=0.1)


MORRIS = """
design = "morris"
samples = 6
levels = 4
seed = 2
[base.simulation]
duration = 1.5
[[axis]]
key = "model_error.payload_mass"
uniform = [0.0, 1.0]
[[axis]]
key = "arm.initial_position"
uniform = [[-1.0, 0.2], [1.0, 0.2]]
"""


def test_a_morris_design_is_the_sample_and_its_shared_points_run_once(tmp_path):
    spec = load_sweep(write(tmp_path / "s.toml", MORRIS))
    cases = expand_cases(spec)
    assert len(cases) == 6 * (2 + 1)  # tilt is fixed: two inputs
    sample = morris_sample([[0.0, 1.0], [-1.0, 1.0]], 6, 4, seed=2)
    drawn = [
        [c.inputs["model_error.payload_mass"], c.inputs["arm.initial_position[0]"]]
        for c in cases
    ]
    np.testing.assert_allclose(drawn, sample, rtol=0, atol=1e-12)
    # A stored row per id (shared grid points once), the metric linear in
    # the inputs: mu* is the coefficient times the range, from the rows.
    stored = {}
    for c in cases:
        mass, pan = (
            c.inputs["model_error.payload_mass"],
            c.inputs["arm.initial_position[0]"],
        )
        stored[c.id] = {
            "case": c.index,
            "case_id": c.id,
            "error": None,
            "worst_error_ratio": 0.5 * mass - 3.0 * pan,
        }
    result = sweep_sensitivity(spec, pa.Table.from_pylist(list(stored.values())))
    assert result["design"] == "morris" and result["levels"] == 4
    assert result["cases"] == 18 and result["base_samples"] == 6
    effects = {e["input"]: e["mu_star"] for e in result["indices"]}
    assert effects == pytest.approx(
        {"model_error.payload_mass": 0.5, "arm.initial_position[0]": 6.0}, rel=1e-9
    )
    lines = sensitivity_lines(result)
    assert lines[0].startswith("Morris elementary effects of worst_error_ratio")
    assert "mu* = 6 +- 0" in lines[2]


def test_shared_points_of_a_coarse_grid_are_one_case(tmp_path):
    text = MORRIS.replace("samples = 6", "samples = 20").replace(
        "levels = 4", "levels = 2"
    )
    cases = expand_cases(load_sweep(write(tmp_path / "s.toml", text)))
    assert len({c.id for c in cases}) < len(cases) == 60  # 2 levels: 4 points


@pytest.mark.parametrize(
    ("change", "key", "words"),
    [
        (("levels = 4", "levels = 5"), "levels", "even"),
        (("samples = 6", "samples = 1"), "samples", "at least 2 trajectories"),
        (("uniform = [0.0, 1.0]", "normal = [0.5, 0.1]"), "axis[0].normal", "morris"),
        (("seed = 2", 'gains = ["optimal", "riccati"]'), "gains", "morris design"),
    ],
)
def test_what_a_morris_design_cannot_screen_is_refused(tmp_path, change, key, words):
    with pytest.raises(SweepFileError, match=words) as info:
        load_sweep(write(tmp_path / "s.toml", MORRIS.replace(*change)))
    assert info.value.name == key


def test_a_morris_sample_need_not_be_a_power_of_two_and_levels_are_its_own(
    tmp_path,
):
    spec = load_sweep(write(tmp_path / "s.toml", MORRIS))  # samples = 6
    other = load_sweep(write(tmp_path / "o.toml", MORRIS.replace("= 4", "= 6")))
    assert spec.identity != other.identity  # levels decide the cases
    saltelli = MORRIS.replace('"morris"', '"saltelli"').replace("levels = 4\n", "")
    with pytest.raises(SweepFileError, match="power of 2"):
        load_sweep(write(tmp_path / "t.toml", saltelli))


def test_the_figure_and_csv_hold_mu_star_and_sigma(tmp_path):
    import csv

    from mobile_pointer.sweeps.sensitivity import write_sensitivity_csv
    from mobile_pointer.views.sweep_sensitivity import sensitivity_figure

    _, found = _indices(lambda x: x[:, 0] ** 2 + x[:, 1], [[0.0, 1.0]] * 2, 8)
    result = {
        "design": "morris",
        "metric": "worst_error_ratio",
        "base_samples": 8,
        "levels": 4,
        "cases": 24,
        "confidence_level": CONFIDENCE,
        "indices": [{**e, "input": n} for e, n in zip(found, NAMES, strict=False)],
    }
    ax = sensitivity_figure(result).axes[0]
    widths = [p.get_width() for p in ax.patches]
    expected = [e["mu_star"] for e in found] + [e["sigma"] for e in found]
    assert widths == pytest.approx(expected, rel=1e-12)
    assert "Morris screening of worst_error_ratio" in ax.get_title()
    path = write_sensitivity_csv(result, tmp_path / "m.csv")
    with open(path, encoding="utf-8") as handle:
        table = list(csv.DictReader(handle))
    assert list(table[0]) == ["input", "mu_star", "mu_star_conf", "mu", "sigma"]
    assert [float(r["mu_star"]) for r in table] == pytest.approx(expected[:2])
