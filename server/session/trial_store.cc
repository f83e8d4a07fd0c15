#include "server/session/trial_store.h"

#include <algorithm>
#include <cstdio>

namespace safefall {

TrialStore::TrialStore(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

void TrialStore::AttachDatabase(std::unique_ptr<TrialDb> db, Encoder encoder) {
  std::lock_guard<std::mutex> lock(mutex_);
  next_id_ = std::max(next_id_, db->MaxId() + 1);
  db_ = std::move(db);
  encoder_ = std::move(encoder);
}

std::shared_ptr<const TrialResult> TrialStore::Add(TrialResult result) {
  std::shared_ptr<const TrialResult> stored;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result.id = next_id_++;
    stored = std::make_shared<const TrialResult>(std::move(result));
    results_.push_back(stored);
    while (results_.size() > capacity_) results_.pop_front();
  }
  if (db_) {
    // Encoded and committed outside the store's lock (readers are not held up); the database
    // serialises its writers.
    std::string error;
    if (!db_->Insert(stored->id, stored->source, encoder_.summary(*stored), encoder_.full(*stored),
                     &error)) {
      std::fprintf(stderr, "safefall: %s\n", error.c_str());
      std::lock_guard<std::mutex> lock(mutex_);
      ++persist_failures_;
    }
  }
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

std::vector<std::string> TrialStore::ListEncoded(bool full, std::size_t limit) const {
  return db_ ? db_->List(full, limit) : std::vector<std::string>{};
}

std::optional<std::string> TrialStore::GetEncoded(int id) const {
  return db_ ? db_->Get(id) : std::nullopt;
}

std::size_t TrialStore::persist_failures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return persist_failures_;
}

}  // namespace safefall
