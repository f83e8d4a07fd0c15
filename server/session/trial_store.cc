#include "server/session/trial_store.h"

#include <algorithm>

namespace safefall {

TrialStore::TrialStore(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

std::shared_ptr<const TrialResult> TrialStore::Add(TrialResult result) {
  std::lock_guard<std::mutex> lock(mutex_);
  result.id = next_id_++;
  auto stored = std::make_shared<const TrialResult>(std::move(result));
  results_.push_back(stored);
  while (results_.size() > capacity_) results_.pop_front();
  return stored;
}

std::shared_ptr<const TrialResult> TrialStore::Get(int id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  // Ids increase along the deque: binary search.
  auto it = std::lower_bound(results_.begin(), results_.end(), id,
                             [](const auto& r, int v) { return r->id < v; });
  if (it == results_.end() || (*it)->id != id) return nullptr;
  return *it;
}

std::vector<std::shared_ptr<const TrialResult>> TrialStore::List() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {results_.rbegin(), results_.rend()};
}

std::size_t TrialStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return results_.size();
}

}  // namespace safefall
