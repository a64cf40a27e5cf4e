// DistanceFieldCache: remembers the signed distance fields built for scenes, keyed by the scene
// object, its version (every edit bumps it), the padding and the resolution, so repeated plans
// in an unchanged scene skip the field construction (the thesis also excludes it, §4.1.4).
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "legible/world/distance_field.hpp"
#include "legible/world/scene.hpp"

namespace legible {

class DistanceFieldCache {
 public:
  /// Keeps at most `capacity` (>= 1) fields; the least recently used is dropped first.
  explicit DistanceFieldCache(std::size_t capacity = 8);

  /// The field of `scene` over its bounds padded by `padding` at `resolution` metres, built
  /// with makeSceneDistanceField on a miss. Thread-safe.
  std::shared_ptr<const DistanceField> get(const std::shared_ptr<const Scene>& scene, double padding,
                                           double resolution);
  std::size_t size() const;
  void clear();

 private:
  struct Entry {
    std::weak_ptr<const Scene> scene;
    const Scene* address = nullptr;
    std::uint64_t version = 0;
    double padding = 0.0, resolution = 0.0;
    std::shared_ptr<const DistanceField> field;
    std::uint64_t last_use = 0;
  };
  std::size_t capacity_;
  std::vector<Entry> entries_;
  std::uint64_t clock_ = 0;
  mutable std::mutex mutex_;
};

}  // namespace legible
