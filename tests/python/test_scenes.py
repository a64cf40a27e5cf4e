"""legible.scenes: the seeded problem suite of thesis §4.1.4 (grasp in clutter, Fig. 4.5),
the two-basin toy world of Fig. 4.15 and the microwave in a corner of Fig. 4.7."""

import numpy as np
import pytest

import legible as lg


@pytest.fixture(scope="module")
def suite():
    return lg.scenes.grasp_in_clutter()


def test_grasp_suite_is_reproducible(suite):
    again = lg.scenes.grasp_in_clutter()
    assert [p.name for p in suite] == [p.name for p in again]
    for a, b in zip(suite, again):
        assert np.array_equal(a.start, b.start) and np.array_equal(a.goal, b.goal)
        assert a.scene.objects.__repr__() == b.scene.objects.__repr__()


def test_split_shares_no_feature(suite):
    train = [p for p in suite if p.split == "train"]
    test = [p for p in suite if p.split == "test"]
    assert len(train) > len(test) > 0
    for key in ("start", "target", "layout"):
        assert not {p.features[key] for p in train} & {p.features[key] for p in test}, key
    # Also geometrically: no test start or goal configuration appears in training.
    train_starts = {tuple(np.round(p.start, 9)) for p in train}
    assert not any(tuple(np.round(p.start, 9)) in train_starts for p in test)


def test_clutter_levels_and_collision_free_endpoints(suite):
    counts = {}
    for p in suite:
        counts.setdefault(p.features["clutter"], []).append(p.features["n_clutter"])
        checker = lg.CollisionChecker(p.robot, p.scene)
        assert not checker.in_collision(p.start) and not checker.in_collision(p.goal), p.name
        assert "table" in p.scene and "bottle" in p.scene
        assert len(p.scene) == 2 + p.features["n_clutter"]
    assert max(counts["none"]) == 0
    assert np.mean(counts["low"]) < np.mean(counts["medium"]) < np.mean(counts["high"])


def test_goals_are_pregrasp_poses_near_the_bottle(suite):
    for p in suite[::7]:
        bottle = p.scene.object("bottle")["pose"][:3, 3]
        hand = p.robot.fk(p.goal)[:3, 3]
        assert np.linalg.norm(hand - bottle) == pytest.approx(0.12, abs=1e-3)


def test_many_straight_lines_collide(suite):
    # The suite must exercise obstacle avoidance, not only free straight lines.
    blocked = 0
    for p in suite:
        checker = lg.CollisionChecker(p.robot, p.scene)
        blocked += any(checker.in_collision(q) for q in lg.straight_line(p.start, p.goal, 50))
    assert blocked >= len(suite) // 3


def test_bad_arguments():
    with pytest.raises(ValueError):
        lg.scenes.grasp_in_clutter(split="validation")
    with pytest.raises(ValueError):
        lg.scenes.grasp_in_clutter(levels=("extreme",))


def test_two_basins_world():
    problem, inits = lg.scenes.two_basins(n_waypoints=30)
    assert set(inits) == {"left", "right"}
    assert inits["left"].shape == (30, 2)
    assert inits["left"][15, 1] > 0 > inits["right"][15, 1]
    assert len(problem.scene) == 1


def test_microwave_has_eight_collision_free_pairs():
    problems = lg.scenes.microwave_in_corner()
    assert len(problems) == 8
    for p in problems:
        checker = lg.CollisionChecker(p.robot, p.scene)
        assert not checker.in_collision(p.start) and not checker.in_collision(p.goal)
