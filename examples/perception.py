"""The perception studies of docs/perception.md (issue 24): every number.

Two cases: a drone flying over TIAGo (``examples/drone_overhead.toml`` with
a camera, the arm starting on the drone) and a walker crossing in front of
the paper robot (``examples/perception_walker.toml``). Each runs with the
oracle, a constant-velocity (CV) and a constant-acceleration (CA)
estimator at 30 frames/s and 33 ms; the CV estimator over camera rates
10/30/60 Hz times latencies 0/33/100 ms; the CV estimator without its
feedforward (position-only pointing); and with encoder-only rates
(``sensors.rates = "differentiated"``). For each: does the target stay in
the image (``in_view_fraction``, ``lost_time``), and with what pixel error
after t_f? A markdown table goes to stdout, the numbers to
``perception_studies.json`` in the output folder.

Run (80 to 100 s on two shared cores; ``--quick``: the walker only, 2 s,
three runs, about 5 s)::

    .venv/bin/python examples/perception.py [--out FOLDER] [--quick]
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

import mobile_pointer as mp
from mobile_pointer.motion.platform import PlatformState
from mobile_pointer.pointing.head_ik import HeadPointingIK
from mobile_pointer.results import summarize
from mobile_pointer.robot import load_robot

EXAMPLES = Path(__file__).resolve().parent
#: The camera every case starts from: 30 frames/s, 33 ms late, 1 px noise,
#: an RGB-D depth with sigma_z = 1e-3 z^2 [m].
CAMERA = {
    "rate": 30.0,
    "latency": 0.033,
    "pixel_noise": 1.0,
    "depth_noise": 0.001,
    "seed": 1,
}
ESTIMATORS = ("oracle", "constant_velocity", "constant_acceleration")
LABELS = {"constant_velocity": "CV", "constant_acceleration": "CA"}
RATES = (10.0, 30.0, 60.0)
LATENCIES = (0.0, 0.033, 0.1)
COLUMNS = (
    "case",
    "estimator",
    "rate [Hz]",
    "latency [ms]",
    "variant",
    "in view [%]",
    "lost [s]",
    "reacq.",
    "px rms after t_f",
    "px max after t_f",
    "px rms in view after t_f",
    "left the image at [s]",
    "out of reach [s]",
    "at a stop [s]",
    "est. pos. rms [m]",
    "est. vel. rms [m/s]",
)


def _drone() -> dict[str, Any]:
    """The drone over TIAGo, the arm starting on the drone (the IK's angles)."""
    data = tomllib.loads((EXAMPLES / "drone_overhead.toml").read_text())
    position = data["target"]["position"]
    ik = HeadPointingIK(load_robot("tiago"), position)
    start = PlatformState(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    angles = ik.solve(start, np.array(position, dtype=float))
    data["arm"]["initial_position"] = [float(angles[3]), float(angles[4])]
    data["controller"] = {"rate": 300.0}
    return data


def _walker() -> dict[str, Any]:
    """The walker round the paper robot (its own camera replaced by CAMERA)."""
    return tomllib.loads((EXAMPLES / "perception_walker.toml").read_text())


def _cases(quick: bool) -> list[tuple[str, dict[str, Any], dict[str, Any]]]:
    """(case, base scenario, variation) for every run of the study."""
    bases = {"walker": _walker()} if quick else {"drone": _drone(), "walker": _walker()}
    runs: list[tuple[str, dict[str, Any], dict[str, Any]]] = []
    for name, base in bases.items():
        if quick:
            base["simulation"]["duration"] = 2.0
        for kind in ESTIMATORS:
            runs.append((name, base, {"kind": kind}))
        if quick:
            continue
        for rate in RATES:
            for latency in LATENCIES:
                if (rate, latency) != (CAMERA["rate"], CAMERA["latency"]):
                    runs.append((name, base, {"rate": rate, "latency": latency}))
        runs.append((name, base, {"feedforward": False}))
        runs.append((name, base, {"rates": "differentiated"}))
    return runs


def _scenario(base: dict[str, Any], change: dict[str, Any]) -> dict[str, Any]:
    """The base with the camera, a CV estimator and one variation."""
    data = copy.deepcopy(base)
    data["simulation"]["gains"] = "optimal"
    data["camera"] = {
        **CAMERA,
        "rate": change.get("rate", CAMERA["rate"]),
        "latency": change.get("latency", CAMERA["latency"]),
    }
    data["estimator"] = {
        "kind": change.get("kind", "constant_velocity"),
        "acceleration_noise": 1.0,
        "max_coast": 0.5,
        "feedforward": change.get("feedforward", True),
    }
    if "rates" in change:
        data.setdefault("sensors", {})["rates"] = change["rates"]
    return data


def _in_view_rms(run: mp.Run) -> float | None:
    """RMS pixel error from t_f on, over the rows with the target in view [px]."""
    c = run.columns
    rows = (c["t"] >= run.horizon) & (c["in_view"] == 1.0)
    pixel = c["pixel_error"][rows]
    return float(np.sqrt(np.mean(pixel * pixel))) if pixel.size else None


def _variant(change: dict[str, Any]) -> str:
    """The table's name of a run's pointing and rates variation."""
    if change.get("feedforward") is False:
        return "position only"
    if change.get("rates") == "differentiated":
        return "encoder rates"
    return "feedforward"


def _at_stop(run: mp.Run) -> float:
    """How long either joint was held at a URDF stop [s].

    The run's length times the share of rows.
    """
    c = run.columns
    held = (c["pan_at_stop"] != 0.0) | (c["tilt_at_stop"] != 0.0)
    return float(c["t"][-1] * np.mean(held))


def _left_view(run: mp.Run) -> float | None:
    """The first output time with the target outside the image [s]."""
    c = run.columns
    out = np.flatnonzero(c["in_view"] == 0.0)
    return float(c["t"][out[0]]) if out.size else None


def study(quick: bool = False) -> list[dict[str, Any]]:
    """Run every case; one row of numbers per run.

    Args:
        quick: The walker only, 2 s long, with the three estimators.

    Returns:
        Rows keyed by ``COLUMNS`` (None where a metric has no sample).
    """
    rows = []
    for name, base, change in _cases(quick):
        data = _scenario(base, change)
        run = mp.simulate(scenario=mp.load_scenario(data))
        summary = summarize(run)
        p = summary.perception
        assert p is not None  # the camera is on
        camera, estimator = data["camera"], data["estimator"]
        rows.append(
            {
                "case": name,
                "estimator": estimator["kind"],
                "rate [Hz]": camera["rate"],
                "latency [ms]": 1000.0 * camera["latency"],
                "variant": _variant(change),
                "feedforward": estimator["feedforward"],
                "joint rates": data.get("sensors", {}).get("rates", "measured"),
                "in view [%]": 100.0 * p.in_view_fraction,
                "lost [s]": p.lost_time,
                "reacq.": p.reacquisitions,
                "px rms after t_f": p.pixel_error_rms_after_tf,
                "px max after t_f": p.pixel_error_max_after_tf,
                "px rms in view after t_f": _in_view_rms(run),
                "left the image at [s]": _left_view(run),
                "out of reach [s]": summary.unreachable_time,
                "at a stop [s]": _at_stop(run),
                "est. pos. rms [m]": p.position_error_rms,
                "est. vel. rms [m/s]": p.velocity_error_rms,
            }
        )
    return rows


def _cell(value: Any) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        if value != 0.0 and (abs(value) >= 1e4 or abs(value) < 1e-2):
            return f"{value:.2e}"
        return f"{value:.3g}" if abs(value) < 100 else f"{value:.0f}"
    return LABELS.get(str(value), str(value))


def table(rows: list[dict[str, Any]]) -> str:
    """The rows as a markdown table (``COLUMNS``)."""
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for row in rows:
        lines.append("| " + " | ".join(_cell(row[c]) for c in COLUMNS) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Run the study, print the table, write the JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results-perception-studies")
    parser.add_argument("--quick", action="store_true", help="walker only, 2 s")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    rows = study(args.quick)
    elapsed = time.perf_counter() - start
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    document = {"quick": args.quick, "camera": CAMERA, "runs": rows}
    document["wall_time_s"] = elapsed
    (out / "perception_studies.json").write_text(json.dumps(document, indent=2))
    print(table(rows))
    print(
        f"\n{len(rows)} runs in {elapsed:.0f} s; "
        f"numbers in {out}/perception_studies.json"
    )


if __name__ == "__main__":
    main()
