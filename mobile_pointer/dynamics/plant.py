"""The plant: arm forward dynamics with the platform's motion imposed.

ABA gives the accelerations for given joint forces; the platform force that
makes the platform's accelerations the prescribed ones solves a 3 x 3 system
in M^-1 (``docs/derivations.md``). It uses other algorithms than the
controller (ABA, M^-1), on a model copy of its own, so that a study can give
the controller a wrong model while the plant stays true.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..robot import Configuration, to_pinocchio

__all__ = ["PrescribedPlatformPlant"]


class PrescribedPlatformPlant:
    """Arm forward dynamics with prescribed platform motion.

    Args:
        model: Pinocchio model of the robot; the plant keeps its own copy.
    """

    def __init__(
        self, model: pin.Model, configuration: Configuration = to_pinocchio
    ) -> None:
        self.model = pin.Model(model)
        self.configuration = configuration
        self.data = self.model.createData()
        self._q = np.zeros(self.model.nq)
        self._tau = np.zeros(self.model.nv)
        self._home = np.zeros(5)

    def arm_acceleration(
        self,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        arm_torque: tuple[float, float],
    ) -> tuple[float, float]:
        """Pan and tilt accelerations under the given arm torques.

        Args:
            q: ``(x, y, heading, pan, tilt)`` [m, m, rad, rad, rad].
            v: Its time derivative.
            platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)``.
            arm_torque: ``(tau_pan, tau_tilt)`` [N m].

        Returns:
            ``(pan_acc, tilt_acc)`` [rad/s^2].
        """
        qp = self.configuration(q, self._q)
        # The dynamics do not depend on x, y; Pinocchio's M^-1 recursion works
        # in world axes and loses digits far from the origin (1e-10 at 100 m).
        qp[0] = qp[1] = 0.0
        tau = self._tau
        tau[3], tau[4] = arm_torque[0], arm_torque[1]
        free = pin.aba(self.model, self.data, qp, v, tau).tolist()
        inverse = pin.computeMinverse(self.model, self.data, qp).tolist()
        # Solve the symmetric 3 x 3 system M^-1[p, p] f = a_p - a_free[p]
        # (Cramer's rule: small, well conditioned at the origin).
        (a, b, c), (_, d, e), (_, _, f) = (row[:3] for row in inverse[:3])
        r0 = platform_acceleration[0] - free[0]
        r1 = platform_acceleration[1] - free[1]
        r2 = platform_acceleration[2] - free[2]
        co0, co1, co2 = d * f - e * e, c * e - b * f, b * e - c * d
        det = a * co0 + b * co1 + c * co2
        f0 = (r0 * co0 + r1 * co1 + r2 * co2) / det
        f1 = (r0 * co1 + r1 * (a * f - c * c) + r2 * (b * c - a * e)) / det
        f2 = (r0 * co2 + r1 * (b * c - a * e) + r2 * (a * d - b * b)) / det
        pan, tilt = inverse[3], inverse[4]
        return (
            free[3] + pan[0] * f0 + pan[1] * f1 + pan[2] * f2,
            free[4] + tilt[0] * f0 + tilt[1] * f1 + tilt[2] * f2,
        )

    def arm_mass(self, pan: float, tilt: float) -> tuple[float, float, float]:
        """The arm block of the plant's mass matrix: ``(M_pp, M_pt, M_tt)``.

        With the platform's motion prescribed, the arm's equation is
        ``M_aa q_a'' + M_ap a_p + h_a = tau`` (``docs/derivations.md``, joint
        stops): ``M_aa`` is the mass the stops' impulses and reactions act
        on. It depends on pan and tilt only (the platform's pose moves the
        whole arm rigidly), so the platform is put at the origin.

        Args:
            pan: Pan [rad].
            tilt: Tilt [rad].

        Returns:
            ``(M_pan_pan, M_pan_tilt, M_tilt_tilt)`` [kg m^2].
        """
        home = self._home
        home[3], home[4] = pan, tilt
        qp = self.configuration(home, self._q)
        mass = pin.crba(self.model, self.data, qp)  # upper triangle filled
        return float(mass[3, 3]), float(mass[3, 4]), float(mass[4, 4])
