// The backend seam (server/backend/live_backend.h): the session runs any LiveBackend, reports
// its capabilities, and answers the operations a backend cannot do with 409 conflict naming the
// capability — never a silent no-op. The simulator backend can do everything.
#include "server/backend/live_backend.h"

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "server/session/live_session.h"
#include "server/sim/sim_backend.h"
#include "tests/support/await_command.h"
#include "tests/support/still_robot_backend.h"

namespace safefall {
namespace {

using namespace std::chrono_literals;

using testing::Await;

TEST(LiveBackend, SimulatorCanDoEverything) {
  std::string error;
  auto sim = SimBackend::Create(SimBackendOptions{}, &error);
  ASSERT_NE(sim, nullptr) << error;
  const BackendCapabilities c = sim->capabilities();
  EXPECT_EQ(c.backend, "sim");
  EXPECT_TRUE(c.has_ground_truth);
  EXPECT_TRUE(c.can_push);
  EXPECT_TRUE(c.can_reset);
  EXPECT_TRUE(c.can_pause);
  EXPECT_TRUE(c.objects_in_physics);
  EXPECT_DOUBLE_EQ(c.control_period_s, 0.001);
  ApiError e;
  ASSERT_TRUE(sim->SetProfile(Profile::NaoHardware(), &e)) << e.message;
  EXPECT_DOUBLE_EQ(sim->capabilities().control_period_s, 0.033);
}

class RobotSessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    live_ = LiveSession::Create(LiveSessionOptions{},
                                std::make_unique<testing::StillRobotBackend>(0.01), &store_);
    ASSERT_NE(live_, nullptr);
    live_->Start();
  }
  void TearDown() override { live_->Stop(); }
  TrialStore store_;
  std::unique_ptr<LiveSession> live_;
};

TEST_F(RobotSessionTest, OptionalOperationsAreRefusedNamingTheCapability) {
  PushSpec push;
  push.force_N = 30;
  push.duration_s = 0.1;
  const CommandOutcome p = Await([&](LiveSession::Done d) { live_->Push(push, std::move(d)); });
  EXPECT_EQ(p.error.code, "conflict");
  EXPECT_NE(p.error.message.find("push needs a simulated backend (can_push)"), std::string::npos)
      << p.error.message;
  EXPECT_NE(p.error.message.find("push the real robot by hand"), std::string::npos);
  const CommandOutcome r =
      Await([&](LiveSession::Done d) { live_->Reset("stand", 0, std::move(d)); });
  EXPECT_EQ(r.error.code, "conflict");
  EXPECT_NE(r.error.message.find("can_reset"), std::string::npos) << r.error.message;
  SimCommand pause;
  pause.action = SimCommand::Action::kPause;
  const CommandOutcome s = Await([&](LiveSession::Done d) { live_->Control(pause, std::move(d)); });
  EXPECT_EQ(s.error.code, "conflict");
  EXPECT_NE(s.error.message.find("can_pause"), std::string::npos) << s.error.message;
  EXPECT_FALSE(s.sim.paused);
}

TEST_F(RobotSessionTest, ConfigurationWorksAndTheRobotPacesTheLoop) {
  const CommandOutcome c = Await([&](LiveSession::Done d) {
    live_->UpdateController(
        [](FallControllerConfig cfg) {
          cfg.trigger_lean_deg = 12.0;
          return cfg;
        },
        std::move(d));
  });
  ASSERT_TRUE(c.ok()) << c.error.message;
  EXPECT_DOUBLE_EQ(c.controller.trigger_lean_deg, 12.0);
  EXPECT_EQ(live_->Capabilities().backend, "still_robot");
  EXPECT_FALSE(live_->Capabilities().can_push);
  EXPECT_EQ(live_->LatestSnapshot()->backend, "still_robot");
  const double t0 = live_->LatestSnapshot()->time_s;
  std::this_thread::sleep_for(300ms);
  EXPECT_GT(live_->LatestSnapshot()->time_s, t0) << "the robot's ticks did not advance the loop";
  EXPECT_GT(live_->Stats().control_steps, 0u);
}

}  // namespace
}  // namespace safefall
