// NaoRobot over the real link to the bridge driving the fake NAO (three processes' worth of
// code, loopback only): the RobotInterface contract, and what is particular to a robot backend.
#include "server/nao/nao_robot.h"

#include <gtest/gtest.h>

#include "nao_processes.h"
#include "tests/support/robot_interface_contract.h"

namespace safefall {
namespace {

struct NaoBackendState {
  std::unique_ptr<testing::FakeNaoRig> rig;
  std::unique_ptr<NaoRobot> robot;
  JointCommand last;
  bool has_last = false;
};

// A RobotInterface wrapper that remembers the last command, so that `advance` can keep answering
// every robot cycle (the bridge's watchdog would otherwise take over after 100 ms).
class RecordingNao final : public RobotInterface {
 public:
  explicit RecordingNao(NaoBackendState* s) : s_(s) {}
  SensorRead ReadSensors(SensorFrame& out) override { return s_->robot->ReadSensors(out); }
  void WriteCommand(const JointCommand& c) override {
    s_->last = c;
    s_->has_last = true;
    s_->robot->WriteCommand(c);
  }
  Capabilities GetCapabilities() const override { return s_->robot->GetCapabilities(); }

 private:
  NaoBackendState* s_;
};

testing::ContractBackend MakeNao() {
  auto state = std::make_shared<NaoBackendState>();
  state->rig = std::make_unique<testing::FakeNaoRig>("lola");
  EXPECT_TRUE(state->rig->ok()) << "fake NAO or bridge did not start";
  NaoLinkOptions o;
  o.port = state->rig->link_port;
  state->robot = std::make_unique<NaoRobot>(o);
  std::string error;
  EXPECT_TRUE(state->robot->Connect(&error)) << error;
  auto wrapper = std::make_shared<RecordingNao>(state.get());
  testing::ContractBackend b;
  b.robot = std::shared_ptr<RobotInterface>(wrapper.get(), [state, wrapper](RobotInterface*) {});
  b.advance = [state](double seconds) {
    const double t0 = state->robot->latest().t_robot_s;
    while (state->robot->latest().t_robot_s - t0 < seconds - 0.006) {
      ASSERT_TRUE(state->robot->WaitForFrame(0.5)) << "link lost";
      if (state->has_last) state->robot->WriteCommand(state->last);
    }
  };
  b.name = "nao/fake_nao_lola";
  return b;
}

using testing::RobotInterfaceContract;
INSTANTIATE_TEST_SUITE_P(NaoRobot, RobotInterfaceContract, ::testing::Values(&MakeNao),
                         [](const auto&) { return "FakeNaoOverBridge"; });

TEST(NaoRobot, HelloDescribesTheRobotAndCapabilitiesAreAHardwareOnes) {
  testing::FakeNaoRig rig;
  ASSERT_TRUE(rig.ok());
  NaoLinkOptions o;
  o.port = rig.link_port;
  NaoRobot robot(o);
  std::string error;
  ASSERT_TRUE(robot.Connect(&error)) << error;
  EXPECT_EQ(robot.link().hello().robot, link::RobotKind::kV6);
  EXPECT_EQ(robot.link().hello().body_id, "FAKE-NAO-0001");
  EXPECT_NEAR(robot.GetCapabilities().control_period_s, 0.012, 1e-9);
  EXPECT_FALSE(robot.GetCapabilities().has_joint_velocities);
  EXPECT_FALSE(robot.GetCapabilities().has_yaw);
  GroundTruth truth;
  EXPECT_FALSE(robot.ReadGroundTruth(truth));
  EXPECT_EQ(robot.latest().safety, link::SafetyState::kHold);  // nothing commanded yet
}

TEST(NaoRobot, EmergencyStopCutsStiffnessAtTheRobot) {
  testing::FakeNaoRig rig;
  ASSERT_TRUE(rig.ok());
  NaoLinkOptions o;
  o.port = rig.link_port;
  NaoRobot robot(o);
  std::string error;
  ASSERT_TRUE(robot.Connect(&error)) << error;
  JointCommand hold;
  SensorFrame s;
  EXPECT_EQ(robot.ReadSensors(s), SensorRead::kFresh);
  hold.q_target_rad = s.q_rad;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(robot.WaitForFrame(0.5));
    robot.WriteCommand(hold);
  }
  ASSERT_TRUE(robot.EmergencyStop());
  // The bridge reports the latched e-stop within a few frames; commands do not release it.
  for (int i = 0; i < 50 && robot.latest().safety != link::SafetyState::kEstop; ++i) {
    ASSERT_TRUE(robot.WaitForFrame(0.5));
    robot.WriteCommand(hold);
  }
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(robot.WaitForFrame(0.5));
    robot.WriteCommand(hold);
  }
  EXPECT_EQ(robot.latest().safety, link::SafetyState::kEstop);
  EXPECT_EQ(rig.Control({{"op", "state"}})["stiffness_max"].get<double>(), 0.0);
  robot.RequestRearm();
  for (int i = 0; i < 50 && robot.latest().safety != link::SafetyState::kActive; ++i) {
    ASSERT_TRUE(robot.WaitForFrame(0.5));
    robot.WriteCommand(hold);
  }
  EXPECT_EQ(robot.latest().safety, link::SafetyState::kActive);
}

}  // namespace
}  // namespace safefall
