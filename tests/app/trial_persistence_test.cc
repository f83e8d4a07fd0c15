// `safefall serve --data DIR` as a user runs it: trials survive a restart and a kill -9 in the
// middle of a stream of trials (none the API had confirmed is lost), and a corrupt or locked
// database stops the server at startup with a message naming the file. Every server here uses
// its own temporary data directory.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "api/api_test_util.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

extern char** environ;

namespace safefall::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A `safefall serve` child process on an ephemeral port.
class ServeProcess {
 public:
  explicit ServeProcess(std::vector<std::string> args) {
    int out[2], err[2];
    if (pipe(out) != 0 || pipe(err) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_adddup2(&fa, err[1], 2);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    posix_spawn_file_actions_addclose(&fa, err[0]);
    args.insert(args.begin(), {SafefallBinary(), "serve", "--port", "0"});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, SafefallBinary(), &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    close(out[1]);
    close(err[1]);
    out_ = out[0];
    err_ = err[0];
    // The first stdout line names the port; an early exit leaves it 0.
    std::string line;
    char c;
    while (read(out_, &c, 1) == 1 && c != '\n') line += c;
    const auto at = line.find("http://127.0.0.1:");
    if (at != std::string::npos)
      port_ = static_cast<std::uint16_t>(std::stoi(line.substr(at + 17)));
  }
  ~ServeProcess() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      Wait();
    }
    close(out_);
    close(err_);
  }
  std::uint16_t port() const { return port_; }
  void Kill9() { kill(pid_, SIGKILL); }
  int Wait() {  // exit status, or 128 + signal
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string Stderr() {
    std::string s;
    char buf[1024];
    ssize_t n;
    while ((n = read(err_, buf, sizeof buf)) > 0) s.append(buf, static_cast<std::size_t>(n));
    return s;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1, err_ = -1;
  std::uint16_t port_ = 0;
  bool waited_ = false;
};

std::set<int> ListedIds(std::uint16_t port) {
  std::set<int> ids;
  const json list = Get(port, "/api/v1/trials?limit=1000").Json();
  if (!list.contains("trials")) return ids;
  for (const auto& t : list["trials"]) ids.insert(t["id"].get<int>());
  return ids;
}

const char* kTrial =
    R"({"push":{"heading_deg":0,"force_N":40,"duration_s":0.2},"max_time_s":0.5,"seed":1})";

TEST(TrialPersistence, TrialsSurviveARestart) {
  TempDir data("safefall-data");
  int id = 0;
  {
    ServeProcess serve({"--data", data.path(), "--objects", "none"});
    ASSERT_NE(serve.port(), 0) << serve.Stderr();
    const HttpResult r = Post(serve.port(), "/api/v1/trials", kTrial);
    ASSERT_EQ(r.status, 200) << r.body;
    id = r.Json()["id"];
  }  // killed
  ServeProcess again({"--data", data.path(), "--objects", "none"});
  ASSERT_NE(again.port(), 0) << again.Stderr();
  const HttpResult t = Get(again.port(), "/api/v1/trials/" + std::to_string(id));
  ASSERT_EQ(t.status, 200) << t.body;
  EXPECT_EQ(t.Json()["id"], id);
  EXPECT_TRUE(t.Json()["com_track"].is_array());
  EXPECT_TRUE(ListedIds(again.port()).count(id));
  // Ids continue after the stored ones.
  const HttpResult next = Post(again.port(), "/api/v1/trials", kTrial);
  ASSERT_EQ(next.status, 200);
  EXPECT_GT(next.Json()["id"].get<int>(), id);
}

// Clients stream trials; the server is killed with SIGKILL while several are in flight. Every
// trial whose POST had been answered with 200 is there after the restart.
TEST(TrialPersistence, KillNineLosesNoConfirmedTrial) {
  TempDir data("safefall-data");
  std::set<int> confirmed;
  std::mutex mutex;
  {
    ServeProcess serve({"--data", data.path(), "--objects", "none", "--trial-workers", "2"});
    ASSERT_NE(serve.port(), 0) << serve.Stderr();
    std::atomic<bool> stop{false};
    std::vector<std::thread> clients;
    for (int c = 0; c < 4; ++c) {
      clients.emplace_back([&] {
        while (!stop) {
          const HttpResult r = Post(serve.port(), "/api/v1/trials", kTrial);
          if (r.status != 200) continue;  // 409 (queue full) or the connection died
          std::lock_guard<std::mutex> lock(mutex);
          confirmed.insert(r.Json()["id"].get<int>());
        }
      });
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (confirmed.size() >= 6) break;
      }
      ASSERT_LT(std::chrono::steady_clock::now() - t0, 120s) << "trials too slow";
      std::this_thread::sleep_for(20ms);
    }
    serve.Kill9();  // trials are running on both workers now
    EXPECT_EQ(serve.Wait(), 128 + SIGKILL);
    stop = true;
    for (auto& t : clients) t.join();
  }
  ServeProcess again({"--data", data.path(), "--objects", "none"});
  ASSERT_NE(again.port(), 0) << again.Stderr();
  const std::set<int> listed = ListedIds(again.port());
  for (int id : confirmed) EXPECT_TRUE(listed.count(id)) << "confirmed trial " << id << " lost";
  EXPECT_GE(confirmed.size(), 6u);
}

TEST(TrialPersistence, CorruptDatabaseStopsTheServerWithAClearMessage) {
  TempDir data("safefall-data");
  {
    std::ofstream f(data.path() + "/trials.db", std::ios::binary);
    for (int i = 0; i < 512; ++i) f << "garbage ";
  }
  ServeProcess serve({"--data", data.path()});
  EXPECT_EQ(serve.port(), 0);
  EXPECT_EQ(serve.Wait(), 1);
  const std::string err = serve.Stderr();
  EXPECT_NE(err.find(data.path() + "/trials.db"), std::string::npos) << err;
  EXPECT_NE(err.find("not readable"), std::string::npos) << err;
}

TEST(TrialPersistence, LockedDatabaseOrBusyDirectoryStopsTheServerWithAClearMessage) {
  TempDir data("safefall-data");
  {
    ServeProcess first({"--data", data.path(), "--objects", "none"});
    ASSERT_NE(first.port(), 0) << first.Stderr();
    ServeProcess second({"--data", data.path(), "--objects", "none"});
    EXPECT_EQ(second.Wait(), 1);
    EXPECT_NE(second.Stderr().find("in use by another safefall server"), std::string::npos);
  }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((data.path() + "/trials.db").c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  ServeProcess serve({"--data", data.path()});
  EXPECT_EQ(serve.Wait(), 1);
  const std::string err = serve.Stderr();
  EXPECT_NE(err.find("locked by another process"), std::string::npos) << err;
  sqlite3_exec(raw, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
}

TEST(TrialPersistence, MemoryOptOutWritesNothing) {
  TempDir data("safefall-data");
  const std::string saved =
      std::getenv("SAFEFALL_DATA_DIR") ? std::getenv("SAFEFALL_DATA_DIR") : "";
  setenv("SAFEFALL_DATA_DIR", data.path().c_str(), 1);  // the default, were it not for :memory:
  {
    ServeProcess serve({"--data", ":memory:", "--objects", "none"});
    ASSERT_NE(serve.port(), 0) << serve.Stderr();
    ASSERT_EQ(Post(serve.port(), "/api/v1/trials", kTrial).status, 200);
  }
  if (saved.empty()) {
    unsetenv("SAFEFALL_DATA_DIR");
  } else {
    setenv("SAFEFALL_DATA_DIR", saved.c_str(), 1);
  }
  EXPECT_TRUE(fs::is_empty(data.path()));
}

}  // namespace
}  // namespace safefall::testing
