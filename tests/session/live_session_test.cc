// The live session loop (server/session): pacing, pause/step/resume, the mailbox contract (one
// reply per command, rejected commands change nothing), events, live trials, the trial store
// and the trial runner (off the loop thread).
#include "server/session/live_session.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <future>
#include <mutex>
#include <set>
#include <thread>

#include "server/common/build_paths.h"
#include "server/session/trial_runner.h"
#include "server/session/trial_store.h"
#include "server/sim/sim_backend.h"
#include "tests/support/await_command.h"

namespace safefall {
namespace {

using namespace std::chrono_literals;

using testing::Await;

class LiveSessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    auto backend = SimBackend::Create(SimBackendOptions{}, &error);
    ASSERT_NE(backend, nullptr) << error;
    live_ = LiveSession::Create(LiveSessionOptions{}, std::move(backend), &store_);
    live_->SetEventSink([this](const SessionEvent& e) {
      std::lock_guard<std::mutex> lock(events_mutex_);
      events_.push_back(e);
      events_cv_.notify_all();
    });
  }
  void TearDown() override {
    if (live_) live_->Stop();
  }

  bool WaitForEvent(const std::string& name, std::chrono::milliseconds timeout,
                    SessionEvent* out = nullptr) {
    std::unique_lock<std::mutex> lock(events_mutex_);
    return events_cv_.wait_for(lock, timeout, [&] {
      for (const auto& e : events_) {
        if (e.event == name) {
          if (out) *out = e;
          return true;
        }
      }
      return false;
    });
  }

  SimStatus Control(SimCommand::Action action, int steps = 1, double speed = 1.0) {
    SimCommand c;
    c.action = action;
    c.steps = steps;
    c.speed = speed;
    const CommandOutcome o = Await([&](LiveSession::Done d) { live_->Control(c, std::move(d)); });
    EXPECT_TRUE(o.ok()) << o.error.message;
    return o.sim;
  }

  TrialStore store_{10};
  std::unique_ptr<LiveSession> live_;
  std::mutex events_mutex_;
  std::condition_variable events_cv_;
  std::vector<SessionEvent> events_;
};

TEST_F(LiveSessionTest, PacedToWallClockNeverAhead) {
  live_->Start();
  const double t0 = live_->LatestSnapshot()->time_s;
  const auto w0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(1500ms);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const double sim_s = live_->LatestSnapshot()->time_s - t0;
  // Never faster than the wall clock (one publish period of slack); real time on an idle
  // machine (the benchmark reports the exact factor), and it must at least move on a busy one.
  EXPECT_LE(sim_s, wall_s + 0.02);
  EXPECT_GE(sim_s, 0.2 * wall_s);
  EXPECT_GT(live_->Stats().publishes, 50u);
}

TEST_F(LiveSessionTest, SpeedFactorScalesPacing) {
  live_->Start();
  Control(SimCommand::Action::kSetSpeed, 1, 0.25);
  const double t0 = live_->LatestSnapshot()->time_s;
  std::this_thread::sleep_for(1000ms);
  const double sim_s = live_->LatestSnapshot()->time_s - t0;
  EXPECT_LE(sim_s, 0.25 * 1.0 + 0.05);
  EXPECT_GT(sim_s, 0.05);
  EXPECT_DOUBLE_EQ(live_->LatestSnapshot()->speed, 0.25);
}

TEST_F(LiveSessionTest, PauseStepResume) {
  live_->Start();
  const SimStatus paused = Control(SimCommand::Action::kPause);
  EXPECT_TRUE(paused.paused);
  const double t0 = live_->LatestSnapshot()->time_s;
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(live_->LatestSnapshot()->time_s, t0) << "time moved while paused";
  const SimStatus stepped = Control(SimCommand::Action::kStep, 7);
  const double period_s = 0.001;  // ideal profile: 1 kHz
  EXPECT_NEAR(stepped.time_s - t0, 7 * period_s, 1e-9);
  EXPECT_NEAR(live_->LatestSnapshot()->time_s - t0, 7 * period_s, 1e-9);
  const SimStatus resumed = Control(SimCommand::Action::kResume);
  EXPECT_FALSE(resumed.paused);
  std::this_thread::sleep_for(300ms);
  EXPECT_GT(live_->LatestSnapshot()->time_s, stepped.time_s);
}

TEST_F(LiveSessionTest, StepWhileRunningIsAConflictAndChangesNothing) {
  live_->Start();
  SimCommand c;
  c.action = SimCommand::Action::kStep;
  c.steps = 100;
  const CommandOutcome o = Await([&](LiveSession::Done d) { live_->Control(c, std::move(d)); });
  EXPECT_EQ(o.error.code, "conflict");
  EXPECT_FALSE(o.sim.paused);
}

TEST_F(LiveSessionTest, RejectedCommandsChangeNothing) {
  live_->Start();
  const LiveConfig before = live_->Config();
  PushSpec push;
  push.force_N = 10;
  push.duration_s = 0.1;
  push.body = "no_such_body";
  CommandOutcome o = Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); });
  EXPECT_EQ(o.error.code, "not_found");
  EXPECT_FALSE(live_->LatestSnapshot()->push.has_value());
  Profile bad = Profile::Ideal();
  bad.control_period_s = 0.00123;  // not a multiple of the physics step
  o = Await([&](LiveSession::Done d) { live_->SetProfile(bad, std::move(d)); });
  EXPECT_EQ(o.error.code, "bad_request");
  o = Await([&](LiveSession::Done d) { live_->Reset("handstand", 0, std::move(d)); });
  EXPECT_EQ(o.error.code, "bad_request");
  const LiveConfig after = live_->Config();
  EXPECT_EQ(after.profile.control_period_s, before.profile.control_period_s);
  EXPECT_EQ(after.pose, before.pose);
  EXPECT_EQ(after.objects.size(), before.objects.size());
}

TEST_F(LiveSessionTest, AcceptedCommandsAreVisibleWhenTheReplyArrives) {
  live_->Start();
  const CommandOutcome o = Await([&](LiveSession::Done d) {
    live_->UpdateController(
        [](const FallControllerConfig& c) {
          FallControllerConfig n = c;
          n.support_action = SupportAction::kLiftRight;
          n.target_heading_deg = 45.0;
          return n;
        },
        std::move(d));
  });
  ASSERT_TRUE(o.ok()) << o.error.message;
  EXPECT_EQ(o.controller.support_action, SupportAction::kLiftRight);
  // The snapshot published before the reply already carries the new config.
  EXPECT_EQ(live_->LatestSnapshot()->controller_config.support_action, SupportAction::kLiftRight);
  EXPECT_EQ(live_->Config().controller.target_heading_deg, 45.0);

  ObjectSpec vase;
  vase.name = "vase";
  vase.x_m = 0.5;
  const CommandOutcome so =
      Await([&](LiveSession::Done d) { live_->SetObjects({vase}, std::move(d)); });
  ASSERT_TRUE(so.ok()) << so.error.message;
  ASSERT_EQ(live_->Config().objects.size(), 1u);
  EXPECT_EQ(live_->Config().objects[0].name, "vase");
  bool model_has_vase = false;
  for (const auto& g : live_->Model()->geoms)
    model_has_vase |= g.body == "world" && g.type == "cylinder";
  EXPECT_TRUE(model_has_vase);
}

TEST_F(LiveSessionTest, EveryCommandGetsExactlyOneReplyUnderConcurrency) {
  live_->Start();
  std::atomic<int> replies{0}, ok{0};
  constexpr int kThreads = 4, kPerThread = 50;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        live_->UpdateController(
            [t](const FallControllerConfig& c) {
              FallControllerConfig n = c;
              n.inertia_shaping = (t % 2) == 0;
              return n;
            },
            [&](CommandOutcome o) {
              ++replies;
              if (o.ok()) ++ok;
            });
      }
    });
  }
  for (auto& th : threads) th.join();
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (replies < kThreads * kPerThread && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(replies.load(), kThreads * kPerThread);
  EXPECT_GT(ok.load(), 0);
}

TEST_F(LiveSessionTest, StopAnswersQueuedCommands) {
  // Never started: commands queue up; Stop answers each of them.
  std::atomic<int> unavailable{0};
  for (int i = 0; i < 5; ++i) {
    live_->Reset("stand", 0, [&](CommandOutcome o) {
      if (o.error.code == "backend_unavailable") ++unavailable;
    });
  }
  live_->Stop();
  EXPECT_EQ(unavailable.load(), 5);
  CommandOutcome late = Await([&](LiveSession::Done d) { live_->Reset("stand", 0, std::move(d)); });
  EXPECT_EQ(late.error.code, "backend_unavailable");
}

TEST_F(LiveSessionTest, ResetEmitsEventAndReturnsSnapshot) {
  live_->Start();
  const CommandOutcome o =
      Await([&](LiveSession::Done d) { live_->Reset("single_support_left", 3, std::move(d)); });
  ASSERT_TRUE(o.ok()) << o.error.message;
  ASSERT_NE(o.snapshot, nullptr);
  EXPECT_LT(o.snapshot->time_s, 0.05);
  EXPECT_EQ(live_->Config().pose, "single_support_left");
  EXPECT_TRUE(WaitForEvent("reset", 2s));
}

TEST_F(LiveSessionTest, LivePushProducesAStoredLiveTrial) {
  live_->Start();
  PushSpec push;
  push.heading_deg = 0;
  push.force_N = 60;
  push.duration_s = 0.25;
  const CommandOutcome o = Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); });
  ASSERT_TRUE(o.ok()) << o.error.message;
  EXPECT_GT(o.push_id, 0);
  EXPECT_TRUE(WaitForEvent("push_started", 2s));
  SessionEvent done;
  ASSERT_TRUE(WaitForEvent("trial_done", 30s, &done)) << "the live trial never finished";
  auto stored = store_.Get(done.trial_id);
  ASSERT_NE(stored, nullptr);
  EXPECT_EQ(stored->source, "live");
  EXPECT_FALSE(stored->com_track.empty());
}

// Defect 4 (issue 12): a push on a robot that has already fallen must not emit a second
// "fallen": the backend's control loop is the one emitter, on the phase change only.
TEST_F(LiveSessionTest, PushOnAFallenRobotEmitsNoSecondFallen) {
  live_->Start();
  PushSpec push;
  push.heading_deg = 0;
  push.force_N = 60;
  push.duration_s = 0.25;
  ASSERT_TRUE(Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); }).ok());
  ASSERT_TRUE(WaitForEvent("fallen", 30s)) << "the robot never fell";
  ASSERT_TRUE(WaitForEvent("trial_done", 30s));
  // A push on the fallen robot is refused (409 reset_first), so it starts nothing to announce.
  EXPECT_EQ(Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); }).error.code,
            "conflict");
  std::this_thread::sleep_for(600ms);
  std::lock_guard<std::mutex> lock(events_mutex_);
  int fallen = 0, pushes = 0;
  for (const SessionEvent& e : events_) {
    fallen += e.event == "fallen";
    pushes += e.event == "push_started";
  }
  EXPECT_EQ(pushes, 1);
  EXPECT_EQ(fallen, 1) << "a spurious fallen after the refused push";
}

// One emitter per event: each finished live trial is announced exactly once.
TEST_F(LiveSessionTest, EachLiveTrialIsAnnouncedOnce) {
  live_->Start();
  PushSpec push;
  push.force_N = 60;
  push.duration_s = 0.25;
  ASSERT_TRUE(Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); }).ok());
  ASSERT_TRUE(WaitForEvent("trial_done", 30s));
  std::this_thread::sleep_for(300ms);
  std::lock_guard<std::mutex> lock(events_mutex_);
  int done = 0;
  for (const SessionEvent& e : events_) done += e.event == "trial_done";
  EXPECT_EQ(done, 1);
  EXPECT_EQ(store_.List().size(), 1u);
}

// Pushes only from a standing robot: after a fall the push is refused (409 conflict naming
// reset_first, nothing changes, no junk trial); with reset_first the robot is reset into its pose
// and pushed. The live phase ends with the trial: fallen as soon as the trial recorded the fall.
TEST_F(LiveSessionTest, PushNeedsAStandingRobotAndThePhaseEndsWithTheTrial) {
  live_->Start();
  PushSpec push;
  push.heading_deg = 0;
  push.force_N = 60;
  push.duration_s = 0.25;
  CommandOutcome o = Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); });
  ASSERT_TRUE(o.ok()) << o.error.message;
  SessionEvent done;
  ASSERT_TRUE(WaitForEvent("trial_done", 30s, &done));
  auto first = store_.Get(done.trial_id);
  ASSERT_NE(first, nullptr);
  ASSERT_TRUE(first->fell);
  // The trial is over: the phase says fallen now, even while the controller's own detection lags.
  for (int i = 0; i < 50 && live_->LatestSnapshot()->controller_status.phase != FallPhase::kFallen;
       ++i) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(live_->LatestSnapshot()->controller_status.phase, FallPhase::kFallen);
  const std::size_t trials_before = store_.size();
  o = Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); });
  EXPECT_EQ(o.error.code, "conflict");
  EXPECT_EQ(o.error.field, "reset_first");
  EXPECT_NE(o.error.message.find("fell"), std::string::npos) << o.error.message;
  EXPECT_FALSE(live_->LatestSnapshot()->push.has_value());
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(store_.size(), trials_before);
  // reset_first: reset into the pose, then pushed from standing.
  o = Await([&](LiveSession::Done d) { live_->Push(push, /*reset_first=*/true, std::move(d)); });
  ASSERT_TRUE(o.ok()) << o.error.message;
  EXPECT_LT(o.applied_at_s, 0.05) << "the push should act right after the reset";
  EXPECT_TRUE(WaitForEvent("reset", 2s));
}

TEST(TrialStore, KeepsTheMostRecentWithIncreasingIds) {
  TrialStore store(3);
  for (int i = 0; i < 5; ++i) store.Add(TrialResult{});
  EXPECT_EQ(store.size(), 3u);
  EXPECT_EQ(store.Get(1), nullptr);
  EXPECT_EQ(store.Get(2), nullptr);
  ASSERT_NE(store.Get(4), nullptr);
  EXPECT_EQ(store.Get(4)->id, 4);
  const auto list = store.List();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0]->id, 5);
  EXPECT_EQ(list[2]->id, 3);
}

TEST(TrialStore, ConcurrentAddsGetUniqueIds) {
  TrialStore store(1000);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 100; ++i) store.Add(TrialResult{});
    });
  }
  for (auto& t : threads) t.join();
  std::set<int> ids;
  for (const auto& r : store.List()) ids.insert(r->id);
  EXPECT_EQ(ids.size(), 400u);
  EXPECT_EQ(*ids.begin(), 1);
  EXPECT_EQ(*ids.rbegin(), 400);
}

TEST_F(LiveSessionTest, TrialRunnerRunsOffTheLoopAndNeverDisturbsIt) {
  live_->Start();
  TrialRunnerOptions options;
  options.max_pending = 1;
  TrialRunner runner(options, &store_);
  TrialRequest request;
  request.push.force_N = 40;
  request.push.duration_s = 0.2;
  request.max_time_s = 1.0;
  const LiveConfig before = live_->Config();
  std::promise<std::pair<std::shared_ptr<const TrialResult>, ApiError>> promise;
  auto future = promise.get_future();
  const double live_t0 = live_->LatestSnapshot()->time_s;
  ASSERT_TRUE(runner.Submit(request, [&](std::shared_ptr<const TrialResult> r, ApiError e) {
    promise.set_value({std::move(r), std::move(e)});
  }));
  // The queue holds one: a second trial is refused while the first runs.
  EXPECT_FALSE(runner.Submit(request, [](std::shared_ptr<const TrialResult>, ApiError) {}));
  ASSERT_EQ(future.wait_for(60s), std::future_status::ready);
  auto [result, error] = future.get();
  ASSERT_NE(result, nullptr) << error.message;
  EXPECT_EQ(result->source, "api");
  EXPECT_EQ(store_.Get(result->id), result);
  // The live simulation kept running and its configuration is untouched.
  EXPECT_GT(live_->LatestSnapshot()->time_s, live_t0);
  EXPECT_FALSE(live_->LatestSnapshot()->push.has_value());
  EXPECT_EQ(live_->Config().pose, before.pose);
}

}  // namespace
}  // namespace safefall

namespace safefall {
namespace {

// Defect 2 (issue 12): a profile change whose rebuild fails is an error, and changes nothing
// (the old code reported success). The rebuild fails here because the model files are gone.
TEST(LiveSessionProfile, FailedRebuildIsReportedAndChangesNothing) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("safefall_profile_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* f : {"scene.xml", "nao.xml"}) {
    std::filesystem::copy_file(std::filesystem::path(DefaultModelDir()) / f, dir / f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  SimBackendOptions options;
  options.sim.model_dir = dir.string();
  std::string error;
  auto backend = SimBackend::Create(options, &error);
  ASSERT_NE(backend, nullptr) << error;
  std::filesystem::remove_all(dir);
  TrialStore store;
  auto live = LiveSession::Create(LiveSessionOptions{}, std::move(backend), &store);
  live->Start();
  Profile hw = Profile::NaoHardware();
  const CommandOutcome o = Await([&](LiveSession::Done d) { live->SetProfile(hw, std::move(d)); });
  EXPECT_FALSE(o.ok()) << "a failed profile change reported success";
  EXPECT_EQ(o.error.code, "bad_request");
  EXPECT_EQ(o.error.field, "profile");
  EXPECT_EQ(live->Config().profile.name, "ideal");
  live->Stop();
}

}  // namespace
}  // namespace safefall
