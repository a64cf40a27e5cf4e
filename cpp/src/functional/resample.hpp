// Path resampling helpers of the functional planner (resampleUniform is public, in
// legible/functional/ompl_planner.hpp).
#pragma once

#include "legible/core/types.hpp"

namespace legible::functional {

/// Resamples the polyline through the rows of `path` at `n` points that include every vertex
/// of `path`: each segment gets a number of sub-intervals proportional to its length (at least
/// one), so the result stays on the (validated) polyline. Requires n >= path.rows().
Trajectory resampleKeepingVertices(const Trajectory& path, int n);

}  // namespace legible::functional
