"""Robustness studies (issue 11): every number of docs/robustness.md.

Run:  python examples/robustness.py [OUT_DIR] [--quick]

Prints five Markdown tables (torque limits, platform feedforward, rate and
latency, sensors, payload) and writes OUT_DIR/error_vs_rate.png. All runs
use the paper's scenario (examples/paper.toml) with one section changed.
``--quick`` uses fewer points and a shorter run (for the test suite).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import mobile_pointer as mp
from mobile_pointer.motion import motion_in_world
from mobile_pointer.simulation.piecewise import UnstableLoopError

QUICK = "--quick" in sys.argv
ROBOT = mp.load_robot()
BASE: dict = {"simulation": {"duration": 3.0}} if QUICK else {}
JOINTS = ("pan", "tilt")
#: The error columns of the rate, latency and sensor tables.
COLUMNS = ("max |e| after t_f [rad]", "from t_f + 1 s")


def table_row(*cells: object) -> str:
    r"""One Markdown table row; a ``|`` in a cell is escaped (``\|``)."""
    return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"


def table_head(*cells: str) -> None:
    """Print a Markdown table's header and its separator line."""
    print(table_row(*cells))
    print("|" + "---|" * len(cells))


def run(gains: str = "optimal", **sections: dict) -> mp.Run | None:
    """One run; None if the discrete loop is unstable (the arm runs away)."""
    try:
        return mp.simulate(ROBOT, mp.load_scenario({**BASE, **sections}), gains)
    except UnstableLoopError:
        return None


def late_error(r: mp.Run | None) -> float:
    """Largest |error| after t_f over both joints [rad] (inf if unstable)."""
    if r is None:
        return math.inf
    return max(mp.summarize(r).max_abs_error_after_tf)


def steady_error(r: mp.Run | None) -> float:
    """Largest |error| from t_f + 1 s on, both joints [rad] (no transient)."""
    if r is None:
        return math.inf
    late = r.columns["t"] >= r.horizon + 1.0
    return max(float(np.max(np.abs(r.columns[f"{j}_error"][late]))) for j in JOINTS)


def late_pan(r: mp.Run | None) -> float:
    """Largest |pan error| after t_f [rad]."""
    return math.inf if r is None else mp.summarize(r).max_abs_error_after_tf.pan


def holds(r: mp.Run | None) -> bool:
    return r is not None and mp.summarize(r).tolerance_met


def torque_limits() -> None:
    print("\n## 1. Torque limits (URDF: 30 N m)\n")
    table_head(
        "gains",
        "peak commanded pan [N m]",
        "saturated time [s]",
        "|e_pan(t_f)| [rad]",
        "meets e_max at t_f",
    )
    for gains in ("optimal", "riccati"):
        r = run(gains, actuators={"limits": "urdf"})
        assert r is not None  # continuous control
        s = mp.summarize(r)
        saturated = max(s.saturated_fraction) * r.columns["t"][-1]
        print(
            table_row(
                gains,
                f"{s.peak_torque.pan:.2f}",
                f"{saturated:.3f}",
                f"{s.error_at_tf.pan:.4g}",
                s.tolerance_met_at_tf,
            )
        )


def coupling_estimate(r: mp.Run) -> float:
    """Quasi-static error the fixed-platform law should show (see the doc)."""
    dyn, c, g = mp.arm_dynamics(ROBOT), r.columns, r.schedule.at(0.0)
    path = mp.load_scenario(BASE or None).platform_trajectory(ROBOT.parameters)
    peak = 0.0
    for k in np.flatnonzero(c["t"] >= r.horizon):
        p = path.state(c["t"][k])
        vx, vy, ax, ay = motion_in_world(p.heading, p.speed, p.yaw_rate, p.acceleration)
        q = np.array([p.x, p.y, p.heading, c["pan"][k], c["tilt"][k]])
        v = np.array([vx, vy, p.yaw_rate, c["pan_rate"][k], c["tilt_rate"][k]])
        full = dyn(q, v, np.array([ax, ay, p.yaw_acceleration]))
        still = dyn(q, np.array([0.0, 0.0, 0.0, v[3], v[4]]), np.zeros(3))
        dh = np.linalg.solve(full.mass_matrix, full.bias - still.bias)
        pan = (c["pan_acc_des"][k] + g.pan.kv * c["pan_rate_des"][k] + dh[0]) / g.pan.kp
        peak = max(peak, abs(pan))
    return peak


def feedforward() -> None:
    print("\n## 2. What the platform feedforward buys (optimal gains)\n")
    table_head("law", "max |e_pan| after t_f [rad]", "ratio to computed_torque")
    runs = {law: run(controller={"law": law}) for law in mp.control.CONTROL_LAWS}
    ref = late_pan(runs["computed_torque"])
    for law, r in runs.items():
        e = late_pan(r)
        print(table_row(law, f"{e:.4g}", f"{e / ref:.1f}"))
    fixed = runs["computed_torque_fixed_platform"]
    assert fixed is not None
    estimate = coupling_estimate(fixed)
    measured = late_pan(fixed)
    print(
        f"\nNeglected-coupling estimate of the fixed-platform pan error: "
        f"{estimate:.4g} rad (measured {measured:.4g} rad, ratio "
        f"{measured / estimate:.2f})."
    )


def lowest(values, passes):
    """The smallest value that passes, scanning from the largest down."""
    best = None
    for value in sorted(values, reverse=True):
        if not passes(value):
            break
        best = value
    return best


def rate_and_latency(out: Path) -> None:
    print("\n## 3. Controller rate and latency (optimal gains)\n")
    rates = (
        [1, 2, 5, 10, 100]
        if QUICK
        else [1, 2, 3, 4, 5, 6, 8, 10, 20, 50, 100, 200, 500, 1000]
    )
    errors = {}
    for rate in rates:
        errors[rate] = run(controller={"rate": float(rate)})
    table_head("rate [Hz]", *COLUMNS, "within e_max")
    for rate, r in errors.items():
        print(
            table_row(rate, f"{late_error(r):.4g}", f"{steady_error(r):.4g}", holds(r))
        )
    ok = lowest(rates, lambda rate: holds(errors[rate]))
    print(f"\nLowest rate tried that keeps |e| <= e_max after t_f: {ok} Hz.")
    tick_ms = [1, 10, 50] if QUICK else [1, 10, 25, 50, 75, 100, 125, 150, 200]
    results = {
        ms: run(controller={"rate": 1000.0, "latency": ms / 1000.0}) for ms in tick_ms
    }
    print()
    table_head("latency at 1 kHz [ms]", *COLUMNS, "within e_max")
    for ms, r in results.items():
        print(table_row(ms, f"{late_error(r):.4g}", f"{steady_error(r):.4g}", holds(r)))
    worst = max((ms for ms in tick_ms if holds(results[ms])), default=None)
    print(f"\nLargest latency tried that keeps |e| <= e_max after t_f: {worst} ms.")
    error_vs_rate(rates, errors, out)


def error_vs_rate(rates: list[int], runs: dict, out: Path) -> None:
    """OUT/error_vs_rate.png: the errors against the rate, unstable rates on top.

    A rate whose loop went unstable has no error to plot (the run was
    stopped); it is marked on the top edge, so every rate tried is shown.
    """
    from matplotlib.figure import Figure

    gains = mp.load_scenario(BASE or None).gains
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.subplots()
    stable = [r for r in rates if runs[r] is not None]
    unstable = [r for r in rates if runs[r] is None]
    ax.loglog(stable, [late_error(runs[r]) for r in stable], "o-", label="after t_f")
    ax.loglog(
        stable,
        [steady_error(runs[r]) for r in stable],
        "s--",
        label="from t_f + 1 s",
    )
    limits = {j: getattr(gains, j).e_max for j in JOINTS}
    if len(set(limits.values())) == 1:
        limits = {"pan and tilt": limits["pan"]}
    for (joint, limit), style in zip(limits.items(), ("-", "--"), strict=False):
        ax.axhline(
            limit,
            color="tab:purple",
            lw=1,
            ls=style,
            label=f"e_max {limit:g} rad ({joint})",
        )
    if unstable:  # at the top edge: x in Hz, y in axes fractions
        ax.plot(
            unstable,
            [1.0] * len(unstable),
            "v",
            color="tab:red",
            ms=8,
            clip_on=False,
            transform=ax.get_xaxis_transform(),
            label="unstable (run stopped, no error)",
        )
        ax.set_xlim(min(rates) / 1.3, max(rates) * 1.3)
    ax.set_xlabel("controller rate [Hz]")
    ax.set_ylabel("max |error|, optimal gains [rad]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="lower left")
    fig.savefig(out / "error_vs_rate.png", dpi=110)


def sensors() -> None:
    print("\n## 4. Sensors (optimal gains, 1 kHz)\n")
    table_head("sensor", *COLUMNS)
    counts = [1024, 2**20] if QUICK else [1024, 4096, 2**14, 2**16, 2**20]
    for n in counts:
        r = run(controller={"rate": 1000.0}, sensors={"encoder_counts": n})
        print(
            table_row(
                f"{n} counts/rev", f"{late_error(r):.4g}", f"{steady_error(r):.4g}"
            )
        )
    for sigma in [1e-3] if QUICK else [1e-5, 1e-4, 1e-3, 3e-3]:
        r = run(controller={"rate": 1000.0}, sensors={"angle_noise": sigma})
        print(
            table_row(
                f"angle noise {sigma:g} rad",
                f"{late_error(r):.4g}",
                f"{steady_error(r):.4g}",
            )
        )


def payload() -> None:
    print("\n## 5. Unmodelled payload at 0.30 m\n")
    table_head("payload [kg]", "optimal: max |e| after t_f [rad]", "riccati")
    for mass in [0.0, 1.0, 2.0] if QUICK else [0.0, 0.25, 0.5, 1.0, 1.5, 2.0]:
        e = [
            late_error(run(g, model_error={"payload_mass": mass}))
            for g in ("optimal", "riccati")
        ]
        print(table_row(f"{mass:g}", f"{e[0]:.4g}", f"{e[1]:.4g}"))


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    out = Path(args[0]) if args else Path("results-robustness")
    out.mkdir(parents=True, exist_ok=True)
    torque_limits()
    feedforward()
    rate_and_latency(out)
    sensors()
    payload()
