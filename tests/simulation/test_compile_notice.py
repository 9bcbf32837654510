"""A cold compile is announced on stderr, with progress; a warm cache is silent."""

from __future__ import annotations

import logging
import time

import mobile_pointer as mp
from mobile_pointer.simulation.fast import cache


def _messages(caplog):
    return [r.getMessage() for r in caplog.records if r.name == "mobile_pointer"]


def test_a_cold_compile_says_so_with_progress(tmp_path, monkeypatch, caplog):
    monkeypatch.setattr(cache, "_announced", False)
    monkeypatch.setattr(cache, "TICK_SECONDS", 0.05)
    caplog.set_level(logging.WARNING, logger="mobile_pointer")
    with cache.compile_notice(tmp_path):  # an empty folder: nothing cached
        time.sleep(0.3)
    lines = _messages(caplog)
    assert lines[0].startswith("compiling the fast path once (about 35 s")
    assert str(tmp_path) in lines[0]
    assert sum("still compiling" in line for line in lines) >= 2
    assert lines[-1].startswith("compiled the fast path in")
    caplog.clear()
    with cache.compile_notice(tmp_path):  # once per process
        pass
    assert _messages(caplog) == []


def test_a_warm_cache_is_silent(tmp_path, monkeypatch, caplog):
    monkeypatch.setattr(cache, "_announced", False)
    nested = tmp_path / "fast_0123abcd"  # where numba puts its index files
    nested.mkdir()
    (nested / "kernels.run-42.py311.nbi").write_bytes(b"")
    caplog.set_level(logging.WARNING, logger="mobile_pointer")
    with cache.compile_notice(tmp_path):
        pass
    assert _messages(caplog) == []


def test_the_fast_run_is_wrapped(robot, tmp_path, monkeypatch, caplog):
    """The compiled run asks the notice (here: a cold folder, announced)."""
    monkeypatch.setattr(cache, "_announced", False)
    monkeypatch.setattr(
        "mobile_pointer.simulation.fast.path.cache_folder", lambda: tmp_path
    )
    caplog.set_level(logging.WARNING, logger="mobile_pointer")
    scenario = {"simulation": {"method": "RK45-fast", "duration": 1.0}}
    mp.simulate(robot, scenario)
    lines = _messages(caplog)
    assert lines[0].startswith("compiling the fast path once") and lines[-1].startswith(
        "compiled"
    )
    caplog.clear()
    mp.simulate(robot, {"simulation": {"duration": 1.0}})  # the reference path
    assert _messages(caplog) == []


def test_the_real_cache_is_warm_after_a_run(robot):
    """After a compiled run, the folder numba wrote counts as warm."""
    mp.simulate(robot, {"simulation": {"method": "RK45-fast", "duration": 1.0}})
    assert not cache.is_cold(cache.cache_folder())
