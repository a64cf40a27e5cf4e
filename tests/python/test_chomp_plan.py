"""lg.TrajectoryProblem / lg.plan (legible/chomp/plan.hpp): one problem, one pipeline.

lg.chomp is a facade over it (same bits), C_W (Eq. 5.20) works with goal sets and
constraints, the SDF build counts inside the time budget, and a Python subclass of lg.Cost is
a term of the objective (its gradient checked by central differences, the optimum by
stationarity of the total U)."""

import time

import numpy as np
import pytest

import legible as lg


def _sphere_scene():
    s = lg.Scene()
    s.add_sphere(0.15, (0.5, 0.02, 0.0))
    return s


def test_plan_is_what_chomp_runs():
    robot = lg.PointRobot(3)
    scene = _sphere_scene()
    a = lg.chomp(robot, scene, [0, 0, 0], [1, 0, 0], n_waypoints=25, max_iterations=60)
    problem = lg.TrajectoryProblem(robot, scene, start=[0, 0, 0], goal=[1, 0, 0], n_waypoints=25)
    b = lg.plan(problem, max_iterations=60)
    assert a.iterations == b.iterations > 0
    assert a.status == b.status
    assert np.array_equal(a.trajectory, b.trajectory)
    assert np.abs(b.trajectory - lg.straight_line([0, 0, 0], [1, 0, 0], 25)).max() > 1e-3


def test_problem_errors_name_the_argument():
    robot = lg.PointRobot(2)
    with pytest.raises(TypeError, match="robot"):
        lg.TrajectoryProblem(None)
    with pytest.raises(lg.InvalidArgumentError, match="n_waypoints"):
        lg.TrajectoryProblem(robot, start=[0, 0], goal=[1, 1], n_waypoints=2)
    with pytest.raises(lg.InvalidArgumentError, match="constraints"):
        lg.TrajectoryProblem(robot, start=[0, 0], goal=[1, 1], constraints=[object()])
    with pytest.raises(lg.InvalidArgumentError, match="costs"):
        lg.TrajectoryProblem(robot, start=[0, 0], goal=[1, 1], costs=[object()])
    with pytest.raises(lg.InvalidArgumentError, match="goal is required"):
        lg.plan(lg.TrajectoryProblem(robot, start=[0, 0]))
    with pytest.raises(TypeError, match="problem"):
        lg.plan("not a problem")


@pytest.mark.parametrize("projection", ["kkt", "goal_set"])
def test_joint_weights_with_a_goal_set(projection):
    # Goal manifold x + y = 2: with C_W = diag(1, 3) the weighted optimum ends at (1.5, 0.5)
    # (Eq. 5.20), the unweighted one at (1, 1).
    robot = lg.PointRobot(2)
    goal_set = lg.ConfigurationGoalConstraint.linear([[1.0, 1.0]], [2.0])
    for w, a in (([1.0, 3.0], 1.5), (None, 1.0)):
        res = lg.chomp(robot, None, [0, 0], [2, 0], n_waypoints=12, goal_set=goal_set, projection=projection,
                       metric=w, eta=1.0, max_iterations=3000, relative_tolerance=1e-7)
        assert res.status == "converged", res.message
        assert res.trajectory[-1] == pytest.approx([a, 2 - a], abs=1e-4)


def test_joint_weights_with_constraints():
    # An obstacle below the line pushes the path up against a wall y <= 0.1 on every free
    # waypoint (a LinearConstraint inequality, KKT with an active set): with C_W the wall
    # holds, the prior is the weighted smoothness 1/2 (N-1) sum_j w_j |d xi_j|^2 (Eq. 5.20),
    # and the weights change the path.
    robot = lg.PointRobot(2)
    scene = lg.Scene()
    scene.add_sphere(0.15, (0.5, -0.12, 0.0))
    n = 20
    G = np.zeros((n - 2, (n - 2) * 2))
    for i in range(n - 2):
        G[i, 2 * i + 1] = 1.0
    wall = lg.LinearConstraint(G, 0.1 * np.ones(n - 2), inequality=True)
    out = {}
    for w in ((1.0, 1.0), (1.0, 3.0)):
        res = lg.chomp(robot, scene, [0, 0], [1, 0], n_waypoints=n, constraints=[wall], metric=list(w),
                       obstacle_weight=100, max_iterations=400)
        assert res.success and res.constraint_violation <= 1e-6, res.message
        assert res.trajectory[:, 1].max() == pytest.approx(0.1, abs=1e-6)  # the wall is active
        d = np.diff(res.trajectory, axis=0)
        assert res.scores["smoothness"] == pytest.approx(0.5 * (n - 1) * float(np.sum(np.array(w) * d ** 2)))
        out[w] = res.trajectory
    assert np.abs(out[(1.0, 1.0)] - out[(1.0, 3.0)]).max() > 1e-4


def test_sdf_build_counts_inside_the_time_limit():
    rng = np.random.default_rng(0)
    scene = lg.Scene()
    for p in rng.uniform([-1.2, -1.2, 1.7], [1.2, 1.2, 2.3], size=(1500, 3)):
        scene.add_sphere(0.03, p)
    robot = lg.robots.wam7()
    start = np.zeros(7)
    start[3] = 1.5
    goal = np.array([0.5, 0.2, 0.0, 1.2, 0.0, 0.3, 0.0])
    limit = 0.05
    t0 = time.perf_counter()
    res = lg.chomp(robot, scene, start, goal, n_waypoints=20, time_limit_s=limit, sdf_resolution=0.01)
    assert time.perf_counter() - t0 < limit + 1.0
    assert res.status == "time_limit" and not res.success, res.message
    assert "signed distance field" in res.message
    # Observer planning builds it inside the predictable solve's budget too (a finer field,
    # so not the one the first call left building).
    t0 = time.perf_counter()
    res = lg.plan_predictable(robot, start, [goal], scene=scene, n_waypoints=20,
                              options=dict(time_limit_s=limit, sdf_resolution=0.009))
    assert time.perf_counter() - t0 < limit + 1.0
    assert res.status == "time_limit", res.message


class PullCost(lg.Cost):
    """k/2 sum_i |xi_i - p|^2 over the waypoints: a Python term."""

    name = "pull"

    def __init__(self, point, k):
        super().__init__()
        self.point, self.k = np.asarray(point, dtype=float), float(k)

    def value(self, xi):
        return 0.5 * self.k * float(np.sum((xi - self.point) ** 2))

    def value_and_gradient(self, xi):
        return self.value(xi), self.k * (xi - self.point)


def _fd_gradient(f, xi, h=1e-6):
    g = np.zeros_like(xi)
    for idx in np.ndindex(*xi.shape):
        e = np.zeros_like(xi)
        e[idx] = h
        g[idx] = (f(xi + e) - f(xi - e)) / (2 * h)
    return g


def test_python_cost_gradient_and_optimum():
    cost = PullCost([0.5, 0.4], 2.0)
    rng = np.random.default_rng(1)
    xi = rng.normal(size=(8, 2))
    v, g = cost.value_and_gradient(xi)
    assert v == pytest.approx(cost.value(xi))
    assert np.allclose(g, _fd_gradient(cost.value, xi), rtol=1e-6, atol=1e-8)
    assert cost.name == "pull"

    robot = lg.PointRobot(2)
    n = 15
    res = lg.chomp(robot, None, [0, 0], [1, 0], n_waypoints=n, costs=[(cost, 1.0)], eta=1.0,
                   max_iterations=2000, relative_tolerance=1e-8)
    assert res.status == "converged", res.message
    assert "pull" in res.cost_history and res.scores["pull"] == pytest.approx(cost.value(res.trajectory))

    # Stationarity of the total U = C + pull on the interior rows, by central differences of
    # the smoothness 1/2 (N-1) sum |xi_{i+1} - xi_i|^2 (the velocity metric of Eq. 4.7).
    def total(x):
        return 0.5 * (n - 1) * float(np.sum(np.diff(x, axis=0) ** 2)) + cost.value(x)

    line = lg.straight_line([0, 0], [1, 0], n)
    g_res = _fd_gradient(total, res.trajectory)[1:-1]
    g_line = _fd_gradient(total, line)[1:-1]
    assert np.abs(g_res).max() < 1e-4 * np.abs(g_line).max()
    # The same term through lg.plan, in a problem, gives the same bits.
    problem = lg.TrajectoryProblem(robot, start=[0, 0], goal=[1, 0], n_waypoints=n, costs=[(cost, 1.0)])
    res2 = lg.plan(problem, eta=1.0, max_iterations=2000, relative_tolerance=1e-8)
    assert np.array_equal(res2.trajectory, res.trajectory)


def test_python_cost_errors_surface_as_exceptions():
    class Bad(lg.Cost):
        name = "bad"

        def value(self, xi):
            return 0.0

        def value_and_gradient(self, xi):
            return 0.0, np.zeros((2, 2))  # wrong shape

    with pytest.raises(ValueError, match="bad gradient"):
        lg.chomp(lg.PointRobot(2), None, [0, 0], [1, 0], n_waypoints=10, costs=[(Bad(), 1.0)])
