"""lg.sequences: legible visits of several goals in a chosen order (thesis Ch. 9)."""
import numpy as np
import pytest

import legible as lg
from legible import sequences as sq

# A lone goal A on the left and two goals B, C on the right, nearly on one ray from A. Greedy
# takes A first (its segment is the most legible from S), which leaves B and C aligned as seen
# from A; visiting C first and then A separates the rest. Enumeration of all 6 orders proves it.
TRAP = np.array([[-1.0, 0.0], [1.0, 0.2], [1.6, 0.4]])


def test_greedy_order_is_worse_on_the_constructed_case():
    robot = lg.PointRobot(2)
    table = sq.SegmentTable(robot, TRAP)
    plans = {m: sq.plan_sequence(robot, [0, 0], TRAP, method=m, table=table) for m in sq.METHODS}
    g, b, o = plans["greedy"], plans["best_order"], plans["optimal"]
    assert g.order[0] == 0 and b.order[0] != 0
    assert b.legibility > g.legibility + 0.02
    assert o.legibility >= b.legibility - 1e-12  # the uniform allocation is a candidate
    for p in plans.values():
        assert sorted(p.order) == [0, 1, 2] and not p.fallbacks
        assert np.isnan(p.segment_legibility[-1]) and len(p.segments) == 3
        np.testing.assert_allclose(p.legibility, np.mean(p.segment_legibility[:2]))
        # each segment starts where the last ended and ends at its goal
        np.testing.assert_allclose(p.trajectories[0][0], [0, 0])
        for k in range(1, 3):
            np.testing.assert_allclose(p.trajectories[k][0], p.trajectories[k - 1][-1])
        for k, gi in enumerate(p.order):
            np.testing.assert_allclose(p.trajectories[k][-1], TRAP[gi], atol=1e-9)
    # the budget: sum rho_k C_pred,k <= rho_u sum C_pred,k
    c = np.array([s.predictable_cost for s in o.segments[:-1]])
    assert np.dot(o.levels[:-1], c) <= 0.5 * c.sum() * (1 + 1e-9)
    for s, rho in zip(o.segments[:-1], o.levels[:-1]):
        assert s.cost <= (1 + rho) * s.predictable_cost * (1 + 1e-6)


def test_segment_legibility_is_the_observers_over_remaining_goals():
    robot = lg.PointRobot(2)
    p = sq.plan_sequence(robot, [0, 0], TRAP, method="greedy")
    rem = [k for k in range(3) if k != p.order[0]]
    obs = lg.Observer(TRAP[rem])
    np.testing.assert_allclose(p.segment_legibility[1], obs.legibility(p.trajectories[1], rem.index(p.order[1])))


def test_sequence_in_a_scene_is_collision_free():
    # The box sits where the free greedy plan's exaggerated A -> C segment passes.
    robot = lg.PointRobot(2, radius=0.05)
    scene = lg.Scene()
    scene.add_box(size=(0.3, 0.4, 1.0), position=(1.2, 0.7, 0.0))
    checker = lg.CollisionChecker(robot, scene)
    free = sq.plan_sequence(robot, [0, 0], TRAP, method="greedy")
    assert any(checker.in_collision(q) for xi in free.trajectories for q in xi)
    p = sq.plan_sequence(robot, [0, 0], TRAP, method="greedy", scene=scene)
    assert not p.fallbacks
    for xi in p.trajectories:
        assert not any(checker.in_collision(q) for q in xi)


def test_wam_end_effector_sequence():
    robot = lg.robots.wam7()
    q0 = np.zeros(7)
    q0[1], q0[3] = 0.5, 1.5
    p0 = robot.fk(q0)[:3, 3]
    goals = p0 + np.array([[0.0, 0.3, -0.1], [0.1, -0.05, -0.1], [0.15, -0.2, -0.1]])
    table = sq.SegmentTable(robot, goals, space="end_effector")
    g = sq.plan_sequence(robot, q0, goals, method="greedy", space="end_effector", table=table)
    b = sq.plan_sequence(robot, q0, goals, method="best_order", space="end_effector", table=table)
    assert b.legibility >= g.legibility - 1e-12
    for k, gi in enumerate(b.order):
        assert np.linalg.norm(robot.fk(b.trajectories[k][-1])[:3, 3] - goals[gi]) < 1e-4
        assert b.trajectories[k].shape == (30, 7)


def test_bad_input():
    robot = lg.PointRobot(2)
    with pytest.raises(lg.InvalidArgumentError, match="method"):
        sq.plan_sequence(robot, [0, 0], TRAP, method="tsp")
    with pytest.raises(lg.InvalidArgumentError, match="goals"):
        sq.plan_sequence(robot, [0, 0], TRAP[:1])
    with pytest.raises(lg.InvalidArgumentError, match="at most"):
        sq.plan_sequence(robot, [0, 0], np.random.default_rng(0).uniform(size=(6, 2)), method="optimal")
    with pytest.raises(lg.InvalidArgumentError, match="trust_ratio"):
        sq.plan_sequence(robot, [0, 0], TRAP, trust_ratio=0.5)
    with pytest.raises(lg.InvalidArgumentError, match="levels"):
        sq.plan_sequence(robot, [0, 0], TRAP, levels=[-1.0])
    with pytest.raises(lg.InvalidArgumentError, match="table"):
        sq.plan_sequence(robot, [0, 0], TRAP, table=sq.SegmentTable(robot, TRAP[:2]))
