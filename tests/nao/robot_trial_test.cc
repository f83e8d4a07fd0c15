// RobotTrialRecorder's fall heading without ground truth: the heading of the estimated CoM
// displacement from the start to the fall end, the simulator's definition (TrialRecorder). The
// estimate is in the initial feet frame (the estimator tracks the yaw: gyro_yaw.h), so the torso's
// tilt direction at the end, which differs from where the CoM went when the fall curves, is only
// reported.
#include "server/nao/robot_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "controller/heading.h"

namespace safefall {
namespace {

constexpr double kPi = std::numbers::pi;

// An estimate with the CoM at (x, y, z) and the torso at ZYX Euler angles (yaw, pitch, roll).
RobotState EstimateAt(const Eigen::Vector3d& p_W_com, double yaw, double pitch, double roll) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  RobotState s;
  s.R_W_torso = Eigen::Quaterniond(R);
  s.p_W_com = p_W_com;
  s.lean_rad = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  return s;
}

TEST(RobotTrialHeading, IsTheEstimatedCoMDisplacementNotTheTiltAtTheEnd) {
  RobotTrialRecorder r;
  const Eigen::Vector3d start(0.01, 0.0, 0.26);
  r.Start(0.0, EstimateAt(start, 0, 0, 0), TrialRequest{}, "push_started");
  // The CoM goes forward, then curves to the right (−y), while the torso pivots 60° and tips
  // forward; the lean passes 70° at the 90th tick.
  const int n = 100;
  for (int i = 1; i <= n && r.active(); ++i) {
    const double f = static_cast<double>(i) / n, t = 0.01 * i;
    const Eigen::Vector3d p = start + Eigen::Vector3d(0.12 * f, -0.12 * f * f, -0.1 * f);
    r.Tick(t, EstimateAt(p, f * kPi / 3, f * 1.35, 0.0), FallStatus{}, {});
  }
  EXPECT_FALSE(r.active());
  const std::optional<TrialResult> result = r.Take();
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->fell);
  ASSERT_TRUE(result->fall_heading_deg);
  // Ended at lean 70° (1.22 rad of 1.35 at f = 0.91): displacement (0.12 f, −0.12 f²).
  const double f_end = 0.91;
  const double expected =
      HeadingDegFromVector(Eigen::Vector2d(0.12 * f_end, -0.12 * f_end * f_end));
  EXPECT_NEAR(*result->fall_heading_deg, expected, 0.5);
  EXPECT_NEAR(r.com_heading_deg(), *result->fall_heading_deg, 1e-9);
  // The torso tipped along its own x, turned by the yaw: −(60° · 0.91) as an API heading.
  EXPECT_NEAR(r.tilt_heading_deg(), -60.0 * f_end, 0.5);
  EXPECT_NEAR(r.yaw_deg(), 60.0 * f_end, 0.5);
  EXPECT_NEAR(*result->fall_end_time_s, 0.91, 1e-9);
}

TEST(RobotTrialHeading, ATrialThatDoesNotFallHasNoHeading) {
  RobotTrialRecorder r;
  RobotTrialConfig config;
  config.max_time_s = 0.5;
  const Eigen::Vector3d start(0.0, 0.0, 0.26);
  r.Start(0.0, EstimateAt(start, 0, 0, 0), TrialRequest{}, "push_started", config);
  for (int i = 1; i <= 100 && r.active(); ++i) {
    r.Tick(0.01 * i, EstimateAt(start + Eigen::Vector3d(0.01, 0, 0), 0, 0.05, 0), FallStatus{}, {});
  }
  const std::optional<TrialResult> result = r.Take();
  ASSERT_TRUE(result);
  EXPECT_FALSE(result->fell);
  EXPECT_FALSE(result->fall_heading_deg);
  EXPECT_NEAR(*result->fall_end_time_s, 0.5, 1e-9);
}

}  // namespace
}  // namespace safefall
