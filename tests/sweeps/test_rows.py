"""Rows of cases and the Parquet store, without a cluster."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import mobile_pointer as mp
from mobile_pointer.scenario import load_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.sweeps import expand_cases, load_sweep
from mobile_pointer.sweeps.engine import _task, open_store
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
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
    ).stdout.strip()
    store = open_store(spec, cases[0], tmp_path / "out")
    (store.folder / f".part-{dead}-x.parquet.tmp").write_bytes(b"half a chunk")
    (store.folder / f".part-{os.getpid()}-y.parquet.tmp").write_bytes(b"writing")
    store.close()
    store = open_store(spec, cases[0], tmp_path / "out")  # a restart
    names = sorted(p.name for p in store.folder.glob("*.tmp"))
    assert names == [f".part-{os.getpid()}-y.parquet.tmp"]  # a live writer's kept
    first, second = store.write(rows[:2]), store.write(rows[2:])
    assert store.parts() == [first, second] and first.name != second.name
    assert store.done_ids() == {c.id for c in cases}
    back = pq.read_table(second).to_pylist()[0]
    assert back["max_error_after_tf"] == rows[2]["max_error_after_tf"]
    assert store.read({cases[2].id}).num_rows == 1
    store.close()
    with open_store(spec, cases[0], tmp_path / "out") as reopened:
        assert reopened.parts() == [first, second]


OTHER = SWEEP.replace("duration = 1.5", "duration = 2.0")


def test_a_folder_holds_one_sweep(tmp_path: Path) -> None:
    """Another sweep (another identity) is refused, naming the owner."""
    mine = load_sweep(write(tmp_path / "mine.toml", SWEEP))
    other = load_sweep(write(tmp_path / "other.toml", OTHER))
    open_store(mine, expand_cases(mine)[0], tmp_path / "out").close()
    with pytest.raises(mp.OutputFolderError, match="another sweep.*mine.toml"):
        open_store(other, expand_cases(other)[0], tmp_path / "out")
    # The same sweep again resumes (its file may be rewritten, same content).
    again = load_sweep(write(tmp_path / "again.toml", SWEEP))
    open_store(again, expand_cases(again)[0], tmp_path / "out").close()


def test_a_running_sweep_holds_its_folder(tmp_path: Path) -> None:
    spec = load_sweep(write(tmp_path / "s.toml", SWEEP))
    running = open_store(spec, expand_cases(spec)[0], tmp_path / "out")
    with pytest.raises(mp.OutputFolderError, match="a sweep is running into it"):
        open_store(spec, expand_cases(spec)[0], tmp_path / "out")
    running.close()
    open_store(spec, expand_cases(spec)[0], tmp_path / "out").close()


@pytest.mark.parametrize("content", [["sweep_axis.png"], ["cases", "notes.txt"]])
def test_a_users_folder_is_refused_and_nothing_is_created(tmp_path, content):
    spec = load_sweep(write(tmp_path / "s.toml", SWEEP))
    out = tmp_path / "out"
    out.mkdir()
    for name in content:
        (out / name).mkdir() if name == "cases" else (out / name).write_text("mine")
    with pytest.raises(mp.OutputFolderError, match="no .mobile-pointer.json"):
        open_store(spec, expand_cases(spec)[0], out)
    assert sorted(p.name for p in out.iterdir()) == sorted(content)
    assert (out / content[-1]).read_text() == "mine"


def test_the_root_and_a_link_into_a_users_folder_are_refused(tmp_path):
    spec = load_sweep(write(tmp_path / "s.toml", SWEEP))
    cases = expand_cases(spec)
    with pytest.raises(mp.OutputFolderError, match="root folder"):
        open_store(spec, cases[0], Path("/"))
    users = tmp_path / "users"
    users.mkdir()
    (users / "thesis.tex").write_text("mine")
    (tmp_path / "link").symlink_to(users)
    with pytest.raises(mp.OutputFolderError, match="no .mobile-pointer.json"):
        open_store(spec, cases[0], tmp_path / "link")
    assert [p.name for p in users.iterdir()] == ["thesis.tex"]
