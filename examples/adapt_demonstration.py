"""Adapting a demonstration to new endpoints (thesis §5.2, Eq. 5.1): a person shows the
robot one motion; for a new start and goal the robot keeps its shape by minimising the
Hilbert-norm distance to the demonstration, exactly as a DMP does under the velocity norm
(Theorem 1), or under another norm for a different notion of "similar".

    python examples/adapt_demonstration.py
"""

import numpy as np

import legible as lg


def main() -> None:
    t = np.linspace(0.0, 1.0, 100)
    # A 2-D demonstration: a reach that lifts over something in the middle.
    demo = np.column_stack([t, 0.3 * np.sin(np.pi * t)])
    start, goal = np.array([0.2, -0.1]), np.array([1.4, 0.4])
    for name, norm in (("velocity norm (DMP)", None), ("acceleration norm", lg.norms.acceleration())):
        adapted = lg.adapt(demo, start, goal, norm=norm)
        lift = adapted[:, 1] - np.linspace(start[1], goal[1], len(t))
        print(f"{name:22s} endpoints {adapted[0].round(3).tolist()} -> {adapted[-1].round(3).tolist()}, "
              f"keeps a lift of {lift.max():.3f} (demo 0.300)")


if __name__ == "__main__":
    main()
