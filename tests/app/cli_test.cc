// The `safefall` executable as a user runs it: help, trial, bad input, sweep, shards + merge.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "server/common/build_paths.h"
#include "support/test_paths.h"

namespace {

struct ExecResult {
  int status = -1;
  std::string out;  // stdout + stderr
};

ExecResult Exec(const std::string& args) {
  const std::string cmd = std::string(safefall::testing::SafefallBinary()) + " " + args + " 2>&1";
  ExecResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// A fresh directory per test, removed when the test ends.
class ScopedTempDir {
 public:
  ScopedTempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("safefall-cli-" + std::to_string(::getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::create_directories(path_);
  }
  ~ScopedTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

TEST(Cli, EveryCommandHasHelp) {
  for (const char* c :
       {"--help", "serve --help", "trial --help", "sweep --help", "sweep-merge --help"}) {
    const ExecResult r = Exec(c);
    EXPECT_EQ(r.status, 0) << c;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << c;
    EXPECT_EQ(r.out.find("%%"), std::string::npos) << c << ": printf escaping in plain text";
  }
  EXPECT_EQ(Exec("frobnicate").status, 2);
}

TEST(Cli, TrialPrintsTheResult) {
  const ExecResult r =
      Exec("trial --json '{\"push\": {\"heading_deg\": 0, \"force_N\": 20, \"duration_s\": 0.3}}'");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["fell"].get<bool>());
  EXPECT_LE(std::abs(j["fall_heading_deg"].get<double>()), 15.0);
  EXPECT_FALSE(j["com_track"].empty());
  EXPECT_TRUE(j.contains("objects_hit"));
  EXPECT_TRUE(j.contains("events"));
}

TEST(Cli, BadTrialRequestNamesTheFieldAndFails) {
  const ExecResult r = Exec(
      "trial --json '{\"push\": {\"heading_deg\": 0, \"force_N\": 9000, \"duration_s\": 0.3}}'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("force_N"), std::string::npos) << r.out;
  EXPECT_EQ(Exec("trial --json '{not json'").status, 2);
  EXPECT_EQ(Exec("trial").status, 2);
  EXPECT_EQ(Exec("trial --file /nonexistent.json").status, 2);
}

TEST(Cli, ModelThatFailsToLoadPrintsMujocosError) {
  const ScopedTempDir temp;
  const std::string dir = temp.str();
  // The robot loads (the controller's kinematics need it), the scene does not.
  std::filesystem::copy_file(std::string(safefall::DefaultModelDir()) + "/nao.xml",
                             dir + "/nao.xml", std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "/scene.xml")
      << "<mujoco><worldbody><geom type=\"bogus\"/></worldbody></mujoco>";
  const ExecResult r = Exec("trial --model-dir " + dir +
                            " --json '{\"push\": {\"heading_deg\": 0, \"force_N\": 20, "
                            "\"duration_s\": 0.3}}'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("MuJoCo"), std::string::npos) << r.out;
}

TEST(Cli, ShardedSweepMergesToTheFullSweep) {
  const ScopedTempDir temp;
  const std::string dir = temp.str();
  const std::string common =
      " --headings 0,90,180,-90 --forces 20 --quiet --threads 2 --model-dir " +
      std::string(safefall::DefaultModelDir());
  for (const std::string& args :
       {" --out " + dir + "/full.jsonl", " --shard 0/2 --out " + dir + "/s0.jsonl",
        " --shard 1/2 --out " + dir + "/s1.jsonl"}) {
    const ExecResult r = Exec("sweep" + common + args);
    ASSERT_EQ(r.status, 0) << r.out;
  }
  const ExecResult merge =
      Exec("sweep-merge " + dir + "/s0.jsonl " + dir + "/s1.jsonl --out " + dir + "/merged.jsonl");
  ASSERT_EQ(merge.status, 0) << merge.out;
  // Same trials, same outcomes, as the unsharded sweep (lines ordered by index after merging).
  std::ifstream full(dir + "/full.jsonl"), merged(dir + "/merged.jsonl");
  std::map<int, nlohmann::json> a, b;
  std::string line;
  while (std::getline(full, line)) {
    auto j = nlohmann::json::parse(line);
    a[j["index"].get<int>()] = j;
  }
  while (std::getline(merged, line)) {
    auto j = nlohmann::json::parse(line);
    b[j["index"].get<int>()] = j;
  }
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [i, j] : a) EXPECT_EQ(j["fall_heading_deg"], b[i]["fall_heading_deg"]) << i;
  EXPECT_TRUE(std::filesystem::exists(dir + "/merged.map.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/full.summary.json"));
  // A missing shard is reported.
  EXPECT_EQ(Exec("sweep-merge " + dir + "/s0.jsonl --out " + dir + "/partial.jsonl").status, 1);
}

// The backend registry (server/app/backend_registry.cc): an unknown backend is a usage error
// naming the backends there are, before anything starts.
TEST(Cli, ServeNamesTheBackendsItHas) {
  const ExecResult r = Exec("serve --backend warp_drive --port 0");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--backend must be one of: sim"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warp_drive"), std::string::npos) << r.out;
}

// A robot is paced by its own frames: --paused with --robot is a usage error (it was accepted and
// ignored), before any connection is tried.
TEST(Cli, ServeRefusesPausedWithARobot) {
  const ExecResult r = Exec("serve --robot 127.0.0.1:9 --paused --port 0 --data :memory:");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--paused: a robot cannot be paused"), std::string::npos) << r.out;
}

TEST(Cli, FakeNaoRejectsABadFootShapeOrMode) {
  ExecResult r = Exec("fake-nao --foot-shape round");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--foot-shape must be curved or rectangular, got 'round'"),
            std::string::npos)
      << r.out;
  r = Exec("fake-nao --mode v7");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--mode must be lola or dcm"), std::string::npos) << r.out;
}

TEST(Cli, SweepRejectsBadFlags) {
  EXPECT_EQ(Exec("sweep --strategies fly").status, 2);
  EXPECT_EQ(Exec("sweep --shard 3/2").status, 2);
  EXPECT_EQ(Exec("sweep --forces 1e9").status, 2);
  EXPECT_EQ(Exec("sweep --headings").status, 2);
}

}  // namespace

namespace {

// The avoidance benchmark through the CLI: help, a bad flag named, and shards that merge to the
// same summary as the unsharded run (probe, none and auto only: --no-actions keeps it quick).
TEST(Cli, AvoidanceBenchmarkShardsMergeAndBadFlagsAreNamed) {
  const ExecResult help = Exec("sweep --avoidance --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("avoidable"), std::string::npos);
  const ExecResult bad = Exec("sweep --avoidance --forces 5");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("--forces"), std::string::npos);
  ScopedTempDir dir;
  const std::string d = dir.str();
  const std::string common = " --avoidance --cases 3 --no-actions --threads 1 --seed 4";
  ASSERT_EQ(Exec("sweep" + common + " --out " + d + "/full.jsonl").status, 0);
  ASSERT_EQ(Exec("sweep" + common + " --shard 0/2 --out " + d + "/s0.jsonl").status, 0);
  ASSERT_EQ(Exec("sweep" + common + " --shard 1/2 --out " + d + "/s1.jsonl").status, 0);
  ASSERT_EQ(Exec("sweep --avoidance --merge " + d + "/s0.jsonl " + d + "/s1.jsonl --out " + d +
                 "/merged.jsonl")
                .status,
            0);
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string full = read(d + "/full.summary.json");
  EXPECT_FALSE(full.empty());
  EXPECT_EQ(read(d + "/merged.summary.json"), full);
  EXPECT_NE(read(d + "/full.map.svg").find("<svg"), std::string::npos);
}

}  // namespace
