"""Sobol' indices of a saltelli design: Ishigami, refusals, a tiny sweep."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

from mobile_pointer.errors import SweepFileError
from mobile_pointer.sweeps import expand_cases, load_sweep
from mobile_pointer.sweeps.sensitivity import (
    saltelli_sample,
    sobol_indices,
    sweep_sensitivity,
)
from tests.support.sweeps import write

A, B = 7.0, 0.1  # the Ishigami function's usual constants


def _ishigami_indices() -> tuple[list[float], list[float]]:
    """S1 and ST of Ishigami's function, from its variance decomposition."""
    pi4 = math.pi**4
    v1 = 0.5 * (1 + B * pi4 / 5) ** 2
    v2 = A * A / 8
    v13 = B * B * pi4 * pi4 * (1 / 18 - 1 / 50)
    total = v1 + v2 + v13
    return [v1 / total, v2 / total, 0.0], [(v1 + v13) / total, v2 / total, v13 / total]


def test_the_known_indices_are_those_the_issue_quotes() -> None:
    s1, st = _ishigami_indices()
    assert np.round(s1, 3).tolist() == [0.314, 0.442, 0.0]
    assert np.round(st, 3).tolist() == [0.558, 0.442, 0.244]


def test_ishigami_indices_within_their_confidence_intervals() -> None:
    bounds = [[-math.pi, math.pi]] * 3
    x = saltelli_sample(bounds, 2048, seed=11)
    assert x.shape == (2048 * 5, 3)
    y = np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])
    found = sobol_indices(["x1", "x2", "x3"], bounds, y, seed=11)
    s1, st = _ishigami_indices()
    for entry, first, total in zip(found, s1, st, strict=True):
        assert abs(entry["S1"] - first) <= entry["S1_conf"] < 0.06, entry
        assert abs(entry["ST"] - total) <= entry["ST_conf"] < 0.06, entry


SENSITIVITY = """
design = "saltelli"
samples = 2
seed = 5
[base.simulation]
duration = 1.5
[base.controller]
rate = 200.0
[[axis]]
key = "model_error.payload_mass"
uniform = [0.0, 1.0]
[[axis]]
key = "arm.initial_position"
uniform = [[-1.0, 0.2], [1.0, 0.2]]
"""


def test_a_design_is_saltellis_sample_over_the_varying_components(tmp_path):
    spec = load_sweep(write(tmp_path / "s.toml", SENSITIVITY))
    cases = expand_cases(spec)
    assert len(cases) == 2 * (2 + 2)  # tilt is fixed: two inputs
    sample = saltelli_sample([[0.0, 1.0], [-1.0, 1.0]], 2, seed=5)
    drawn = [
        [c.inputs["model_error.payload_mass"], c.inputs["arm.initial_position[0]"]]
        for c in cases
    ]
    np.testing.assert_allclose(drawn, sample, rtol=0, atol=1e-12)
    assert {c.inputs["arm.initial_position[1]"] for c in cases} == {0.2}


@pytest.mark.parametrize(
    ("change", "key", "words"),
    [
        (("uniform = [0.0, 1.0]", "normal = [0.5, 0.1]"), "axis[0].normal", "no range"),
        (("uniform = [0.0, 1.0]", "choice = [0.0, 1.0]"), "axis[0].choice", "choice"),
        (("uniform = [0.0, 1.0]", "values = [0.0, 1.0]"), "axis[0].values", "grid"),
        (("uniform = [0.0, 1.0]", "sobol = [0.0, 1.0]"), "axis[0].sobol", "uniform"),
        (("samples = 2", "samples = 6"), "samples", "power of 2"),
        (("seed = 5", 'metric = "worst"'), "metric", "worst_error_ratio"),
        (("seed = 5", 'gains = ["optimal", "riccati"]'), "gains", "one gain set"),
        (("seed = 5", "gains_only = true"), "gains_only", "simulated"),
    ],
)
def test_what_a_design_cannot_analyse_is_refused(tmp_path, change, key, words):
    text = SENSITIVITY.replace(*change)
    with pytest.raises(SweepFileError, match=words) as info:
        load_sweep(write(tmp_path / "s.toml", text))
    assert info.value.name == key


def _rows(spec, cases, metric):
    rows = [
        {"case": c.index, "case_id": c.id, "error": None, "worst_error_ratio": m}
        for c, m in zip(cases, metric, strict=True)
    ]
    return pa.Table.from_pylist(rows)


def test_failed_cases_are_named_and_nothing_is_estimated(tmp_path) -> None:
    spec = load_sweep(write(tmp_path / "s.toml", SENSITIVITY))
    cases = expand_cases(spec)
    metric = [1.0 + c.inputs["model_error.payload_mass"] for c in cases]
    metric[3] = None
    result = sweep_sensitivity(spec, _rows(spec, cases, metric), [c.id for c in cases])
    assert result["failed_cases"] == [3] and "indices" not in result
    assert "(cases 3)" in result["error"] and "need every sample" in result["error"]
    metric[3] = 1.0
    result = sweep_sensitivity(spec, _rows(spec, cases, metric))  # by case number
    assert [e["input"] for e in result["indices"]] == [
        "model_error.payload_mass",
        "arm.initial_position[0]",
    ]


def test_a_tiny_design_through_the_command(tmp_path: Path) -> None:
    """8 short cases on 1 worker: indices in the summary, a CSV and a figure."""
    import csv
    import json

    from SALib.analyze import sobol

    from tests.support.sweeps import rows, run

    config = write(tmp_path / "s.toml", SENSITIVITY)
    done = run(
        "--config",
        str(config),
        "--out",
        "out",
        "--workers",
        "1",
        "--json",
        cwd=tmp_path,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["cases"] == summary["ran"] == 8 and summary["failed"] == 0
    assert summary["failure_probability"] is None  # not independent draws
    result = summary["sensitivity"]
    assert result["metric"] == "worst_error_ratio" and result["cases"] == 8
    out = tmp_path / "out"
    assert {
        str(out / "sweep_sensitivity.png"),
        str(out / "sweep_sensitivity.csv"),
    } <= set(summary["figures"])
    with open(out / "sweep_sensitivity.csv", encoding="utf-8") as handle:
        table = list(csv.DictReader(handle))
    assert [r["input"] for r in table] == [e["input"] for e in result["indices"]]
    for row, entry in zip(table, result["indices"], strict=True):
        assert float(row["ST"]) == pytest.approx(entry["ST"], rel=1e-12)
    # The stored metric, in the sample's order, analysed by SALib here.
    stored = {r["case_id"]: r for r in rows(out)}
    cases = expand_cases(load_sweep(config))
    y = np.array([stored[c.id]["worst_error_ratio"] for c in cases])
    problem = {"num_vars": 2, "names": ["m", "p"], "bounds": [[0.0, 1.0], [-1.0, 1.0]]}
    direct = sobol.analyze(
        problem, y, calc_second_order=False, num_resamples=1000, seed=5
    )
    assert [e["S1"] for e in result["indices"]] == pytest.approx(direct["S1"])
    assert [e["ST"] for e in result["indices"]] == pytest.approx(direct["ST"])
    assert (
        "Sobol' indices of worst_error_ratio"
        in run(
            "--config", str(config), "--out", "out", "--workers", "1", cwd=tmp_path
        ).stdout
    )  # resumed: nothing to run, the same analysis
