"""How fast the simulation runs, against the bare Pinocchio cost.

Run: ``.venv/bin/python benchmarks/run.py [--out benchmarks/results.json]
[--quick]``. Prints a table and writes JSON. Not part of the test suite (the
machines are noisy: this is a measurement, not a pass/fail check). Each
micro-benchmark reports the best of several repeats (the least disturbed).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np
import pinocchio as pin
from fast_path import measure as fast_path_targets  # beside this script
from scipy.integrate import solve_ivp

import mobile_pointer as mp
from mobile_pointer.control import ComputedTorqueController
from mobile_pointer.robot import to_pinocchio
from mobile_pointer.scenario import design_gains, resolve_scenario
from mobile_pointer.simulation import ClosedLoop, PointingSimulation

ROOT = Path(__file__).resolve().parents[1]


def best_us(function, number: int, repeat: int = 7) -> float:
    """Best time of one call [us] over ``repeat`` runs of ``number`` calls."""
    return min(timeit.repeat(function, number=number, repeat=repeat)) / number * 1e6


def bare_pinocchio(robot: mp.Robot, number: int) -> dict:
    model, data = robot.model, robot.model.createData()
    q = to_pinocchio([1.0, 2.0, 0.3, 0.4, 0.1])
    v = np.array([0.9, 0.3, 0.2, 0.1, 0.3])
    a = np.array([0.1, 0.2, 0.3, 0.0, 0.0])
    tau = np.zeros(5)
    out = {
        "crba_us": best_us(lambda: pin.crba(model, data, q), number),
        "rnea_us": best_us(lambda: pin.rnea(model, data, q, v, a), number),
        "aba_us": best_us(lambda: pin.aba(model, data, q, v, tau), number),
    }
    out["crba_rnea_aba_us"] = best_us(
        lambda: (
            pin.crba(model, data, q),
            pin.rnea(model, data, q, v, a),
            pin.aba(model, data, q, v, tau),
        ),
        number,
    )
    return out


def closed_loop(robot: mp.Robot, scenario, name: str) -> ClosedLoop:
    parts = PointingSimulation(robot, scenario).parts
    controller = ComputedTorqueController(
        parts.controller_dynamics, design_gains(scenario, name)
    )
    return ClosedLoop(parts.platform, parts.pointing, controller, parts.plant)


def right_hand_side(robot: mp.Robot, number: int) -> dict:
    """One state over and over (best case), and the paper run's own calls."""
    scenario = resolve_scenario({})
    loop = closed_loop(robot, scenario, "optimal")
    state = np.array([0.3, 0.05, 0.1, 0.01])
    calls = []

    def recording(t, y):
        calls.append((t, y.copy()))
        return loop.rhs(t, y)

    solve_ivp(
        recording,
        (0.0, scenario.simulation.duration),
        [0.0] * 4,
        method="RK45",
        rtol=scenario.simulation.rtol,
        atol=scenario.simulation.atol,
        dense_output=True,
    )

    def replay():
        for t, y in calls:
            loop.rhs(t, y)

    replay_us = min(timeit.repeat(replay, number=1, repeat=7)) / len(calls) * 1e6
    return {
        "rhs_same_state_us": best_us(lambda: loop.rhs(4.3, state), number),
        "rhs_us": replay_us,
        "replayed_calls": len(calls),
    }


def dynamics_methods(robot: mp.Robot, number: int) -> dict:
    q = np.array([1.0, 2.0, 0.3, 0.4, 0.1])
    v = np.array([np.cos(0.3), np.sin(0.3), 0.5, 0.2, -0.1])
    a = np.array(
        [
            0.2 * np.cos(0.3) - 0.5 * np.sin(0.3),
            0.2 * np.sin(0.3) + 0.5 * np.cos(0.3),
            0.1,
        ]
    )
    out = {}
    for method in ("pinocchio", "analytic"):
        evaluator = mp.arm_dynamics(robot, method)
        out[f"{method}_entries_us"] = best_us(lambda e=evaluator: e(q, v, a), number)
    return out


def paper_scenario(robot: mp.Robot) -> dict:
    simulation = PointingSimulation(robot, resolve_scenario({}))
    out = {}
    for name in ("optimal", "riccati"):
        runs = [simulation.run(name) for _ in range(5)]
        out[name] = {
            "rhs_evaluations": runs[0].rhs_evaluations,
            "integration_s": min(r.wall_time_s for r in runs),
        }
    return out


_PHASES = r"""
import json, sys, time, tempfile
from pathlib import Path
t0 = time.perf_counter()
import mobile_pointer as mp
from mobile_pointer.scenario import load_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.results import summary_document, write_results
t1 = time.perf_counter()
from mobile_pointer.views import save_figures
from mobile_pointer.views import write_recording
t2 = time.perf_counter()
robot, scenario = mp.load_robot(), load_scenario()
simulation = PointingSimulation(robot, scenario)
runs = {name: simulation.run(name) for name in scenario.gain_sets()}
t3 = time.perf_counter()
out = Path(tempfile.mkdtemp())
save_figures(runs, scenario.target.position, out)
t4 = time.perf_counter()
write_recording(out / "animation.html", robot, scenario.target.position,
                runs["optimal"], scenario.animation.frame_rate)
t5 = time.perf_counter()
print(json.dumps({"import_core_s": t1 - t0, "import_plots_viewer_s": t2 - t1,
                  "simulation_s": t3 - t2, "figures_s": t4 - t3, "html_s": t5 - t4,
                  "html_bytes": (out / "animation.html").stat().st_size}))
"""


def simulate_command() -> dict:
    """The whole ``mobile-pointer simulate``, and its phases in a fresh process."""
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "mobile_pointer", "simulate", "--out", folder],
            check=True,
            capture_output=True,
        )
        total = time.perf_counter() - start
    phases = json.loads(
        subprocess.run(
            [sys.executable, "-c", _PHASES], check=True, capture_output=True, text=True
        ).stdout
    )
    return {"simulate_command_s": total, **phases}


def _weaving_platform(duration: float) -> dict:
    """Left and right turns every 2.5 s for the whole run: steady excitation."""
    count = int(duration / 2.5) + 2
    times = [2.5 * k for k in range(count)]
    right = [0.0] + [11.5 if k % 2 else 8.5 for k in range(1, count)]
    left = [0.0] + [8.5 if k % 2 else 11.5 for k in range(1, count)]
    return {"knot_times": times, "right_wheel_speeds": right, "left_wheel_speeds": left}


def scaling(robot: mp.Robot, quick: bool) -> dict:
    durations = {}
    for path in ("default", "weaving"):
        for duration in (1.0, 10.0) if quick else (1.0, 10.0, 100.0):
            data = {
                "simulation": {
                    "duration": duration,
                    "gains": "optimal",
                    "output_rate": 10.0,
                }
            }
            if path == "weaving":
                data["platform"] = _weaving_platform(duration)
            run = PointingSimulation(robot, resolve_scenario(data)).run("optimal")
            durations[f"{path} {duration:g} s"] = {
                "rhs_evaluations": run.rhs_evaluations,
                "integration_s": run.wall_time_s,
                "evaluations_per_simulated_s": run.rhs_evaluations / duration,
            }
    reference = PointingSimulation(
        robot, resolve_scenario({"simulation": {"rtol": 1e-12, "atol": 1e-14}})
    ).run("optimal")
    tolerances = {}
    for rtol in (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
        run = PointingSimulation(
            robot, resolve_scenario({"simulation": {"rtol": rtol, "atol": rtol * 1e-2}})
        ).run("optimal")
        error = max(
            float(np.abs(run.columns[j] - reference.columns[j]).max())
            for j in ("pan", "tilt")
        )
        tolerances[f"{rtol:g}"] = {
            "rhs_evaluations": run.rhs_evaluations,
            "integration_s": run.wall_time_s,
            "max_angle_error_rad": error,
        }
    return {"duration": durations, "tolerance": tolerances}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results.json"))
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    parser.add_argument("--core", type=int, default=None, help="pin to this core")
    args = parser.parse_args()
    if args.core is not None:
        os.sched_setaffinity(0, {args.core})
    number = 2000 if args.quick else 20000
    robot = mp.load_robot()
    results = {
        "machine": {
            "python": sys.version.split()[0],
            "pinocchio": pin.__version__,
            "numpy": np.__version__,
            "processor": platform.processor() or platform.machine(),
        },
        "bare_pinocchio": bare_pinocchio(robot, number),
        "right_hand_side": right_hand_side(robot, number),
        "arm_dynamics": dynamics_methods(robot, number),
        "paper_scenario": paper_scenario(robot),
        "simulate": simulate_command(),
        "scaling": scaling(robot, args.quick),
        "fast_path": fast_path_targets(robot),
    }
    bare = results["bare_pinocchio"]["crba_rnea_aba_us"]
    results["right_hand_side"]["ratio_to_bare"] = (
        results["right_hand_side"]["rhs_us"] / bare
    )
    Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    print(report(results))
    print(f"\nwrote {args.out}")


def report(r: dict) -> str:
    b, rhs, dyn = r["bare_pinocchio"], r["right_hand_side"], r["arm_dynamics"]
    sim, paper = r["simulate"], r["paper_scenario"]
    lines = [
        f"{'measurement':48s} {'value':>12s}",
        f"{'bare Pinocchio crba + rnea + aba [us]':48s} {b['crba_rnea_aba_us']:12.2f}",
        f"{'  crba / rnea / aba [us]':48s} "
        f"{b['crba_us']:4.2f} / {b['rnea_us']:4.2f} / {b['aba_us']:4.2f}",
        f"{'right-hand side, the paper run replayed [us]':48s} {rhs['rhs_us']:12.2f}",
        f"{'  one state repeated (best case) [us]':48s} "
        f"{rhs['rhs_same_state_us']:12.2f}",
        f"{'  ratio to bare Pinocchio (target <= 3)':48s} {rhs['ratio_to_bare']:12.2f}",
        f"{'M_M, h_M Pinocchio / analytic [us]':48s} "
        f"{dyn['pinocchio_entries_us']:5.2f} / {dyn['analytic_entries_us']:5.2f}",
    ]
    for name, run in paper.items():
        lines.append(
            f"{f'paper scenario, {name}: evaluations':48s} {run['rhs_evaluations']:12d}"
        )
        lines.append(
            f"{'  integration [s] (target <= 0.1)':48s} {run['integration_s']:12.3f}"
        )
    lines += [
        f"{'mobile-pointer simulate, whole [s] (<= 5)':48s} "
        f"{sim['simulate_command_s']:12.2f}",
        f"{'  import core / plots + viewer [s]':48s} "
        f"{sim['import_core_s']:5.2f} / {sim['import_plots_viewer_s']:5.2f}",
        f"{'  simulation / figures / html [s]':48s} {sim['simulation_s']:5.2f} / "
        f"{sim['figures_s']:5.2f} / {sim['html_s']:5.2f}",
        f"{'animation.html [MB] (target <= 3)':48s} {sim['html_bytes'] / 2**20:12.2f}",
    ]
    fast = r["fast_path"]
    fast_run, ref_run = fast["paper_run"]["RK45-fast"], fast["paper_run"]["RK45"]
    lines += [
        "issue 15's targets, measured together in one process:",
        f"{'  bare crba + rnea + aba [us]':48s} "
        f"{fast['bare']['crba_rnea_aba_us']:12.2f}",
        f"{'  per evaluation, RK45-fast / RK45 [us]':48s} "
        f"{fast_run['per_evaluation_us']:5.2f} / {ref_run['per_evaluation_us']:5.1f}",
        f"{'  ratio to bare, RK45-fast (target <= 2.5)':48s} "
        f"{fast['ratio_to_bare']['RK45-fast']:12.2f}",
        f"{'  10-s paper runs per s, RK45-fast (>= 40)':48s} "
        f"{fast_run['runs_per_s']:12.1f}",
        f"{'  10-s paper runs per s, RK45':48s} {ref_run['runs_per_s']:12.1f}",
        f"{'  Riccati run, RK45-fast: evaluations, [s]':48s} "
        f"{fast['riccati_run']['RK45-fast']['rhs_evaluations']:6d} "
        f"{fast['riccati_run']['RK45-fast']['integration_s']:6.3f}",
    ]
    for label, row in fast["duration_fast"].items():
        lines.append(
            f"{f'  weaving {label}, RK45-fast: [ms] per simulated s':48s} "
            f"{1e3 * row['integration_s_per_simulated_s']:12.2f}"
        )
    for label, row in r["scaling"]["duration"].items():
        lines.append(
            f"{f'{label}: evaluations, per simulated s':48s} "
            f"{row['rhs_evaluations']:6d} {row['evaluations_per_simulated_s']:6.0f}"
        )
    for rtol, row in r["scaling"]["tolerance"].items():
        lines.append(
            f"{f'rtol {rtol}: evaluations, max error [rad]':48s} "
            f"{row['rhs_evaluations']:6d} {row['max_angle_error_rad']:9.1e}"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    main()
