"""Load each shipped cable robot, hold its home command for half a second, print its cables.

Run: python examples/quick_tour.py
"""

from __future__ import annotations

import numpy as np

from cablesim import Robot, available_robots


def main() -> None:
    np.set_printoptions(precision=4, suppress=True)
    for name in available_robots():
        robot = Robot.load(name)
        command = robot.motor_commands()  # the home keyframe's command (holding torques/tensions)
        if robot.drive == "force":
            command = np.full(robot.n_cables, 100.0)  # paper 002's all-100 N test
        elif robot.drive in ("rigid_pulley", "slack_pulley"):
            command = np.full(robot.n_cables, 1.0)  # equal pulley torques: balanced at the centre
        robot.step(command, nstep=round(0.5 / robot.timestep))
        s = robot.state()
        unit = "N" if robot.drive.input_kind == "cable_tension" else "N·m"
        print(f"{name} ({robot.drive}, {robot.task}) after {s.t:.2f} s")
        print(f"  command [{unit}]     {command}")
        print(f"  platform position [m]  {s.position}")
        print(f"  cable lengths L1 [m]   {s.cable_length}")
        print(f"  rest lengths L2 [m]    {s.cable_rest_length}")
        print(f"  tensions [N]           {robot.cable_tensions()}")


if __name__ == "__main__":
    main()
