"""Reproduce the paper's Table 3 and Figs. 4-6 from Python.

Run: ``python examples/reproduce_paper.py [output_dir]`` (default
``results-paper/``). Prints the gains (computed, never typed in), runs the
paper's scenario with the optimal and Riccati gains, and writes the figures.
"""

from __future__ import annotations

import sys
from pathlib import Path

import mobile_pointer as mp
from mobile_pointer.scenario import gain_report, load_scenario
from mobile_pointer.simulation import PointingSimulation
from mobile_pointer.views import save_figures


def main() -> None:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "results-paper")
    scenario = load_scenario()  # the paper's scenario
    report = gain_report(scenario)
    print("Table 3, computed:")
    for joint in ("pan", "tilt"):
        for gain in ("kp", "kv"):
            print(
                f"  {joint:4s} {gain}: optimal "
                f"{getattr(getattr(report.optimal, joint), gain):.10g}"
                f"   Riccati {getattr(getattr(report.riccati, joint), gain):.10g}"
            )

    simulation = PointingSimulation(mp.load_robot(), scenario)
    runs = {name: simulation.run(name) for name in ("optimal", "riccati")}
    for name, run in runs.items():
        pan, tilt = (abs(e) for e in run.error_at_tf)
        print(
            f"{name:8s}: |error| at t_f = {pan:.2e} (pan), {tilt:.2e} (tilt) rad;"
            f" torque at t = 0: {run.columns['tau_pan'][0]:.2f} N m (pan)"
        )

    out.mkdir(parents=True, exist_ok=True)
    for path in save_figures(runs, scenario.target.position, out):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
