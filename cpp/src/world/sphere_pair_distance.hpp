// Exact signed distance between a sphere and a primitive (sphere, box, cylinder, capsule),
// computed in closed form instead of through FCL's GJK/EPA. libccd's penetration search does
// not terminate for some degenerate pairs (a robot sphere concentric with a scene sphere is
// one), and the closed form is exact for any overlap depth, so the checker uses it for every
// pair that has a sphere and a primitive.
#pragma once

#include "legible/core/geometry.hpp"
#include "legible/core/types.hpp"

namespace legible::detail {

/// Signed distance (negative inside) from world point p to the primitive `shape` posed at
/// `pose`, with the nearest point on its surface in `surface` and the outward unit normal
/// there in `normal`. Returns false (leaving the outputs alone) for meshes.
bool pointPrimitiveDistance(const Eigen::Vector3d& p, const Shape& shape, const Pose& pose,
                            double& distance, Eigen::Vector3d& surface, Eigen::Vector3d& normal);

/// Signed distance between the sphere (centre c, radius r) and the posed primitive `other`:
/// pointPrimitiveDistance minus r. `on_sphere` / `on_other` are the nearest (or deepest)
/// points. Returns false for meshes.
bool spherePrimitiveDistance(const Eigen::Vector3d& c, double r, const Shape& other,
                             const Pose& pose, double& distance, Eigen::Vector3d& on_sphere,
                             Eigen::Vector3d& on_other);

}  // namespace legible::detail
