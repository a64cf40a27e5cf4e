#include "legible/chomp/distance_field_cache.hpp"

#include <algorithm>

#include "legible/chomp/chomp_solver.hpp"

namespace legible {

DistanceFieldCache::DistanceFieldCache(std::size_t capacity) : capacity_(capacity) {
  if (capacity < 1) throw InvalidArgument("capacity must be >= 1");
}

std::shared_ptr<const DistanceField> DistanceFieldCache::get(const std::shared_ptr<const Scene>& scene,
                                                             double padding, double resolution) {
  if (!scene) throw InvalidArgument("scene must not be null");
  std::lock_guard<std::mutex> lock(mutex_);
  // Drop fields of scenes that no longer exist (their address may be reused).
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [](const Entry& e) { return e.scene.expired(); }),
                 entries_.end());
  for (Entry& e : entries_) {
    if (e.address == scene.get() && e.version == scene->version() && e.padding == padding &&
        e.resolution == resolution) {
      e.last_use = ++clock_;
      return e.field;
    }
  }
  auto field = makeSceneDistanceField(*scene, padding, resolution);
  if (entries_.size() >= capacity_) {
    auto oldest = std::min_element(entries_.begin(), entries_.end(),
                                   [](const Entry& a, const Entry& b) { return a.last_use < b.last_use; });
    entries_.erase(oldest);
  }
  entries_.push_back({scene, scene.get(), scene->version(), padding, resolution, field, ++clock_});
  return field;
}

std::size_t DistanceFieldCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

void DistanceFieldCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
}

}  // namespace legible
