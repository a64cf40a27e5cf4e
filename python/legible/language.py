"""Legible referring expressions (thesis §8.5, after Tellex et al.'s inverse semantics).

In language the trajectory becomes an utterance Lambda and the goal a grounding Gamma. The
speaker's predictability P(Lambda | Gamma) is proportional to the grounding model
P(phi | Lambda, Gamma), a product of one factor per word or phrase, normalised over the
expressions the speaker could say; the listener's legibility P(Gamma | Lambda) normalises the
same product over the groundings (objects) the listener could pick::

    P(Gamma | Lambda) = P(phi | Lambda, Gamma) / sum_Gamma' P(phi | Lambda, Gamma')

The legible expression maximises log P(target | Lambda) - length_penalty * words(Lambda); the
predictable one maximises P(Lambda | target), which the product makes the shortest true
description ("the product prevents adding unnecessary words").

Objects (``Entity``) carry typed attributes: ``category`` and ``colour`` given by the caller,
``size`` ("big"/"small") and the spatial relations computed from geometry (axis-aligned boxes
from a ``legible.Scene`` or given directly). Relations are read in the observer's frame: x
points away from the observer (``in front of`` = nearer the observer), y to the observer's left.

Grammar (one optional relation, whose landmarks are simple noun phrases)::

    EXPR := "the" [colour] [size] category [relation NP]      relation NP := "on" NP | "near" NP
          | "left of" NP | "right of" NP | "in front of" NP | "behind" NP | "between" NP "and" NP
    NP   := "the" [colour] category

Factors of P(phi | Lambda, Gamma) (all in ``GroundingModel``, tunable):

- category / colour word: ``match`` (0.99) when the word is the object's attribute, else
  ``mismatch`` (0.001);
- size word: logistic in the object's log-volume relative to the others of its category,
  sigma(+-size_slope * z) for "big"/"small" (0.5 when it has no category mates);
- relation: a score in [floor, 1] from geometry (below), times the landmark phrase, whose
  grounding the listener does not know: sum over landmarks l != Gamma of P(l | NP) rel(Gamma, l),
  with P(l | NP) the listener's own normalised reading of the noun phrase.

Relation scores (centres c, half-extents h of axis-aligned boxes; gaps between boxes g):
``on``: a's bottom within ``on_tolerance`` of b's top and a's centre over b's top face;
``near``: exp(-(g / near_distance)^2); ``left of``/``right of``: sigma(+-(c_a - c_b)_y /
direction_scale), ``in front of``/``behind``: sigma(-+(c_a - c_b)_x / direction_scale); ``between``: a's
centre projects inside the segment b-c (logistic at both ends) and lies within
``between_width`` of it.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from typing import Optional, Sequence

import numpy as np
from scipy.special import softmax

from . import _core

__all__ = ["Entity", "GroundingModel", "Expression", "NounPhrase", "LanguageScene", "RELATIONS", "describe",
           "candidate_expressions", "listener", "speaker"]

RELATIONS = ("on", "near", "left of", "right of", "in front of", "behind", "between")


@dataclasses.dataclass(frozen=True)
class Entity:
    """An object a listener can pick: its name, category, colour (or None) and axis-aligned box."""

    name: str
    category: str
    colour: Optional[str]
    center: tuple
    half_extent: tuple

    def box(self):
        c, h = np.asarray(self.center, float), np.asarray(self.half_extent, float)
        return c - h, c + h


@dataclasses.dataclass(frozen=True)
class NounPhrase:
    """ "the [colour] category" (a landmark)."""

    category: str
    colour: Optional[str] = None

    def words(self):
        return ["the"] + ([self.colour] if self.colour else []) + self.category.split()


@dataclasses.dataclass(frozen=True)
class Expression:
    """ "the [colour] [size] category [relation landmark(s)]"."""

    category: str
    colour: Optional[str] = None
    size: Optional[str] = None
    relation: Optional[str] = None
    landmarks: tuple = ()

    def words(self):
        w = ["the"] + ([self.colour] if self.colour else []) + ([self.size] if self.size else []) + self.category.split()
        if self.relation:
            w += self.relation.split()
            for k, lm in enumerate(self.landmarks):
                if k:
                    w.append("and")
                w += lm.words()
        return w

    @property
    def length(self) -> int:
        return len(self.words())

    def __str__(self):
        return " ".join(self.words())


@dataclasses.dataclass
class GroundingModel:
    """The tunable factors of P(phi | Lambda, Gamma) (see the module docs)."""

    match: float = 0.99
    mismatch: float = 0.001
    size_slope: float = 3.0
    floor: float = 0.01
    on_tolerance: float = 0.02
    near_distance: float = 0.25
    direction_scale: float = 0.03
    between_width: float = 0.15
    length_penalty: float = 0.1

    def __post_init__(self):
        for name in ("match", "mismatch", "floor"):
            v = getattr(self, name)
            if not (0.0 < v <= 1.0):
                raise _core.InvalidArgumentError(f"{name} must be in (0, 1], got {v}")
        for name in ("size_slope", "on_tolerance", "near_distance", "direction_scale", "between_width"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise _core.InvalidArgumentError(f"{name} must be a positive number, got {v}")
        if not (math.isfinite(self.length_penalty) and self.length_penalty >= 0):
            raise _core.InvalidArgumentError(f"length_penalty must be >= 0, got {self.length_penalty}")


def _sigmoid(x):
    return 1.0 / (1.0 + math.exp(-max(-500.0, min(500.0, x))))


def _gap(a: Entity, b: Entity) -> float:
    (alo, ahi), (blo, bhi) = a.box(), b.box()
    d = np.maximum(0.0, np.maximum(blo - ahi, alo - bhi))
    return float(np.linalg.norm(d))


class LanguageScene:
    """The entities a referring expression can ground to, with their geometry."""

    def __init__(self, entities: Sequence[Entity], model: Optional[GroundingModel] = None):
        self.entities = list(entities)
        if not self.entities:
            raise _core.InvalidArgumentError("entities must not be empty")
        names = [e.name for e in self.entities]
        if len(set(names)) != len(names):
            raise _core.InvalidArgumentError(f"entity names must be unique, got {names}")
        for e in self.entities:
            if not e.category or not isinstance(e.category, str):
                raise _core.InvalidArgumentError(f"entity {e.name!r} needs a category string")
            if np.any(np.asarray(e.half_extent, float) < 0) or not np.all(np.isfinite(e.center)):
                raise _core.InvalidArgumentError(f"entity {e.name!r} needs a finite centre and half extents >= 0")
        self.model = model or GroundingModel()
        self._index = {n: k for k, n in enumerate(names)}
        self._size_z = self._size_scores()
        self._relations = {}

    @classmethod
    def from_scene(cls, scene, attributes: dict, model: Optional[GroundingModel] = None) -> "LanguageScene":
        """Entities for the objects of a ``legible.Scene`` named in ``attributes``
        (``{name: {"category": ..., "colour": ...}}``); boxes come from the objects' shapes."""
        ents = []
        for name, attr in attributes.items():
            obj = scene.object(name)
            if "category" not in attr:
                raise _core.InvalidArgumentError(f"attributes[{name!r}] needs a 'category'")
            ents.append(Entity(name, str(attr["category"]), attr.get("colour"), *_box_of(obj)))
        return cls(ents, model)

    def index(self, target) -> int:
        if isinstance(target, str):
            if target not in self._index:
                raise _core.InvalidArgumentError(f"target {target!r} is not an entity (entities: {list(self._index)})")
            return self._index[target]
        t = int(target)
        if not 0 <= t < len(self.entities):
            raise _core.InvalidArgumentError(f"target must be in [0, {len(self.entities)}), got {t}")
        return t

    def _size_scores(self):
        vol = np.array([np.prod(2 * np.asarray(e.half_extent, float) + 1e-9) for e in self.entities])
        z = np.zeros(len(self.entities))
        for k, e in enumerate(self.entities):
            mates = [j for j, f in enumerate(self.entities) if f.category == e.category]
            if len(mates) < 2:
                z[k] = np.nan
                continue
            lv = np.log(vol[mates])
            spread = max(float(np.std(lv)), 0.1)
            z[k] = (math.log(vol[k]) - float(np.mean(lv))) / spread
        return z

    # --- factors -----------------------------------------------------------------------
    def word_factor(self, attribute_value, word) -> float:
        m = self.model
        return m.match if attribute_value == word else m.mismatch

    def size_factor(self, k: int, word: str) -> float:
        z = self._size_z[k]
        if np.isnan(z):
            return 0.5
        return _sigmoid((1 if word == "big" else -1) * self.model.size_slope * z)

    def relation(self, name: str, a: int, b: int, c: Optional[int] = None) -> float:
        """Score in [floor, 1] of "entity a <relation> entity b (and c)" from geometry."""
        m = self.model
        A, B = self.entities[a], self.entities[b]
        ca, cb = np.asarray(A.center, float), np.asarray(B.center, float)
        ha, hb = np.asarray(A.half_extent, float), np.asarray(B.half_extent, float)
        if name == "on":
            bottom, top = ca[2] - ha[2], cb[2] + hb[2]
            over = np.all(np.abs(ca[:2] - cb[:2]) <= hb[:2] + 1e-9)
            s = math.exp(-((bottom - top) / m.on_tolerance) ** 2) if over else 0.0
        elif name == "near":
            s = math.exp(-(_gap(A, B) / m.near_distance) ** 2)
        elif name in ("left of", "right of"):
            sign = 1.0 if name == "left of" else -1.0
            s = _sigmoid(sign * (ca[1] - cb[1]) / m.direction_scale)
        elif name in ("in front of", "behind"):
            sign = -1.0 if name == "in front of" else 1.0
            s = _sigmoid(sign * (ca[0] - cb[0]) / m.direction_scale)
        elif name == "between":
            if c is None:
                raise _core.InvalidArgumentError("'between' needs two landmarks")
            cc = np.asarray(self.entities[c].center, float)
            seg = cc - cb
            L2 = float(seg @ seg)
            if L2 < 1e-12:
                return m.floor
            t = float((ca - cb) @ seg) / L2
            off = float(np.linalg.norm(ca - (cb + t * seg)))
            L = math.sqrt(L2)
            s = (_sigmoid(t * L / m.direction_scale) * _sigmoid((1 - t) * L / m.direction_scale)
                 * math.exp(-(off / m.between_width) ** 2))
        else:
            raise _core.InvalidArgumentError(f"relation must be one of {RELATIONS}, got {name!r}")
        return m.floor + (1.0 - m.floor) * s

    def noun_phrase_scores(self, np_: NounPhrase) -> np.ndarray:
        """Unnormalised P(phi | NP, l) for every entity l."""
        out = np.empty(len(self.entities))
        for k, e in enumerate(self.entities):
            f = self.word_factor(e.category, np_.category)
            if np_.colour:
                f *= self.word_factor(e.colour, np_.colour)
            out[k] = f
        return out

    def _relation_tensor(self, name):
        """rel(a, b) for all pairs (n, n), or between(a, b, c) (n, n, n); zero where entities repeat."""
        if name not in self._relations:
            n = len(self.entities)
            if name == "between":
                t = np.zeros((n, n, n))
                for a, b, c in itertools.permutations(range(n), 3):
                    t[a, b, c] = self.relation("between", a, b, c)
            else:
                t = np.zeros((n, n))
                for a, b in itertools.permutations(range(n), 2):
                    t[a, b] = self.relation(name, a, b)
            self._relations[name] = t
        return self._relations[name]

    def grounding_scores(self, expr: Expression) -> np.ndarray:
        """P(phi | Lambda, Gamma = k) for every entity k: the product of the expression's factors.
        The landmark grounding is the listener's own reading of each noun phrase, k excluded."""
        n = len(self.entities)
        f = np.array([self.word_factor(e.category, expr.category) for e in self.entities])
        if expr.colour:
            f *= np.array([self.word_factor(e.colour, expr.colour) for e in self.entities])
        if expr.size:
            f *= np.array([self.size_factor(k, expr.size) for k in range(n)])
        if expr.relation:
            need = 2 if expr.relation == "between" else 1
            if len(expr.landmarks) != need:
                raise _core.InvalidArgumentError(f"{expr.relation!r} needs {need} landmark(s), got {len(expr.landmarks)}")
            reads = [self.noun_phrase_scores(lm) for lm in expr.landmarks]
            # sum over landmarks l != k of P(l | NP) rel(k, l), with P(l | NP) normalised over l != k.
            norms = [np.maximum(r.sum() - r, 1e-300) for r in reads]
            tensor = self._relation_tensor(expr.relation)
            if expr.relation == "between":
                rel = np.einsum("b,kbc,c->k", reads[0], tensor, reads[1]) / (norms[0] * norms[1])
            else:
                rel = tensor @ reads[0] / norms[0]
            f *= np.maximum(rel, self.model.floor * self.model.mismatch)
        return f

    def grounding_score(self, expr: Expression, k: int) -> float:
        """P(phi | Lambda, Gamma = entity k)."""
        return float(self.grounding_scores(expr)[self.index(k)])


def _box_of(obj):
    pose = np.asarray(obj["pose"], float)
    R, t = pose[:3, :3], pose[:3, 3]
    kind = obj["type"]
    if kind == "box":
        local = 0.5 * np.asarray(obj["size"], float)
    elif kind == "sphere":
        local = np.full(3, obj["radius"])
    elif kind in ("cylinder", "capsule"):
        extra = obj["radius"] if kind == "capsule" else 0.0
        local = np.array([obj["radius"], obj["radius"], 0.5 * obj["length"] + extra])
    else:
        raise _core.InvalidArgumentError(f"object {obj['name']!r}: language scenes support box, sphere, cylinder "
                                         f"and capsule objects, got {kind!r}")
    half = np.abs(R) @ local  # box of the rotated box
    return tuple(t), tuple(half)


def candidate_expressions(scene: LanguageScene, target) -> list:
    """Every expression of the grammar for the target's category: optional colour (its own),
    optional size word, optional relation with noun-phrase landmarks of the other entities."""
    k = scene.index(target)
    e = scene.entities[k]
    others = [f for j, f in enumerate(scene.entities) if j != k]
    nps = sorted({NounPhrase(f.category, c) for f in others for c in (None, f.colour)},
                 key=lambda p: (p.category, p.colour or ""))
    heads = [(c, s) for c in dict.fromkeys((None, e.colour)) for s in (None, "big", "small")]
    out = []
    for colour, size in heads:
        out.append(Expression(e.category, colour, size))
        for rel in RELATIONS:
            if rel == "between":
                for a, b in itertools.combinations(nps, 2):
                    out.append(Expression(e.category, colour, size, rel, (a, b)))
            else:
                for lm in nps:
                    out.append(Expression(e.category, colour, size, rel, (lm,)))
    return out


def listener(scene: LanguageScene, expr: Expression) -> np.ndarray:
    """P(Gamma | Lambda) over the entities (normalised in log space)."""
    return softmax(np.log(scene.grounding_scores(expr)))


def speaker(scene: LanguageScene, target, expressions=None) -> tuple:
    """P(Lambda | Gamma = target) over ``expressions`` (default: candidate_expressions):
    ``(expressions, probabilities)``."""
    k = scene.index(target)
    exprs = candidate_expressions(scene, k) if expressions is None else list(expressions)
    return exprs, softmax(np.log(np.array([scene.grounding_scores(x)[k] for x in exprs])))


def describe(scene, target, attributes=None, model: Optional[GroundingModel] = None, legible=True) -> dict:
    """The referring expression for ``target`` (a name or index).

    ``scene`` is a LanguageScene, or a ``legible.Scene`` with ``attributes`` ({name: {category,
    colour}}). Returns a dict: ``text`` (the legible expression, or the predictable one with
    ``legible=False``), ``expression``, ``p_target`` (the listener's P(target | expression)),
    ``predictable`` / ``p_target_predictable`` (the speaker's most probable expression and its
    legibility), ``legible`` / ``p_target_legible``."""
    if not isinstance(scene, LanguageScene):
        if attributes is None:
            raise _core.InvalidArgumentError("describe(scene, target) with a legible.Scene needs attributes=")
        scene = LanguageScene.from_scene(scene, attributes, model)
    k = scene.index(target)
    exprs = candidate_expressions(scene, k)
    listened = [listener(scene, x) for x in exprs]
    _, p_speak = speaker(scene, k, exprs)
    pred = exprs[int(np.argmax(p_speak))]
    best, best_score, best_p = None, -np.inf, 0.0
    for x, q in zip(exprs, listened):
        p = q[k]
        score = math.log(max(p, 1e-300)) - scene.model.length_penalty * x.length
        if score > best_score + 1e-12:
            best, best_score, best_p = x, score, p
    p_pred = listener(scene, pred)[k]
    chosen = best if legible else pred
    return dict(text=str(chosen), expression=chosen, p_target=best_p if legible else p_pred,
                predictable=str(pred), p_target_predictable=float(p_pred),
                legible=str(best), p_target_legible=float(best_p), target=scene.entities[k].name)
