"""The fast path's run against the reference run: equal to the integrator's error."""

from __future__ import annotations

import numpy as np
import pytest

# The state's difference from the reference is the integrator's error, at
# most 1e4 times these; the rest of a row is a function of time (rounding).
TOLERANCE = {
    "pan": 1e-9,
    "tilt": 1e-9,
    "pan_error": 1e-9,
    "tilt_error": 1e-9,
    "pan_measured": 1e-9,
    "tilt_measured": 1e-9,
    "line_of_sight_error": 1e-9,  # an angle: the state's error, like them
    "pan_rate": 1e-8,
    "tilt_rate": 1e-8,
    "tau_pan": 1e-7,
    "tau_tilt": 1e-7,
    "tau_pan_applied": 1e-7,
    "tau_tilt_applied": 1e-7,
    "tau_pan_decided": 1e-7,  # the command decided: tau_pan without ticks
    "tau_tilt_decided": 1e-7,
    "pan_acc": 1e-6,
    "tilt_acc": 1e-6,
    # Perception (camera on): pixels are f = 525 px per radian of the state's
    # error; the estimate takes the detections through the measured pose.
    "u": 1e-6,
    "v": 1e-6,
    "pixel_error": 1e-6,
    **{f"target_est_{a}": 1e-8 for a in "xyz"},
    **{f"target_est_v{a}": 1e-7 for a in "xyz"},
}


def assert_same_run(reference, fast):
    """The same run, to the integrator's error.

    The two paths take the same number of steps, but not the same steps: in
    the first steps the error estimate is at the level of rounding (the
    arm starts at rest), so last-bit differences of the right-hand sides
    (RNEA here, ABA there) move the step sizes, from the third step on by
    up to 1e-3 of a step. The state then differs by the integrator's error
    (1e-9 rad on the paper run), and what is a function of time alone (the
    platform, the target, the desired angles) by rounding.
    """
    if reference.stops.events:
        # The reference also evaluates the loop in a held joint's release
        # event, once a step and in its root search; the compiled path reads
        # that from the step's last stage.
        assert 0.5 * reference.rhs_evaluations <= fast.rhs_evaluations
        assert fast.rhs_evaluations <= 1.05 * reference.rhs_evaluations
    else:
        assert abs(fast.rhs_evaluations - reference.rhs_evaluations) <= (
            0.05 * reference.rhs_evaluations
        )
    for column, values in reference.columns.items():
        rounding = 1e-12 * max(1.0, np.max(np.abs(values)))
        tolerance = (
            1e4 * TOLERANCE.get(column, rounding) if column in TOLERANCE else rounding
        )
        missing = np.isnan(values)  # no detection, no estimate yet
        assert np.array_equal(np.isnan(fast.columns[column]), missing), column
        difference = np.max(
            np.abs(fast.columns[column] - values), initial=0.0, where=~missing
        )
        assert difference <= tolerance, (column, difference)
    for joint in ("pan", "tilt"):
        assert getattr(fast.error_at_tf, joint) == pytest.approx(
            getattr(reference.error_at_tf, joint), abs=1e-5
        )
    for name, value in reference.platform.to_json().items():
        got = getattr(fast.platform, name)
        assert got == (value if value is None else pytest.approx(value, rel=1e-12))
    assert fast.unreachable_time == reference.unreachable_time
    # the joint stops: the same impacts, the time held to the event's location
    assert fast.stops.stop_impacts == reference.stops.stop_impacts
    for joint in ("pan", "tilt"):
        assert getattr(fast.stops.time_at_stop, joint) == pytest.approx(
            getattr(reference.stops.time_at_stop, joint), abs=1e-6
        )
        assert getattr(fast.stops.max_impact_speed, joint) == pytest.approx(
            getattr(reference.stops.max_impact_speed, joint), rel=1e-6, abs=1e-9
        )
