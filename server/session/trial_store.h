// The trial results the server keeps (docs/api.md GET /api/v1/trials): the most recent `capacity`
// results, from headless API trials ("api") and from pushes in the live simulation ("live").
// Thread-safe; ids increase from 1 and are never reused. Stored results are immutable and shared.
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "server/backend/backend_types.h"

namespace safefall {

class TrialStore {
 public:
  static constexpr std::size_t kDefaultCapacity = 100;
  explicit TrialStore(std::size_t capacity = kDefaultCapacity);

  // Assigns the next id to `result` (overwriting result.id), stores it and returns it. The
  // oldest result is dropped when the store is full.
  std::shared_ptr<const TrialResult> Add(TrialResult result);
  // nullptr if the id is unknown or was dropped.
  std::shared_ptr<const TrialResult> Get(int id) const;
  // Most recent first.
  std::vector<std::shared_ptr<const TrialResult>> List() const;
  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<std::shared_ptr<const TrialResult>> results_;  // oldest first
  int next_id_ = 1;
};

}  // namespace safefall
