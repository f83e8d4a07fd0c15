// The ImuFsrEstimator (IMU attitude + anchor foot, Eq. 10–13, the nao_hardware estimator) against
// the oracle on the real model, 30 Hz hardware profile without sensor noise: a steady push from
// behind topples the robot; until 40° of lean the estimated CoM stays within 2 cm of the truth
// (after removing the constant start offset: the fallback cannot know where it stands).
#include <gtest/gtest.h>

#include "controller/estimation/imu_fsr_estimator.h"
#include "controller/estimation/oracle_estimator.h"
#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/sim_robot.h"

namespace safefall {
namespace {

TEST(EstimatorFallback, TracksTheCoMThroughAForwardFallAt30Hz) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error);
  ASSERT_TRUE(scene) << error;
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  Profile hw = Profile::NaoHardware();
  hw.imu_angle_noise_rad = hw.fsr_noise_N = hw.joint_angle_noise_rad = hw.yaw_drift_rad_s = 0.0;
  Profile with_truth = hw;
  with_truth.ground_truth_pose = true;
  SimRobot robot(world, hw, 1), truth_reader(world, with_truth, 1);
  auto load = RobotModel::Load(std::string(DefaultModelDir()) + "/nao.xml");
  ASSERT_TRUE(load) << load.error;
  ImuFsrEstimator fallback(load.model);
  OracleEstimator oracle(load.model);
  const mjData* d = world.data();
  JointCommand hold;
  for (int j = 0; j < kNumJoints; ++j) hold.q_target_rad[j] = d->qpos[scene->joint_qpos[j]];
  robot.Reset(1, hold.q_target_rad);
  SensorFrame s;
  GroundTruth t;
  RobotState est, truth;
  (void)robot.ReadSensors(s);  // the simulated robot is always read
  ASSERT_TRUE(truth_reader.ReadGroundTruth(t));
  fallback.Reset(s, nullptr, est);
  oracle.Reset(s, &t, truth);
  const Eigen::Vector3d offset = truth.p_W_com - est.p_W_com;
  const int steps = static_cast<int>(std::lround(hw.control_period_s / world.timestep_s()));
  world.StartPush(scene->torso_body, Eigen::Vector3d(10.0, 0.0, 0.0),
                  Eigen::Vector3d(d->xipos + 3 * scene->torso_body), 1.0);
  int compared = 0;
  for (int k = 0; k < 60; ++k) {
    (void)robot.ReadSensors(s);  // the simulated robot is always read
    ASSERT_TRUE(truth_reader.ReadGroundTruth(t));
    fallback.Update(s, nullptr, est);
    oracle.Update(s, &t, truth);
    if (truth.lean_rad < 40.0 / 57.2958) {
      EXPECT_LT((est.p_W_com + offset - truth.p_W_com).norm(), 0.02) << "t " << s.time_s;
      EXPECT_NEAR(est.lean_rad, truth.lean_rad, 0.01);
      ++compared;
    }
    robot.WriteCommand(hold);
    for (int i = 0; i < steps; ++i) {
      robot.ApplyDueCommands();
      ASSERT_TRUE(world.Step());
    }
  }
  EXPECT_GT(compared, 10);
  EXPECT_GT(truth.lean_rad, 40.0 / 57.2958);  // it really fell
}

}  // namespace
}  // namespace safefall
