#include "controller/fall/swing_leg_task.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "controller/solver/kinematics.h"

namespace safefall {
namespace {

double Smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

double YawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

constexpr int kMaxLiftBodies = 64;  // LiftMotion's scratch (the NAO model has 25 bodies)

}  // namespace

void SwingLegTask::Start(const SupportPlan& plan, const RobotState& state,
                         const JointVector& q_cmd_rad, SolverData& data, double t_s) {
  active_ = plan.action != SupportAction::kNone && plan.action != SupportAction::kAuto;
  if (!active_) return;
  step_ = plan.action == SupportAction::kStepLeft || plan.action == SupportAction::kStepRight;
  stance_ = OtherSide(plan.swing);
  t0_s_ = t_s;
  X_W_swing0_ = state.X_W_foot[Index(plan.swing)];
  UpdateKinematics(*model_, data, q_cmd_rad, KinematicsDetail::kFramesAndCom);
  X_S_torso_ = TorsoInFoot(data, stance_);
  if (step_) {
    duration_s_ = std::max(plan.duration_s, 1e-3);
    const double z_ankle = -model_->Sole(plan.swing).bottom_z_A - config_.press_depth_m;
    X_W_goal_ = Eigen::Isometry3d::Identity();
    X_W_goal_.linear() = Eigen::AngleAxisd(plan.yaw_W_step_rad, Eigen::Vector3d::UnitZ()).matrix();
    X_W_goal_.translation() = Eigen::Vector3d(plan.p_W_step.x(), plan.p_W_step.y(), z_ankle);
  } else {
    duration_s_ = config_.lift_time_s;
    X_W_goal_ = X_W_swing0_;
    X_W_goal_.translation().z() += config_.lift_height_m;
  }
}

Eigen::Isometry3d SwingLegTask::Target_W(double t_s) const {
  const double s = Smooth((t_s - t0_s_) / duration_s_);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d p0 = X_W_swing0_.translation(), p1 = X_W_goal_.translation();
  Eigen::Vector3d p = (1.0 - s) * p0 + s * p1;
  if (step_) {
    p.z() += 4.0 * s * (1.0 - s) * config_.step_clearance_m;
    const double yaw0 = YawOf(X_W_swing0_.linear()), yaw1 = YawOf(X_W_goal_.linear());
    const double yaw = yaw0 + s * std::remainder(yaw1 - yaw0, 2.0 * std::numbers::pi);
    // Flat on the floor at landing; tilt from the start orientation blended out.
    const Eigen::Quaterniond q0(X_W_swing0_.linear());
    const Eigen::Quaterniond q1(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    X.linear() = q0.slerp(s, q1).toRotationMatrix();
  } else {
    X.linear() = X_W_swing0_.linear();
  }
  X.translation() = p;
  return X;
}

InverseKinematicsResult SwingLegTask::Update(const RobotState& state, double t_s, SolverData& data,
                                             JointVector& q_cmd_rad) {
  InverseKinematicsResult result;
  if (!active_) return result;
  InverseKinematicsTarget target;
  target.stance = stance_;
  target.X_S_swing = state.X_W_foot[Index(stance_)].inverse() * Target_W(t_s);  // world → S
  target.control_body = control_body_;
  target.X_S_torso = X_S_torso_;
  result = SolveInverseKinematics(*model_, data, target, config_.ik, q_cmd_rad);
  return result;
}

InternalMotion SwingLegTask::MotionBetween(const RobotModel& model, SolverData& data,
                                           const JointVector& q0_rad, const JointVector& q1_rad,
                                           Side stance, const Eigen::Isometry3d& X_W_stance) {
  const std::vector<KinematicBody>& tree = model.KinematicTree();
  const int n = static_cast<int>(tree.size());
  if (n > kMaxLiftBodies) return {};
  // Each body's CoM in the stance ankle frame S, at q0 and at q1.
  std::array<Eigen::Vector3d, kMaxLiftBodies> p0_S;
  auto BodyComs_S = [&](const JointVector& q, auto&& use) {
    UpdateKinematics(model, data, q, KinematicsDetail::kFramesAndCom);
    const Eigen::Isometry3d X_S_T = FootPose_T(data, stance).inverse();
    for (int i = 0; i < n; ++i) use(i, X_S_T * BodyCom_T(model, data, static_cast<std::size_t>(i)));
  };
  BodyComs_S(q0_rad, [&](int i, const Eigen::Vector3d& p) { p0_S[i] = p; });
  InternalMotion out;
  out.valid = true;
  out.p_W_ref = X_W_stance.translation();
  BodyComs_S(q1_rad, [&](int i, const Eigen::Vector3d& p1) {
    const Eigen::Vector3d r = X_W_stance.linear() * p0_S[i];  // p_i − a
    const Eigen::Vector3d dp = X_W_stance.linear() * (p1 - p0_S[i]);
    out.D_W += tree[i].mass_kg * dp;
    out.H_W += tree[i].mass_kg * r.cross(dp);
  });
  return out;
}

InternalMotion SwingLegTask::LiftMotion(const RobotState& state, const JointVector& q_cmd_rad,
                                        Side swing, SolverData& data, int iterations) const {
  const Side stance = OtherSide(swing);
  JointVector q = q_cmd_rad;
  UpdateKinematics(*model_, data, q, KinematicsDetail::kLegFrames);
  Eigen::Isometry3d X_W_goal = state.X_W_foot[Index(swing)];
  X_W_goal.translation().z() += config_.lift_height_m;
  InverseKinematicsTarget target;
  target.stance = stance;
  target.X_S_swing = state.X_W_foot[Index(stance)].inverse() * X_W_goal;
  target.control_body = true;
  target.X_S_torso = TorsoInFoot(data, stance);
  InverseKinematicsConfig ik = config_.ik;
  ik.max_iterations = std::max(iterations, 1);
  (void)SolveInverseKinematics(*model_, data, target, ik, q);
  return MotionBetween(*model_, data, q_cmd_rad, q, stance, state.X_W_foot[Index(stance)]);
}

Eigen::Matrix<double, 6, kNumCoords> SwingLegTask::TaskJacobian(const SolverData& data) const {
  Eigen::Matrix<double, 6, kNumCoords> J = Eigen::Matrix<double, 6, kNumCoords>::Zero();
  J.leftCols<kNumLegCoords>() = ComputeStepAndBodyJacobian(*model_, data, stance_).topRows<6>();
  return J;
}

}  // namespace safefall
