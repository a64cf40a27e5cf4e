"""The thesis-sized grasp-in-clutter suite (scenes.grasp_in_clutter_hard) and suite_difficulty."""

import numpy as np
import pytest

import legible as lg
from legible import scenes


@pytest.fixture(scope="module")
def test_split():
    return scenes.grasp_in_clutter_hard("test")


def test_sizes_match_the_thesis(test_split):
    assert len(test_split) == 170
    assert len(scenes.grasp_in_clutter_hard("train")) == 90
    assert len({p.name for p in test_split}) == 170


def test_deterministic_by_seed():
    a = scenes.grasp_in_clutter_hard("test", n_problems=6)
    b = scenes.grasp_in_clutter_hard("test", n_problems=6)
    c = scenes.grasp_in_clutter_hard("test", n_problems=6, seed=1)
    for p, q in zip(a, b):
        np.testing.assert_array_equal(p.start, q.start)
        np.testing.assert_array_equal(p.goal, q.goal)
        assert p.features == q.features
    assert any(p.features["target"] != q.features["target"] for p, q in zip(a, c))


def test_splits_share_no_start():
    train = {p.features["start"] for p in scenes.grasp_in_clutter_hard("train")}
    test = {p.features["start"] for p in scenes.grasp_in_clutter_hard("test", n_problems=20)}
    assert train and test and not train & test


def test_start_and_goal_are_collision_free_and_cluttered(test_split):
    for p in test_split[::5]:
        checker = lg.CollisionChecker(p.robot, p.scene)
        assert not checker.in_collision(p.start), p.name
        assert not checker.in_collision(p.goal), p.name
        assert p.features["n_clutter"] >= 4, p.name
        assert p.features["target"][0] >= 0.85, p.name  # at the back of the table


def test_harder_than_the_round_one_suite(test_split):
    hard = scenes.suite_difficulty(test_split[:32], n_waypoints=30)
    easy = scenes.suite_difficulty(scenes.grasp_in_clutter(split="test"), n_waypoints=30)
    assert hard["fraction_colliding"] > easy["fraction_colliding"]
    assert hard["fraction_colliding"] >= 0.9
    assert hard["waypoints_in_collision_median"] > easy["waypoints_in_collision_median"]


def test_difficulty_of_known_cases():
    robot = lg.PointRobot(2)
    free = scenes.Problem(robot=robot, scene=lg.Scene(), start=np.array([-1.0, 0.0]),
                          goal=np.array([1.0, 0.0]), name="free")
    wall_scene = lg.Scene()
    wall_scene.add_box(size=(0.2, 1.0, 1.0), position=(0.0, 0.0, 0.0))
    wall = scenes.Problem(robot=robot, scene=wall_scene, start=np.array([-1.0, 0.0]),
                          goal=np.array([1.0, 0.0]), name="wall")
    d = scenes.suite_difficulty([free, wall], n_waypoints=21)
    assert d["collides"] == [False, True]
    assert d["depth"][0] == 0.0 and d["depth"][1] > 0.05
    assert 0.0 < d["waypoints_in_collision"][1] < 0.5
    assert d["fraction_colliding"] == 0.5


def test_bad_arguments():
    with pytest.raises(ValueError, match="split"):
        scenes.grasp_in_clutter_hard("all")
    with pytest.raises(ValueError, match="n_problems"):
        scenes.grasp_in_clutter_hard("test", n_problems=-1)
    with pytest.raises(ValueError, match="n_waypoints"):
        scenes.suite_difficulty([], n_waypoints=1)
