"""Issue 15's targets: the hot path against bare Pinocchio, in one process.

Run: ``.venv/bin/python benchmarks/fast_path.py [--core N] [--out FILE]``
(``benchmarks/run.py`` runs it too). Best of several repeats, pinned to one
core when ``--core`` is given, all in this process:

- the bare ``crba + rnea + aba`` (the issue's yardstick) and the fast path's
  own three calls (``rnea`` for the controller, ``crba + rnea`` for the
  plant);
- the all-inclusive cost per right-hand side: a whole integration's wall
  time over its evaluations, fast path (``simulation.method = "RK45-fast"``)
  and reference (``solve_ivp`` RK45 on ``ClosedLoop``);
- whole 10-s paper runs per second (scenario checks, gains, platform
  tables, integration, the 1001 output rows, the summary's passes);
- the Riccati run (stiff: its evaluation count is set by the pole at -99.9);
- cost against duration on a path that keeps turning (10 to 1000 s);
- the first fast run in a fresh process (numba's cache loaded, not compiled);
- the real heads (issue 23) beside the paper robot: per evaluation, 10-s
  runs per second and RK45-fast against RK45 for ``examples/tiago.toml`` and
  ``examples/pr2.toml`` (``--heads`` runs this part alone).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
import timeit
from pathlib import Path

import numpy as np
import pinocchio as pin

import mobile_pointer as mp
from mobile_pointer.simulation import PointingSimulation

ROOT = Path(__file__).resolve().parents[1]


def best(function, number: int, repeat: int = 7) -> float:
    """Best time of one call [s] over ``repeat`` runs of ``number`` calls."""
    return min(timeit.repeat(function, number=number, repeat=repeat)) / number


def bare_calls(robot: mp.Robot) -> dict:
    """The Pinocchio calls alone, on preallocated arrays [us]."""
    model, data = robot.model, robot.model.createData()
    q = robot.to_pinocchio([1.0, 2.0, 0.3, 0.4, 0.1])
    v, a = np.array([0.9, 0.3, 0.2, 0.1, 0.3]), np.array([0.1, 0.2, 0.3, 0.4, 0.5])
    tau = np.zeros(5)
    return {
        "crba_rnea_aba_us": 1e6
        * best(
            lambda: (
                pin.crba(model, data, q),
                pin.rnea(model, data, q, v, a),
                pin.aba(model, data, q, v, tau),
            ),
            20000,
        ),
        "fast_path_calls_us": 1e6
        * best(
            lambda: (
                pin.rnea(model, data, q, v, a),
                pin.crba(model, data, q),
                pin.rnea(model, data, q, v, a),
            ),
            20000,
        ),
    }


def _scenario(method: str, gains: str = "optimal", **changes) -> mp.Scenario:
    return mp.load_scenario(
        {**changes, "simulation": {"method": method, "gains": gains}}
    )


def per_run(robot: mp.Robot, scenario: mp.Scenario, name: str, repeat: int) -> dict:
    """A whole run (PointingSimulation built each time) and its integration."""
    runs = []

    def one() -> None:
        runs.append(PointingSimulation(robot, scenario).run(name))

    one()  # warm: caches (gains, platform tables, numba's compiled code)
    seconds = best(one, 1, repeat)
    integration = min(r.wall_time_s for r in runs)
    evaluations = runs[-1].rhs_evaluations
    return {
        "run_s": seconds,
        "runs_per_s": 1.0 / seconds,
        "integration_s": integration,
        "rhs_evaluations": evaluations,
        "per_evaluation_us": 1e6 * integration / evaluations,
    }


def _weaving(duration: float) -> dict:
    """Left and right turns every 2.5 s for the whole run."""
    count = int(duration / 2.5) + 2
    return {
        "knot_times": [2.5 * k for k in range(count)],
        "right_wheel_speeds": [0.0] + [11.5 if k % 2 else 8.5 for k in range(1, count)],
        "left_wheel_speeds": [0.0] + [8.5 if k % 2 else 11.5 for k in range(1, count)],
    }


def durations(robot: mp.Robot) -> dict:
    out = {}
    for duration in (10.0, 100.0, 1000.0):
        scenario = mp.load_scenario(
            {
                "platform": _weaving(duration),
                "simulation": {
                    "method": "RK45-fast",
                    "duration": duration,
                    "output_rate": 10.0,
                },
            }
        )
        run = per_run(robot, scenario, "optimal", 3)
        out[f"{duration:g} s"] = {
            **run,
            "evaluations_per_simulated_s": run["rhs_evaluations"] / duration,
            "integration_s_per_simulated_s": run["integration_s"] / duration,
        }
    return out


_FRESH = """
import time
t0 = time.perf_counter()
import mobile_pointer as mp
robot = mp.load_robot()
t1 = time.perf_counter()
scenario = mp.load_scenario({"simulation": {"method": "RK45-fast"}})
mp.simulate(robot, scenario)
t2 = time.perf_counter()
mp.simulate(robot, scenario)
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2)
"""


def fresh_process() -> dict:
    """Import, the first fast run (numba's cache loaded), the second."""
    out = subprocess.run(
        [sys.executable, "-c", _FRESH], check=True, capture_output=True, text=True
    ).stdout.split()
    imports, first, second = (float(v) for v in out)
    return {"import_s": imports, "first_fast_run_s": first, "second_fast_run_s": second}


def heads(paper: mp.Robot) -> dict:
    """TIAGo and PR2 (their examples, 10 s) next to the paper run, fast."""
    out: dict = {"paper": per_run(paper, _scenario("RK45-fast"), "optimal", 15)}
    out["paper"]["bare"] = bare_calls(paper)
    for name in ("tiago", "pr2"):
        example = mp.load_scenario(ROOT / "examples" / f"{name}.toml")
        robot = mp.load_robot(example.robot.config)
        runs = {}
        for method in ("RK45", "RK45-fast"):
            data = example.as_dict()
            data["simulation"]["method"] = method
            scenario = mp.load_scenario(data)
            runs[method] = PointingSimulation(robot, scenario).run("optimal")
            out[f"{name} {method}"] = per_run(
                robot, scenario, "optimal", 15 if method == "RK45-fast" else 3
            )
        out[f"{name} RK45-fast"]["bare"] = bare_calls(robot)
        out[f"{name} RK45-fast"]["ratio_to_paper"] = (
            out[f"{name} RK45-fast"]["per_evaluation_us"]
            / out["paper"]["per_evaluation_us"]
        )
        reference, fast = runs["RK45"], runs["RK45-fast"]
        out[f"{name} agreement"] = {
            column: float(
                np.max(np.abs(fast.columns[column] - reference.columns[column]))
            )
            for column in ("pan", "tilt", "pan_des", "tilt_des", "tau_pan", "tau_tilt")
        }
    # The paper run again: the machine's load drifts.
    again = per_run(paper, _scenario("RK45-fast"), "optimal", 15)
    if again["per_evaluation_us"] < out["paper"]["per_evaluation_us"]:
        out["paper"].update(again)
    return out


def measure(robot: mp.Robot) -> dict:
    """Everything above, as a dict (JSON-ready)."""
    bare = bare_calls(robot)
    paper = {
        method: per_run(robot, _scenario(method), "optimal", 15)
        for method in ("RK45", "RK45-fast")
    }
    # The machine's load drifts: the bare calls again, right after, and the
    # ratio taken against the quicker of the two.
    after = bare_calls(robot)
    bare = {key: min(bare[key], after[key]) for key in bare}
    riccati = {
        method: per_run(robot, _scenario(method, "riccati"), "riccati", 5)
        for method in ("RK45", "RK45-fast")
    }
    moving = per_run(
        robot,
        _scenario("RK45-fast", target={"kind": "orbit", "orbit_radius": 4.0}),
        "optimal",
        7,
    )
    yardstick = bare["crba_rnea_aba_us"]
    return {
        "bare": bare,
        "paper_run": paper,
        "ratio_to_bare": {
            m: paper[m]["per_evaluation_us"] / yardstick for m in ("RK45", "RK45-fast")
        },
        "riccati_run": riccati,
        "orbit_target_fast": moving,
        "duration_fast": durations(robot),
        "fresh_process": fresh_process(),
        "heads": heads(robot),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--core", type=int, default=None, help="pin to this core")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "fast_path.json"))
    parser.add_argument("--heads", action="store_true", help="the real heads only")
    args = parser.parse_args()
    if args.core is not None:
        os.sched_setaffinity(0, {args.core})
    if args.heads:
        results = {
            "core": args.core,
            "timestamp": time.strftime("%Y-%m-%d %H:%M"),
            "heads": heads(mp.load_robot()),
        }
        print(json.dumps(results, indent=2))
        return
    results = {
        "core": args.core,
        "timestamp": time.strftime("%Y-%m-%d %H:%M"),
        **measure(mp.load_robot()),
    }
    Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
