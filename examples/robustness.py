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
    print(
        "| gains | peak commanded pan [N m] | saturated time [s] | |e_pan(t_f)| "
        "[rad] | meets e_max at t_f |"
    )
    print("|---|---|---|---|---|")
    for gains in ("optimal", "riccati"):
        r = run(gains, actuators={"limits": "urdf"})
        assert r is not None  # continuous control
        s = mp.summarize(r)
        saturated = max(s.saturated_fraction) * r.columns["t"][-1]
        print(
            f"| {gains} | {s.peak_torque.pan:.2f} | {saturated:.3f} | "
            f"{s.error_at_tf.pan:.4g} | {s.tolerance_met_at_tf} |"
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
    print("| law | max |e_pan| after t_f [rad] | ratio to computed_torque |")
    print("|---|---|---|")
    runs = {law: run(controller={"law": law}) for law in mp.control.CONTROL_LAWS}
    ref = late_pan(runs["computed_torque"])
    for law, r in runs.items():
        e = late_pan(r)
        print(f"| {law} | {e:.4g} | {e / ref:.1f} |")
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
    print("| rate [Hz] | max |e| after t_f [rad] | from t_f + 1 s | within e_max |")
    print("|---|---|---|---|")
    for rate, r in errors.items():
        print(f"| {rate} | {late_error(r):.4g} | {steady_error(r):.4g} | {holds(r)} |")
    ok = lowest(rates, lambda rate: holds(errors[rate]))
    print(f"\nLowest rate tried that keeps |e| <= e_max after t_f: {ok} Hz.")
    tick_ms = [1, 10, 50] if QUICK else [1, 10, 25, 50, 75, 100, 125, 150, 200]
    results = {
        ms: run(controller={"rate": 1000.0, "latency": ms / 1000.0}) for ms in tick_ms
    }
    print(
        "\n| latency at 1 kHz [ms] | max |e| after t_f [rad] | from t_f + 1 s "
        "| within e_max |"
    )
    print("|---|---|---|---|")
    for ms, r in results.items():
        print(f"| {ms} | {late_error(r):.4g} | {steady_error(r):.4g} | {holds(r)} |")
    worst = max((ms for ms in tick_ms if holds(results[ms])), default=None)
    print(f"\nLargest latency tried that keeps |e| <= e_max after t_f: {worst} ms.")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.0, 4.0))
    ax = fig.subplots()
    stable = [r for r in rates if errors[r] is not None]
    ax.loglog(stable, [late_error(errors[r]) for r in stable], "o-", label="after t_f")
    ax.loglog(
        stable,
        [steady_error(errors[r]) for r in stable],
        "s--",
        label="from t_f + 1 s",
    )
    ax.axhline(0.005, color="tab:purple", lw=1, label="e_max 0.005 rad")
    ax.set_xlabel("controller rate [Hz]")
    ax.set_ylabel("max |error|, optimal gains [rad]")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "error_vs_rate.png", dpi=110)


def sensors() -> None:
    print("\n## 4. Sensors (optimal gains, 1 kHz)\n")
    print("| sensor | max |e| after t_f [rad] | from t_f + 1 s |")
    print("|---|---|---|")
    counts = [1024, 2**20] if QUICK else [1024, 4096, 2**14, 2**16, 2**20]
    for n in counts:
        r = run(controller={"rate": 1000.0}, sensors={"encoder_counts": n})
        print(f"| {n} counts/rev | {late_error(r):.4g} | {steady_error(r):.4g} |")
    for sigma in [1e-3] if QUICK else [1e-5, 1e-4, 1e-3, 3e-3]:
        r = run(controller={"rate": 1000.0}, sensors={"angle_noise": sigma})
        print(
            f"| angle noise {sigma:g} rad | {late_error(r):.4g} "
            f"| {steady_error(r):.4g} |"
        )


def payload() -> None:
    print("\n## 5. Unmodelled payload at 0.30 m\n")
    print("| payload [kg] | optimal: max |e| after t_f [rad] | riccati |")
    print("|---|---|---|")
    for mass in [0.0, 1.0, 2.0] if QUICK else [0.0, 0.25, 0.5, 1.0, 1.5, 2.0]:
        e = [
            late_error(run(g, model_error={"payload_mass": mass}))
            for g in ("optimal", "riccati")
        ]
        print(f"| {mass:g} | {e[0]:.4g} | {e[1]:.4g} |")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    out = Path(args[0]) if args else Path("robustness_results")
    out.mkdir(parents=True, exist_ok=True)
    torque_limits()
    feedforward()
    rate_and_latency(out)
    sensors()
    payload()
