"""Per-worker reuse gives a fresh run's rows; guided batches; the client compile."""

from __future__ import annotations

import json
import subprocess
import sys

import pyarrow as pa
import pytest

from mobile_pointer.sweeps import expand_cases, load_sweep
from mobile_pointer.sweeps.dispatch import MAX_BATCH, MIN_BATCH, batch_sizes
from mobile_pointer.sweeps.engine import _task, row_schema
from mobile_pointer.sweeps.metrics import run_arrow, run_batch
from tests.support.sweeps import VOLATILE, environment, write

SWEEP = """
[base.simulation]
duration = 2.0
method = "{method}"
[[axis]]
key = "arm.initial_position"
values = [[0.0, 0.0], [1.0, 0.3], [-2.0, -0.2]]
"""
# A new process: no cached robot, design, table or compiled code loaded yet.
FRESH = """
import json, sys
from mobile_pointer.results import summarize
from mobile_pointer.robot import load_robot
from mobile_pointer.scenario import load_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.sweeps.metrics import case_row
scenario = load_scenario(json.loads(sys.argv[1]))
run = PointingSimulation(load_robot("paper"), scenario).run("optimal")
print(json.dumps(case_row(summarize(run))))
"""


def _fresh_row(scenario: dict) -> dict:
    done = subprocess.run(
        [sys.executable, "-c", FRESH, json.dumps(scenario)],
        capture_output=True,
        text=True,
        env=environment(),
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.mark.parametrize("method", ["RK45-fast", "RK45"])
def test_a_batch_row_is_the_row_of_a_fresh_single_run(tmp_path, method):
    """The last case of a batch (robot, gains, tables, compiled code reused)."""
    spec = load_sweep(write(tmp_path / "s.toml", SWEEP.format(method=method)))
    cases = expand_cases(spec)
    tasks = [_task(c, spec) for c in cases]
    rows = run_batch(tasks)
    arrow = run_arrow(tasks, row_schema(cases[0])).to_pylist()
    fresh = _fresh_row(cases[-1].scenario)
    for row in (rows[-1], arrow[-1]):
        assert row["error"] is None
        mine = {k: row[k] for k in fresh if k not in VOLATILE}
        assert mine == {k: fresh[k] for k in mine}  # the same bits
    assert len(fresh) >= 30  # every metric column of a run
    assert [{k: v for k, v in r.items() if k not in VOLATILE} for r in rows] == [
        {k: v for k, v in r.items() if k not in VOLATILE} for r in arrow
    ]


def test_gains_only_rows_are_each_sets_design_at_t_zero(tmp_path):
    from mobile_pointer.scenario import gain_report, load_scenario

    text = (
        'gains_only = true\ngains = ["optimal", "riccati", "riccati_finite"]\n'
        '[[axis]]\nkey = "gains.horizon"\nvalues = [0.5, 2.0, 0.5]\n'
    )
    spec = load_sweep(write(tmp_path / "g.toml", text))
    rows = run_batch([_task(c, spec) for c in expand_cases(spec)])
    assert len(rows) == 9 and all(r["error"] is None for r in rows)
    for row in rows:
        report = gain_report(
            load_scenario({"gains": {"horizon": row["gains.horizon"]}})
        )
        for joint in ("pan", "tilt"):
            if row["gains"] == "riccati_finite":
                series = getattr(report.riccati_finite, joint)
                expected = (series.kp[0], series.kv[0])
            else:
                gains = getattr(getattr(report, row["gains"]), joint)
                expected = (gains.kp, gains.kv)
            assert (row[f"kp.{joint}"], row[f"kv.{joint}"]) == expected
    assert rows[0]["kp.pan"] == rows[6]["kp.pan"] != rows[3]["kp.pan"]


@pytest.mark.parametrize(("count", "workers"), [(200, 2), (1000, 2), (7, 4), (1, 1)])
def test_guided_batches_cover_the_cases_and_shrink_to_the_end(count, workers):
    sizes = batch_sizes(count, workers)
    assert sum(sizes) == count
    assert sizes == sorted(sizes, reverse=True)
    assert max(sizes) <= MAX_BATCH and min(sizes[:-1] or [MIN_BATCH]) >= MIN_BATCH
    left = count
    for size in sizes[:-1]:  # each a 1/(3 workers) share of what is left
        assert size == max(MIN_BATCH, min(MAX_BATCH, -(-left // (3 * workers))))
        left -= size
    assert batch_sizes(count, workers, 3) == [3] * (count // 3) + [count % 3] * (
        count % 3 > 0
    )


RATES = """
[base.simulation]
method = "{method}"
[[axis]]
key = "controller.rate"
values = [0.0, 100.0, 200.0]
[[axis]]
key = "arm.initial_position"
values = [[0.0, 0.0], [1.0, 0.3]]
"""


@pytest.mark.parametrize(
    ("method", "cold", "runs"),
    [("auto", True, 2), ("RK45-fast", True, 2), ("RK45", True, 0), ("auto", False, 0)],
)
def test_the_client_compiles_once_per_kind_before_any_cluster(
    tmp_path, monkeypatch, method, cold, runs
):
    """A cold cache: one tiny RK45-fast run per kind (rate or not), here first."""
    from mobile_pointer.simulation import PointingSimulation
    from mobile_pointer.simulation.fast import cache
    from mobile_pointer.sweeps import EngineOptions, engine, run_sweep
    from mobile_pointer.sweeps.warm import TINY_S

    spec = load_sweep(write(tmp_path / "s.toml", RATES.format(method=method)))
    cases = expand_cases(spec)
    ran: list[tuple[float, float, str]] = []
    real = PointingSimulation.run

    def run(self, name):
        sim = self.scenario.simulation
        ran.append((self.scenario.controller.rate, sim.duration, sim.method))
        return real(self, name)

    class StartedError(Exception):
        pass

    def client_for(*args):
        raise StartedError(list(ran))

    monkeypatch.setattr(cache, "is_cold", lambda folder: cold)
    monkeypatch.setattr(PointingSimulation, "run", run)
    monkeypatch.setattr(engine, "client_for", client_for)
    with pytest.raises(StartedError) as started:
        run_sweep(spec, cases, tmp_path / "out", EngineOptions(workers=1))
    before = started.value.args[0]
    assert len(before) == runs == len(ran)  # all of it before the cluster
    kinds = {(c.scenario["controller"]["rate"] > 0) for c in cases}
    assert runs in (0, len(kinds))
    for _, duration, used in before:
        assert duration == TINY_S and used == "RK45-fast"
    assert {rate > 0 for rate, _, _ in before} == (kinds if runs else set())


def test_a_record_batch_is_stored_as_its_rows(tmp_path):
    from mobile_pointer.sweeps.engine import open_store

    spec = load_sweep(write(tmp_path / "s.toml", SWEEP.format(method="RK45-fast")))
    cases = expand_cases(spec)
    tasks = [_task(c, spec) for c in cases]
    batch = run_arrow(tasks, row_schema(cases[0]))
    assert isinstance(batch, pa.RecordBatch) and batch.num_rows == 3
    with open_store(spec, cases[0], tmp_path / "out") as store:
        store.write(batch)
        back = store.read().to_pylist()
    assert back == batch.to_pylist()


def test_local_workers_run_without_the_statistical_profiler():
    """Each local worker's config has the profiler off; the scheduler on loopback,
    keeping 10 task transitions in its log (not Dask's 1000, each holding its
    task's cases in the client's process)."""
    from mobile_pointer.sweeps.cluster import WORKER_CONFIG, client_for

    client, cluster = client_for(None, 1)
    try:
        key = "distributed.worker.profile.enabled"
        found = client.run(lambda: __import__("dask").config.get(key))
        assert list(found.values()) == [WORKER_CONFIG[key]] == [False]
        assert client.scheduler.address.startswith("tcp://127.0.0.1:")
        assert cluster.scheduler.transition_log.maxlen == 10
    finally:
        client.close()
        cluster.close()
    import dask

    assert dask.config.get(key) is True  # this process keeps Dask's default


LAZY = """
samples = 120
seed = 7
gains_only = true
batch = 5
[[axis]]
key = "arm.initial_position"
uniform = [[-1.0, -0.3], [1.0, 0.3]]
"""


def test_cases_are_made_as_they_are_dispatched(tmp_path, monkeypatch):
    """The client holds a few batches of cases, not the sweep: at each stored
    chunk, the cases made so far exceed the rows stored by at most the
    batches in flight; and every case is stored once, in the file's order."""
    from mobile_pointer.sweeps import EngineOptions, iter_cases, run_sweep
    from mobile_pointer.sweeps.dispatch import IN_FLIGHT
    from mobile_pointer.sweeps.store import ResultStore

    spec = load_sweep(write(tmp_path / "s.toml", LAZY))
    made: list[int] = []

    def counted():
        for case in iter_cases(spec):
            made.append(case.index)
            yield case

    ahead: list[int] = []
    real = ResultStore.write

    def write_chunk(self, rows):
        path = real(self, rows)
        ahead.append(len(made) - self.read().num_rows)
        return path

    monkeypatch.setattr(ResultStore, "write", write_chunk)
    outcome = run_sweep(spec, counted(), tmp_path / "out", EngineOptions(workers=1))
    assert len(made) == spec.count == 120 and outcome.ran == 120
    assert len(ahead) == 120 // 5 and max(ahead) <= IN_FLIGHT * 5
    assert ahead[0] == IN_FLIGHT * 5  # taken only as batches went out
    stored = outcome.store.read()
    assert stored.column("case").to_pylist() == list(range(120))
    assert outcome.cases.ids == [c.id for c in expand_cases(spec)]
