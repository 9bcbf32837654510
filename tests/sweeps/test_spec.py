"""The sweep file: expansion into cases, case ids, and refusal of bad files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from mobile_pointer.cli import main
from mobile_pointer.scenario import load_scenario
from mobile_pointer.sweeps import expand_cases, load_sweep
from tests.support.sweeps import write

ISSUE_EXAMPLE = """
samples = {samples}
seed = 1
[[axis]]
key = "controller.rate"
values = [100, 200, 500, 1000]
[[axis]]
key = "arm.initial_position"
uniform = [[-3.14, -0.5], [3.14, 1.5]]
"""


def test_grid_times_samples_cases_within_their_ranges(tmp_path: Path) -> None:
    spec = load_sweep(write(tmp_path / "s.toml", ISSUE_EXAMPLE.format(samples=50)))
    cases = expand_cases(spec)
    assert len(cases) == 4 * 50
    rates = [c.inputs["controller.rate"] for c in cases]
    assert sorted(set(rates)) == [100.0, 200.0, 500.0, 1000.0]
    assert all(rates.count(r) == 50 for r in set(rates))
    pan = np.array([c.inputs["arm.initial_position[0]"] for c in cases])
    tilt = np.array([c.inputs["arm.initial_position[1]"] for c in cases])
    assert pan.min() >= -3.14 and pan.max() <= 3.14
    assert tilt.min() >= -0.5 and tilt.max() <= 1.5
    # uniform on [a, b]: mean (a+b)/2, standard error (b-a)/sqrt(12 n); 5 sigma
    n = pan.size
    assert abs(pan.mean()) < 5 * 6.28 / np.sqrt(12 * n)
    assert abs(tilt.mean() - 0.5) < 5 * 2.0 / np.sqrt(12 * n)
    assert len({c.id for c in cases}) == len(cases)


def test_a_case_is_the_base_with_its_keys_set(tmp_path: Path) -> None:
    spec = load_sweep(write(tmp_path / "s.toml", ISSUE_EXAMPLE.format(samples=2)))
    case = expand_cases(spec)[3]
    pan, tilt = (
        case.inputs["arm.initial_position[0]"],
        case.inputs["arm.initial_position[1]"],
    )
    rate = case.inputs["controller.rate"]
    expected = load_scenario(
        {"controller": {"rate": rate}, "arm": {"initial_position": [pan, tilt]}}
    ).as_dict()
    assert case.scenario == expected


def test_ids_name_the_resolved_scenario(tmp_path: Path) -> None:
    as_int = 'gains = "optimal"\n[[axis]]\nkey = "controller.rate"\nvalues = [100]\n'
    as_float = as_int.replace("[100]", "[100.0]")
    other = as_int.replace("[100]", "[101]")
    ids = [
        expand_cases(load_sweep(write(tmp_path / f"{k}.toml", text)))[0].id
        for k, text in enumerate((as_int, as_float, other))
    ]
    assert ids[0] == ids[1] != ids[2]
    # the same sweep read again draws the same cases; another seed others
    first = expand_cases(
        load_sweep(write(tmp_path / "a.toml", ISSUE_EXAMPLE.format(samples=3)))
    )
    again = expand_cases(load_sweep(tmp_path / "a.toml"))
    reseeded = expand_cases(
        load_sweep(
            write(
                tmp_path / "b.toml",
                ISSUE_EXAMPLE.format(samples=3).replace("seed = 1", "seed = 2"),
            )
        )
    )
    assert [c.id for c in first] == [c.id for c in again]
    assert not {c.id for c in first} & {c.id for c in reseeded}


BAD = {
    "unknown key": ("sample = 3\n", "sample"),
    "unknown axis field": (
        '[[axis]]\nkey = "controller.rate"\nvalue = [1]\n',
        "axis[0].value",
    ),
    "no such scenario key": (
        '[[axis]]\nkey = "controller.rte"\nvalues = [1]\n',
        "axis[0].key",
    ),
    "value out of range": (
        '[[axis]]\nkey = "controller.rate"\nvalues = [100, -5]\n',
        "axis[0].values[1]",
    ),
    "low > high": (
        '[[axis]]\nkey = "model_error.payload_mass"\nuniform = [2.0, 1.0]\n',
        "axis[0].uniform",
    ),
    "samples <= 0": (
        'samples = 0\n[[axis]]\nkey = "sensors.seed"\nchoice = [1, 2]\n',
        "samples",
    ),
    "missing base": ('base = "nowhere.toml"\n', "base"),
    "bad key in the base": ("[base.controller]\nrat = 3\n", "base.controller.rat"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_a_bad_sweep_file_exits_2_naming_the_key_and_starts_no_cluster(
    name: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture,
) -> None:
    import distributed

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("a cluster was started")

    monkeypatch.setattr(distributed, "LocalCluster", refuse)
    monkeypatch.setattr(distributed, "Client", refuse)
    text, key = BAD[name]
    path = write(tmp_path / "bad.toml", text)
    code = main(
        ["sweep", "--config", str(path), "--out", str(tmp_path / "out"), "--json"]
    )
    captured = capsys.readouterr()
    assert code == 2
    assert captured.out == ""
    assert f"error: {key} = " in captured.err
    assert not (tmp_path / "out").exists()


def test_gains_only_rows_are_the_designed_gains(tmp_path: Path) -> None:
    from mobile_pointer.scenario import gain_report
    from mobile_pointer.sweeps.engine import _task
    from mobile_pointer.sweeps.metrics import run_batch

    spec = load_sweep(
        write(
            tmp_path / "g.toml",
            'gains_only = true\n[[axis]]\nkey = "gains.horizon"\nvalues = [0.5, 2.0]\n',
        )
    )
    rows = run_batch([_task(c, spec) for c in expand_cases(spec)])
    for row, horizon in zip(rows, (0.5, 2.0), strict=True):
        report = gain_report(load_scenario({"gains": {"horizon": horizon}}))
        assert row["kp.pan"] == report.optimal.pan.kp
        assert row["kv.tilt"] == report.optimal.tilt.kv
    assert rows[0]["kp.pan"] != rows[1]["kp.pan"]
    assert all(row["error"] is None for row in rows)
    json.dumps(rows)


def test_scalar_and_normal_and_choice_axes(tmp_path: Path) -> None:
    text = """
samples = 400
[[axis]]
key = "model_error.payload_mass"
uniform = [0.5, 2.0]
[[axis]]
key = "sensors.seed"
choice = [1, 2, 3]
[[axis]]
key = "model_error.payload_distance"
normal = [0.3, 0.01]
"""
    cases = expand_cases(load_sweep(write(tmp_path / "s.toml", text)))
    mass = np.array([c.inputs["model_error.payload_mass"] for c in cases])
    distance = np.array([c.inputs["model_error.payload_distance"] for c in cases])
    assert 0.5 <= mass.min() and mass.max() <= 2.0
    assert {c.inputs["sensors.seed"] for c in cases} == {1, 2, 3}
    # sample mean and deviation of 400 normal draws: within 5 standard errors
    assert abs(distance.mean() - 0.3) < 5 * 0.01 / np.sqrt(400)
    assert abs(distance.std() - 0.01) < 5 * 0.01 / np.sqrt(2 * 400)
