// The dicts that both collision checkers' bindings return (CollisionChecker, SphereCollisionChecker).
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "legible/world/collision_checker.hpp"

namespace legible::python {

inline pybind11::dict pathDict(const PathCheckReport& r) {
  pybind11::dict d;
  d["collision_free"] = r.collision_free;
  d["first_colliding_segment"] = r.first_colliding_segment;
  d["first_colliding_fraction"] = r.first_colliding_fraction;
  d["checks"] = r.checks;
  return d;
}

/// distance, link, other (object or link name), self (bool), points (2, 3): on the link, on the other.
inline pybind11::dict distanceDict(const DistanceReport& r) {
  pybind11::dict d;
  d["distance"] = r.distance;
  d["link"] = r.link;
  d["other"] = r.other;
  d["self"] = r.self;
  RowMatrix pts(2, 3);
  pts.row(0) = r.point_on_link.transpose();
  pts.row(1) = r.point_on_other.transpose();
  d["points"] = pts;
  return d;
}

}  // namespace legible::python
