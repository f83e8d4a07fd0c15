// The trial results on disk (docs/api.md *Trial storage*): one SQLite database in WAL mode,
// `<data dir>/trials.db`, one row per result with its API encodings (summary and full JSON).
// A result is committed (synchronous=FULL) before Insert returns, so a result the API has
// confirmed survives a crash or kill -9. Retention: the most recent `max_trials` results and at
// most `max_bytes` of JSON; the oldest go first.
//
// Open fails with a message naming the file when the directory cannot be created, another
// server holds the data directory (an flock on `<data dir>/safefall.lock`), the database is
// locked by another process, or the file is not a valid trial database. Thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace safefall {

struct TrialDbOptions {
  std::string dir;  // created (0700) if missing
  std::size_t max_trials = 100;
  std::size_t max_bytes = 256u * 1024 * 1024;
  double busy_timeout_s = 1.0;  // waiting for another process's lock at startup
};

class TrialDb {
 public:
  static std::unique_ptr<TrialDb> Open(const TrialDbOptions& options, std::string* error);
  ~TrialDb();
  TrialDb(const TrialDb&) = delete;
  TrialDb& operator=(const TrialDb&) = delete;

  // Stores one result (its id is the store's); applies the retention. False + *error on failure.
  bool Insert(int id, const std::string& source, const std::string& summary_json,
              const std::string& full_json, std::string* error);
  // Most recent first; `full` selects the full encoding.
  std::vector<std::string> List(bool full, std::size_t limit) const;
  std::optional<std::string> Get(int id) const;  // full encoding
  int MaxId() const;                             // 0 if empty
  std::size_t Count() const;
  std::size_t Bytes() const;  // JSON bytes held
  const std::string& path() const { return path_; }

 private:
  TrialDb(std::string path, sqlite3* db, int lock_fd, const TrialDbOptions& options);
  void ApplyRetention();  // with mutex_ held

  const std::string path_;
  sqlite3* const db_;
  const int lock_fd_;
  const TrialDbOptions options_;
  mutable std::mutex mutex_;
  std::size_t count_ = 0;
  std::size_t bytes_ = 0;
};

// The default data directory: $SAFEFALL_DATA_DIR if set, else $XDG_DATA_HOME/safefall, else
// ~/.local/share/safefall. ":memory:" means "do not persist". Empty if none can be found.
std::string DefaultDataDir();

}  // namespace safefall
