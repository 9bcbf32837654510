"""Robot parameters and the desired pan/tilt along the default path.

Loads the robot, prints its parameters, then the pointing IK (Eq. 6,
corrected) along the default platform path.

Run: ``python examples/kinematics_demo.py``
"""

from __future__ import annotations

import math

import numpy as np

import mobile_pointer as mp
from mobile_pointer.motion import WheelDrive

TARGET_IN_WORLD = (100.0, 100.0, 10.0)  # [m], Table 2


def main() -> None:
    robot = mp.load_robot()
    params = robot.parameters
    print(f"Robot read from {robot.urdf_path}")
    for name, value in params.as_dict().items():
        print(f"  {name:24s} {value:10.5g} {params.unit(name)}")

    path = mp.PlatformTrajectory(
        WheelDrive(mp.default_wheel_speed_profile(), params.wheel_radius, params.track)
    )
    print(f"\nDesired arm angles for the target {TARGET_IN_WORLD} m:")
    print("   t [s]    x [m]    y [m]  heading    pan_des   tilt_des  [rad]")
    for t in np.arange(0.0, 12.01, 1.0):
        state = path.state(t)
        ref = mp.PointingIK(TARGET_IN_WORLD, params.pivot_height).reference(state)
        print(
            f"  {t:6.2f} {state.x:8.3f} {state.y:8.3f} {state.heading:8.4f}"
            f" {ref.pan:10.5f} {ref.tilt:10.5f}"
        )

    samples = [path.state(t) for t in np.linspace(0.0, 12.0, 12001)]
    print("\nDefault path peaks (0-12 s):")
    print(f"  speed                {max(abs(s.speed) for s in samples):.3f} m/s")
    print(
        f"  along-path accel.    {max(abs(s.acceleration) for s in samples):.3f} m/s^2"
    )
    print(
        f"  lateral accel.       "
        f"{max(abs(s.speed * s.yaw_rate) for s in samples):.3f} m/s^2"
    )
    print(f"  yaw rate             {max(abs(s.yaw_rate) for s in samples):.3f} rad/s")
    print(
        f"  yaw accel.           "
        f"{max(abs(s.yaw_acceleration) for s in samples):.3f} rad/s^2"
    )
    print(f"  heading change       {math.degrees(samples[-1].heading):.1f} deg")

    # Feasibility: what the wheels must give with the arm held at home.
    torques = []
    for s in samples[::10]:
        vx, vy = s.velocity_in_world
        ax, ay = s.acceleration_in_world
        reactions = mp.platform_reactions(
            robot,
            np.array([s.x, s.y, s.heading, 0.0, 0.0]),
            np.array([vx, vy, s.yaw_rate, 0.0, 0.0]),
            np.array([ax, ay, s.yaw_acceleration]),
            np.zeros(2),
        )
        torques.append(
            (
                abs(reactions.right_wheel_torque),
                abs(reactions.left_wheel_torque),
                abs(reactions.lateral_force),
            )
        )
    right, left, lateral = (max(column) for column in zip(*torques, strict=True))
    print(f"  wheel torque (R, L)  {right:.2f}, {left:.2f} N m")
    weight = params.gravity * (
        params.platform_mass + params.pan_link_mass + params.arm_mass
    )
    print(
        f"  lateral grip needed  {lateral:.1f} N ({lateral / weight:.2f} of the "
        "robot's weight)"
    )


if __name__ == "__main__":
    main()
