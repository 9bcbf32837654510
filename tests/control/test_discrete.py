"""The discrete controller, zero-order hold, latency and the control laws."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mobile_pointer as mp
from mobile_pointer.control import (
    ArmMeasurement,
    DiscreteController,
    controller_for_law,
)
from mobile_pointer.motion import motion_in_world
from mobile_pointer.scenario import design_gains
from mobile_pointer.simulation import ClosedLoop, loop_parts
from mobile_pointer.simulation.conditions import Sensors
from mobile_pointer.simulation.piecewise import run_discrete

TIGHT = {"duration": 1.5, "rtol": 1e-10, "atol": 1e-12, "output_rate": 100.0}


def test_zero_order_hold_converges_at_first_order(robot):
    """max |q_discrete - q_continuous| ~ C / rate: slope 1 in log-log."""
    continuous = mp.simulate(robot, mp.load_scenario({"simulation": TIGHT}))
    rates = np.array([100.0, 200.0, 400.0, 800.0])
    errors = []
    for rate in rates:
        run = mp.simulate(
            robot,
            mp.load_scenario({"simulation": TIGHT, "controller": {"rate": rate}}),
        )
        errors.append(
            max(
                np.max(np.abs(run.columns[c] - continuous.columns[c]))
                for c in ("pan", "tilt")
            )
        )
    order = np.polyfit(np.log(1.0 / rates), np.log(errors), 1)[0]
    assert order == pytest.approx(1.0, abs=0.05)  # measured 1.006
    assert errors[-1] < 0.01  # and it does converge (1.4e-3 at 800 Hz)


def _loop_parts(robot, scenario):
    sim = loop_parts(robot, scenario)
    law = controller_for_law(
        "computed_torque", sim.controller_dynamics, design_gains(scenario, "optimal")
    )
    loop = ClosedLoop(sim.platform, sim.pointing, law, sim.plant, sim.limits)
    return sim, law, loop


class DelayedSensors(Sensors):
    """Exact sensors whose readings (and odometry) arrive ``k`` ticks late."""

    def __init__(self, scenario, k):
        super().__init__(scenario.sensors)
        self.k, self.readings, self.states = k, [], []

    def measure(self, *state):
        self.readings.append(ArmMeasurement(*state))
        return self.readings[max(len(self.readings) - 1 - self.k, 0)]

    def platform(self, state):
        self.states.append(state)
        return self.states[max(len(self.states) - 1 - self.k, 0)]


class DelayedController(DiscreteController):
    """Latency 0, but the tick time seen is ``k`` ticks old as well."""

    def __init__(self, *args, k, rate):
        super().__init__(*args)
        self.k, self.rate, self.tick = k, rate, 0

    def step(self, t, measurement, platform):
        seen = max(self.tick - self.k, 0) / self.rate
        self.tick += 1
        return super().step(seen, measurement, platform)


@pytest.mark.parametrize("k", [1, 3])
def test_latency_of_k_ticks_is_measurements_k_ticks_late(robot, k):
    rate = 200.0
    scenario = mp.load_scenario({"simulation": {"duration": 1.0}})
    sim, law, loop = _loop_parts(robot, scenario)
    x0 = [0.0, 0.0, 0.0, 0.0]
    args = (rate, 1.0, x0, 1e-8, 1e-10)
    latent = run_discrete(
        loop,
        DiscreteController(sim.pointing, law, sim.limits, k),
        Sensors(scenario.sensors),
        *args,
    )
    delayed = run_discrete(
        loop,
        DelayedController(sim.pointing, law, sim.limits, k=k, rate=rate),
        DelayedSensors(scenario, k),
        *args,
    )

    def torques(run):
        return [(h.tau_pan, h.tau_tilt) for h in run.held]

    assert torques(latent) == torques(delayed)
    times = np.linspace(0.0, 1.0, 57)
    np.testing.assert_array_equal(latent(times), delayed(times))
    # And the latency matters: the first held command repeats k + 1 ticks.
    first = torques(latent)[0]
    assert torques(latent)[: k + 1] == [first] * (k + 1)
    assert torques(latent)[k + 1] != first


def test_scenario_latency_rounds_up_to_whole_ticks(robot):
    """latency 4.2 ms at 1 kHz is 5 ticks: the same run as 5 ms."""
    base = {"simulation": {"duration": 0.3}, "gains": {"horizon": 0.3}}
    runs = [
        mp.simulate(
            robot,
            mp.load_scenario({**base, "controller": {"rate": 1000.0, "latency": lat}}),
        )
        for lat in (0.0042, 0.005, 0.004)
    ]
    np.testing.assert_array_equal(runs[0].columns["pan"], runs[1].columns["pan"])
    assert np.max(np.abs(runs[0].columns["pan"] - runs[2].columns["pan"])) > 0.0


def test_step_costs_little(robot):
    """One tick of the paper's law: IK + CRBA/RNEA + law (aim <= 20 us)."""
    import timeit

    scenario = mp.Scenario()
    sim, law, _ = _loop_parts(robot, scenario)
    controller = DiscreteController(sim.pointing, law, sim.limits, 2)
    state = sim.platform.state(4.3)
    measurement = ArmMeasurement(0.3, 0.05, 0.1, 0.01)
    per_tick = (
        min(
            timeit.repeat(lambda: controller.step(4.3, measurement, state), number=2000)
        )
        / 2000
    )
    assert per_tick < 200e-6  # generous on a shared machine; benchmarks report


def _neglected_coupling_estimate(robot, run, scenario):
    """Quasi-static error of the fixed-platform law, from the coupling it drops.

    The plant obeys M q'' + h = M (-K_v q' - K_p e) + h_still, so
    e'' + K_v e' + K_p e = -(q''_des + K_v q'_des + M^-1 (h - h_still)).
    Neglecting e'' and e' (slow forcing): e ~ -(...) / K_p, with h and
    h_still from Pinocchio at the logged states.
    """
    dyn = mp.arm_dynamics(robot)
    c, g = run.columns, run.schedule.at(0.0)
    path = scenario.platform_trajectory(robot.parameters)
    estimate = np.zeros((len(c["t"]), 2))
    for k, t in enumerate(c["t"]):
        p = path.state(t)
        vx, vy, ax, ay = motion_in_world(p.heading, p.speed, p.yaw_rate, p.acceleration)
        q = np.array([p.x, p.y, p.heading, c["pan"][k], c["tilt"][k]])
        v = np.array([vx, vy, p.yaw_rate, c["pan_rate"][k], c["tilt_rate"][k]])
        full = dyn(q, v, np.array([ax, ay, p.yaw_acceleration]))
        still = dyn(q, np.array([0, 0, 0, v[3], v[4]]), np.zeros(3))
        dh = np.linalg.solve(full.mass_matrix, full.bias - still.bias)
        estimate[k, 0] = (
            -(c["pan_acc_des"][k] + g.pan.kv * c["pan_rate_des"][k] + dh[0]) / g.pan.kp
        )
        estimate[k, 1] = (
            -(c["tilt_acc_des"][k] + g.tilt.kv * c["tilt_rate_des"][k] + dh[1])
            / g.tilt.kp
        )
    return estimate


def test_platform_feedforward_ablation_is_explained_by_the_coupling(robot):
    """Dropping the platform terms costs 70x on pan; the quasi-static coupling
    estimate gives the fixed-platform peak error after t_f within 25 %."""
    scenario = mp.Scenario()
    runs = {
        law: mp.simulate(robot, mp.load_scenario({"controller": {"law": law}}))
        for law in ("computed_torque", "computed_torque_fixed_platform", "pd_gravity")
    }
    after = runs["computed_torque"].columns["t"] >= scenario.gains.horizon
    peak = {
        law: mp.summarize(run).to_json()["max_abs_error_after_tf"]
        for law, run in runs.items()
    }
    assert (
        peak["computed_torque_fixed_platform"]["pan"]
        > 10 * peak["computed_torque"]["pan"]
    )
    assert peak["pd_gravity"]["pan"] > 10 * peak["computed_torque"]["pan"]
    fixed = runs["computed_torque_fixed_platform"]
    estimate = _neglected_coupling_estimate(robot, fixed, scenario)
    for k, joint in enumerate(("pan", "tilt")):
        ratio = peak["computed_torque_fixed_platform"][joint] / np.max(
            np.abs(estimate[after, k])
        )
        assert 0.8 < ratio < 1.25, (joint, ratio)  # measured 0.93 on both


def _critical_rate(kp, kv):
    """Lowest stable rate of e'' = u with u = -kp e - kv e' held (ZOH).

    Exact discretisation: x+ = (I + T [[0, 1], [0, 0]]) x + [T^2/2, T] u;
    stable while both eigenvalues are inside the unit circle. Bisection.
    """

    def radius(rate):
        t = 1.0 / rate
        a = np.array([[1.0, t], [0.0, 1.0]]) - np.outer([t * t / 2, t], [kp, kv])
        return max(abs(np.linalg.eigvals(a)))

    low, high = 0.5, 1000.0
    for _ in range(60):
        mid = math.sqrt(low * high)
        low, high = (low, mid) if radius(mid) < 1.0 else (mid, high)
    return high


def test_stability_limit_of_the_rate_is_the_sampled_pd_one(robot):
    """Computed torque makes each joint e'' = v; with v held, the loop is a
    sampled PD on a double integrator, whose stability limit (7.68 Hz with
    the optimal pan gains) the simulation reproduces within 20 %."""
    from mobile_pointer.simulation.piecewise import UnstableLoopError

    scenario = mp.load_scenario({"simulation": {"duration": 4.0}})
    gains = design_gains(scenario, "optimal").at(0.0)
    critical = max(
        _critical_rate(gains.pan.kp, gains.pan.kv),
        _critical_rate(gains.tilt.kp, gains.tilt.kv),
    )
    data = {"simulation": {"duration": 4.0}}
    mp.simulate(
        robot, mp.load_scenario({**data, "controller": {"rate": 1.2 * critical}})
    )
    with pytest.raises(UnstableLoopError, match="controller.rate"):
        mp.simulate(
            robot, mp.load_scenario({**data, "controller": {"rate": 0.8 * critical}})
        )
