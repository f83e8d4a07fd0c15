// ComShiftTask on the real NAO model (kinematics only, no physics): the extreme feature of a
// polygon along f_d, the CoM target it gives, and rates that move the CoM there relative to the
// stance foot while the feet keep their relative pose (the primary task's null space).
#include "controller/fall/com_shift_task.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "controller/heading.h"
#include "controller/solver/inverse_kinematics.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "tests/controller/fall/fall_test_util.h"

namespace safefall {
namespace {

// A 16 × 9 cm sole centred on the ankle, as world vertices (the ankle frame A = world).
std::array<Eigen::Vector2d, 4> Sole() {
  return {Eigen::Vector2d(0.08, 0.045), Eigen::Vector2d(-0.08, 0.045),
          Eigen::Vector2d(-0.08, -0.045), Eigen::Vector2d(0.08, -0.045)};
}

TEST(ComShiftTask, TheExtremeFeatureIsTheToeEdgeForwardAndTheCornerDiagonally) {
  auto model = RobotModel::Load(testing::kNaoModelPath);
  ASSERT_TRUE(model);
  ComShiftTask task(*model.model);
  const auto sole = Sole();
  const Eigen::Isometry3d X_W_A = Eigen::Isometry3d::Identity();
  const ComShiftFeature toe =
      task.Feature_A(sole.data(), 4, AzimuthRadFromHeadingDeg(0.0), X_W_A, 0.0);
  // An edge: both toe corners, ordered across f_d (a: the right end).
  EXPECT_LT((toe.a_A - Eigen::Vector2d(0.08, -0.045)).norm() +
                (toe.b_A - Eigen::Vector2d(0.08, 0.045)).norm(),
            1e-9);
  const ComShiftFeature corner =
      task.Feature_A(sole.data(), 4, AzimuthRadFromHeadingDeg(45.0), X_W_A, 0.0);
  EXPECT_LT((corner.a_A - Eigen::Vector2d(0.08, -0.045)).norm(), 1e-9);  // front-right corner
  EXPECT_LT((corner.b_A - corner.a_A).norm(), 1e-9);
  // A sideways target a few degrees off square to the edge (the feet stand slightly yawed)
  // still names the whole right edge, not its front corner.
  const ComShiftFeature side =
      task.Feature_A(sole.data(), 4, AzimuthRadFromHeadingDeg(88.0), X_W_A, 0.0);
  EXPECT_GT((side.a_A - side.b_A).norm(), 0.15);
}

TEST(ComShiftTask, TheTargetIsOverTheFeatureAndBeyondItAlongTheTarget) {
  auto model = RobotModel::Load(testing::kNaoModelPath);
  ASSERT_TRUE(model);
  ComShiftTask task(*model.model);
  const ComShiftTaskConfig& cfg = task.config();
  const auto sole = Sole();
  const ComShiftFeature toe = task.Feature_A(sole.data(), 4, AzimuthRadFromHeadingDeg(0.0),
                                             Eigen::Isometry3d::Identity(), 0.0);
  // After a lift of the right foot the CoM is right of the left sole (y < −4.5 cm): the target
  // brings it over the toe edge, inset from its end, margin_m in front of it.
  const Eigen::Vector2d t = task.Target_A(toe, Eigen::Vector2d(0.03, -0.06));
  EXPECT_NEAR(t.x(), 0.08 + cfg.margin_m, 1e-9);
  EXPECT_NEAR(t.y(), -0.045 + cfg.edge_inset_m, 1e-9);
  // Already over the edge and beyond it: nothing is asked.
  const Eigen::Vector2d c(0.12, 0.01);
  EXPECT_LT((task.Target_A(toe, c) - c).norm(), 1e-12);
}

// Standing on both feet, the CoM moved toward the left sole's toe edge with the feet held
// in the left ankle frame (the step task's Jacobian, as the controller does): the CoM reaches the
// target relative to the left foot and the right foot stays where it was relative to the left.
TEST(ComShiftTask, RatesMoveTheComToTheTargetWithTheFeetHeld) {
  auto load = RobotModel::Load(testing::kNaoModelPath);
  ASSERT_TRUE(load);
  const RobotModel& m = *load.model;
  ComShiftTask task(m);
  SolverData data(m);
  JointVector q = m.StandJoints_rad();
  UpdateKinematics(m, data, q, KinematicsDetail::kFramesAndCom);
  const Eigen::Isometry3d X_L_R0 =
      FootPose_T(data, Side::kLeft).inverse() * FootPose_T(data, Side::kRight);
  const Eigen::Vector2d c0 = ComShiftTask::Com_A(data, Side::kLeft);
  // The toe edge of the left sole in its ankle frame, as the controller names it at the trigger.
  ComShiftFeature feature;
  const SoleRectangle& sole = m.Sole(Side::kLeft);
  // a, b: the ends of the edge in increasing order across f_d = +x (right end first).
  feature.a_A = sole.corners_A[3].head<2>();  // front-right
  feature.b_A = sole.corners_A[0].head<2>();  // front-left
  feature.f_A = Eigen::Vector2d::UnitX();
  const Eigen::Vector2d target = task.Target_A(feature, c0);
  ASSERT_GT((target - c0).norm(), 0.05);  // a real shift: forward and onto the left foot
  const double dt = 0.002;
  for (int i = 0; i < 300; ++i) {
    UpdateKinematics(m, data, q, KinematicsDetail::kFramesAndCom);
    Eigen::Matrix<double, 6, kNumCoords> J1 = Eigen::Matrix<double, 6, kNumCoords>::Zero();
    J1.leftCols<kNumLegCoords>() = ComputeStepAndBodyJacobian(m, data, Side::kLeft).topRows<6>();
    const CoordVector rates = task.Rates(data, Side::kLeft, feature, &J1);
    CoordVector coords = CoordsFromJoints(m, q);
    coords += dt * rates;
    JointsFromCoords(m, coords, q);
  }
  UpdateKinematics(m, data, q, KinematicsDetail::kFramesAndCom);
  const Eigen::Vector2d c1 = ComShiftTask::Com_A(data, Side::kLeft);
  EXPECT_LT((c1 - target).norm(), 0.25 * (c0 - target).norm())
      << "c0 " << c0.transpose() << " c1 " << c1.transpose() << " target " << target.transpose();
  const Eigen::Isometry3d X_L_R1 =
      FootPose_T(data, Side::kLeft).inverse() * FootPose_T(data, Side::kRight);
  EXPECT_LT((X_L_R1.translation() - X_L_R0.translation()).norm(), 0.005);  // feet held
}

}  // namespace
}  // namespace safefall
