// The trial results the server keeps (docs/api.md GET /api/v1/trials): the most recent `capacity`
// results, from headless API trials ("api") and from pushes in the live simulation ("live").
// Thread-safe; ids increase from 1 and are never reused. Stored results are immutable and shared.
//
// With a database attached (AttachDatabase, `safefall serve --data DIR`) every result is also
// committed to disk, in its API encodings, before Add returns, and the API lists and reads the
// trials from there: across restarts, with the database's retention. Ids continue after the
// database's.
#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "server/backend/backend_types.h"
#include "server/session/trial_db.h"

namespace safefall {

class TrialStore {
 public:
  static constexpr std::size_t kDefaultCapacity = 100;
  explicit TrialStore(std::size_t capacity = kDefaultCapacity);

  // The API encodings of a result (summary and full JSON), stored with it.
  struct Encoder {
    std::function<std::string(const TrialResult&)> summary;
    std::function<std::string(const TrialResult&)> full;
  };
  // Persists every result added from now on into `db`. Call before the first Add.
  void AttachDatabase(std::unique_ptr<TrialDb> db, Encoder encoder);
  bool persistent() const { return db_ != nullptr; }
  const TrialDb* database() const { return db_.get(); }

  // Assigns the next id to `result` (overwriting result.id), stores it and returns it. The
  // oldest result is dropped when the store is full. With a database, returns once the result
  // is committed (a failure to write is reported on stderr and counted; the result is still
  // kept in memory).
  std::shared_ptr<const TrialResult> Add(TrialResult result);
  // nullptr if the id is unknown or was dropped (this run's results only).
  std::shared_ptr<const TrialResult> Get(int id) const;
  // Most recent first (this run's results only).
  std::vector<std::shared_ptr<const TrialResult>> List() const;
  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }

  // With a database: the stored encodings, most recent first / by id, across restarts.
  std::vector<std::string> ListEncoded(bool full, std::size_t limit) const;
  std::optional<std::string> GetEncoded(int id) const;
  std::size_t persist_failures() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<std::shared_ptr<const TrialResult>> results_;  // oldest first
  int next_id_ = 1;
  std::unique_ptr<TrialDb> db_;
  Encoder encoder_;
  std::size_t persist_failures_ = 0;
};

}  // namespace safefall
