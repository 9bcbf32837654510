"""The encoder-only rates and the lost head's hold, each against a closed form."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from mobile_pointer.control import ArmMeasurement
from mobile_pointer.pointing import PointingReference
from mobile_pointer.scenario.conditions import SensorsConfig
from mobile_pointer.simulation.conditions import Sensors
from mobile_pointer.simulation.perceived import PerceivedPointing


def _rates(rate: float, cutoff: float, angles: np.ndarray) -> np.ndarray:
    sensors = Sensors(SensorsConfig(rates="differentiated", rate_cutoff=cutoff), rate)
    return np.array([sensors.measure(a, -a, 9.0, 9.0)[2:] for a in angles])


def test_a_ramp_gives_the_first_order_step_response():
    """r_k = w (1 - (1 - a)^k), a = 1 - exp(-2 pi f_c dt); r_0 = 0."""
    rate, cutoff, w = 200.0, 10.0, 0.7
    k = np.arange(50)
    rates = _rates(rate, cutoff, w * k / rate)
    a = 1.0 - math.exp(-math.tau * cutoff / rate)
    expected = np.where(k == 0, 0.0, w * (1.0 - (1.0 - a) ** k))
    np.testing.assert_allclose(rates[:, 0], expected, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(rates[:, 1], -expected, rtol=1e-12, atol=1e-15)


def test_a_sine_at_the_cutoff_is_attenuated_by_one_over_root_two():
    """The analog first-order low-pass at f_c, for f_c far below the rate."""
    rate, cutoff = 2000.0, 4.0
    t = np.arange(int(3.0 * rate)) / rate
    rates = _rates(rate, cutoff, np.sin(math.tau * cutoff * t))[:, 0]
    late = t >= 2.0  # the filter's transient gone
    amplitude = 0.5 * (rates[late].max() - rates[late].min()) / (math.tau * cutoff)
    assert amplitude == pytest.approx(1.0 / math.sqrt(2.0), rel=0.01)


def test_measured_rates_are_untouched():
    sensors = Sensors(SensorsConfig(), 100.0)
    assert sensors.measure(0.1, 0.2, 0.3, 0.4) == ArmMeasurement(0.1, 0.2, 0.3, 0.4)


class _IK:
    def __init__(self) -> None:
        self.target = None

    def reference(self, platform):
        return PointingReference(0.4, 0.2, 1.0, 2.0, 3.0, 4.0)

    def reset(self) -> None:
        pass


def test_the_lost_head_holds_still():
    """Never seen: the measured angles; after tracking: the last reference."""
    perception = SimpleNamespace(
        lost=True,
        measured=ArmMeasurement(math.tau + 0.3, 0.1, 0.5, 0.5),
        target=None,
    )
    pointing = PerceivedPointing(_IK(), perception)  # type: ignore[arg-type]
    assert pointing.reference(None) == pytest.approx((0.3, 0.1, 0, 0, 0, 0))
    perception.lost = False
    assert pointing.reference(None) == (0.4, 0.2, 1.0, 2.0, 3.0, 4.0)
    perception.lost = True
    assert pointing.reference(None) == (0.4, 0.2, 0.0, 0.0, 0.0, 0.0)
