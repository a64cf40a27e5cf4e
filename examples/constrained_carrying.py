"""Carrying a cup upright (thesis §4.2, Fig. 4.13): the WAM moves its hand to a new place
while a trajectory-wide orientation constraint keeps the cup's axis vertical at every
waypoint (CHOMP steps projected by one sparse KKT solve, Eq. 4.16). Without the constraint
the cup tilts on the way.

    python examples/constrained_carrying.py
"""

import numpy as np

import legible as lg


def tilt_degrees(robot, trajectory, tip_axis):
    """Largest angle between the cup's axis and the vertical along the trajectory."""
    worst = 0.0
    for q in trajectory:
        axis = robot.fk(q)[:3, :3] @ tip_axis
        worst = max(worst, float(np.degrees(np.arccos(np.clip(axis[2], -1.0, 1.0)))))
    return worst


def main() -> None:
    robot = lg.robots.wam7()
    near = np.array([0.0, 0.6, 0.0, 1.6, 0.0, 0.4, 0.0])
    # Start and goal: the hand on grasp circles of radius 0 (a fixed hand position, any yaw,
    # hand axis vertical) at two places on a table.
    start = lg.GoalRegionConstraint(robot, lg.grasp_circle((0.55, 0.0, 0.5), 0.0)).ik(near)
    goal = lg.GoalRegionConstraint(robot, lg.grasp_circle((0.35, 0.3, 0.6), 0.0)).ik(start)
    if start is None or goal is None:
        raise SystemExit("no IK solution for the start or goal hand position")
    tip_axis = robot.fk(start)[:3, :3].T @ np.array([0.0, 0.0, 1.0])   # the cup's axis, vertical now
    upright = lg.OrientationConstraint(robot, tip_axis=tip_axis, world_axis=(0, 0, 1))
    free = lg.chomp(robot, None, start, goal, n_waypoints=40)
    carried = lg.chomp(robot, None, start, goal, n_waypoints=40, constraints=[upright], max_iterations=100)
    print(f"unconstrained: {free.status:12s} largest tilt {tilt_degrees(robot, free.trajectory, tip_axis):7.3f} deg")
    print(f"upright:       {carried.status:12s} largest tilt {tilt_degrees(robot, carried.trajectory, tip_axis):7.3f} deg, "
          f"constraint violation {carried.constraint_violation:.1e}")


if __name__ == "__main__":
    main()
