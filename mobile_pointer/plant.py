"""The plant: arm forward dynamics with the platform's motion imposed.

Pinocchio's articulated-body algorithm (ABA) computes the accelerations of
the whole 5-DoF robot for given joint forces. The platform joints are not
free, though: their accelerations are prescribed, and the ground supplies
whatever forces it takes. Joint accelerations are affine in the joint
forces, ``a = a_free + M^-1[:, platform] f``, with ``a_free`` the ABA result
for zero platform force and ``f`` the (unknown) platform force. Solving the
3 x 3 system ``M^-1[platform, platform] f = a_platform - a_free[platform]``
gives f, then the arm accelerations.

Translation invariance lets us evaluate at x = y = 0, which keeps the
world-frame M^-1 recursion at full precision.

This deliberately uses other algorithms (ABA and the M^-1 recursion) than the
controller (CRBA and RNEA), on a model object of its own, so that a study can
give the controller a wrong model while the plant stays true.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .configuration import to_pinocchio

__all__ = ["PrescribedPlatformPlant"]


class PrescribedPlatformPlant:
    """Arm forward dynamics with prescribed platform motion.

    Args:
        model: Pinocchio model of the robot; the plant keeps its own copy.
    """

    def __init__(self, model: pin.Model) -> None:
        self.model = pin.Model(model)
        self.data = self.model.createData()
        self._q = np.zeros(self.model.nq)
        self._tau = np.zeros(self.model.nv)

    def arm_acceleration(
        self,
        q: np.ndarray,
        v: np.ndarray,
        platform_acceleration: np.ndarray,
        arm_torque: np.ndarray,
    ) -> np.ndarray:
        """Pan and tilt accelerations under the given arm torques.

        Args:
            q: ``(x, y, heading, pan, tilt)`` [m, m, rad, rad, rad].
            v: Its time derivative.
            platform_acceleration: ``(d2x/dt2, d2y/dt2, heading_acc)``.
            arm_torque: ``(tau_pan, tau_tilt)`` [N m].

        Returns:
            ``(pan_acc, tilt_acc)`` [rad/s^2].
        """
        qp = to_pinocchio(q, self._q)
        # The dynamics do not depend on x, y; Pinocchio's M^-1 recursion works
        # in world axes and loses digits far from the origin (1e-10 at 100 m).
        qp[0] = qp[1] = 0.0
        self._tau[3:] = arm_torque
        a_free = pin.aba(self.model, self.data, qp, v, self._tau)
        inverse = pin.computeMinverse(self.model, self.data, qp)
        force = np.linalg.solve(inverse[:3, :3], platform_acceleration - a_free[:3])
        return a_free[3:] + inverse[3:, :3] @ force
