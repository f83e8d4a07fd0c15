#include "tests/support/robot_interface_contract.h"

#include <cmath>

#include "controller/joint_speed_limits.h"

namespace safefall::testing {

// Executables without a backend to test link this file too.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RobotInterfaceContract);

namespace {

double SumFsr(const SensorFrame& s) {
  double sum = 0;
  for (double f : s.fsr_N) sum += f;
  return sum;
}

TEST_P(RobotInterfaceContract, CapabilitiesAreSane) {
  ContractBackend b = GetParam()();
  const Capabilities c = b.robot->GetCapabilities();
  EXPECT_GT(c.control_period_s, 0.0);
  EXPECT_LE(c.control_period_s, 0.1);
  GroundTruth truth;
  EXPECT_EQ(b.robot->ReadGroundTruth(truth), c.has_ground_truth) << b.name;
}

TEST_P(RobotInterfaceContract, SensorsAreFiniteAndTimeAdvances) {
  ContractBackend b = GetParam()();
  SensorFrame first, later;
  ASSERT_EQ(b.robot->ReadSensors(first), SensorRead::kFresh);
  b.advance(0.1);
  ASSERT_EQ(b.robot->ReadSensors(later), SensorRead::kFresh);
  EXPECT_NEAR(later.time_s - first.time_s, 0.1, 0.011);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_TRUE(std::isfinite(later.q_rad[j])) << kJointNames[j];
  for (int f = 0; f < kNumFsrs; ++f) EXPECT_GE(later.fsr_N[f], 0.0) << kFsrNames[f];
  EXPECT_TRUE(later.accel_T_m_s2.allFinite());
  EXPECT_TRUE(later.gyro_T_rad_s.allFinite());
  EXPECT_EQ(later.has_qdot, b.robot->GetCapabilities().has_joint_velocities);
  EXPECT_EQ(later.has_yaw, b.robot->GetCapabilities().has_yaw);
}

// Freshness: every new reading has a larger sequence number; its age is small and never negative.
TEST_P(RobotInterfaceContract, ReadingsCarrySequenceAndAge) {
  ContractBackend b = GetParam()();
  SensorFrame first, later;
  ASSERT_EQ(b.robot->ReadSensors(first), SensorRead::kFresh);
  b.advance(0.05);
  ASSERT_EQ(b.robot->ReadSensors(later), SensorRead::kFresh);
  EXPECT_GT(first.sequence, 0u) << b.name;
  EXPECT_GT(later.sequence, first.sequence) << b.name;
  EXPECT_GE(first.age_s, 0.0);
  EXPECT_GE(later.age_s, 0.0);
  EXPECT_LT(later.age_s, 0.1);  // older than that is a lost link, not a reading
}

TEST_P(RobotInterfaceContract, StandingRobotFeelsGravityOnImuAndFeet) {
  ContractBackend b = GetParam()();
  b.advance(0.3);
  SensorFrame s;
  ASSERT_EQ(b.robot->ReadSensors(s), SensorRead::kFresh);
  EXPECT_NEAR(s.accel_T_m_s2.norm(), 9.81, 0.5);
  // +z up when upright (MuJoCo's convention; the real NAO's is negative, SOURCES.md *Sensors*).
  EXPECT_GT(s.accel_T_m_s2.z(), 9.0);
  EXPECT_NEAR(SumFsr(s), 5.305 * 9.81, 0.1 * 5.305 * 9.81);
  EXPECT_LT(std::abs(s.roll_rad), 0.05);
  EXPECT_LT(std::abs(s.pitch_rad), 0.05);
}

TEST_P(RobotInterfaceContract, CommandMovesJointNoFasterThanItsSpeedLimit) {
  ContractBackend b = GetParam()();
  SensorFrame s;
  ASSERT_EQ(b.robot->ReadSensors(s), SensorRead::kFresh);
  JointCommand cmd;
  cmd.q_target_rad = s.q_rad;
  const double start = s.q_rad[kLShoulderPitch];
  cmd.q_target_rad[kLShoulderPitch] = start - 1.0;  // arm forward/up by 1 rad
  const double period = b.robot->GetCapabilities().control_period_s;
  const double horizon_s = 0.1;
  for (double t = 0; t < horizon_s; t += period) {
    b.robot->WriteCommand(cmd);
    b.advance(period);
  }
  ASSERT_EQ(b.robot->ReadSensors(s), SensorRead::kFresh);
  const double moved = start - s.q_rad[kLShoulderPitch];
  EXPECT_GT(moved, 0.05) << "the joint did not follow the command";
  EXPECT_LE(moved, kJointMaxSpeed_rad_s[kLShoulderPitch] * (horizon_s + 2 * period) + 0.01);
}

TEST_P(RobotInterfaceContract, RightHipYawPitchFollowsTheLeftOne) {
  ContractBackend b = GetParam()();
  SensorFrame s;
  ASSERT_EQ(b.robot->ReadSensors(s), SensorRead::kFresh);
  JointCommand cmd;
  cmd.q_target_rad = s.q_rad;
  cmd.q_target_rad[kLHipYawPitch] = -0.2;
  cmd.q_target_rad[kRHipYawPitch] = 0.3;  // ignored: one motor
  const double period = b.robot->GetCapabilities().control_period_s;
  for (double t = 0; t < 0.3; t += period) {
    b.robot->WriteCommand(cmd);
    b.advance(period);
  }
  ASSERT_EQ(b.robot->ReadSensors(s), SensorRead::kFresh);
  EXPECT_LT(s.q_rad[kLHipYawPitch], -0.1);
  EXPECT_NEAR(s.q_rad[kRHipYawPitch], s.q_rad[kLHipYawPitch], 0.01);
}

TEST_P(RobotInterfaceContract, ZeroStiffnessLetsTheRobotCollapse) {
  ContractBackend b = GetParam()();
  SensorFrame s;
  ASSERT_EQ(b.robot->ReadSensors(s), SensorRead::kFresh);
  const double knee = s.q_rad[kLKneePitch];
  JointCommand cmd;
  cmd.q_target_rad = s.q_rad;
  cmd.stiffness = FilledJointVector(0.0);
  const double period = b.robot->GetCapabilities().control_period_s;
  for (double t = 0; t < 0.5; t += period) {
    b.robot->WriteCommand(cmd);
    b.advance(period);
  }
  ASSERT_EQ(b.robot->ReadSensors(s), SensorRead::kFresh);
  EXPECT_GT(std::abs(s.q_rad[kLKneePitch] - knee), 0.05) << "limp joints should give way";
}

}  // namespace
}  // namespace safefall::testing
