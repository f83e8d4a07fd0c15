#include "controller/fall/swing_leg_task.h"

#include <algorithm>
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

Eigen::Matrix<double, 6, kNumCoords> SwingLegTask::TaskJacobian(const SolverData& data) const {
  Eigen::Matrix<double, 6, kNumCoords> J = Eigen::Matrix<double, 6, kNumCoords>::Zero();
  J.leftCols<kNumLegCoords>() = ComputeStepAndBodyJacobian(*model_, data, stance_).topRows<6>();
  return J;
}

}  // namespace safefall
