// SwingReaction on the NAO model (real kinematics and masses): the swing leg's mass that moves
// with the foot, and the sense and size of the turn a swing gives the rest of the robot about the
// stance pivot — the spin about the vertical over an outer edge (a sideways fall, the inner foot
// stepping) and the tilt about a heel edge (a backward fall, the foot thrown forward).
#include "controller/fall/swing_reaction.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "controller/fall/fall_controller.h"
#include "controller/fall/swing_leg_task.h"
#include "controller/heading.h"
#include "controller/solver/inertia.h"
#include "controller/solver/inverse_kinematics.h"
#include "controller/solver/kinematics.h"
#include "tests/controller/fall/fall_test_util.h"

namespace safefall {
namespace {

struct Standing {
  std::shared_ptr<const RobotModel> model;
  RobotState state;
  FallPredictorInput in;
  SwingLegMass left;
};

Standing StandingRobot() {
  Standing s;
  SensorFrame sensors;
  GroundTruth truth;
  auto c = testing::StandingController(sensors, truth);
  if (!c) return s;
  s.model = c->model();
  s.state = c->state();
  SolverData data(*s.model);
  UpdateKinematics(*s.model, data, s.state.q_rad, KinematicsDetail::kFull);
  s.left = SwingLegMassOf(*s.model, data, s.state, Side::kLeft);
  s.in.p_W_com = s.state.p_W_com;
  s.in.mass_kg = s.state.total_mass_kg;
  s.in.I_W_com = RotateInertia(s.state.R_W_torso.toRotationMatrix(), CentroidalInertia_T(data));
  return s;
}

TEST(SwingReaction, TheLegMassMovingWithTheFootIsPartOfTheLeg) {
  const Standing s = StandingRobot();
  ASSERT_TRUE(s.left.valid);
  // The NAO's leg below the hip weighs ≈ 1 kg of 5.3 kg; the thigh moves about half as far as
  // the foot, the foot all the way.
  EXPECT_GT(s.left.moving_mass_kg, 0.3);
  EXPECT_LT(s.left.moving_mass_kg, 1.2);
  // Its weighted CoM lies above the ankle (the shank and the thigh), not beside it.
  EXPECT_GT(s.left.S_W.z(), 0.0);
  EXPECT_LT(s.left.S_W.head<2>().norm() / s.left.moving_mass_kg, 0.05);
}

TEST(SwingReaction, AnInnerFootSteppingForwardSpinsASidewaysFallTowardTheFront) {
  const Standing s = StandingRobot();
  ASSERT_TRUE(s.left.valid);
  // Tipping to the right over the right sole's outer edge (a hinge along x).
  SwingPivot pivot;
  pivot.valid = true;
  pivot.hinge = true;
  pivot.e_W = Eigen::Vector3d::UnitX();
  double outer_y = 1e9;
  for (const Eigen::Vector3d& c : s.state.sole_corners_W[Index(Side::kRight)])
    outer_y = std::min(outer_y, c.y());
  pivot.p_W = {s.state.X_W_foot[Index(Side::kRight)].translation().x(), outer_y, 0.0};
  const SwingReaction fwd = ComputeSwingReaction(s.left, pivot, s.in, {0.10, 0.0}, 1.0);
  // The left leg moving forward on the left of the pivot: the rest turns counter-clockwise, so
  // the fall to the right (heading −90°) turns toward the front. Size: h_z ≈ m_f · 0.15 m ·
  // 0.1 m over I_zz about the edge ≈ 0.05 kg·m²: ≈ 5–25°.
  EXPECT_GT(fwd.dtheta_W.z(), 5.0 / kDegPerRad);
  EXPECT_LT(fwd.dtheta_W.z(), 25.0 / kDegPerRad);
  EXPECT_NEAR(fwd.dtheta_W.x(), 0.0, 1e-9);  // no tilt about the edge from a swing along it
  EXPECT_NEAR(fwd.dtheta_W.y(), 0.0, 1e-9);  // the floor stops the tilt across it
  // Backward: the other sense; no spin fraction: no spin.
  const SwingReaction back = ComputeSwingReaction(s.left, pivot, s.in, {-0.10, 0.0}, 1.0);
  EXPECT_NEAR(back.dtheta_W.z(), -fwd.dtheta_W.z(), 1e-9);
  EXPECT_NEAR(ComputeSwingReaction(s.left, pivot, s.in, {0.10, 0.0}, 0.0).dtheta_W.z(), 0.0, 1e-12);
  // Applied: the CoM turns about the pivot (counter-clockwise seen from above) and moves with
  // the leg; the stance sole spins with it.
  const FallPredictorInput after = ApplySwingReaction(s.in, pivot, fwd);
  EXPECT_GT(after.p_W_com.x(), s.in.p_W_com.x());
  const Eigen::Vector2d corner =
      SpinAboutPivot(pivot.p_W.head<2>() + Eigen::Vector2d(0.05, 0.0), pivot, fwd);
  EXPECT_GT(corner.y(), pivot.p_W.y());
}

TEST(SwingReaction, AFootThrownForwardTipsABackwardFallFurtherBack) {
  const Standing s = StandingRobot();
  ASSERT_TRUE(s.left.valid);
  // Tipping backward over the right heel edge (a hinge along y).
  SwingPivot pivot;
  pivot.valid = true;
  pivot.hinge = true;
  pivot.e_W = Eigen::Vector3d::UnitY();
  double heel_x = 1e9;
  for (const Eigen::Vector3d& c : s.state.sole_corners_W[Index(Side::kRight)])
    heel_x = std::min(heel_x, c.x());
  pivot.p_W = {heel_x, s.state.X_W_foot[Index(Side::kRight)].translation().y(), 0.0};
  const SwingReaction r = ComputeSwingReaction(s.left, pivot, s.in, {0.10, 0.0}, 1.0);
  // Rotation about +y by a negative angle moves the CoM (above the pivot) toward −x: back.
  EXPECT_LT(r.dtheta_W.y(), -0.5 / kDegPerRad);
  const FallPredictorInput after = ApplySwingReaction(s.in, pivot, r);
  EXPECT_LT(after.p_W_com.x() - r.dp_W_com.x(), s.in.p_W_com.x());
}

// Lifting the right foot (SwingLegTask::LiftMotion, the controller's own IK): the DLS solution
// rolls the pelvis over the stance leg, so the CoM moves toward the stance (left) foot
// relative to it and rises; about the left sole's front-inner corner (a forward fall after the
// lift) the reaction turns the rest of the robot the other way, toward the lifted side — more
// than the kinematic shift: the CoM ends on the right of where it was (measured 2.5 cm left and
// 1.5 cm up kinematically; tilt 0.11 rad about +x, the CoM 0.6 cm right net).
TEST(SwingReaction, LiftingAFootTurnsTheRobotTowardTheLiftedSide) {
  const Standing s = StandingRobot();
  ASSERT_TRUE(s.model);
  SolverData data(*s.model);
  const SwingLegTask task(*s.model, FallControllerParams{}.swing);
  const InternalMotion m = task.LiftMotion(s.state, s.state.q_rad, Side::kRight, data, 6);
  ASSERT_TRUE(m.valid);
  const Eigen::Vector3d dc = m.D_W / s.in.mass_kg;
  EXPECT_GT(dc.y(), 0.01);  // toward the stance foot
  EXPECT_LT(dc.y(), 0.05);
  EXPECT_GT(dc.z(), 0.005);  // the leg goes up
  SwingPivot pivot;
  pivot.valid = true;
  double front_x = -1e9, inner_y = 1e9;
  for (const Eigen::Vector3d& c : s.state.sole_corners_W[Index(Side::kLeft)]) {
    front_x = std::max(front_x, c.x());
    inner_y = std::min(inner_y, c.y());
  }
  pivot.p_W = {front_x, inner_y, 0.0};
  const SwingReaction r = ComputeReaction(m, pivot, s.in, 1.0);
  EXPECT_GT(r.dtheta_W.x(), 0.05);  // about +x: the top of the robot goes to −y (right)
  EXPECT_LT(r.dtheta_W.x(), 0.2);
  const FallPredictorInput after = ApplySwingReaction(s.in, pivot, r);
  EXPECT_LT(after.p_W_com.y(), s.in.p_W_com.y());
}

// The step's leg model through InternalMotion is the closed form it replaced: h = (S + m_f (a₀ −
// P)) × Δp, Δθ = −I_P⁻¹ h about a corner, the tilt about e and the spin about z about an edge, and
// the CoM moved by m_f Δp / M — for a pivot away from a₀ (the reference point matters).
TEST(SwingReaction, TheStepsLegModelIsTheClosedFormAboutACornerAndAnEdge) {
  const Standing s = StandingRobot();
  ASSERT_TRUE(s.left.valid);
  const Eigen::Vector2d dp(0.08, 0.03);
  const Eigen::Vector3d dp3(dp.x(), dp.y(), 0.0);
  for (bool hinge : {false, true}) {
    SwingPivot pivot;
    pivot.valid = true;
    pivot.hinge = hinge;
    pivot.e_W = Eigen::Vector3d(1.0, 0.2, 0.0).normalized();
    pivot.p_W = {0.1, -0.09, 0.0};
    const Eigen::Vector3d h =
        (s.left.S_W + s.left.moving_mass_kg * (s.left.p_W_ankle0 - pivot.p_W)).cross(dp3);
    const Eigen::Vector3d r = s.in.p_W_com - pivot.p_W;
    const Eigen::Matrix3d I_P =
        s.in.I_W_com +
        s.in.mass_kg * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    Eigen::Vector3d expected;
    if (hinge) {
      const Eigen::Vector3d& e = pivot.e_W;
      expected =
          -(e.dot(h) / e.dot(I_P * e)) * e - 0.5 * (h.z() / I_P(2, 2)) * Eigen::Vector3d::UnitZ();
    } else {
      expected = -I_P.ldlt().solve(h);
      expected.z() *= 0.5;
    }
    const SwingReaction got = ComputeSwingReaction(s.left, pivot, s.in, dp, 0.5);
    EXPECT_LT((got.dtheta_W - expected).norm(), 1e-12 * expected.norm()) << "hinge " << hinge;
    EXPECT_LT((got.dp_W_com - s.left.moving_mass_kg / s.in.mass_kg * dp3).norm(), 1e-15);
  }
}

// LiftMotion (one IK solve to the lifted foot) against the lift the controller performs: the
// swing task's smoothstep ramp over 0.12 s, re-solved each 1 ms tick from the last command and
// clamped to the joint speeds (FallController::Act), with ideal servos and the robot standing
// still. Both roll the pelvis by ≈ 0.28 rad (measured one-shot 0.27 / 0.25, ramp 0.30 / 0.30 for
// the left / right HipRoll) and move the CoM toward the stance foot; the ramp, whose body task
// holds the torso better over many small steps, moves it less (D_y 0.026 vs 0.135 kg·m, H_x
// −0.024 vs −0.060 kg·m²). A 6-step ramp in the prediction measured no better on the benchmark
// (docs/controller.md *Lift reaction*), so the prediction keeps the one-shot solve.
TEST(SwingReaction, TheLiftMotionRollsThePelvisAsTheSwingTaskDoes) {
  const Standing s = StandingRobot();
  ASSERT_TRUE(s.model);
  const RobotModel& model = *s.model;
  SolverData data(model);
  const FallControllerParams params;
  SwingLegTask task(model, params.swing);
  const InternalMotion m = task.LiftMotion(s.state, s.state.q_rad, Side::kRight, data, 6);
  ASSERT_TRUE(m.valid);
  // The ramp.
  SupportPlan plan;
  plan.action = SupportAction::kLiftRight;
  plan.swing = Side::kRight;
  JointVector q = s.state.q_rad;
  task.Start(plan, s.state, q, data, 0.0);
  const double dt_s = 0.001;
  for (int k = 1; k <= 150; ++k) {
    JointVector next = q;
    (void)task.Update(s.state, k * dt_s, data, next);
    for (int j = 0; j < kNumJoints; ++j) {
      const double max_step = model.Limit(static_cast<JointId>(j)).speed_rad_s * dt_s;
      next[j] = q[j] + std::clamp(next[j] - q[j], -max_step, max_step);
    }
    ApplyCoupling(model, next);
    ClampToLimits(model, next);
    q = next;
  }
  const InternalMotion ramp = SwingLegTask::MotionBetween(
      model, data, s.state.q_rad, q, Side::kLeft, s.state.X_W_foot[Index(Side::kLeft)]);
  ASSERT_TRUE(ramp.valid);
  EXPECT_GT(ramp.D_W.y(), 0.0);  // toward the stance (left) foot, both
  EXPECT_GT(m.D_W.y(), ramp.D_W.y());
  EXPECT_LT(m.H_W.x(), 0.0);
  EXPECT_LT(ramp.H_W.x(), 0.0);
  // The one-shot solve LiftMotion makes.
  JointVector q_solved = s.state.q_rad;
  InverseKinematicsTarget target;
  target.stance = Side::kLeft;
  Eigen::Isometry3d goal = s.state.X_W_foot[Index(Side::kRight)];
  goal.translation().z() += params.swing.lift_height_m;
  UpdateKinematics(model, data, q_solved, KinematicsDetail::kLegFrames);
  target.X_S_swing = s.state.X_W_foot[Index(Side::kLeft)].inverse() * goal;
  target.X_S_torso = TorsoInFoot(data, Side::kLeft);
  (void)SolveInverseKinematics(model, data, target, params.swing.ik, q_solved);
  for (JointId j : {kLHipRoll, kRHipRoll}) {
    EXPECT_NEAR(q[j], s.state.q_rad[j] + 0.28, 0.05) << j;         // the ramp
    EXPECT_NEAR(q_solved[j], s.state.q_rad[j] + 0.28, 0.05) << j;  // the one-shot solve
  }
}

}  // namespace
}  // namespace safefall
