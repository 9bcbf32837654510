"""Real-world conditions (issue 11): saturation, model error, disturbance.

Each test checks a run against an independent quantity: the URDF's numbers
read from the XML, Pinocchio's RNEA on hand-built models, or a linear
error equation integrated here.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import solve_ivp

import mobile_pointer as mp
from mobile_pointer.robot import default_urdf_path, to_pinocchio
from mobile_pointer.simulation import loop_parts

URDF = ET.parse(default_urdf_path())
JOINTS = {j.get("name"): j for j in URDF.iter("joint")}
EFFORT = {n: float(JOINTS[n].find("limit").get("effort")) for n in ("pan", "tilt")}
SHORT = {"simulation": {"duration": 2.0}}


def _scenario(**sections):
    return mp.load_scenario({**SHORT, **sections})


@pytest.fixture(scope="module")
def riccati_limited(robot):
    return mp.simulate(robot, _scenario(actuators={"limits": "urdf"}), "riccati")


def test_applied_torque_never_exceeds_the_urdf_effort(riccati_limited):
    """The Riccati run asks for more than 30 N m on pan; the plant gets 30."""
    c, summary = riccati_limited.columns, mp.summarize(riccati_limited).to_json()
    for joint in ("pan", "tilt"):
        commanded, applied = c[f"tau_{joint}"], c[f"tau_{joint}_applied"]
        assert np.max(np.abs(applied)) <= EFFORT[joint]
        over = np.abs(commanded) > EFFORT[joint]
        np.testing.assert_array_equal(
            applied[over], np.sign(commanded[over]) * EFFORT[joint]
        )
        np.testing.assert_array_equal(applied[~over], commanded[~over])
        assert summary["saturated_fraction"][joint] == pytest.approx(over.mean())
    assert summary["peak_torque"]["pan"] > EFFORT["pan"]
    assert summary["applied_peak_torque"]["pan"] == EFFORT["pan"]


def test_limits_that_never_bind_change_nothing(robot):
    """Optimal gains stay far below 30 N m: "urdf" is bit for bit "none"."""
    free = mp.simulate(robot, _scenario())
    limited = mp.simulate(robot, _scenario(actuators={"limits": "urdf"}))
    assert mp.summarize(free).to_json()["peak_torque"]["pan"] < EFFORT["pan"]
    for name, values in free.columns.items():
        np.testing.assert_array_equal(limited.columns[name], values, err_msg=name)


def _tilt_gravity(model, tilt):
    """Tilt joint torque holding the arm still at ``tilt`` (RNEA, at rest)."""
    q = to_pinocchio([0.0, 0.0, 0.0, 0.3, tilt])
    return pin.rnea(model, model.createData(), q, np.zeros(5), np.zeros(5))[4]


def test_payload_is_on_the_plant_only(robot):
    """The plant holds m g d cos(tilt) more; the controller's model is the URDF's."""
    mass, distance = 1.5, 0.25
    sim = loop_parts(
        robot,
        mp.load_scenario(
            {"model_error": {"payload_mass": mass, "payload_distance": distance}}
        ),
    )
    g = robot.parameters.gravity
    for tilt in (0.0, 0.4, -0.3):
        extra = _tilt_gravity(sim.plant.model, tilt) - _tilt_gravity(robot.model, tilt)
        # The tilt axis is -y: raising the arm is positive tilt.
        assert abs(extra) == pytest.approx(mass * g * distance * math.cos(tilt))
    tilt_id = robot.model.getJointId("tilt")
    controller_model = sim.controller_dynamics.model
    assert controller_model.inertias[tilt_id] == robot.model.inertias[tilt_id]
    arm_mass = float(URDF.find(".//link[@name='arm']/inertial/mass").get("value"))
    assert sim.plant.model.inertias[tilt_id].mass == pytest.approx(arm_mass + mass)


def test_scaled_controller_model_matches_the_hand_formula(robot):
    """M_22 = I_t + m c^2 with m and I_t scaled (Eq. 16), the plant unchanged."""
    p = robot.parameters
    sim = loop_parts(
        robot,
        mp.load_scenario(
            {"model_error": {"mass_scale": [1.0, 2.0], "inertia_scale": [1.0, 3.0]}}
        ),
    )
    q, v, a = np.array([0, 0, 0, 0.2, 0.1]), np.zeros(5), np.zeros(3)
    m22 = sim.controller_dynamics(q, v, a).m22
    c = p.arm_com_distance
    assert m22 == pytest.approx(
        3.0 * p.arm_transverse_inertia + 2.0 * p.arm_mass * c * c
    )
    assert mp.arm_dynamics(robot)(q, v, a).m22 == pytest.approx(
        p.arm_transverse_inertia + p.arm_mass * c * c
    )
    tilt_id = robot.model.getJointId("tilt")
    assert sim.plant.model.inertias[tilt_id] == robot.model.inertias[tilt_id]


def test_unit_scales_and_no_payload_are_the_exact_model(robot):
    """Scales of exactly 1 and no payload: the run is the paper's, bit for bit."""
    exact = mp.simulate(robot, _scenario())
    ones = mp.simulate(
        robot,
        _scenario(
            model_error={
                "mass_scale": [1, 1],
                "inertia_scale": [1, 1.0],
                "payload_mass": 0.0,
                "payload_distance": 1.0,
            }
        ),
    )
    for name, values in exact.columns.items():
        np.testing.assert_array_equal(ones.columns[name], values, err_msg=name)


def test_yaw_disturbance_error_follows_the_linear_error_equation(robot):
    """Platform at rest, arm on target; only the unknown yaw oscillation acts.

    The controller cancels everything it knows, so the pan error it sees
    obeys e'' + K_v e' + K_p e = -d'' and the true pointing error
    eps = e + d obeys eps'' + K_v eps' + K_p eps = K_v d' + K_p d, from
    rest. Integrated here and compared with the logged error.
    """
    h = robot.parameters.pivot_height
    target = (100.0, 100.0, 10.0)
    pan0 = math.atan2(target[1], target[0])
    tilt0 = math.atan2(target[2] - h, math.hypot(target[0], target[1]))
    amplitude, frequency = 2.0, 1.5
    scenario = mp.load_scenario(
        {
            "platform": {
                "knot_times": [0.0],
                "right_wheel_speeds": [0.0],
                "left_wheel_speeds": [0.0],
            },
            "arm": {"initial_position": [pan0, tilt0]},
            "simulation": {"duration": 3.0, "rtol": 1e-10, "atol": 1e-12},
            "disturbance": {"yaw_acceleration": amplitude, "yaw_frequency": frequency},
        }
    )
    run = mp.simulate(robot, scenario)
    kp, kv = run.schedule.at(0.0).pan.kp, run.schedule.at(0.0).pan.kv
    w = 2.0 * math.pi * frequency
    d = lambda t: amplitude / w**2 * (1.0 - math.cos(w * t))  # noqa: E731
    dd = lambda t: amplitude / w * math.sin(w * t)  # noqa: E731
    t = run.columns["t"]
    np.testing.assert_allclose(run.columns["heading"], [d(s) for s in t], atol=1e-12)
    linear = solve_ivp(
        lambda s, y: [y[1], -kv * y[1] - kp * y[0] + kv * dd(s) + kp * d(s)],
        (0.0, t[-1]),
        [0.0, 0.0],
        t_eval=t,
        rtol=1e-11,
        atol=1e-13,
    ).y[0]
    logged = run.columns["pan_error"]
    assert np.max(np.abs(logged)) > 1e-3  # the disturbance is seen
    assert np.max(np.abs(logged - linear)) < 1e-3 * np.max(np.abs(linear))


def test_payload_tilt_offset_is_the_uncancelled_gravity_over_the_stiffness(robot):
    """Settled error = m g d cos(tilt) / (M_22 K_p), M_22 from the URDF (Eq. 16)."""
    mass, distance = 0.25, 0.30
    run = mp.simulate(
        robot,
        mp.load_scenario(
            {"model_error": {"payload_mass": mass, "payload_distance": distance}}
        ),
    )
    p, c = robot.parameters, run.columns
    m22 = p.arm_transverse_inertia + p.arm_mass * p.arm_com_distance**2
    kp = run.schedule.at(0.0).tilt.kp
    late = c["t"] >= 3.0
    tilt = c["tilt"][late]
    expected = mass * p.gravity * distance * np.cos(tilt) / (m22 * kp)
    np.testing.assert_allclose(-c["tilt_error"][late], expected, rtol=0.03)
