"""A trajectory norm (lg.norms) as CHOMP's metric: plan() takes the norm's block over the free
rows (TrajectoryNorm.metric), the same Metric the constructors give, so the solve is the same
bit for bit; a goal set takes the free-end block; joint-coupled norms and norms for another N
are rejected naming ``metric``."""

import numpy as np
import pytest

import legible as lg


def _sphere_scene():
    s = lg.Scene()
    s.add_sphere(0.15, (0.5, 0.03, 0.0))
    return s


def test_a_norm_is_the_same_solve_as_its_metric():
    robot = lg.PointRobot(2)
    n = 20
    runs = [lg.chomp(robot, _sphere_scene(), [0, 0], [1, 0], n_waypoints=n, metric=m, max_iterations=40)
            for m in (lg.Metric.jerk(n - 2), lg.norms.jerk(), lg._core.TrajectoryNorm.jerk(n))]
    assert runs[0].iterations > 0
    for r in runs[1:]:
        assert r.iterations == runs[0].iterations
        assert np.array_equal(r.trajectory, runs[0].trajectory)


def test_the_problem_keeps_the_norm_compiled_for_its_n():
    robot = lg.PointRobot(2)
    init = lg.straight_line([0, 0], [1, 1], 15)
    problem = lg.TrajectoryProblem(robot, start=[0, 0], goal=[1, 1], initial=init, metric=lg.norms.acceleration())
    assert problem.metric is None
    assert problem.norm.n_waypoints == 15  # from the initial trajectory, not n_waypoints=100
    m = problem.norm.metric()
    assert m.differencing_rows == lg.Metric.acceleration(13).differencing_rows
    assert np.array_equal(m.bands, lg.Metric.acceleration(13).bands)


def test_a_goal_set_uses_the_free_end_block():
    # Goal manifold x + y = 2 (a free last waypoint): the norm's block must be the free-end
    # Metric over waypoints 1..N-1, so the two solves agree bit for bit.
    robot = lg.PointRobot(2)
    goal_set = lg.ConfigurationGoalConstraint.linear([[1.0, 1.0]], [2.0])
    n = 12
    runs = [lg.chomp(robot, None, [0, 0], [2, 0], n_waypoints=n, goal_set=goal_set, metric=m, eta=1.0,
                     max_iterations=300)
            for m in (lg.Metric.velocity(n - 1, free_end=True), lg.norms.velocity())]
    assert runs[0].iterations > 0
    assert runs[1].iterations == runs[0].iterations
    assert np.array_equal(runs[1].trajectory, runs[0].trajectory)
    assert runs[1].trajectory[-1].sum() == pytest.approx(2.0, abs=1e-6)
    # The fixed-end block would be a different (smaller) metric: the free-end one was used.
    assert lg.norms.velocity().build(n).metric(free_end=True).size == n - 1


def test_a_user_norm_in_the_free_translation_domain_plans():
    # A learned-style norm over waypoints 1..N-1 (free translations): its block over the free
    # rows is a banded Metric without K; CHOMP runs with it and keeps the endpoints.
    n = 14
    user = lg.norms.jerk(free_translations=True).matrix(n) + np.eye(n - 1)
    norm = lg.norms.custom(user, free_translations=True)
    m = norm.build(n).metric()
    assert m.differencing_rows == 0
    assert np.allclose(m.dense(), user[: n - 2, : n - 2], rtol=0, atol=0)
    res = lg.chomp(lg.PointRobot(2), _sphere_scene(), [0, 0], [1, 0], n_waypoints=n, metric=norm,
                   max_iterations=40)
    assert res.iterations > 0
    assert np.array_equal(res.trajectory[0], [0, 0]) and np.array_equal(res.trajectory[-1], [1, 0])


def test_bad_norms_raise_naming_metric():
    robot = lg.PointRobot(2)
    coupled = lg.norms.coupled(joint_coupling=[[2.0, 0.5], [0.5, 1.0]])
    with pytest.raises(lg.InvalidArgumentError, match="metric.*joint-coupled"):
        lg.chomp(robot, None, [0, 0], [1, 0], n_waypoints=10, metric=coupled)
    with pytest.raises(lg.InvalidArgumentError, match="metric.*12 waypoints"):
        lg.chomp(robot, None, [0, 0], [1, 0], n_waypoints=12, metric=lg._core.TrajectoryNorm.jerk(13))
    fixed = lg.norms.custom(lg.norms.velocity().matrix(10) + np.eye(10))  # tied to N = 10
    with pytest.raises(ValueError, match="metric"):
        lg.chomp(robot, None, [0, 0], [1, 0], n_waypoints=12, metric=fixed)
    wrong_dof = lg.norms.coupled(joint_coupling=np.eye(3))
    with pytest.raises(lg.InvalidArgumentError, match="metric"):
        lg.TrajectoryProblem(robot, start=[0, 0], goal=[1, 0], n_waypoints=10, metric=wrong_dof)
    problem = lg.TrajectoryProblem(robot, start=[0, 0], goal=[1, 0], n_waypoints=10, metric=lg.norms.jerk())
    problem.metric = lg.Metric.jerk(8)
    with pytest.raises(lg.InvalidArgumentError, match="at most one of metric"):
        lg.plan(problem)
