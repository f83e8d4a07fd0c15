#include "server/session/trial_db.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace safefall {
namespace {

constexpr int kApplicationId = 0x53664C31;  // "SfL1": a safefall trial database
constexpr int kSchemaVersion = 1;

// mkdir -p with mode 0700 for the directories it creates.
bool MakeDirs(const std::string& dir, std::string* error) {
  std::string path;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = dir.find('/', pos + 1);
    path = dir.substr(0, pos);
    if (path.empty()) continue;
    if (mkdir(path.c_str(), 0700) != 0 && errno != EEXIST) {
      *error = "cannot create the data directory " + path + ": " + std::strerror(errno);
      return false;
    }
  }
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    *error = "the data directory " + dir + " is not a directory";
    return false;
  }
  return true;
}

std::string Message(sqlite3* db) { return db ? sqlite3_errmsg(db) : "out of memory"; }

bool Exec(sqlite3* db, const char* sql, std::string* error) {
  char* msg = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    *error = msg ? msg : Message(db);
    sqlite3_free(msg);
    return false;
  }
  return true;
}

// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    ok_ = sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) == SQLITE_OK;
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return ok_; }
  sqlite3_stmt* get() { return s_; }

 private:
  sqlite3_stmt* s_ = nullptr;
  bool ok_ = false;
};

std::int64_t QueryInt(sqlite3* db, const char* sql, std::int64_t fallback = -1) {
  Statement st(db, sql);
  if (!st.ok() || sqlite3_step(st.get()) != SQLITE_ROW) return fallback;
  return sqlite3_column_int64(st.get(), 0);
}

std::string Column(sqlite3_stmt* s, int i) {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return text ? std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : "";
}

}  // namespace

std::string DefaultDataDir() {
  if (const char* d = std::getenv("SAFEFALL_DATA_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x == '/') {
    return std::string(x) + "/safefall";
  }
  if (const char* h = std::getenv("HOME"); h && *h == '/') {
    return std::string(h) + "/.local/share/safefall";
  }
  return {};
}

std::unique_ptr<TrialDb> TrialDb::Open(const TrialDbOptions& options, std::string* error) {
  if (options.dir.empty()) {
    *error = "no data directory (set --data DIR, or HOME)";
    return nullptr;
  }
  if (!MakeDirs(options.dir, error)) return nullptr;
  // One server per data directory: two would hand out the same trial ids.
  const std::string lock_path = options.dir + "/safefall.lock";
  const int lock_fd = open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (lock_fd < 0) {
    *error = "cannot open " + lock_path + ": " + std::strerror(errno);
    return nullptr;
  }
  if (flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
    *error = "the data directory " + options.dir + " is in use by another safefall server (" +
             lock_path + " is locked); stop it or pass another --data DIR";
    close(lock_fd);
    return nullptr;
  }
  const std::string path = options.dir + "/trials.db";
  sqlite3* db = nullptr;
  const auto fail = [&](const std::string& what) {
    *error = "the trial database " + path + " " + what +
             " (move it away to start with an empty one, or pass another --data DIR)";
    sqlite3_close(db);
    close(lock_fd);
    return nullptr;
  };
  if (sqlite3_open_v2(path.c_str(), &db,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    return fail("cannot be opened: " + Message(db));
  }
  sqlite3_busy_timeout(db, static_cast<int>(options.busy_timeout_s * 1000));
  std::string e;
  // The first statement that reads the file tells a foreign or corrupt file apart.
  const std::int64_t app_id = QueryInt(db, "PRAGMA application_id");
  if (app_id < 0) return fail("is not readable: " + Message(db));
  const std::int64_t tables = QueryInt(db, "SELECT count(*) FROM sqlite_master");
  if (tables < 0) return fail("is not readable: " + Message(db));
  if (tables > 0 && app_id != kApplicationId) {
    return fail("is not a safefall trial database (application_id " + std::to_string(app_id) + ")");
  }
  if (!Exec(db, "PRAGMA journal_mode=WAL", &e)) return fail("cannot use WAL mode: " + e);
  if (!Exec(db, "PRAGMA synchronous=FULL", &e)) return fail("cannot be configured: " + e);
  // A write transaction at startup: a database another process holds locked fails here, now.
  if (!Exec(db, "BEGIN IMMEDIATE", &e)) {
    return fail(sqlite3_errcode(db) == SQLITE_BUSY ? "is locked by another process: " + e
                                                   : "cannot be written: " + e);
  }
  const std::string schema =
      "CREATE TABLE IF NOT EXISTS trials (id INTEGER PRIMARY KEY, created_unix_s REAL NOT NULL,"
      " source TEXT NOT NULL, summary TEXT NOT NULL, full TEXT NOT NULL, bytes INTEGER NOT NULL);"
      "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value INTEGER NOT NULL);"
      "PRAGMA application_id=" +
      std::to_string(kApplicationId) + ";PRAGMA user_version=" + std::to_string(kSchemaVersion) +
      ";";
  if (!Exec(db, schema.c_str(), &e) || !Exec(db, "COMMIT", &e)) {
    Exec(db, "ROLLBACK", &e);
    return fail("cannot be initialised: " + e);
  }
  if (QueryInt(db, "PRAGMA user_version") > kSchemaVersion) {
    return fail("was written by a newer safefall (schema version " +
                std::to_string(QueryInt(db, "PRAGMA user_version")) + ")");
  }
  {
    Statement check(db, "PRAGMA quick_check");
    if (!check.ok() || sqlite3_step(check.get()) != SQLITE_ROW || Column(check.get(), 0) != "ok") {
      return fail("is corrupt: " + (check.ok() ? Column(check.get(), 0) : Message(db)));
    }
  }
  std::unique_ptr<TrialDb> out(new TrialDb(path, db, lock_fd, options));
  {
    std::lock_guard<std::mutex> lock(out->mutex_);
    out->count_ = static_cast<std::size_t>(QueryInt(db, "SELECT count(*) FROM trials", 0));
    out->bytes_ =
        static_cast<std::size_t>(QueryInt(db, "SELECT coalesce(sum(bytes), 0) FROM trials", 0));
    out->ApplyRetention();  // the limits may have shrunk since the last run
  }
  return out;
}

TrialDb::TrialDb(std::string path, sqlite3* db, int lock_fd, const TrialDbOptions& options)
    : path_(std::move(path)), db_(db), lock_fd_(lock_fd), options_(options) {}

TrialDb::~TrialDb() {
  sqlite3_close(db_);
  close(lock_fd_);  // releases the flock
}

bool TrialDb::Insert(int id, const std::string& source, const std::string& summary_json,
                     const std::string& full_json, std::string* error) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string e;
  if (!Exec(db_, "BEGIN IMMEDIATE", &e)) {
    *error = "cannot store trial " + std::to_string(id) + " in " + path_ + ": " + e;
    return false;
  }
  Statement st(db_,
               "INSERT INTO trials (id, created_unix_s, source, summary, full, bytes)"
               " VALUES (?, ?, ?, ?, ?, ?)");
  const std::size_t bytes = summary_json.size() + full_json.size();
  const double now_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  if (!st.ok() || sqlite3_bind_int(st.get(), 1, id) != SQLITE_OK ||
      sqlite3_bind_double(st.get(), 2, now_s) != SQLITE_OK ||
      sqlite3_bind_text(st.get(), 3, source.data(), static_cast<int>(source.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK ||
      sqlite3_bind_text(st.get(), 4, summary_json.data(), static_cast<int>(summary_json.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK ||
      sqlite3_bind_text(st.get(), 5, full_json.data(), static_cast<int>(full_json.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK ||
      sqlite3_bind_int64(st.get(), 6, static_cast<sqlite3_int64>(bytes)) != SQLITE_OK ||
      sqlite3_step(st.get()) != SQLITE_DONE) {
    *error = "cannot store trial " + std::to_string(id) + " in " + path_ + ": " + Message(db_);
    Exec(db_, "ROLLBACK", &e);
    return false;
  }
  // The last id handed out survives the retention: ids are never reused.
  Statement last(db_, "INSERT OR REPLACE INTO meta (key, value) VALUES ('last_id', ?)");
  if (!last.ok() || sqlite3_bind_int(last.get(), 1, id) != SQLITE_OK ||
      sqlite3_step(last.get()) != SQLITE_DONE || !Exec(db_, "COMMIT", &e)) {
    *error = "cannot store trial " + std::to_string(id) + " in " + path_ + ": " + Message(db_);
    Exec(db_, "ROLLBACK", &e);
    return false;
  }
  ++count_;
  bytes_ += bytes;
  ApplyRetention();
  return true;
}

void TrialDb::ApplyRetention() {
  while (count_ > 0 && (count_ > options_.max_trials || bytes_ > options_.max_bytes)) {
    // Oldest first; bounded batches keep one call short.
    const std::size_t over_count = count_ > options_.max_trials ? count_ - options_.max_trials : 0;
    const std::size_t batch = std::max<std::size_t>(1, std::min<std::size_t>(over_count, 256));
    Statement sel(db_, "SELECT id, bytes FROM trials ORDER BY id LIMIT ?");
    if (!sel.ok() ||
        sqlite3_bind_int64(sel.get(), 1, static_cast<sqlite3_int64>(batch)) != SQLITE_OK)
      return;
    std::vector<std::pair<std::int64_t, std::int64_t>> rows;
    while (sqlite3_step(sel.get()) == SQLITE_ROW) {
      rows.emplace_back(sqlite3_column_int64(sel.get(), 0), sqlite3_column_int64(sel.get(), 1));
    }
    if (rows.empty()) return;
    Statement del(db_, "DELETE FROM trials WHERE id <= ?");
    if (!del.ok() || sqlite3_bind_int64(del.get(), 1, rows.back().first) != SQLITE_OK ||
        sqlite3_step(del.get()) != SQLITE_DONE) {
      return;
    }
    for (const auto& r : rows) {
      --count_;
      bytes_ -= std::min<std::size_t>(bytes_, static_cast<std::size_t>(r.second));
    }
  }
}

std::vector<std::string> TrialDb::List(bool full, std::size_t limit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  Statement st(db_, full ? "SELECT full FROM trials ORDER BY id DESC LIMIT ?"
                         : "SELECT summary FROM trials ORDER BY id DESC LIMIT ?");
  if (!st.ok() || sqlite3_bind_int64(st.get(), 1, static_cast<sqlite3_int64>(limit)) != SQLITE_OK) {
    return out;
  }
  while (sqlite3_step(st.get()) == SQLITE_ROW) out.push_back(Column(st.get(), 0));
  return out;
}

std::optional<std::string> TrialDb::Get(int id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_, "SELECT full FROM trials WHERE id = ?");
  if (!st.ok() || sqlite3_bind_int(st.get(), 1, id) != SQLITE_OK ||
      sqlite3_step(st.get()) != SQLITE_ROW) {
    return std::nullopt;
  }
  return Column(st.get(), 0);
}

int TrialDb::MaxId() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(QueryInt(db_,
                                   "SELECT max(coalesce((SELECT max(id) FROM trials), 0),"
                                   " coalesce((SELECT value FROM meta WHERE key = 'last_id'), 0))",
                                   0));
}

std::size_t TrialDb::Count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

std::size_t TrialDb::Bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

}  // namespace safefall
