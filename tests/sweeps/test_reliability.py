"""The failure probability of a random sweep and its Wilson interval."""

from __future__ import annotations

import math
from statistics import NormalDist
from types import SimpleNamespace

import pytest

from mobile_pointer.sweeps.reliability import (
    failed_cases,
    failure_probability,
    wilson_curve,
)


def _wilson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson's score interval, written out (E. B. Wilson, 1927)."""
    z = NormalDist().inv_cdf(0.5 + level / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


def _rows(ratios, errors=()):
    rows = [
        {"case": i, "worst_error_ratio": r, "error": None} for i, r in enumerate(ratios)
    ]
    rows += [
        {"case": len(rows) + i, "worst_error_ratio": None, "error": e}
        for i, e in enumerate(errors)
    ]
    return rows


def test_a_failure_is_a_failed_case_or_a_ratio_over_one() -> None:
    rows = _rows([0.5, 1.0, 1.0000001, 3.0, None], ["UnstableLoopError: ..."])
    assert failed_cases(rows).tolist() == [False, False, True, True, True, True]


@pytest.mark.parametrize(("k", "n"), [(0, 20), (1, 1000), (7, 37), (50, 50)])
def test_the_interval_is_wilsons(k: int, n: int) -> None:
    chance = failure_probability(_rows([2.0] * k + [0.1] * (n - k)))
    assert chance is not None
    assert (chance["failures"], chance["cases"]) == (k, n)
    assert chance["estimate"] == k / n
    low, high = _wilson(k, n)
    assert chance["ci_low"] == pytest.approx(low, abs=1e-12)
    assert chance["ci_high"] == pytest.approx(high, abs=1e-12)
    assert chance["ci_low"] <= chance["estimate"] <= chance["ci_high"]


def test_the_curve_ends_at_the_estimate_and_narrows() -> None:
    failed = failed_cases(_rows([2.0, 0.1, 0.1, 0.1] * 250))
    curve = wilson_curve(failed)
    assert curve["n"][0] == 1 and curve["n"][-1] == 1000
    assert len(curve["n"]) <= 201 and all(curve["n"][1:] > curve["n"][:-1])
    assert curve["estimate"][-1] == 0.25
    for n, p, lo, hi in zip(*curve.values(), strict=True):
        assert p == failed[:n].mean()
        assert (lo, hi) == pytest.approx(_wilson(int(failed[:n].sum()), int(n)))
    width = curve["high"] - curve["low"]
    assert width[-1] < 0.06 < width[10]


def test_the_summary_holds_it_for_random_sweeps_only(tmp_path) -> None:
    from mobile_pointer.sweeps import CaseLedger, expand_cases
    from mobile_pointer.sweeps.summary import sweep_summary, sweep_text
    from tests.views.test_sweep_figures import _sweep, _table

    def outcome(cases):
        return SimpleNamespace(
            store=SimpleNamespace(folder=tmp_path), already=0, ran=0, workers=1,
            scheduler="", dashboard="", wall_time_s=0.0, cases=CaseLedger.of(cases),
        )  # fmt: skip

    spec = _sweep("sweep_monte_carlo.toml", samples=40)
    cases = expand_cases(spec)
    table = _table(
        spec,
        lambda x: (0.001, 0.004 + 0.01 * x["model_error.payload_mass"]),
        failed=lambda x: x["arm.initial_position[0]"] > 2.5,
    )
    document = sweep_summary(spec, outcome(cases), table)
    rows = table.to_pylist()
    k = sum(1 for r in rows if r["error"] or r["worst_error_ratio"] > 1)
    chance = document["failure_probability"]
    assert 0 < k < 40 and (chance["failures"], chance["cases"]) == (k, 40)
    assert (chance["ci_low"], chance["ci_high"]) == pytest.approx(_wilson(k, 40))
    assert f"({k} of 40; 95% Wilson interval" in sweep_text(document)
    assert document["sensitivity"] is None
    grid = _sweep("sweep_rate_latency.toml")
    grid_cases = expand_cases(grid)
    grid_table = _table(grid, lambda x: (0.001, 0.002))
    assert (
        sweep_summary(grid, outcome(grid_cases), grid_table)["failure_probability"]
        is None
    )
