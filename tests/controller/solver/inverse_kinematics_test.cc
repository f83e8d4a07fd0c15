// Foot-to-foot IK with body placement (Eq. 5–8): the NAO's step range from `stand`, IK→FK round
// trips, joint limits, clean failure for unreachable targets.
#include "controller/solver/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "controller/solver/kinematics.h"
#include "controller/solver/solver_data.h"
#include "solver_test_util.h"

namespace safefall {
namespace {

using testing::LoadOrFail;
using testing::RotationVectorOf;

constexpr double kDeg = std::numbers::pi / 180.0;

// Everything within the MJCF joint ranges.
void ExpectWithinLimits(const RobotModel& model, const JointVector& q) {
  for (int j = 0; j < kNumJoints; ++j) {
    const JointLimit& lim = model.Limit(static_cast<JointId>(j));
    EXPECT_GE(q[j], lim.lower_rad - 1e-12) << kJointNames[j];
    EXPECT_LE(q[j], lim.upper_rad + 1e-12) << kJointNames[j];
  }
  EXPECT_EQ(q[kRHipYawPitch], model.Coupling().multiplier * q[kLHipYawPitch]);
}

// Step target relative to the stance ankle: forward dx, outward lateral distance, yaw; the torso
// over the middle of the feet, lowered by `lower_m` from its stand height over the stance ankle.
InverseKinematicsTarget StepTarget(const RobotModel& model, SolverData& data, Side stance,
                                   double dx, double lateral, double yaw, double lower_m) {
  UpdateKinematics(model, data, model.StandJoints_rad());
  const double out =
      stance == Side::kLeft ? -1.0 : 1.0;  // the swing foot is on the stance's outside
  InverseKinematicsTarget t;
  t.stance = stance;
  t.X_S_swing = Eigen::Isometry3d::Identity();
  t.X_S_swing.translation() = Eigen::Vector3d(dx, out * lateral, 0.0);
  t.X_S_swing.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d X_S_T_stand = TorsoInFoot(data, stance);
  t.X_S_torso = Eigen::Isometry3d::Identity();
  t.X_S_torso.translation() =
      Eigen::Vector3d(0.5 * dx + X_S_T_stand.translation().x(), 0.5 * out * lateral,
                      X_S_T_stand.translation().z() - lower_m);
  return t;
}

TEST(InverseKinematicsTest, ReachesTheNaoStepRangeFromStand) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  ASSERT_TRUE(model->HasStandPose());
  SolverData data(*model);
  const InverseKinematicsConfig config;
  int count = 0, worst_iterations = 0;
  for (Side stance : {Side::kLeft, Side::kRight}) {
    for (double dx : {-0.08, -0.04, 0.0, 0.04, 0.08}) {
      for (double lateral : {0.05, 0.10, 0.15}) {
        for (double yaw_deg : {-45.0, -20.0, 0.0, 20.0, 45.0}) {
          const InverseKinematicsTarget target =
              StepTarget(*model, data, stance, dx, lateral, yaw_deg * kDeg, 0.03);
          JointVector q = model->StandJoints_rad();
          const InverseKinematicsResult r = SolveInverseKinematics(*model, data, target, config, q);
          SCOPED_TRACE(::testing::Message() << "stance " << Index(stance) << " dx " << dx
                                            << " lateral " << lateral << " yaw " << yaw_deg);
          EXPECT_TRUE(r.ok()) << "iterations " << r.iterations << " error " << r.position_error_m
                              << " m " << r.orientation_error_rad << " rad";
          EXPECT_LE(r.iterations, 30);
          worst_iterations = std::max(worst_iterations, r.iterations);
          ExpectWithinLimits(*model, q);
          // Independent check of the result by forward kinematics.
          UpdateKinematics(*model, data, q);
          const Eigen::Isometry3d X = SwingInStance(data, stance);
          EXPECT_LE((X.translation() - target.X_S_swing.translation()).norm(), 1e-3);
          EXPECT_LE(RotationVectorOf(X.linear() * target.X_S_swing.linear().transpose()).norm(),
                    0.5 * kDeg);
          // The arms and head are untouched.
          for (int k = kNumLegCoords; k < kNumCoords; ++k) {
            const JointId j = model->CoordJoints()[k];
            EXPECT_EQ(q[j], model->StandJoints_rad()[j]);
          }
          ++count;
        }
      }
    }
  }
  EXPECT_EQ(count, 150);
  std::cout << "worst iterations over the step range: " << worst_iterations << "\n";
}

TEST(InverseKinematicsTest, RoundTripsRandomReachableTargets) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const InverseKinematicsConfig config;
  int converged = 0;
  constexpr int kTrials = 120;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Side stance = trial % 2 == 0 ? Side::kLeft : Side::kRight;
    // A reachable target: FK of a random leg configuration around stand.
    JointVector q_goal = model->StandJoints_rad();
    for (int k = 0; k < kNumLegCoords; ++k) q_goal[model->CoordJoints()[k]] += 0.3 * u(rng);
    ClampToLimits(*model, q_goal);
    UpdateKinematics(*model, data, q_goal);
    InverseKinematicsTarget target;
    target.stance = stance;
    target.X_S_swing = SwingInStance(data, stance);
    target.X_S_torso = TorsoInFoot(data, stance);
    JointVector q = model->StandJoints_rad();
    const InverseKinematicsResult r = SolveInverseKinematics(*model, data, target, config, q);
    UpdateKinematics(*model, data, q);
    const Eigen::Isometry3d X = SwingInStance(data, stance);
    const double e_p = (X.translation() - target.X_S_swing.translation()).norm();
    const double e_r = RotationVectorOf(X.linear() * target.X_S_swing.linear().transpose()).norm();
    EXPECT_TRUE(r.ok()) << "trial " << trial << " iterations " << r.iterations << " e " << e_p
                        << " m " << e_r << " rad";
    EXPECT_LE(e_p, 1e-3) << "trial " << trial;
    EXPECT_LE(e_r, 0.5 * kDeg) << "trial " << trial;
    EXPECT_NEAR(e_p, r.position_error_m, 1e-12);
    ExpectWithinLimits(*model, q);
    converged += r.ok() ? 1 : 0;
  }
  EXPECT_EQ(converged, kTrials);
}

TEST(InverseKinematicsTest, ReportsUnreachableTargetsCleanly) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  InverseKinematicsConfig config;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, -0.1, 0.0), Eigen::Vector3d(0.0, -0.6, 0.0),
                                   Eigen::Vector3d(-0.3, -0.1, -0.2)}) {
    InverseKinematicsTarget target;
    target.stance = Side::kLeft;
    target.X_S_swing.translation() = p;
    UpdateKinematics(*model, data, model->StandJoints_rad());
    target.X_S_torso = TorsoInFoot(data, Side::kLeft);
    JointVector q = model->StandJoints_rad();
    const InverseKinematicsResult r = SolveInverseKinematics(*model, data, target, config, q);
    EXPECT_FALSE(r.ok()) << p.transpose();
    EXPECT_EQ(r.status, InverseKinematicsStatus::kNotConverged);
    EXPECT_EQ(r.iterations, config.max_iterations);
    EXPECT_GT(r.position_error_m, 0.05);
    ExpectWithinLimits(*model, q);
    for (int j = 0; j < kNumJoints; ++j) EXPECT_TRUE(std::isfinite(q[j]));
  }
}

// min_error_decrease: an unreachable target stops as soon as an iteration stops paying (the
// per-tick swing task uses it), ending within 25 % of where 30 iterations creep to (measured:
// 0.331 m vs 0.283 m after 5 instead of 30 iterations); a
// reachable one still converges.
TEST(InverseKinematicsTest, StallCriterionStopsEarlyOnlyWhenTheErrorStopsShrinking) {
  auto model = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  UpdateKinematics(*model, data, model->StandJoints_rad());
  InverseKinematicsTarget target;
  target.stance = Side::kLeft;
  target.X_S_torso = TorsoInFoot(data, Side::kLeft);
  InverseKinematicsConfig full;
  InverseKinematicsConfig stall = full;
  stall.min_error_decrease = 0.01;
  target.X_S_swing.translation() = Eigen::Vector3d(0.0, -0.6, 0.0);  // 0.6 m to the side
  JointVector q_full = model->StandJoints_rad(), q_stall = q_full;
  const InverseKinematicsResult r_full = SolveInverseKinematics(*model, data, target, full, q_full);
  const InverseKinematicsResult r_stall =
      SolveInverseKinematics(*model, data, target, stall, q_stall);
  EXPECT_EQ(r_full.status, InverseKinematicsStatus::kNotConverged);
  EXPECT_EQ(r_stall.status, InverseKinematicsStatus::kStalled);
  EXPECT_LT(r_stall.iterations, r_full.iterations);
  EXPECT_LE(r_stall.position_error_m, 1.25 * r_full.position_error_m)
      << r_stall.iterations << " vs " << r_full.iterations << " iterations";
  ExpectWithinLimits(*model, q_stall);
  // Reachable: a 5 cm step forward converges with or without the criterion.
  UpdateKinematics(*model, data, model->StandJoints_rad());
  target.X_S_swing = SwingInStance(data, Side::kLeft);
  target.X_S_swing.translation().x() += 0.05;
  JointVector q = model->StandJoints_rad();
  EXPECT_TRUE(SolveInverseKinematics(*model, data, target, stall, q).ok());
}

TEST(InverseKinematicsTest, StepJacobianMatchesFiniteDifferences) {
  auto model = LoadOrFail(RobotModel::LoadFromString(testing::MiniNaoXml()));
  ASSERT_TRUE(model);
  SolverData data(*model);
  std::mt19937 rng(22);
  for (Side stance : {Side::kLeft, Side::kRight}) {
    const JointVector q = testing::RandomJoints(*model, rng);
    UpdateKinematics(*model, data, q);
    const auto J = ComputeStepAndBodyJacobian(*model, data, stance);
    const Eigen::Isometry3d sw0 = SwingInStance(data, stance), T0 = TorsoInFoot(data, stance);
    const double h = 1e-6;
    for (int k = 0; k < kNumLegCoords; ++k) {
      UpdateKinematics(*model, data, testing::Perturbed(*model, q, k, h));
      const Eigen::Isometry3d swp = SwingInStance(data, stance), Tp = TorsoInFoot(data, stance);
      UpdateKinematics(*model, data, testing::Perturbed(*model, q, k, -h));
      const Eigen::Isometry3d swm = SwingInStance(data, stance), Tm = TorsoInFoot(data, stance);
      Eigen::Matrix<double, 12, 1> fd;
      fd.segment<3>(0) = (swp.translation() - swm.translation()) / (2 * h);
      fd.segment<3>(3) = RotationVectorOf(swp.linear() * swm.linear().transpose()) / (2 * h);
      fd.segment<3>(6) = (Tp.translation() - Tm.translation()) / (2 * h);
      fd.segment<3>(9) = RotationVectorOf(Tp.linear() * Tm.linear().transpose()) / (2 * h);
      EXPECT_LE((J.col(k) - fd).cwiseAbs().maxCoeff(), 1e-6)
          << "stance " << Index(stance) << " k " << k;
    }
    (void)sw0;
    (void)T0;
  }
}

// "Any one of the legs could be considered 6-dof" (paper §IV-A): the choice only reorders the
// coordinates, so both bookkeepings give the same solution.
TEST(InverseKinematicsTest, EitherLegMayOwnTheSharedJoint) {
  auto right = LoadOrFail(RobotModel::Load(testing::NaoModelPath()));
  RobotModelConfig config;
  config.six_dof_leg = Side::kLeft;
  auto left = LoadOrFail(RobotModel::Load(testing::NaoModelPath(), config));
  ASSERT_TRUE(right && left);
  SolverData data_r(*right), data_l(*left);
  const InverseKinematicsTarget target =
      StepTarget(*right, data_r, Side::kRight, 0.06, 0.12, 0.5, 0.03);
  JointVector q_r = right->StandJoints_rad(), q_l = left->StandJoints_rad();
  const InverseKinematicsResult r_r = SolveInverseKinematics(*right, data_r, target, {}, q_r);
  const InverseKinematicsResult r_l = SolveInverseKinematics(*left, data_l, target, {}, q_l);
  EXPECT_TRUE(r_r.ok());
  EXPECT_TRUE(r_l.ok());
  EXPECT_EQ(r_r.iterations, r_l.iterations);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(q_r[j], q_l[j], 1e-9) << kJointNames[j];
}

}  // namespace
}  // namespace safefall
