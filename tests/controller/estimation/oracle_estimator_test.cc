// OracleEstimator on the standing keyframe: exact state from ground truth; the IMU + anchor-foot
// fallback (no truth) agrees on the CoM height and the support.
#include "controller/estimation/oracle_estimator.h"

#include <gtest/gtest.h>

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
  OracleEstimator oracle(load.model), fallback(load.model);
  RobotState a, b;
  oracle.Reset(s, &t, a);
  fallback.Reset(s, nullptr, b);
  EXPECT_TRUE(a.from_ground_truth);
  EXPECT_FALSE(b.from_ground_truth);
  // The CoM lies above the support polygon, 0.2–0.35 m high (the model stands with its CoM ≈ 0.26 m
  // high).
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

}  // namespace
}  // namespace safefall
