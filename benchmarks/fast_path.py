"""The hot path against bare Pinocchio, reference and fused loops, in one process.

Run: ``.venv/bin/python benchmarks/fast_path.py [--core N] [--out FILE]``.
Times (best of several repeats, one core): the bare ``crba + rnea + aba``;
one right-hand side of the reference loop (``ClosedLoop.rhs``) and of the
fused loop (``FastLoop.rhs``) on the paper run's own calls; the whole paper
run (gains, platform tables, integration, output rows) with
``simulation.method = "RK45"`` and ``"RK45-fast"``, as runs per second.
"""

from __future__ import annotations

import argparse
import json
import os
import time
import timeit
from pathlib import Path

import numpy as np
import pinocchio as pin
from mobile_pointer.simulation.fast_loop import FastLoop
from scipy.integrate import solve_ivp

import mobile_pointer as mp
from mobile_pointer.control import controller_for_law
from mobile_pointer.simulation import ClosedLoop, PointingSimulation, design_gains

ROOT = Path(__file__).resolve().parents[1]


def best(function, number: int, repeat: int = 7) -> float:
    """Best time of one call [s] over ``repeat`` runs of ``number`` calls."""
    return min(timeit.repeat(function, number=number, repeat=repeat)) / number


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--core", type=int, default=None, help="pin to this core")
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "fast_path.json"))
    args = parser.parse_args()
    if args.core is not None:
        os.sched_setaffinity(0, {args.core})
    robot = mp.load_robot()
    model, data = robot.model, robot.model.createData()
    q = robot.to_pinocchio([1.0, 2.0, 0.3, 0.4, 0.1])
    v, a, tau = np.array([0.9, 0.3, 0.2, 0.1, 0.3]), np.zeros(5), np.zeros(5)
    bare = best(
        lambda: (
            pin.crba(model, data, q),
            pin.rnea(model, data, q, v, a),
            pin.aba(model, data, q, v, tau),
        ),
        20000,
    )
    scenario = mp.load_scenario()
    sim = PointingSimulation(robot, scenario)
    schedule = design_gains(scenario, "optimal")
    law = controller_for_law("computed_torque", sim.controller_dynamics, schedule)
    loop = ClosedLoop(sim.platform, sim.pointing, law, sim.plant, sim.limits)
    fast = FastLoop(
        sim.platform,
        sim.pointing,
        schedule,
        model,
        robot.to_pinocchio,
        sim.plant,
        sim.limits,
    )
    calls: list[tuple[float, np.ndarray]] = []

    def recording(t, y):
        calls.append((t, y.copy()))
        return loop.rhs(t, y)

    solve_ivp(recording, (0.0, 10.0), [0.0] * 4, rtol=1e-7, atol=1e-9)
    floats = [(t, *y.tolist()) for t, y in calls]
    reference_rhs = best(lambda: [loop.rhs(t, y) for t, y in calls], 1) / len(calls)
    fused_rhs = best(lambda: [fast.rhs(*c) for c in floats], 1) / len(calls)
    whole = {}
    for method in ("RK45", "RK45-fast"):
        config = mp.load_scenario(
            {"simulation": {"method": method, "gains": "optimal"}}
        )

        def one_run(config=config):
            return PointingSimulation(robot, config).run("optimal")

        seconds = best(one_run, 1, repeat=5)
        run = one_run()
        whole[method] = {
            "run_s": seconds,
            "runs_per_s": 1.0 / seconds,
            "integration_s": run.wall_time_s,
            "rhs_evaluations": run.rhs_evaluations,
        }
    results = {
        "core": args.core,
        "bare_crba_rnea_aba_us": bare * 1e6,
        "reference_rhs_us": reference_rhs * 1e6,
        "fused_rhs_us": fused_rhs * 1e6,
        "reference_ratio_to_bare": reference_rhs / bare,
        "fused_ratio_to_bare": fused_rhs / bare,
        "paper_run": whole,
        "timestamp": time.strftime("%Y-%m-%d %H:%M"),
    }
    Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
