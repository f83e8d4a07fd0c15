// SimRobot runs the RobotInterface contract, plus checks of its own (profile noise, latency).
#include "server/sim/sim_robot.h"

#include <gtest/gtest.h>

#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "tests/support/robot_interface_contract.h"

namespace safefall {
namespace {

struct SimBackendState {
  std::unique_ptr<MujocoWorld> world;
  std::unique_ptr<SimRobot> robot;
};

testing::ContractBackend MakeBackend(const Profile& profile, const std::string& name) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error, profile.foot_shape);
  EXPECT_TRUE(scene) << error;
  auto state = std::make_shared<SimBackendState>();
  state->world = std::make_unique<MujocoWorld>(scene);
  state->world->ResetToKeyframe(scene->KeyframeOf("stand"));
  state->robot = std::make_unique<SimRobot>(*state->world, profile, 1);
  JointVector q{};
  for (int j = 0; j < kNumJoints; ++j) q[j] = state->world->data()->qpos[scene->joint_qpos[j]];
  state->robot->Reset(1, q);
  testing::ContractBackend b;
  b.robot = std::shared_ptr<RobotInterface>(state, state->robot.get());
  b.advance = [state](double seconds) {
    const int n = static_cast<int>(std::lround(seconds / state->world->timestep_s()));
    for (int i = 0; i < n; ++i) {
      state->robot->ApplyDueCommands();
      ASSERT_TRUE(state->world->Step());
    }
  };
  b.name = name;
  return b;
}

testing::ContractBackend MakeIdeal() { return MakeBackend(Profile::Ideal(), "sim/ideal"); }
testing::ContractBackend MakeHardware() {
  return MakeBackend(Profile::NaoHardware(), "sim/nao_hardware");
}

using testing::RobotInterfaceContract;
INSTANTIATE_TEST_SUITE_P(SimRobot, RobotInterfaceContract,
                         ::testing::Values(&MakeIdeal, &MakeHardware), [](const auto& info) {
                           return info.index == 0 ? "Ideal" : "NaoHardware";
                         });

TEST(SimRobot, HardwareProfileHidesJointVelocitiesAndAddsNoise) {
  testing::ContractBackend ideal = MakeIdeal();
  testing::ContractBackend hw = MakeHardware();
  SensorFrame a, b;
  (void)ideal.robot->ReadSensors(a);  // the simulated robot is always read
  (void)hw.robot->ReadSensors(b);     // the simulated robot is always read
  EXPECT_TRUE(a.has_qdot);
  EXPECT_FALSE(b.has_qdot);
  double diff = 0;
  for (int j = 0; j < kNumJoints; ++j) diff += std::abs(a.q_rad[j] - b.q_rad[j]);
  EXPECT_GT(diff, 0.0) << "encoder noise expected in the hardware profile";
  EXPECT_LT(diff / static_cast<double>(kNumJoints), 0.01);
}

TEST(SimRobot, CommandLatencyDelaysTheActuators) {
  Profile p = Profile::Ideal();
  p.command_latency_s = 0.02;
  testing::ContractBackend b = MakeBackend(p, "latency");
  SensorFrame s;
  (void)b.robot->ReadSensors(s);  // the simulated robot is always read
  auto* robot = static_cast<SimRobot*>(b.robot.get());
  const JointVector before = robot->applied_target_rad();
  JointCommand cmd;
  cmd.q_target_rad = s.q_rad;
  cmd.q_target_rad[kHeadYaw] = 0.5;
  b.robot->WriteCommand(cmd);
  b.advance(0.01);
  EXPECT_DOUBLE_EQ(robot->applied_target_rad()[kHeadYaw], before[kHeadYaw]);
  b.advance(0.011);
  EXPECT_GT(robot->applied_target_rad()[kHeadYaw], before[kHeadYaw]);
}

}  // namespace
}  // namespace safefall
