"""A Panda from its URDF file in a MotionBenchMaker scene: load the robot, the MoveIt
PlanningScene and MotionPlanRequest YAML files, plan functional (RRT-Connect) and smooth
(CHOMP) motion, and time the CHOMP one for execution.

Needs the MotionBenchMaker data (`make bench-data`, or LEGIBLE_MBM_DIR); without it the
script says so and exits cleanly.

    python examples/panda_mbm_scene.py [--scenario table_pick_panda] [--index 1]
"""

import argparse
import os
import sys

import legible as lg
from legible.cli import mbm_dir


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="table_pick_panda")
    ap.add_argument("--index", type=int, default=1)
    args = ap.parse_args()
    root = mbm_dir()
    folder = os.path.join(root, "panda") if root else ""
    if not os.path.isfile(os.path.join(folder, "panda.urdf")):
        print("MotionBenchMaker data not found: run `make bench-data` first (or set LEGIBLE_MBM_DIR); nothing to do")
        return 0
    # The SRDF's planning group gives the chain; its disabled pairs the self-collision filter.
    robot = lg.Robot.from_urdf(os.path.join(folder, "panda.urdf"), srdf=os.path.join(folder, "panda.srdf"),
                               group="panda_arm", package_dirs=[folder])
    problem = os.path.join(folder, "problems", args.scenario)
    scene = lg.io.load_moveit_scene(os.path.join(problem, f"scene{args.index:04d}.yaml"))
    request = lg.io.load_request(os.path.join(problem, f"request{args.index:04d}.yaml"), robot=robot)
    start, goal = request.start, request.goal   # a joint goal, or a GoalRegion for pose goals
    print(f"{robot}\n{scene}")
    rrt = lg.plan_functional(robot, scene, start, goal, time_limit=2.0, seed=0)
    print(f"RRT-Connect: {rrt.status}, success={rrt.success}, path {rrt.path_length:.2f} rad")
    smooth = lg.chomp(robot, scene, start, goal, n_waypoints=100, init=rrt.trajectory if rrt.success else None)
    print(f"CHOMP:       {smooth.status}, success={smooth.success}, path {smooth.path_length:.2f} rad")
    best = smooth if smooth.success else rrt
    if best.success:
        timed = lg.timing.time_parameterize(best, robot)
        print(f"executable in {timed.duration:.2f} s under the Panda's URDF velocity limits")
    return 0


if __name__ == "__main__":
    sys.exit(main())
