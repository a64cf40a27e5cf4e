#include "legible/chomp/distance_field_cache.hpp"

#include <algorithm>
#include <thread>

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
  // Builds run on detached threads; stop them and wait until each has handed over its result
  // (it drops its scene copy before that), so none outlives the cache.
  std::vector<std::shared_future<FieldPtr>> pending;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (Entry& e : entries_) {
      e.build->cancel = true;
      pending.push_back(e.field);
    }
  }
  for (auto& f : pending) f.wait();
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

void DistanceFieldCache::cancelAbandoned() {
  Entry* newest = nullptr;
  for (Entry& e : entries_) {
    if (ready(e.field) || e.build->waiters > 0 || e.build->cancel) continue;
    if (!newest || e.last_use > newest->last_use) {
      if (newest) newest->build->cancel = true;
      newest = &e;
    } else {
      e.build->cancel = true;
    }
  }
}

DistanceFieldCache::FieldPtr DistanceFieldCache::get(const Scene& scene, double padding, double resolution,
                                                     std::optional<Clock::time_point> deadline) {
  std::shared_future<FieldPtr> field;
  std::shared_ptr<Build> build;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Cancelled builds and failed ones are dropped (dropping a future never blocks here).
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [](const Entry& e) {
                                    if (e.build->cancel) return true;
                                    if (!ready(e.field)) return false;
                                    try {
                                      e.field.get();
                                      return false;
                                    } catch (...) {
                                      return true;
                                    }
                                  }),
                   entries_.end());
    for (Entry& e : entries_) {
      if (e.content == scene.contentId() && e.padding == padding && e.resolution == resolution) {
        e.last_use = ++clock_;
        field = e.field;
        build = e.build;
        break;
      }
    }
    if (!field.valid()) {
      build = std::make_shared<Build>();
      std::promise<FieldPtr> promise;
      field = promise.get_future().share();
      auto copy = std::make_shared<const Scene>(scene);
      std::thread([promise = std::move(promise), copy, build, padding, resolution]() mutable {
        try {
          FieldPtr built = makeSceneDistanceField(*copy, padding, resolution, &build->cancel);
          copy.reset();
          promise.set_value(std::move(built));
        } catch (...) {
          copy.reset();
          promise.set_exception(std::current_exception());
        }
      }).detach();
      cancelAbandoned();
      evictFinished();
      entries_.push_back({scene.contentId(), padding, resolution, field, build, ++clock_});
    }
    ++build->waiters;
  }
  const bool in_time = !deadline || field.wait_until(*deadline) == std::future_status::ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    --build->waiters;
  }
  if (!in_time) return nullptr;
  return field.get();  // rethrows the build's error (the entry is dropped on the next call)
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
