#include "legible/chomp/distance_field_cache.hpp"

#include <algorithm>

#include "legible/chomp/chomp_solver.hpp"

namespace legible {
namespace {

bool ready(const std::shared_future<DistanceFieldCache::FieldPtr>& f) {
  return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

}  // namespace

DistanceFieldCache::DistanceFieldCache(std::size_t capacity) : capacity_(capacity) {
  if (capacity < 1) throw InvalidArgument("capacity must be >= 1");
}

DistanceFieldCache::~DistanceFieldCache() {
  // Builds still running hold only their own scene copy; waiting for them here keeps their
  // threads from outliving the cache.
  for (Entry& e : entries_) e.field.wait();
}

void DistanceFieldCache::evictFinished() {
  while (entries_.size() >= capacity_) {
    auto oldest = entries_.end();
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (ready(it->field) && (oldest == entries_.end() || it->last_use < oldest->last_use)) oldest = it;
    if (oldest == entries_.end()) return;  // all still building: exceed the capacity for now
    entries_.erase(oldest);
  }
}

DistanceFieldCache::FieldPtr DistanceFieldCache::get(const Scene& scene, double padding, double resolution,
                                                     std::optional<Clock::time_point> deadline) {
  std::shared_future<FieldPtr> field;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (Entry& e : entries_) {
      if (e.content == scene.contentId() && e.padding == padding && e.resolution == resolution) {
        e.last_use = ++clock_;
        field = e.field;
        break;
      }
    }
    if (!field.valid()) {
      auto copy = std::make_shared<const Scene>(scene);
      field = std::async(std::launch::async, [copy, padding, resolution]() {
                return makeSceneDistanceField(*copy, padding, resolution);
              }).share();
      evictFinished();
      entries_.push_back({scene.contentId(), padding, resolution, field, ++clock_});
    }
  }
  if (deadline && field.wait_until(*deadline) != std::future_status::ready) return nullptr;
  try {
    return field.get();
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.field.valid() && ready(e.field) &&
                                                               e.content == scene.contentId() &&
                                                               e.padding == padding && e.resolution == resolution; }),
                   entries_.end());
    throw;
  }
}

std::size_t DistanceFieldCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

void DistanceFieldCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [](const Entry& e) { return ready(e.field); }),
                 entries_.end());
}

DistanceFieldCache& sharedDistanceFieldCache() {
  static DistanceFieldCache cache(16);
  return cache;
}

}  // namespace legible
