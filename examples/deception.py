"""Deceptive motion (thesis §8.2): the robot reaches for one goal while making the observer
believe it reaches for the other (Eq. 8.1, the "decoy" strategy), compared with legible
motion to the same goal. P(actual goal | snippet) stays low for most of the deceptive motion.

    python examples/deception.py
"""

import numpy as np

import legible as lg


def main() -> None:
    robot = lg.PointRobot(2)
    goals = np.array([[0.4, 1.0], [-0.4, 1.0]])
    observer = lg.Observer(goals)
    predictable = lg.plan_predictable(robot, [0.0, 0.0], goals, 0)
    beta = 2.0 * predictable.scores["cost"]
    legible = lg.plan_legible(robot, [0.0, 0.0], goals, 0, trust_region=beta)
    deceptive = lg.plan_deceptive(robot, [0.0, 0.0], goals, 0, strategy="decoy", decoy_index=1, trust_region=beta)
    for name, res in (("predictable", predictable), ("legible", legible), ("deceptive", deceptive)):
        p = observer.goal_probabilities(res.trajectory)[:, 0]
        print(f"{name:12s} {res.status:24s} mean P(actual goal) {p.mean():.3f}, at t=0.5 {p[len(p) // 2]:.3f}, "
              f"final {p[-1]:.3f}")


if __name__ == "__main__":
    main()
