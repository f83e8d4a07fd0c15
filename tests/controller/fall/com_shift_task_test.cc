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

// The left sole's toe edge in its ankle frame, as the controller names it at the trigger: a, b
// the ends of the edge in increasing order across f_d = +x (right end first).
ComShiftFeature LeftToeEdge(const RobotModel& m) {
  ComShiftFeature feature;
  const SoleRectangle& sole = m.Sole(Side::kLeft);
  feature.a_A = sole.corners_A[3].head<2>();  // front-right
  feature.b_A = sole.corners_A[0].head<2>();  // front-left
  feature.f_A = Eigen::Vector2d::UnitX();
  return feature;
}

// 300 steps of 2 ms of the task's rates on the left stance foot, the feet held in the left ankle
// frame (the step task's Jacobian, as the controller does).
void ShiftOnTheLeftFoot(const RobotModel& m, const ComShiftTask& task, SolverData& data,
                        const ComShiftFeature& feature, const Eigen::Isometry3d& X_G_A,
                        JointVector& q) {
  for (int i = 0; i < 300; ++i) {
    UpdateKinematics(m, data, q, KinematicsDetail::kFramesAndCom);
    Eigen::Matrix<double, 6, kNumCoords> J1 = Eigen::Matrix<double, 6, kNumCoords>::Zero();
    J1.leftCols<kNumLegCoords>() = ComputeStepAndBodyJacobian(m, data, Side::kLeft).topRows<6>();
    CoordVector coords = CoordsFromJoints(m, q);
    coords += 0.002 * task.Rates(data, Side::kLeft, feature, &J1, X_G_A);
    JointsFromCoords(m, coords, q);
  }
  UpdateKinematics(m, data, q, KinematicsDetail::kFramesAndCom);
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
  const ComShiftFeature feature = LeftToeEdge(m);
  const Eigen::Vector2d target = task.Target_A(feature, c0);
  ASSERT_GT((target - c0).norm(), 0.05);  // a real shift: forward and onto the left foot
  ShiftOnTheLeftFoot(m, task, data, feature, Eigen::Isometry3d::Identity(), q);
  const Eigen::Vector2d c1 = ComShiftTask::Com_A(data, Side::kLeft);
  EXPECT_LT((c1 - target).norm(), 0.25 * (c0 - target).norm())
      << "c0 " << c0.transpose() << " c1 " << c1.transpose() << " target " << target.transpose();
  const Eigen::Isometry3d X_L_R1 =
      FootPose_T(data, Side::kLeft).inverse() * FootPose_T(data, Side::kRight);
  EXPECT_LT((X_L_R1.translation() - X_L_R0.translation()).norm(), 0.005);  // feet held
}

// A stance foot rolled 5° over its outer edge (e4 at the trigger): the ankle frame's x-y is not
// the floor's. G (GroundFrame_W) is z-up with the foot's yaw at the ankle; the CoM in G is the
// world CoM's horizontal offset from the ankle, a few centimetres from its ankle-frame x-y.
TEST(ComShiftTask, TheGroundFrameIsGravityAlignedWithTheFootsYaw) {
  auto load = RobotModel::Load(testing::kNaoModelPath);
  ASSERT_TRUE(load);
  const RobotModel& m = *load.model;
  SolverData data(m);
  UpdateKinematics(m, data, m.StandJoints_rad(), KinematicsDetail::kFramesAndCom);
  const double yaw_rad = 30.0 / kDegPerRad, roll_rad = 5.0 / kDegPerRad;
  Eigen::Isometry3d X_W_A = Eigen::Isometry3d::Identity();
  X_W_A.translate(Eigen::Vector3d(0.1, 0.2, 0.05));
  X_W_A.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  X_W_A.rotate(Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
  const Eigen::Isometry3d X_W_G = ComShiftTask::GroundFrame_W(X_W_A);
  EXPECT_LT((X_W_G.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT(
      (X_W_G.linear().col(0) - Eigen::Vector3d(std::cos(yaw_rad), std::sin(yaw_rad), 0.0)).norm(),
      1e-12);
  EXPECT_LT((X_W_G.translation() - X_W_A.translation()).norm(), 1e-12);
  const Eigen::Isometry3d X_G_A = X_W_G.inverse() * X_W_A;
  const Eigen::Vector3d c_A = FootPose_T(data, Side::kLeft).inverse() * Com_T(data);
  const Eigen::Vector3d p_W_com = X_W_A * c_A;
  const Eigen::Vector2d c_G = ComShiftTask::Com_A(data, Side::kLeft, X_G_A);
  const Eigen::Vector2d expected_G =
      (X_W_G.linear().transpose() * (p_W_com - X_W_A.translation())).head<2>();
  EXPECT_LT((c_G - expected_G).norm(), 1e-12);
  // The ankle frame's x-y is off by ≈ c_z sin 5° (the CoM ≈ 0.26 m above the ankle).
  EXPECT_GT((c_G - ComShiftTask::Com_A(data, Side::kLeft)).norm(), 0.015);
}

// With the stance foot rolled 5° (X_G_A), the rates move the CoM to a target in G.
TEST(ComShiftTask, RatesReachATargetInTheGroundFrameWithTheFootTilted) {
  auto load = RobotModel::Load(testing::kNaoModelPath);
  ASSERT_TRUE(load);
  const RobotModel& m = *load.model;
  ComShiftTask task(m);
  SolverData data(m);
  JointVector q = m.StandJoints_rad();
  Eigen::Isometry3d X_G_A = Eigen::Isometry3d::Identity();
  X_G_A.rotate(Eigen::AngleAxisd(-5.0 / kDegPerRad, Eigen::Vector3d::UnitX()));
  UpdateKinematics(m, data, q, KinematicsDetail::kFramesAndCom);
  const Eigen::Vector2d c0 = ComShiftTask::Com_A(data, Side::kLeft, X_G_A);
  const ComShiftFeature feature = LeftToeEdge(m);
  const Eigen::Vector2d target = task.Target_A(feature, c0);
  ASSERT_GT((target - c0).norm(), 0.05);
  ShiftOnTheLeftFoot(m, task, data, feature, X_G_A, q);
  const Eigen::Vector2d c1 = ComShiftTask::Com_A(data, Side::kLeft, X_G_A);
  EXPECT_LT((c1 - target).norm(), 0.25 * (c0 - target).norm())
      << "c0 " << c0.transpose() << " c1 " << c1.transpose() << " target " << target.transpose();
}

}  // namespace
}  // namespace safefall
