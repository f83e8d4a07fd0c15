// The trial database (server/session/trial_db.h) on a real SQLite file in a temporary
// directory: round trip, retention by count and size, ids never reused across reopen, one
// server per directory, and clear errors for corrupt, foreign and locked databases.
#include "server/session/trial_db.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "server/session/trial_store.h"
#include "support/temp_dir.h"

namespace safefall {
namespace {

namespace fs = std::filesystem;

TrialDbOptions Options(const std::string& dir, std::size_t max_trials = 100,
                       std::size_t max_bytes = 1 << 20) {
  TrialDbOptions o;
  o.dir = dir;
  o.max_trials = max_trials;
  o.max_bytes = max_bytes;
  o.busy_timeout_s = 0.2;
  return o;
}

TEST(TrialDb, StoresListsAndReadsBack) {
  testing::TempDir tmp("safefall-db");
  std::string error;
  auto db = TrialDb::Open(Options(tmp.path() + "/sub/dir"), &error);  // creates the directories
  ASSERT_TRUE(db) << error;
  for (int id = 1; id <= 3; ++id) {
    ASSERT_TRUE(db->Insert(id, "api", "{\"id\":" + std::to_string(id) + "}",
                           "{\"id\":" + std::to_string(id) + ",\"full\":true}", &error))
        << error;
  }
  EXPECT_EQ(db->Count(), 3u);
  EXPECT_EQ(db->MaxId(), 3);
  const auto summaries = db->List(false, 2);
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0], "{\"id\":3}");  // most recent first
  EXPECT_EQ(db->Get(2).value_or(""), "{\"id\":2,\"full\":true}");
  EXPECT_FALSE(db->Get(9));
  EXPECT_FALSE(db->Insert(2, "api", "{}", "{}", &error)) << "an id was stored twice";
  EXPECT_NE(error.find("trial 2"), std::string::npos) << error;
}

TEST(TrialDb, RetentionByCountAndSizeAndIdsAreNeverReused) {
  testing::TempDir tmp("safefall-db");
  std::string error;
  {
    auto db = TrialDb::Open(Options(tmp.path(), 5, 1 << 20), &error);
    ASSERT_TRUE(db) << error;
    for (int id = 1; id <= 12; ++id) ASSERT_TRUE(db->Insert(id, "api", "{}", "{}", &error));
    EXPECT_EQ(db->Count(), 5u);
    EXPECT_FALSE(db->Get(7));
    EXPECT_TRUE(db->Get(8));
  }
  {
    // Size: 1000-byte results, at most 3500 bytes kept.
    auto db = TrialDb::Open(Options(tmp.path(), 100, 3500), &error);
    ASSERT_TRUE(db) << error;
    EXPECT_LE(db->Bytes(), 3500u);
    const std::string big(500, 'x');
    for (int id = 13; id <= 20; ++id) ASSERT_TRUE(db->Insert(id, "api", big, big, &error));
    EXPECT_EQ(db->Count(), 3u);
    EXPECT_LE(db->Bytes(), 3500u);
    EXPECT_TRUE(db->Get(20));
    EXPECT_FALSE(db->Get(17));
  }
  {
    // Retention dropped everything: the ids still continue.
    auto db = TrialDb::Open(Options(tmp.path(), 1, 1), &error);
    ASSERT_TRUE(db) << error;
    EXPECT_EQ(db->Count(), 0u);
    EXPECT_EQ(db->MaxId(), 20);
    TrialStore store;
    store.AttachDatabase(std::move(db), {[](const TrialResult&) { return std::string("{}"); },
                                         [](const TrialResult&) { return std::string("{}"); }});
    EXPECT_EQ(store.Add(TrialResult{})->id, 21);
  }
}

TEST(TrialDb, StoreCommitsBeforeAddReturns) {
  testing::TempDir tmp("safefall-db");
  std::string error;
  auto db = TrialDb::Open(Options(tmp.path()), &error);
  ASSERT_TRUE(db) << error;
  TrialStore store;
  store.AttachDatabase(
      std::move(db), {[](const TrialResult& r) { return "{\"s\":" + std::to_string(r.id) + "}"; },
                      [](const TrialResult& r) { return "{\"f\":" + std::to_string(r.id) + "}"; }});
  const int id = store.Add(TrialResult{})->id;
  // Another connection (as a restarted server would) sees it at once.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((tmp.path() + "/trials.db").c_str(), &raw), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(raw, "SELECT full FROM trials WHERE id = ?", -1, &st, nullptr),
            SQLITE_OK);
  sqlite3_bind_int(st, 1, id);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 0))),
            "{\"f\":" + std::to_string(id) + "}");
  sqlite3_finalize(st);
  sqlite3_close(raw);
  EXPECT_EQ(store.ListEncoded(false, 10).at(0), "{\"s\":" + std::to_string(id) + "}");
  EXPECT_EQ(store.persist_failures(), 0u);
}

TEST(TrialDb, OneServerPerDirectory) {
  testing::TempDir tmp("safefall-db");
  std::string error;
  auto first = TrialDb::Open(Options(tmp.path()), &error);
  ASSERT_TRUE(first) << error;
  EXPECT_FALSE(TrialDb::Open(Options(tmp.path()), &error));
  EXPECT_NE(error.find("in use by another safefall server"), std::string::npos) << error;
  first.reset();
  EXPECT_TRUE(TrialDb::Open(Options(tmp.path()), &error)) << error;
}

TEST(TrialDb, CorruptFileIsAClearError) {
  testing::TempDir tmp("safefall-db");
  {
    std::ofstream f(tmp.path() + "/trials.db", std::ios::binary);
    for (int i = 0; i < 512; ++i) f << "this is not a database ";
  }
  std::string error;
  EXPECT_FALSE(TrialDb::Open(Options(tmp.path()), &error));
  EXPECT_NE(error.find(tmp.path() + "/trials.db"), std::string::npos) << error;
  EXPECT_NE(error.find("not readable"), std::string::npos) << error;
  EXPECT_NE(error.find("move it away"), std::string::npos) << error;
}

TEST(TrialDb, ForeignDatabaseIsAClearError) {
  testing::TempDir tmp("safefall-db");
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((tmp.path() + "/trials.db").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE other (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  std::string error;
  EXPECT_FALSE(TrialDb::Open(Options(tmp.path()), &error));
  EXPECT_NE(error.find("not a safefall trial database"), std::string::npos) << error;
}

TEST(TrialDb, LockedDatabaseIsAClearError) {
  testing::TempDir tmp("safefall-db");
  std::string error;
  ASSERT_TRUE(TrialDb::Open(Options(tmp.path()), &error)) << error;  // creates it, in WAL mode
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((tmp.path() + "/trials.db").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  EXPECT_FALSE(TrialDb::Open(Options(tmp.path()), &error));
  EXPECT_NE(error.find("locked by another process"), std::string::npos) << error;
  sqlite3_exec(raw, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  EXPECT_TRUE(TrialDb::Open(Options(tmp.path()), &error)) << error;
}

TEST(TrialDb, DefaultDataDirFollowsTheEnvironment) {
  const char* saved_home = std::getenv("HOME");
  const std::string home = saved_home ? saved_home : "";
  const char* saved_data = std::getenv("SAFEFALL_DATA_DIR");
  const std::string data = saved_data ? saved_data : "";
  unsetenv("SAFEFALL_DATA_DIR");
  unsetenv("XDG_DATA_HOME");
  setenv("HOME", "/home/x", 1);
  EXPECT_EQ(DefaultDataDir(), "/home/x/.local/share/safefall");
  setenv("XDG_DATA_HOME", "/data", 1);
  EXPECT_EQ(DefaultDataDir(), "/data/safefall");
  setenv("SAFEFALL_DATA_DIR", ":memory:", 1);
  EXPECT_EQ(DefaultDataDir(), ":memory:");
  unsetenv("SAFEFALL_DATA_DIR");
  unsetenv("XDG_DATA_HOME");
  if (saved_home) setenv("HOME", home.c_str(), 1);
  if (saved_data) setenv("SAFEFALL_DATA_DIR", data.c_str(), 1);
}

}  // namespace
}  // namespace safefall
