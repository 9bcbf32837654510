"""The closed loop at one instant: the simulation's right-hand side.

Platform state, pointing IK (Eq. 6, corrected), computed torque (Eqs. 18,
20, on the controller's model) and the plant (ABA on its own model), in that
order. This is the integrator's hot path: preallocated arrays, no look-ups,
no checks (the scenario was checked once). See ``docs/derivations.md``.

Real-world conditions (``docs/robustness.md``) enter here too: the desired
angles are clamped to the URDF range, the applied torque may saturate, a platform yaw
disturbance may move the plant's platform (not the controller's), and the
torque may be held from the last controller tick (discrete control).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..control import ArmController, ArmRange, clamp_reference
from ..control.formulas import saturate
from ..dynamics import PrescribedPlatformPlant
from ..motion import PlatformState, PlatformTrajectory, motion_in_world
from ..pointing import Pointing, PointingReference, wrap_angle
from ..values import Joints
from .samples import HeldCommand, LoopSample
from .stops import held_accelerations

__all__ = ["ClosedLoop", "Disturbance", "saturate_pair"]

#: ``t -> (heading offset, yaw rate, yaw acceleration)`` of a disturbance.
Disturbance = Callable[[float], tuple[float, float, float]]


class ClosedLoop:
    """Platform, pointing IK, controller and plant, evaluated together.

    Args:
        platform: The prescribed platform motion.
        pointing: The pointing IK (target and pivot height).
        controller: The controller (any law of ``CONTROL_LAWS``).
        plant: The arm's forward dynamics.
        limits: The joints' position limits [rad]: the desired angles are
            clamped to them (None: never clamped).
        torque_limits: ``(pan, tilt)`` effort limits [N m] at which the
            applied torque saturates (None: no saturation).
        disturbance: A platform yaw disturbance on the plant (None: none).
    """

    def __init__(
        self,
        platform: PlatformTrajectory,
        pointing: Pointing,
        controller: ArmController,
        plant: PrescribedPlatformPlant,
        limits: ArmRange | None = None,
        torque_limits: Joints[float] | None = None,
        disturbance: Disturbance | None = None,
    ) -> None:
        self.platform = platform
        self.pointing = pointing
        self.controller = controller
        self.plant = plant
        self.limits = limits or ArmRange()
        self.torque_limits = torque_limits
        self.disturbance = disturbance
        self._q = np.zeros(5)
        self._v = np.zeros(5)
        self._a = np.zeros(3)
        self._qd = np.zeros(5)
        self._vd = np.zeros(5)
        self._ad = np.zeros(3)
        self._qd_offset = 0.0
        self.last_time = 0.0
        #: The joints held at a stop (joint -> +1 upper, -1 lower): the
        #: plant's mode (:mod:`.hybrid` sets it), and their reactions [N m].
        self.locked: dict[int, float] = {}
        self.reaction = (0.0, 0.0)

    def sample(
        self, t: float, state: np.ndarray, held: HeldCommand | None = None
    ) -> LoopSample[float]:
        """Everything at time t [s] for the arm state ``(pan, tilt, rates)``.

        With ``held`` the plant gets the held command (discrete control);
        the errors are still those of the true state against the reference.
        """
        pan, tilt, pan_rate, tilt_rate = state.tolist()
        p, reference, reached = self._prepare(t, pan, tilt, pan_rate, tilt_rate)
        q, v, a = self._q, self._v, self._a
        tau_pan, tau_tilt, pan_error, tilt_error = self.controller.command(
            t, q, v, a, reference
        )
        pan_measured, tilt_measured = pan, tilt
        if held is not None:
            tau_pan, tau_tilt, pan_measured, tilt_measured = held
        applied_pan, applied_tilt = tau_pan, tau_tilt
        if self.torque_limits is not None:
            applied_pan, applied_tilt = saturate_pair(
                tau_pan, tau_tilt, self.torque_limits
            )
        heading = p.heading
        if self.disturbance is not None:
            q, v, a = self._disturbed(t)
            heading = q[2]
            pan_error = wrap_angle(pan_error + self._qd_offset)
        pan_acc, tilt_acc = self.plant.arm_acceleration(
            q, v, a, (applied_pan, applied_tilt)
        )
        if self.locked:
            pan_acc, tilt_acc = self._held(pan, tilt, pan_acc, tilt_acc)
        target = self.pointing.target.at(t)
        return LoopSample(
            p.x,
            p.y,
            heading,
            p.speed,
            p.yaw_rate,
            p.acceleration,
            p.yaw_acceleration,
            pan,
            tilt,
            pan_rate,
            tilt_rate,
            *reference,
            tau_pan,
            tau_tilt,
            pan_error,
            tilt_error,
            pan_acc,
            tilt_acc,
            pan_measured,
            tilt_measured,
            applied_pan,
            applied_tilt,
            target[0],
            target[1],
            target[2],
            1.0 if reached else 0.0,
        )

    def _prepare(
        self, t: float, pan: float, tilt: float, pan_rate: float, tilt_rate: float
    ) -> tuple[PlatformState, PointingReference, bool]:
        """Platform state, clamped reference, whether the target was in reach.

        Fills the q, v, a work arrays.
        """
        self.last_time = t
        p = self.platform.state(t)
        _, x, y, heading, speed, yaw_rate, acc, yaw_acc, _ = p
        reference = self.pointing.reference(p)
        reached = self.limits.reaches(reference)
        if not reached:
            reference = clamp_reference(reference, self.limits)
        vx, vy, ax, ay = motion_in_world(heading, speed, yaw_rate, acc)
        q, v, a = self._q, self._v, self._a
        q[0], q[1], q[2], q[3], q[4] = x, y, heading, pan, tilt
        v[0], v[1], v[2], v[3], v[4] = vx, vy, yaw_rate, pan_rate, tilt_rate
        a[0], a[1], a[2] = ax, ay, yaw_acc
        return p, reference, reached

    def _disturbed(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The plant's platform: the nominal one with the yaw disturbance."""
        offset, rate, acceleration = self.disturbance(t)  # type: ignore[misc]
        self._qd_offset = offset
        qd, vd, ad = self._qd, self._vd, self._ad
        qd[:], vd[:], ad[:] = self._q, self._v, self._a
        qd[2] += offset
        vd[2] += rate
        ad[2] += acceleration
        return qd, vd, ad

    def _held(
        self, pan: float, tilt: float, pan_acc: float, tilt_acc: float
    ) -> tuple[float, float]:
        """The accelerations with the locked joints held (Eqs. S2-S3)."""
        mass = self.plant.arm_mass(pan, tilt)
        acc, self.reaction = held_accelerations(mass, (pan_acc, tilt_acc), self.locked)
        return acc

    def plant_rhs(
        self, t: float, state: np.ndarray, torque: tuple[float, float]
    ) -> tuple[float, float, float, float]:
        """d/dt of the arm state under a held (applied) torque, no controller."""
        pan, tilt, pan_rate, tilt_rate = state.tolist()
        p = self.platform.state(t)
        vx, vy, ax, ay = motion_in_world(p.heading, p.speed, p.yaw_rate, p.acceleration)
        q, v, a = self._q, self._v, self._a
        q[0], q[1], q[2], q[3], q[4] = p.x, p.y, p.heading, pan, tilt
        v[0], v[1], v[2], v[3], v[4] = vx, vy, p.yaw_rate, pan_rate, tilt_rate
        a[0], a[1], a[2] = ax, ay, p.yaw_acceleration
        if self.disturbance is not None:
            q, v, a = self._disturbed(t)
        pan_acc, tilt_acc = self.plant.arm_acceleration(q, v, a, torque)
        if self.locked:
            pan_acc, tilt_acc = self._held(pan, tilt, pan_acc, tilt_acc)
        return pan_rate, tilt_rate, pan_acc, tilt_acc

    def rhs(self, t: float, state: np.ndarray) -> tuple[float, float, float, float]:
        """d/dt of ``(pan, tilt, pan_rate, tilt_rate)`` (for ``solve_ivp``)."""
        pan, tilt, pan_rate, tilt_rate = state.tolist()
        _, reference, _ = self._prepare(t, pan, tilt, pan_rate, tilt_rate)
        q, v, a = self._q, self._v, self._a
        command = self.controller.command(t, q, v, a, reference)
        torque = command[0], command[1]
        if self.torque_limits is not None:
            torque = saturate_pair(torque[0], torque[1], self.torque_limits)
        if self.disturbance is not None:
            q, v, a = self._disturbed(t)
        pan_acc, tilt_acc = self.plant.arm_acceleration(q, v, a, torque)
        if self.locked:
            pan_acc, tilt_acc = self._held(pan, tilt, pan_acc, tilt_acc)
        return pan_rate, tilt_rate, pan_acc, tilt_acc


def saturate_pair(
    tau_pan: float, tau_tilt: float, limits: Joints[float]
) -> tuple[float, float]:
    """Each torque clipped to ``[-limit, limit]`` [N m]."""
    return saturate(tau_pan, limits.pan), saturate(tau_tilt, limits.tilt)
