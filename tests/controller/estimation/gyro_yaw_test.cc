// GyroYaw: the torso's yaw without a yaw sensor, from the gyro's ZYX Euler yaw rate while no
// loaded foot is flat, from the kinematics of a flat loaded foot (which does not turn) otherwise.
// The gyro reads body rates ω_T of a torso with ZYX Euler angles (ψ, θ, φ) and rates.
#include "controller/estimation/gyro_yaw.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "controller/heading.h"

namespace safefall {
namespace {

using Eigen::AngleAxisd;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Body rates of a torso at ZYX Euler angles (yaw, pitch, roll) turning at their rates.
Vector3d BodyRates(double yaw, double pitch, double roll, double yaw_rate, double pitch_rate,
                   double roll_rate) {
  const Eigen::Matrix3d Rz = AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = AngleAxisd(pitch, Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rx = AngleAxisd(roll, Vector3d::UnitX()).toRotationMatrix();
  const Vector3d omega_W = yaw_rate * Vector3d::UnitZ() + pitch_rate * (Rz * Vector3d::UnitY()) +
                           roll_rate * (Rz * Ry * Vector3d::UnitX());
  return (Rz * Ry * Rx).transpose() * omega_W;
}

// A fall over 1 s at 83 Hz, no foot flat: yaw, pitch and roll go linearly to their ends.
double IntegrateFall(double yaw_end, double pitch_end, double roll_end) {
  GyroYaw g;
  g.Reset();
  const int n = 83;
  const double dt = 1.0 / n;
  for (int i = 0; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    const Vector3d w =
        BodyRates(f * yaw_end, f * pitch_end, f * roll_end, yaw_end, pitch_end, roll_end);
    g.Update(i == 0 ? 0.0 : dt, w, f * roll_end, f * pitch_end, -1, 0.0);
  }
  return g.yaw_rad();
}

TEST(GyroYaw, AForwardFallRollingSidewaysHasNoYaw) {
  // Pitched 60° forward while rolling 30°: the world-z rate is −φ̇ sin θ, not a yaw.
  EXPECT_NEAR(IntegrateFall(0.0, kPi / 3, kPi / 6) * kDegPerRad, 0.0, 0.5);
}

TEST(GyroYaw, AFallThatPivotsIntegratesItsYaw) {
  // The lift-right fall: ≈ 60° of yaw while it tips forward and sideways.
  EXPECT_NEAR(IntegrateFall(kPi / 3, 1.0, -0.4) * kDegPerRad, 60.0, 0.5);
}

TEST(GyroYaw, AFlatLoadedFootHoldsTheYawAgainstGyroDrift) {
  GyroYaw g;
  g.Reset();
  // Standing on the left foot (index 0), which the torso sees turned by 5°: the world x axis is
  // put along the foot, so the torso's yaw is −5°.
  const double foot_level_rad = 5.0 / kDegPerRad;
  EXPECT_NEAR(g.Update(0.0, Vector3d::Zero(), 0.0, 0.0, 0, foot_level_rad) * kDegPerRad, -5.0,
              1e-9);
  // 10 s of a gyro biased by 0.02 rad/s about z: the flat foot holds the yaw.
  for (int i = 0; i < 1000; ++i) g.Update(0.01, Vector3d(0, 0, 0.02), 0.0, 0.0, 0, foot_level_rad);
  EXPECT_NEAR(g.yaw_rad() * kDegPerRad, -5.0, 1e-9);
  // The torso turns 10° on the flat foot (the foot now seen at −5°): the kinematics say so.
  g.Update(0.01, Vector3d::Zero(), 0.0, 0.0, 0, -5.0 / kDegPerRad);
  EXPECT_NEAR(g.yaw_rad() * kDegPerRad, 5.0, 1e-9);
  // Off the flat foot, the gyro (the bias too) takes over from there: 1 s at 0.02 rad/s.
  for (int i = 0; i < 100; ++i) g.Update(0.01, Vector3d(0, 0, 0.02), 0.0, 0.0, -1, 0.0);
  EXPECT_NEAR(g.yaw_rad() * kDegPerRad, 5.0 + 0.02 * kDegPerRad * (1.0 - 0.005), 0.05);
  // Landing flat on the right foot (index 1): its world yaw is frozen where the gyro put it.
  const double before = g.yaw_rad();
  g.Update(0.01, Vector3d::Zero(), 0.0, 0.0, 1, 0.3);
  for (int i = 0; i < 100; ++i) g.Update(0.01, Vector3d(0, 0, 0.02), 0.0, 0.0, 1, 0.3);
  EXPECT_NEAR(g.yaw_rad(), before, 0.01 * 0.02);
}

TEST(GyroYaw, WithoutAFlatFootItStartsAtZero) {
  GyroYaw g;
  g.Reset();
  EXPECT_EQ(g.Update(0.0, Vector3d(0, 0, 1.0), 0.0, 0.0, -1, 0.7), 0.0);
  g.Update(0.1, Vector3d(0, 0, 1.0), 0.0, 0.0, -1, 0.7);
  EXPECT_NEAR(g.yaw_rad(), 0.1, 1e-12);
}

}  // namespace
}  // namespace safefall
