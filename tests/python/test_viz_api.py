"""legible.viz without a browser: arguments, timed trajectories, the time slider's effect."""

import numpy as np
import pytest

import legible as lg

pytest.importorskip("viser")
from legible import timing, viz  # noqa: E402


def test_show_checks_its_arguments():
    robot = lg.PointRobot(2)
    with pytest.raises(lg.InvalidArgumentError, match="at least one"):
        viz.show(robot, None)
    with pytest.raises(lg.InvalidArgumentError, match=r"shape \(N, 2\)"):
        viz.show(robot, None, np.zeros((5, 3)))
    with pytest.raises(lg.InvalidArgumentError, match="labels"):
        viz.show(robot, None, np.zeros((5, 2)), labels=["a", "b"])
    with pytest.raises(lg.InvalidArgumentError, match="goals"):
        viz.show(robot, None, np.zeros((5, 2)), observer=lg.Observer(np.eye(2)))


def test_timed_trajectory_plays_in_seconds_and_the_slider_moves_the_robot():
    robot = lg.PlanarArm([0.5, 0.4, 0.3])
    xi = lg.straight_line([0.0, 0.3, -0.2], [1.0, -0.5, 0.8], 50)
    timed = timing.time_parameterize(xi, robot)
    goals = np.array([robot.fk(xi[-1])[:3, 3], robot.fk(-xi[-1])[:3, 3]])
    observer = lg.Observer(goals, space="end_effector", robot=robot)
    with viz.show(robot, None, {"planned": xi, "timed": timed}, goals=goals, observer=observer) as viewer:
        assert viewer.url.startswith("http://127.0.0.1:") and viewer.duration == pytest.approx(timed.duration)
        assert viewer.slider.max == pytest.approx(timed.duration)
        # Link frames are children of each trajectory's group frame (offset side by side).
        tip = viewer._frames[1][list(robot.link_names).index("tip")]
        viewer.set_time(0.0)
        start = np.array(tip.position)
        viewer.set_time(timed.duration)
        np.testing.assert_allclose(np.array(tip.position), robot.fk(xi[-1])[:3, 3], atol=1e-6)
        assert np.linalg.norm(np.array(tip.position) - start) > 0.1
        p_end = viewer.probabilities[1][-1]
        assert p_end[0] > 0.99   # at the end the observer is sure of the goal reached
        assert "G0: 1.00" in viewer.readout.content
