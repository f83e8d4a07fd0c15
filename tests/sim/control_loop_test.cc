// The ControlLoop (server/backend/control_loop.h) on the simulated NAO: a lost link (a read that
// fails) is an event, holds the controller (no commands) and restarts it when the link is back;
// phase changes are events, each once.
#include "server/backend/control_loop.h"

#include <gtest/gtest.h>

#include <vector>

#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/sim_robot.h"

namespace safefall {
namespace {

// The simulated robot behind a link that drops while `lost` is set (a network robot's failure).
class DroppingLink final : public RobotInterface {
 public:
  explicit DroppingLink(SimRobot& robot) : robot_(robot) {}
  SensorRead ReadSensors(SensorFrame& out) override {
    if (lost) {
      out.age_s += 0.01;  // the last reading gets older
      return SensorRead::kLinkLost;
    }
    return robot_.ReadSensors(out);
  }
  void WriteCommand(const JointCommand& command) override {
    ++writes;
    robot_.WriteCommand(command);
  }
  Capabilities GetCapabilities() const override { return robot_.GetCapabilities(); }
  bool ReadGroundTruth(GroundTruth& out) override { return robot_.ReadGroundTruth(out); }
  bool lost = false;
  int writes = 0;

 private:
  SimRobot& robot_;
};

TEST(ControlLoop, LostLinkIsAnEventHoldsTheControllerAndRecovers) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  ASSERT_TRUE(scene) << error;
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  SimRobot robot(world, Profile::Ideal(), 1);
  DroppingLink link(robot);
  auto controller = FallController::Create(std::string(DefaultModelDir()) + "/nao.xml", &error);
  ASSERT_TRUE(controller) << error;
  ControlLoop loop(link, *controller);
  std::vector<std::string> events;
  loop.SetEventSink([&](const TrialEvent& e) { events.push_back(e.event); });
  JointVector hold{};
  for (int j = 0; j < kNumJoints; ++j) hold[j] = world.data()->qpos[scene->joint_qpos[j]];
  robot.Reset(1, hold);
  loop.Reset(hold);
  auto tick = [&] {
    const bool fresh = loop.Control();
    robot.ApplyDueCommands();
    EXPECT_TRUE(world.Step());
    return fresh;
  };
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(tick());
  const std::uint64_t seq = loop.sensors().sequence;
  EXPECT_EQ(seq, 21u);  // the reset read + 20 ticks
  const int writes = link.writes;
  link.lost = true;
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(tick());
  EXPECT_TRUE(loop.link_lost());
  EXPECT_EQ(link.writes, writes) << "commands were written to a lost link";
  EXPECT_EQ(loop.sensors().sequence, seq);  // no new reading
  EXPECT_GT(loop.sensors().age_s, 0.05);
  link.lost = false;
  EXPECT_TRUE(tick());
  EXPECT_FALSE(loop.link_lost());
  EXPECT_EQ(link.writes, writes + 1);
  EXPECT_EQ(controller->status().phase, FallPhase::kBalancing);
  EXPECT_EQ(events, (std::vector<std::string>{"link_lost", "link_restored"}));
}

}  // namespace
}  // namespace safefall
