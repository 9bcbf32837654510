"""Cost of one tick of the discrete controller (issue 11; aim <= 20 us).

Run: ``python benchmarks/discrete_tick.py``. One tick is the pointing IK,
the controller's M_M and h_M (CRBA + RNEA) and the law, with a latency
buffer of 2 ticks, on the paper's scenario at t = 4.3 s.
"""

from __future__ import annotations

import timeit

import mobile_pointer as mp
from mobile_pointer.control import (
    ArmMeasurement,
    DiscreteController,
    controller_for_law,
)
from mobile_pointer.scenario import design_gains
from mobile_pointer.simulation import PointingSimulation


def tick_us(law_name: str = "computed_torque", number: int = 20000) -> float:
    """Best time of one ``DiscreteController.step`` [us]."""
    robot = mp.load_robot()
    scenario = mp.Scenario()
    sim = PointingSimulation(robot, scenario)
    law = controller_for_law(
        law_name, sim.controller_dynamics, design_gains(scenario, "optimal")
    )
    controller = DiscreteController(sim.pointing, law, sim.limits, 2)
    state = sim.platform.state(4.3)
    measurement = ArmMeasurement(0.3, 0.05, 0.1, 0.01)

    def step() -> None:
        controller.step(4.3, measurement, state)

    return min(timeit.repeat(step, number=number, repeat=7)) / number * 1e6


if __name__ == "__main__":
    for name in mp.control.CONTROL_LAWS:
        print(f"{name:34s} {tick_us(name):8.2f} us per tick")
