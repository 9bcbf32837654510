"""Rows of cases and the Parquet store, without a cluster."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

import mobile_pointer as mp
from mobile_pointer.scenario import load_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.sweeps import ResultStore, expand_cases, load_sweep
from mobile_pointer.sweeps.engine import _task, row_schema
from mobile_pointer.sweeps.metrics import run_batch
from tests.support.sweeps import write

SWEEP = """
[base.simulation]
duration = 1.5
[[axis]]
key = "target.position"
values = [[100.0, 100.0, 10.0], [0.0, 0.0, 10.0], [-50.0, 20.0, 5.0]]
"""


def test_rows_hold_the_runs_metrics_and_a_failing_case_its_error(
    tmp_path: Path, robot: mp.Robot
) -> None:
    spec = load_sweep(write(tmp_path / "s.toml", SWEEP))
    cases = expand_cases(spec)
    rows = run_batch([_task(c, spec) for c in cases])
    assert [r["case"] for r in rows] == [0, 1, 2]
    # the target straight above the pan axis: pan is undefined, the case fails
    assert (
        "ScenarioError" in rows[1]["error"]
        and rows[1].get("max_error_after_tf") is None
    )
    for row, position in ((rows[0], [100, 100, 10]), (rows[2], [-50, 20, 5])):
        assert row["error"] is None
        scenario = load_scenario(
            {"simulation": {"duration": 1.5}, "target": {"position": position}}
        )
        run = PointingSimulation(robot, scenario).run("optimal")
        c = run.columns
        after = c["t"] >= run.horizon
        late = max(np.max(np.abs(c[f"{j}_error"][after])) for j in ("pan", "tilt"))
        assert row["max_error_after_tf"] == late
        assert row["peak_torque.tilt"] == np.max(np.abs(c["tau_tilt"]))
        assert row["tolerance_met_at_tf"] == all(
            abs(e) <= 0.005 for e in run.error_at_tf
        )
        assert row["target.position[0]"] == position[0]
    store = ResultStore(tmp_path / "out", row_schema(cases))
    (store.folder / ".part-0000.parquet.tmp").write_bytes(b"half a chunk")
    store = ResultStore(tmp_path / "out", row_schema(cases))  # a restart
    assert not list(store.folder.glob("*.tmp"))
    store.write(rows[:2])
    store.write(rows[2:])
    assert [p.name for p in store.parts()] == ["part-0000.parquet", "part-0001.parquet"]
    assert store.done_ids() == {c.id for c in cases}
    back = pq.read_table(store.parts()[1]).to_pylist()[0]
    assert back["max_error_after_tf"] == rows[2]["max_error_after_tf"]
    assert store.read({cases[2].id}).num_rows == 1
    assert ResultStore(tmp_path / "out", row_schema(cases)).parts()[-1].name == (
        "part-0001.parquet"
    )
