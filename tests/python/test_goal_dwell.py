"""Goal Set CHOMP's resting end (ChompOptions.goal_dwell, obstacle_cost.hpp). Eq. 4.2 weighs
the last waypoint by half its last segment, so a free end can slide along its goal set into
collision while the objective barely notices. On hard-suite problems where that happened
(found by benchmarks/bench_chomp_vs_rrt.py --goal-set-only, goal_set_hard.md), the thesis's
weighting (goal_dwell=0) ends in collision and the default dwell ends collision-free on the
grasp circle."""

import numpy as np
import pytest

import legible as lg
from legible.learning.situations import GRASP_RADIUS

# The CHOMP settings of the Goal Set benchmark (bench_chomp.py's tuning).
PARAMS = dict(eta=5.0, obstacle_weight=20.0, epsilon=0.05, time_limit_s=5.0)


def _grasp_problem(name):
    p = next(q for q in lg.scenes.grasp_in_clutter_hard(split="test") if q.name == name)
    bottle = np.asarray(p.scene.object("bottle")["pose"])[:3, 3]
    region = lg.grasp_circle(bottle, GRASP_RADIUS, approach=(bottle[0], bottle[1], 0.0))
    goal = lg.GoalRegionConstraint(p.robot, region).choose_configuration(p.start, p.scene)
    assert goal is not None
    return p, region, np.asarray(goal)


@pytest.mark.parametrize("name", ["hard-test-041", "hard-test-098"])
def test_the_dwell_keeps_a_sliding_goal_out_of_collision(name):
    p, region, goal = _grasp_problem(name)
    checker = lg.CollisionChecker(p.robot, p.scene)
    runs = {}
    for dwell in (0.0, lg.ChompOptions().goal_dwell):
        options = lg.ChompOptions(**PARAMS, goal_dwell=dwell)
        runs[dwell] = lg.chomp(p.robot, p.scene, p.start, goal, n_waypoints=100, options=options,
                               goal_set=region)
    thesis, default = runs[0.0], runs[lg.ChompOptions().goal_dwell]
    assert not thesis.success and checker.in_collision(thesis.trajectory[-1])
    assert default.success, default.message
    assert not checker.in_collision(default.trajectory[-1])
    assert region.contains(p.robot.fk(default.trajectory[-1]), 1e-4)
    assert 0.0 <= default.scores["obstacle_goal_dwell"] <= default.scores["obstacle"]
    assert "obstacle_goal_dwell" not in thesis.scores


def test_the_dwell_does_not_touch_a_fixed_goal():
    p, _, goal = _grasp_problem("hard-test-041")
    a = lg.chomp(p.robot, p.scene, p.start, goal, n_waypoints=100, options=lg.ChompOptions(**PARAMS, goal_dwell=0.0))
    b = lg.chomp(p.robot, p.scene, p.start, goal, n_waypoints=100, options=lg.ChompOptions(**PARAMS, goal_dwell=2.0))
    np.testing.assert_array_equal(a.trajectory, b.trajectory)
    assert "obstacle_goal_dwell" not in b.scores


def test_a_negative_or_infinite_dwell_is_refused_naming_it():
    p, region, goal = _grasp_problem("hard-test-041")
    for bad in (-0.1, np.inf):
        with pytest.raises(ValueError, match="goal_dwell"):
            lg.chomp(p.robot, p.scene, p.start, goal, n_waypoints=20,
                     options=lg.ChompOptions(goal_dwell=bad), goal_set=region)
