// Reproducible scenes for tests, benchmarks and demos: the thesis's "grasping in clutter"
// setting (Sec. 4.1.4, Fig. 4.5): a table in front of the arm with boxes and bottles on it.
#pragma once

#include <cstdint>

#include "legible/world/scene.hpp"

namespace legible {

/// A table (0.8 x 1.2 x 0.05 m box, top at z = -0.25 in the WAM's base frame, 0.35-1.15 m in
/// front of it) and `n_clutter` objects standing on it, alternating boxes (sides 5-15 cm,
/// heights 8-25 cm, random yaw) and upright cylinders (radius 3-5 cm, heights 10-30 cm) at
/// positions drawn from `seed` (the same seed gives the same scene on every platform).
/// Names: "table", "clutter_0", ... Throws InvalidArgument for a negative n_clutter.
Scene tableClutterScene(int n_clutter, std::uint32_t seed);

}  // namespace legible
