// DistanceFieldCache: the signed distance fields built for scenes, so that repeated plans in an
// unchanged scene skip the field construction (the thesis also excludes it, §4.1.4).
//
// Why one cache, owned by C++: every planner (CHOMP, constrained and goal-set CHOMP, observer
// planning) asks sharedDistanceFieldCache() for its field inside its own time budget, so a field
// is built once per scene content however the call arrived (Python, C++, several threads).
//   key: Scene::contentId() (kept by copies, so the copy a binding makes to solve without the
//        GIL finds the field built for the original), the padding and the resolution;
//   build: on a miss the field is built on its own thread from a copy of the scene; a caller
//        with a deadline waits at most until it and gets null when the field is not ready (the
//        build goes on and lands in the cache, so a retry finds it); concurrent callers of one
//        key share one build;
//   bound: at most `capacity` fields (the least recently used finished one is dropped first),
//        and at most one abandoned build (nobody waiting) in flight: starting a build cancels
//        the older abandoned ones, so callers with ever new scenes and short budgets do not pile
//        up builds that compete for the CPU and memory.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <atomic>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "legible/world/distance_field.hpp"
#include "legible/world/scene.hpp"

namespace legible {

class DistanceFieldCache {
 public:
  using Clock = std::chrono::steady_clock;
  using FieldPtr = std::shared_ptr<const DistanceField>;

  /// Keeps at most `capacity` (>= 1) fields.
  explicit DistanceFieldCache(std::size_t capacity = 16);
  ~DistanceFieldCache();

  /// The field of `scene` over its bounds padded by `padding` at `resolution` metres
  /// (makeSceneDistanceField). Null when `deadline` passes before it is ready. Rethrows the
  /// build's InvalidArgument (e.g. too many grid nodes). Thread-safe.
  FieldPtr get(const Scene& scene, double padding, double resolution,
               std::optional<Clock::time_point> deadline = std::nullopt);
  /// Fields held, finished or still being built.
  std::size_t size() const;
  /// Drops every finished field (fields still being built stay until they finish).
  void clear();

 private:
  struct Build {
    std::atomic<bool> cancel{false};
    int waiters = 0;  ///< callers waiting for it (guarded by the cache's mutex)
  };
  struct Entry {
    std::uint64_t content = 0;
    double padding = 0.0, resolution = 0.0;
    std::shared_future<FieldPtr> field;
    std::shared_ptr<Build> build;
    std::uint64_t last_use = 0;
  };
  void evictFinished();
  void cancelAbandoned();

  std::size_t capacity_;
  std::vector<Entry> entries_;
  std::uint64_t clock_ = 0;
  mutable std::mutex mutex_;
};

/// The one cache every planner uses (capacity 16).
DistanceFieldCache& sharedDistanceFieldCache();

}  // namespace legible
