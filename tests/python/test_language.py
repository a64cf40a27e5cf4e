"""Legible referring expressions (thesis §8.5): the speaker's predictable expression is the
shortest true one; the legible one adds the words that best separate the target, exactly when
the shortest is ambiguous."""

import numpy as np
import pytest

import legible as lg
from legible import language as ll


def room(legs):
    """A couch, a chair, a lamp on the floor (z = 0) and table legs given as (name, colour,
    position, lying on the couch?)."""
    s = lg.Scene()
    s.add_box(size=(0.8, 2.0, 0.4), position=(2.0, 0.0, 0.2), name="couch")
    s.add_box(size=(0.5, 0.5, 0.9), position=(1.2, 1.5, 0.45), name="chair")
    s.add_cylinder(0.15, 1.5, position=(1.0, -1.6, 0.75), name="lamp")
    attrs = {"couch": dict(category="couch", colour="red"), "chair": dict(category="chair", colour="brown"),
             "lamp": dict(category="lamp", colour="white")}
    for name, colour, (x, y), on_couch in legs:
        z = 0.4 + 0.03 if on_couch else 0.03
        s.add_box(size=(0.6, 0.06, 0.06), position=(x, y, z), name=name)
        attrs[name] = dict(category="table leg", colour=colour)
    return s, attrs


def test_one_table_leg_is_the_table_leg():
    s, attrs = room([("leg", "white", (0.6, 0.2), False)])
    d = ll.describe(s, "leg", attrs)
    assert d["text"] == "the table leg"
    assert d["predictable"] == d["legible"] == "the table leg"
    assert d["p_target"] > 0.9


def test_colour_separates_two_table_legs():
    s, attrs = room([("white_leg", "white", (0.6, 0.2), False), ("black_leg", "black", (0.6, -0.6), False)])
    d = ll.describe(s, "white_leg", attrs)
    assert d["predictable"] == "the table leg"
    assert d["legible"] == "the white table leg"
    assert d["p_target_predictable"] < 0.55 < 0.9 < d["p_target_legible"]


def test_relation_separates_when_colours_are_equal():
    # Same colour: only geometry separates the leg on the couch from the one on the floor.
    s, attrs = room([("couch_leg", "black", (2.0, 0.3), True), ("floor_leg", "black", (0.5, -0.4), False)])
    d = ll.describe(s, "couch_leg", attrs)
    assert d["legible"] == "the table leg on the couch"
    assert d["p_target_legible"] > 0.9
    scene = ll.LanguageScene.from_scene(s, attrs)
    i_couch, i_leg, i_floor = scene.index("couch"), scene.index("couch_leg"), scene.index("floor_leg")
    assert scene.relation("on", i_leg, i_couch) > 0.9 > 0.1 > scene.relation("on", i_floor, i_couch)


def test_relations_follow_the_geometry():
    ents = [ll.Entity("a", "cup", "red", (1.0, 0.5, 0.0), (0.05, 0.05, 0.05)),
            ll.Entity("b", "cup", "red", (1.0, -0.5, 0.0), (0.05, 0.05, 0.05)),
            ll.Entity("c", "box", "blue", (1.0, 0.0, 0.0), (0.05, 0.05, 0.05)),
            ll.Entity("d", "box", "blue", (1.4, 0.0, 0.0), (0.05, 0.05, 0.05))]
    sc = ll.LanguageScene(ents)
    a, b, c, d = range(4)
    assert sc.relation("left of", a, c) > 0.9 and sc.relation("right of", a, c) < 0.1
    assert sc.relation("right of", b, c) > 0.9
    assert sc.relation("in front of", c, d) > 0.9 and sc.relation("behind", d, c) > 0.9
    assert sc.relation("between", c, a, b) > 0.9 and sc.relation("between", d, a, b) < 0.1
    assert sc.relation("near", c, d) > sc.relation("near", a, b)
    # The listener reads "the box between the cups" as c.
    x = ll.Expression("box", relation="between", landmarks=(ll.NounPhrase("cup"), ll.NounPhrase("cup")))
    assert ll.listener(sc, x)[c] > 0.9
    with pytest.raises(lg.InvalidArgumentError, match="relation"):
        sc.relation("above", a, b)


def random_scene(rng, n):
    cats = ["cup", "bottle", "bowl", "box"]
    cols = ["red", "green", "blue", "white"]
    ents = []
    for k in range(n):
        size = rng.uniform(0.03, 0.08)
        ents.append(ll.Entity(f"o{k}", str(rng.choice(cats)), str(rng.choice(cols)),
                              (rng.uniform(0.3, 1.2), rng.uniform(-0.6, 0.6), size), (size, size, size)))
    return ll.LanguageScene(ents)


def test_predictable_and_legible_differ_exactly_when_the_shortest_is_ambiguous():
    rng = np.random.default_rng(0)
    ambiguous_seen = unique_seen = 0
    for _ in range(25):
        sc = random_scene(rng, int(rng.integers(3, 7)))
        t = int(rng.integers(len(sc.entities)))
        d = ll.describe(sc, t)
        mates = sum(e.category == sc.entities[t].category for e in sc.entities)
        assert d["predictable"] == f"the {sc.entities[t].category}"  # the shortest true expression
        ambiguous = mates > 1
        assert (d["legible"] != d["predictable"]) == ambiguous, (d, mates)
        assert d["p_target_legible"] >= d["p_target_predictable"] - 1e-12
        ambiguous_seen += ambiguous
        unique_seen += not ambiguous
    assert ambiguous_seen >= 5 and unique_seen >= 5


def test_speaker_and_listener_are_normalised_and_the_factors_tunable():
    s, attrs = room([("white_leg", "white", (0.6, 0.2), False), ("black_leg", "black", (0.6, -0.6), False)])
    sc = ll.LanguageScene.from_scene(s, attrs)
    exprs, p = ll.speaker(sc, "white_leg")
    assert p.sum() == pytest.approx(1.0) and np.all(p >= 0)
    q = ll.listener(sc, exprs[0])
    assert q.sum() == pytest.approx(1.0)
    # A huge length penalty makes the legible speaker as terse as the predictable one.
    terse = ll.LanguageScene.from_scene(s, attrs, ll.GroundingModel(length_penalty=10.0))
    assert ll.describe(terse, "white_leg")["legible"] == "the table leg"
    with pytest.raises(lg.InvalidArgumentError, match="match"):
        ll.GroundingModel(match=0.0)
    with pytest.raises(lg.InvalidArgumentError, match="target"):
        ll.describe(sc, "sofa")
    with pytest.raises(lg.InvalidArgumentError, match="attributes"):
        ll.describe(s, "white_leg")


def test_size_and_direction_words_separate_when_they_are_what_differs():
    ents = [ll.Entity("big", "cup", "red", (0.6, 0.0, 0.1), (0.1, 0.1, 0.1)),
            ll.Entity("small", "cup", "red", (0.6, 0.4, 0.03), (0.03, 0.03, 0.03)),
            ll.Entity("plate", "plate", "white", (0.9, -0.4, 0.01), (0.1, 0.1, 0.01))]
    sc = ll.LanguageScene(ents)
    assert ll.describe(sc, "big")["legible"] == "the big cup"
    assert ll.describe(sc, "small")["legible"] == "the small cup"
    assert ll.describe(sc, "plate")["legible"] == "the plate"
    # Three equal red cups in a row away from the observer: only depth separates the nearest
    # (the middle one is in front of the far one too, so the listener is not certain).
    row = [ll.Entity(f"c{k}", "cup", "red", (0.5 + 0.3 * k, 0.0, 0.05), (0.05,) * 3) for k in range(3)]
    d = ll.describe(ll.LanguageScene(row), "c0")
    assert d["legible"] == "the cup in front of the cup"
    assert d["p_target_predictable"] == pytest.approx(1 / 3)
    assert d["p_target_legible"] > 0.6
