"""Legible reaching on the 7-DOF WAM (thesis Ch. 6): two bottles on a table, the observer
watching the hand. Plans the predictable and the legible motion, scores them with the
observer's model, makes the legible one executable (TOPP-RA under the URDF velocity limits)
and writes it as a MoveIt RobotTrajectory.

    python examples/legible_reach_wam.py [--out DIR] [--view]
"""

import argparse
import os
import tempfile

import legible as lg
from legible.demos.legibility import WAM_START, hand_goals, table_scene


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=tempfile.mkdtemp(prefix="legible-"), help="output folder")
    ap.add_argument("--view", action="store_true", help="open the 3-D viewer (Ctrl-C to stop)")
    args = ap.parse_args()

    robot, scene = lg.robots.wam7(), table_scene()
    goals = hand_goals()                                    # pre-grasp hand positions (m)
    observer = lg.Observer(goals, space="end_effector", robot=robot)
    predictable = lg.plan_predictable(robot, WAM_START, goals, 0, scene=scene, space="end_effector")
    beta = 1.3 * observer.cost(predictable.trajectory)     # trust region C[xi] <= beta (Eq. 6.12)
    legible = lg.plan_legible(robot, WAM_START, goals, 0, scene=scene, trust_region=beta,
                              space="end_effector", initial=predictable.trajectory)
    for name, res in (("predictable", predictable), ("legible", legible)):
        xi = res.trajectory
        print(f"{name:12s} {res.status:10s} collision-free={res.collision_free} "
              f"LEGIBILITY={observer.legibility(xi, 0):.4f} PREDICTABILITY={observer.predictability(xi):.4f}")

    timed = lg.timing.time_parameterize(legible, robot, method="topp")
    seen = observer.legibility(timed.observed(legible.trajectory.shape[0]), 0)
    print(f"executable: {timed.duration:.2f} s, LEGIBILITY as executed {seen:.4f}")
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "legible_wam.yaml")
    lg.trajectory_io.save_moveit(path, timed, display=True, model_id=robot.name, frame_id=robot.base_link)
    print(f"wrote {path}")
    if args.view:
        lg.viz.show(robot, scene, {"predictable": predictable, "legible": legible}, goals=goals,
                    observer=observer).wait()


if __name__ == "__main__":
    main()
