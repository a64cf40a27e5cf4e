// Covering a collision shape with spheres, for the workspace obstacle cost of CHOMP (the body
// points u in B of Eq. 4.2 become sphere centres, whose Jacobians J enter Eq. 4.3; the obstacle
// cost subtracts their radii).
#pragma once

#include <vector>

#include "legible/core/geometry.hpp"

namespace legible {

/// A sphere in some frame: centre and radius.
struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Spheres whose union contains `shape` placed at `origin`, centres expressed in the frame
/// `origin` is given in. A sphere is itself; a cylinder (radius r) or capsule becomes a row of
/// spheres along its axis spaced at most `spacing * r` (each of radius sqrt(r^2 + (s/2)^2), so
/// the row covers the solid); a box becomes a grid of at most 6 cells per axis, each cell
/// covered by its circumscribed sphere; a mesh is first bounded by a capsule (its longest
/// box axis, radius the largest distance of a vertex from that axis) and then covered as a
/// capsule. Throws InvalidArgument unless spacing is positive and finite.
std::vector<Sphere> coveringSpheres(const Shape& shape, const Pose& origin, double spacing = 1.0);

}  // namespace legible
