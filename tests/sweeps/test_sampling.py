"""Quasi-random axes (sobol, latin_hypercube): one scipy.stats.qmc design."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import qmc

from mobile_pointer.errors import SweepFileError
from mobile_pointer.sweeps import expand_cases, load_sweep
from tests.support.sweeps import write

QMC = """
samples = {samples}
seed = 7
[base.simulation]
duration = 1.0
[[axis]]
key = "arm.initial_position"
{kind} = [[-3.0, -0.5], [3.0, 1.0]]
[[axis]]
key = "model_error.payload_mass"
{kind} = [0.0, 2.0]
"""
LOWS, HIGHS = np.array([-3.0, -0.5, 0.0]), np.array([3.0, 1.0, 2.0])
COLUMNS = ("arm.initial_position[0]", "arm.initial_position[1]")
COLUMNS += ("model_error.payload_mass",)


def _points(tmp_path: Path, kind: str, samples: int = 64, seed: int = 7):
    text = QMC.format(kind=kind, samples=samples).replace("seed = 7", f"seed = {seed}")
    cases = expand_cases(load_sweep(write(tmp_path / f"{kind}.toml", text)))
    return np.array([[c.inputs[k] for k in COLUMNS] for c in cases])


@pytest.mark.parametrize("kind", ["sobol", "latin_hypercube"])
def test_the_cases_are_the_designs_points_within_bounds(tmp_path, kind):
    points = _points(tmp_path, kind)
    engine = (
        qmc.Sobol(d=3, scramble=True, seed=7)
        if kind == "sobol"
        else qmc.LatinHypercube(d=3, seed=7)
    )
    expected = qmc.scale(engine.random(64), LOWS, HIGHS)
    np.testing.assert_allclose(points, expected, rtol=0, atol=1e-12)
    assert np.all(points >= LOWS) and np.all(points <= HIGHS)
    unit = (points - LOWS) / (HIGHS - LOWS)
    drawn = [
        qmc.discrepancy((_points(tmp_path, "uniform", seed=s) - LOWS) / (HIGHS - LOWS))
        for s in range(5)
    ]
    assert qmc.discrepancy(unit) < min(drawn)
    if kind == "latin_hypercube":  # one point in each of the 64 strata per axis
        for k in range(3):
            assert sorted(np.floor(unit[:, k] * 64).astype(int)) == list(range(64))


def test_every_grid_point_gets_the_same_design(tmp_path: Path) -> None:
    text = QMC.format(kind="sobol", samples=8) + (
        '[[axis]]\nkey = "controller.rate"\nvalues = [100.0, 200.0]\n'
    )
    cases = expand_cases(load_sweep(write(tmp_path / "s.toml", text)))
    assert len(cases) == 16
    first = [[c.inputs[k] for k in COLUMNS] for c in cases[:8]]
    second = [[c.inputs[k] for k in COLUMNS] for c in cases[8:]]
    assert first == second
    assert {c.inputs["controller.rate"] for c in cases[8:]} == {200.0}


def test_pseudo_random_axes_draw_what_they_drew(tmp_path: Path) -> None:
    """A quasi-random axis beside a uniform one leaves the uniform draws alone."""
    plain = QMC.format(kind="uniform", samples=8).split('[[axis]]\nkey = "model')[0]
    both = plain + '[[axis]]\nkey = "model_error.payload_mass"\nsobol = [0.0, 2.0]\n'
    alone = expand_cases(load_sweep(write(tmp_path / "a.toml", plain)))
    mixed = expand_cases(load_sweep(write(tmp_path / "b.toml", both)))
    assert [c.inputs[COLUMNS[0]] for c in alone] == [
        c.inputs[COLUMNS[0]] for c in mixed
    ]
    mass = np.array([c.inputs[COLUMNS[2]] for c in mixed])
    expected = qmc.Sobol(d=1, scramble=True, seed=7).random(8)[:, 0] * 2.0
    np.testing.assert_allclose(mass, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    ("text", "key", "words"),
    [
        (QMC.format(kind="sobol", samples=100), "samples", "a power of 2.*try 64"),
        (
            QMC.format(kind="sobol", samples=8).replace(
                "sobol = [0.0, 2.0]", "latin_hypercube = [0.0, 2.0]"
            ),
            r"axis\[1\].latin_hypercube",
            "a sobol range like axis.0.",
        ),
        (
            QMC.format(kind="latin_hypercube", samples=5).replace(
                "[0.0, 2.0]", "[2.0, 0.0]"
            ),
            r"axis\[1\].latin_hypercube",
            "low > high",
        ),
    ],
)
def test_bad_quasi_random_axes_are_refused_naming_the_key(tmp_path, text, key, words):
    with pytest.raises(SweepFileError, match=key) as info:
        load_sweep(write(tmp_path / "s.toml", text))
    assert info.value.name == key.replace("\\", "")
    assert re.search(words, str(info.value))


def test_latin_hypercube_takes_any_count(tmp_path: Path) -> None:
    assert len(_points(tmp_path, "latin_hypercube", samples=5)) == 5
