// The estimators on the standing keyframe: the OracleEstimator's exact state from ground truth;
// the ImuFsrEstimator (IMU + anchor foot, no truth) agrees on the CoM height and the support; the
// configuration picks one (make_estimator.h).
#include "controller/estimation/oracle_estimator.h"

#include <gtest/gtest.h>

#include "controller/estimation/imu_fsr_estimator.h"
#include "controller/estimation/make_estimator.h"
#include "server/common/build_paths.h"

namespace safefall {
namespace {

TEST(OracleEstimator, StandingFromTruthAndFromImuAgree) {
  auto load = RobotModel::Load(std::string(DefaultModelDir()) + "/nao.xml");
  ASSERT_TRUE(load) << load.error;
  const RobotModel& m = *load.model;
  SensorFrame s;
  s.q_rad = m.StandJoints_rad();
  for (double& f : s.fsr_N) f = 6.5;
  GroundTruth t;
  t.p_W_torso = m.StandTorsoPosition_W();
  t.R_W_torso = Eigen::Quaterniond(m.StandTorsoRotation_W());
  OracleEstimator oracle(load.model);
  ImuFsrEstimator fallback(load.model);
  RobotState a, b;
  oracle.Reset(s, &t, a);
  fallback.Reset(s, nullptr, b);
  EXPECT_TRUE(a.from_ground_truth);
  EXPECT_FALSE(b.from_ground_truth);
  // The CoM lies above the support polygon, 0.2–0.35 m high (the model's is ≈ 0.26 m).
  EXPECT_GT(a.p_W_com.z(), 0.2);
  EXPECT_LT(a.p_W_com.z(), 0.35);
  EXPECT_NEAR(b.p_W_com.z(), a.p_W_com.z(), 0.005);  // anchor sole on the floor
  EXPECT_EQ(a.support_polygon_size, b.support_polygon_size);
  EXPECT_TRUE(a.has_cop);
  EXPECT_NEAR(a.lean_rad, 0.0, 1e-9);
  // A static robot: capture point = CoM projection.
  EXPECT_NEAR((a.p_W_capture_point - a.p_W_com.head<2>()).norm(), 0.0, 1e-9);
  EXPECT_GT(a.total_mass_kg, 4.0);
}

// The oracle needs ground truth: without it the state is marked invalid, never guessed; the IMU
// estimator never reads truth even when a backend offers it.
TEST(OracleEstimator, WithoutGroundTruthTheStateIsInvalid) {
  auto load = RobotModel::Load(std::string(DefaultModelDir()) + "/nao.xml");
  ASSERT_TRUE(load) << load.error;
  SensorFrame s;
  s.q_rad = load.model->StandJoints_rad();
  for (double& f : s.fsr_N) f = 6.5;
  OracleEstimator oracle(load.model);
  RobotState a;
  oracle.Reset(s, nullptr, a);
  EXPECT_FALSE(a.valid);
  GroundTruth far;
  far.p_W_torso = Eigen::Vector3d(5.0, 5.0, 5.0);  // nonsense the IMU estimator must ignore
  ImuFsrEstimator imu(load.model);
  RobotState b, c;
  imu.Reset(s, &far, b);
  ImuFsrEstimator imu2(load.model);
  imu2.Reset(s, nullptr, c);
  EXPECT_FALSE(b.from_ground_truth);
  EXPECT_EQ(b.p_W_com, c.p_W_com);
}

TEST(MakeEstimator, TheProfileChooses) {
  EXPECT_EQ(EstimatorFor(Profile::Ideal()), EstimatorKind::kOracle);
  EXPECT_EQ(EstimatorFor(Profile::NaoHardware()), EstimatorKind::kImuFsr);
  auto load = RobotModel::Load(std::string(DefaultModelDir()) + "/nao.xml");
  ASSERT_TRUE(load) << load.error;
  EXPECT_NE(dynamic_cast<ImuFsrEstimator*>(MakeEstimator(EstimatorKind::kImuFsr, load.model).get()),
            nullptr);
  EXPECT_NE(dynamic_cast<OracleEstimator*>(MakeEstimator(EstimatorKind::kOracle, load.model).get()),
            nullptr);
}

}  // namespace
}  // namespace safefall
