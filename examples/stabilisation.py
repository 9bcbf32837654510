"""The stabilisation studies of docs/stabilisation.md (issue 26, item 5).

Three studies, every number from a run of the package (RK45 on the
reference path; a rolling base is not covered by RK45-fast):

1. **Ship's deck, paper robot** (``examples/ship_antenna.toml``: roll
   +-10 deg at 8 s, pitch +-3 deg at 6 s, heave +-0.5 m at 7 s about a
   point 1 m below the base) with a fixed far target and a drone circling
   30 m ahead; each with the full feedforward, with ``"none"`` (the deck's
   pose only) and with the ``pd_gravity`` law. The line-of-sight error is
   measured over the window t >= 2 t_f; the peak torques are demanded ones
   (``actuators.limits = "none"``), against the URDF's effort limits.
2. **The highest sea state held within e_max**: the ship's sea state scaled
   by a factor k (roll 10 k deg, pitch 3 k deg, heave 0.5 k m; the pitch and
   heave periods scaled with the roll period, 0.75 T and 0.875 T), full
   feedforward, ``actuators.limits = "urdf"``; k bisected to 5 % in
   [0, 8.5] (roll below 90 deg, ``MAX_TILT``) for T = 1, 2, 4, 8 s on the
   fixed far target; a run holds if its max
   line-of-sight error over 2 t_f <= t <= 2 t_f + T is within e_max.
3. **TIAGo on a bumpy floor**: an attitude log (``t,roll,pitch,heave``,
   100 Hz) from a terrain profile under a base of wheelbase L and track W
   driving straight at v (``bumpy_floor.csv`` beside this script, written by
   :func:`write_floor`), a fixed target; full vs none vs pd_gravity.

A markdown table per study goes to stdout, the numbers to
``stabilisation.json`` in the output folder and, with ``--figure``, a
figure of the ship's line-of-sight errors.

Run (about 2 to 3 minutes on two shared cores; ``--quick``: study 1's
fixed target only, about 20 s)::

    .venv/bin/python examples/stabilisation.py [--out FOLDER] [--quick]
        [--figure docs/stabilisation.png]
"""

from __future__ import annotations

import argparse
import json
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

import mobile_pointer as mp
from mobile_pointer.results import summarize

EXAMPLES = Path(__file__).resolve().parent
FLOOR = EXAMPLES / "bumpy_floor.csv"
#: The line-of-sight tolerance [rad]: the per-joint e_max of the paper.
E_MAX = 0.005
#: Study 1's variants: (label, controller section).
VARIANTS = (
    ("full", {"law": "computed_torque", "base_rotation_feedforward": "full"}),
    ("none", {"law": "computed_torque", "base_rotation_feedforward": "none"}),
    ("pd_gravity", {"law": "pd_gravity"}),
)
#: The drone: a horizontal circle of radius 10 m about (30, 0) at 15 m
#: height, 0.2 rad/s (2 m/s), starting at (40, 0, 15).
DRONE = {
    "kind": "orbit",
    "orbit_centre": [30.0, 0.0],
    "orbit_radius": 10.0,
    "orbit_height": 15.0,
    "orbit_angular_speed": 0.2,
    "orbit_phase": 0.0,
}
PERIODS = (1.0, 2.0, 4.0, 8.0)
#: The scale k's bracket: roll 10 k deg stays below MAX_TILT (90 deg).
K_HIGH = 8.5
RELATIVE = 0.05
#: The floor: wheelbase, track [m], speed [m/s], duration [s].
L, W, V, FLOOR_DURATION = 0.5, 0.45, 0.3, 12.0


def ship() -> dict[str, Any]:
    """examples/ship_antenna.toml as a dict."""
    return tomllib.loads((EXAMPLES / "ship_antenna.toml").read_text())


def _window(run: mp.Run, end: float | None = None) -> np.ndarray:
    c = run.columns
    rows = c["t"] >= 2.0 * run.horizon
    if end is not None:
        rows &= c["t"] <= end
    return rows


def measure(data: dict[str, Any], end: float | None = None) -> dict[str, Any]:
    """Run a scenario dict; the errors over t >= 2 t_f and the torques."""
    start = time.perf_counter()
    run = mp.simulate(scenario=mp.load_scenario(data))
    wall = time.perf_counter() - start
    s = summarize(run)
    c = run.columns
    rows = _window(run, end)
    sight = c["line_of_sight_error"][rows]
    late = {j: float(np.max(np.abs(c[f"tau_{j}"][rows]))) for j in ("pan", "tilt")}
    return {
        "max_after_tf": s.max_line_of_sight_error_after_tf,
        "max_after_2tf": float(np.max(sight)),
        "rms_after_2tf": float(np.sqrt(np.mean(sight * sight))),
        "peak_tau_pan": s.peak_torque.pan,
        "peak_tau_tilt": s.peak_torque.tilt,
        "peak_tau_pan_after_2tf": late["pan"],
        "peak_tau_tilt_after_2tf": late["tilt"],
        "effort_pan": s.effort_limit.pan,
        "effort_tilt": s.effort_limit.tilt,
        "saturated_pan": s.saturated_fraction.pan,
        "saturated_tilt": s.saturated_fraction.tilt,
        "unreachable_s": s.unreachable_time,
        "at_stop_s": float(
            c["t"][-1] * np.mean((c["pan_at_stop"] != 0.0) | (c["tilt_at_stop"] != 0.0))
        ),
        "peak_rate_pan": s.peak_rate.pan,
        "peak_rate_tilt": s.peak_rate.tilt,
        "method": s.method_run,
        "wall_s": wall,
        "_run": run,
    }


def study_ship(quick: bool) -> list[dict[str, Any]]:
    """Study 1: the ship's deck, fixed target and drone, three variants."""
    rows = []
    targets: dict[str, dict[str, Any] | None] = {"fixed (50, 0, 5) m": None}
    if not quick:
        targets["drone (orbit r 10 m, 2 m/s)"] = DRONE
    for target, section in targets.items():
        for label, controller in VARIANTS:
            data = ship()
            if section is not None:
                data["target"] = dict(section)
            data["controller"] = dict(controller)
            rows.append(
                {"case": "ship", "target": target, "variant": label, **measure(data)}
            )
    return rows


def _sea(k: float, period: float) -> dict[str, Any]:
    """The ship's sea state times k, its periods scaled to a roll period."""
    data = ship()
    attitude = data["platform"]["attitude"]
    scale = period / 8.0
    for axis in ("roll", "pitch", "heave"):
        attitude[f"{axis}_amplitude"] *= k
        attitude[f"{axis}_period"] *= scale
    data["actuators"] = {"limits": "urdf"}
    data["simulation"]["duration"] = 2.0 + period
    return data


def _holds(k: float, period: float, log: list[dict[str, Any]]) -> bool:
    try:
        row = measure(_sea(k, period))
    except Exception as error:  # a refusal or failure: not held
        log.append({"period": period, "k": k, "held": False, "error": str(error)})
        return False
    held = row["max_after_2tf"] <= E_MAX
    row.pop("_run")
    log.append({"period": period, "k": k, "held": held, **row})
    return held


def study_sea_state() -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Study 2: bisect k for each roll period; (one row per period, every run)."""
    rows: list[dict[str, Any]] = []
    log: list[dict[str, Any]] = []
    for period in PERIODS:
        low, high = 0.0, K_HIGH
        if _holds(high, period, log):
            low = high
        else:
            while high - low > RELATIVE * high:
                middle = 0.5 * (low + high)
                if _holds(middle, period, log):
                    low = middle
                else:
                    high = middle
        runs = [r for r in log if r["period"] == period]
        held = [r for r in runs if r["held"] and r["k"] == low]
        failed = [r for r in runs if not r["held"] and r["k"] == high]
        rows.append(
            {
                "period": period,
                "k_held": low,
                "k_failed": None if low == K_HIGH else high,
                "roll_deg_held": 10.0 * low,
                "runs": len(runs),
                "held": held[0] if held else None,
                "failed": failed[0] if failed else None,
            }
        )
    return rows, log


def terrain(s: np.ndarray, side: float) -> np.ndarray:
    """Floor height [m] at distance s [m] along the path, side +1 left, -1 right.

    Three sinusoids (1 cm at 2.5 m, 4 mm at 0.7 m, 2 mm at 0.23 m, out of
    phase left and right) and two 1.5 cm cosine bumps 0.2 m long under the
    left wheels at s = 1.0 m and under both at s = 2.2 m.
    """
    z = (
        0.010 * np.sin(2 * np.pi * s / 2.5 + 0.5 * side)
        + 0.004 * np.sin(2 * np.pi * s / 0.7 + 1.3 * side)
        + 0.002 * np.sin(2 * np.pi * s / 0.23 + 2.1 * side)
    )
    for centre, sides in ((1.0, (1.0,)), (2.2, (1.0, -1.0))):
        if side in sides:
            u = (s - centre) / 0.2
            z = z + np.where(np.abs(u) < 0.5, 0.0075 * (1 + np.cos(2 * np.pi * u)), 0.0)
    return z


def write_floor(path: Path = FLOOR) -> np.ndarray:
    """The attitude log of the base crossing ``terrain`` at V (100 Hz)."""
    t = np.arange(0.0, FLOOR_DURATION + 1e-9, 0.01)
    s = V * t
    front, rear = s + L / 2, s - L / 2
    fl, fr = terrain(front, 1.0), terrain(front, -1.0)
    rl, rr = terrain(rear, 1.0), terrain(rear, -1.0)
    # Positive pitch lowers the nose; positive roll lifts the left side.
    pitch = np.arctan2(0.5 * (rl + rr) - 0.5 * (fl + fr), L)
    roll = np.arctan2(0.5 * (fl + rl) - 0.5 * (fr + rr), W)
    heave = 0.25 * (fl + fr + rl + rr)
    table = np.column_stack([t, roll, pitch, heave])
    lines = ["t,roll,pitch,heave"] + [
        f"{a:.2f},{b:.9f},{c:.9f},{d:.9f}" for a, b, c, d in table
    ]
    path.write_text("\n".join(lines) + "\n")
    return table


def floor_scenario() -> dict[str, Any]:
    """TIAGo driving straight at V from t = 0 over the floor log."""
    from mobile_pointer.robot import load_robot

    wheel = V / load_robot("tiago").wheel_radius
    return {
        "robot": {"config": "tiago"},
        "target": {"position": [8.0, 2.0, 1.2]},
        "platform": {
            "knot_times": [0.0],
            "right_wheel_speeds": [wheel],
            "left_wheel_speeds": [wheel],
            "attitude": {"kind": "csv", "csv": str(FLOOR), "centre_height": 0.0},
        },
        "simulation": {"gains": "optimal", "duration": FLOOR_DURATION},
    }


def study_floor() -> list[dict[str, Any]]:
    """Study 3: TIAGo on the bumpy floor, three variants."""
    log = write_floor()
    rows = []
    for label, controller in VARIANTS:
        data = floor_scenario()
        data["controller"] = dict(controller)
        rows.append(
            {
                "case": "tiago floor",
                "target": "fixed (8, 2, 1.2) m",
                "variant": label,
                **measure(data),
            }
        )
    rows[0]["floor_max_roll_deg"] = float(np.degrees(np.max(np.abs(log[:, 1]))))
    rows[0]["floor_max_pitch_deg"] = float(np.degrees(np.max(np.abs(log[:, 2]))))
    rows[0]["floor_max_heave_m"] = float(np.max(np.abs(log[:, 3])))
    return rows


def _cell(value: Any) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, float):
        if value != 0.0 and (abs(value) >= 1e4 or abs(value) < 1e-2):
            return f"{value:.2e}"
        return f"{value:.3g}"
    return str(value)


RUN_COLUMNS = (
    ("target", "target"),
    ("variant", "feedforward / law"),
    ("max_after_tf", "max LOS after t_f [rad]"),
    ("max_after_2tf", "max LOS from 2 t_f [rad]"),
    ("rms_after_2tf", "rms LOS from 2 t_f [rad]"),
    ("ratio", "max / full's"),
    ("peak_tau_pan", "peak tau pan [N m]"),
    ("peak_tau_tilt", "peak tau tilt [N m]"),
    ("peak_tau_pan_after_2tf", "peak tau pan from 2 t_f"),
    ("peak_tau_tilt_after_2tf", "peak tau tilt from 2 t_f"),
    ("effort", "URDF effort pan / tilt [N m]"),
)


def run_table(rows: list[dict[str, Any]]) -> str:
    """Studies 1 and 3 as a markdown table."""
    lines = [
        "| " + " | ".join(h for _, h in RUN_COLUMNS) + " |",
        "|" + "---|" * len(RUN_COLUMNS),
    ]
    for row in rows:
        cells = []
        for key, _ in RUN_COLUMNS:
            if key == "effort":
                cells.append(f"{row['effort_pan']:.3g} / {row['effort_tilt']:.3g}")
            else:
                cells.append(_cell(row.get(key)))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _ratios(rows: list[dict[str, Any]]) -> None:
    full: dict[str, float] = {}
    for row in rows:
        if row["variant"] == "full":
            full[row["target"]] = row["max_after_2tf"]
        row["ratio"] = row["max_after_2tf"] / full[row["target"]]


def _limit(run: dict[str, Any] | None) -> str:
    """What the first failed run shows: saturation, stops, out of reach."""
    if run is None:
        return f"held at the bracket's top (roll {10 * K_HIGH:.0f} deg < 90 deg)"
    if "error" in run:
        return "refused: " + run["error"].splitlines()[0][:80]
    parts = []
    if max(run["saturated_pan"], run["saturated_tilt"]) > 0.0:
        parts.append(
            f"torque saturated (pan {100 * run['saturated_pan']:.0f} %, "
            f"tilt {100 * run['saturated_tilt']:.0f} % of samples)"
        )
    if run["unreachable_s"]:
        parts.append(f"tilt out of range {run['unreachable_s']:.2f} s")
    if run["at_stop_s"]:
        parts.append(f"at a stop {run['at_stop_s']:.2f} s")
    return "; ".join(parts) or "none of these"


def _pair(run: dict[str, Any] | None) -> str:
    if run is None:
        return "n/a"
    return f"{_cell(run['peak_tau_pan'])} / {_cell(run['peak_tau_tilt'])}"


def sea_table(rows: list[dict[str, Any]]) -> str:
    """Study 2 as a markdown table."""
    lines = [
        "| roll period [s] | k held | roll held [deg] | k failed | runs | "
        "max LOS held [rad] | peak tau pan / tilt held [N m] | max LOS failed [rad] | "
        "what the failed run shows |",
        "|" + "---|" * 9,
    ]
    for row in rows:
        held, failed = row["held"], row["failed"]
        lines.append(
            "| "
            + " | ".join(
                [
                    _cell(row["period"]),
                    _cell(row["k_held"]),
                    _cell(row["roll_deg_held"]),
                    _cell(row["k_failed"]),
                    str(row["runs"]),
                    _cell(held["max_after_2tf"]) if held else "n/a",
                    _pair(held),
                    _cell(failed.get("max_after_2tf")) if failed else "n/a",
                    _limit(failed),
                ]
            )
            + " |"
        )
    return "\n".join(lines)


def figure(rows: list[dict[str, Any]], path: Path) -> None:
    """The ship's line-of-sight errors against time, each target and variant."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    targets = list(dict.fromkeys(r["target"] for r in rows))
    fig, axes = plt.subplots(
        1,
        len(targets),
        figsize=(6 * len(targets), 4.4),
        squeeze=False,
        layout="constrained",
    )
    for ax, target in zip(axes[0], targets, strict=True):
        for row in rows:
            if row["target"] != target:
                continue
            c = row["_run"].columns
            ax.semilogy(
                c["t"],
                np.maximum(c["line_of_sight_error"], 1e-12),
                label=row["variant"],
            )
        ax.axhline(E_MAX, color="k", ls="--", lw=0.8, label="e_max")
        ax.axvline(2.0, color="grey", ls=":", lw=0.8, label="2 t_f: the window starts")
        ax.set_title(f"ship's deck, {target}")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("line-of-sight error [rad]")
        ax.set_ylim(1e-11, 3.0)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels))
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _plain(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "_run"} for r in rows]


def main(argv: list[str] | None = None) -> None:
    """Run the studies, print the tables, write the JSON (and the figure)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results-stabilisation")
    parser.add_argument("--quick", action="store_true", help="study 1, fixed target")
    parser.add_argument("--figure", default=None, help="PNG of study 1's errors")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    ship_rows = study_ship(args.quick)
    _ratios(ship_rows)
    print(f"e_max = {E_MAX} rad; windows: LOS from 2 t_f = 2 s on\n")
    print("## 1. Ship's deck, paper robot\n")
    print(run_table(ship_rows))
    document: dict[str, Any] = {"quick": args.quick, "e_max": E_MAX}
    document["ship"] = _plain(ship_rows)
    if args.figure:
        figure(ship_rows, Path(args.figure))
    if not args.quick:
        sea_rows, sea_log = study_sea_state()
        print(
            "\n## 2. Highest sea state within e_max (full feedforward, URDF limits)\n"
        )
        print(sea_table(sea_rows))
        document["sea_state"] = sea_rows
        document["sea_state_runs"] = sea_log
        floor_rows = study_floor()
        _ratios(floor_rows)
        print("\n## 3. TIAGo on a bumpy floor\n")
        f = floor_rows[0]
        print(
            f"floor log: max |roll| {f['floor_max_roll_deg']:.3g} deg, max |pitch| "
            f"{f['floor_max_pitch_deg']:.3g} deg, max |heave| "
            f"{1000 * f['floor_max_heave_m']:.3g} mm\n"
        )
        print(run_table(floor_rows))
        document["floor"] = _plain(floor_rows)
    elapsed = time.perf_counter() - start
    document["wall_time_s"] = elapsed
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "stabilisation.json").write_text(json.dumps(document, indent=2))
    print(f"\nstudies in {elapsed:.0f} s; numbers in {out}/stabilisation.json")


if __name__ == "__main__":
    main()
