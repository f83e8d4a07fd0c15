#include "controller/solver/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "controller/solver/spatial.h"

namespace safefall {
namespace {

using Matrix12x11 = Eigen::Matrix<double, 12, kNumLegCoords>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Rotation vector of R (axis · angle).
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// [position error; rotation-vector error] taking `current` to `target` (both in the same frame).
Vector6 PoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Vector6 e;
  e.head<3>() = target.translation() - current.translation();
  e.tail<3>() = RotationVector(target.linear() * current.linear().transpose());
  return e;
}

// The 6 × 11 leg Jacobian of `side` scattered into leg-coordinate columns.
Eigen::Matrix<double, 6, kNumLegCoords> LegColumns(const RobotModel& model, const SolverData& data,
                                                   Side side) {
  Eigen::Matrix<double, 6, kNumLegCoords> J = Eigen::Matrix<double, 6, kNumLegCoords>::Zero();
  const LegJacobian J_leg = ComputeLegJacobian(model, data, side);
  for (int i = 0; i < 6; ++i) J.col(model.LegCoords(side)[i]) += J_leg.col(i);
  return J;
}

struct TaskErrors {
  Vector6 step;
  Vector6 body;
};

TaskErrors Errors(const SolverData& data, const InverseKinematicsTarget& target) {
  TaskErrors e;
  e.step = PoseError(target.X_S_swing, SwingInStance(data, target.stance));
  e.body = PoseError(target.X_S_torso, TorsoInFoot(data, target.stance));
  return e;
}

LegVector Step(const RobotModel& model, const SolverData& data,
               const InverseKinematicsTarget& target, const InverseKinematicsConfig& config,
               const TaskErrors& errors, JointVector& q_rad) {
  // Eq. 6–8: stacked, weighted system Ĵ Δθ ≈ [ΔP_{swing−stance}; ε W ΔP_body].
  Matrix12x11 J = ComputeStepAndBodyJacobian(model, data, target.stance);
  Eigen::Matrix<double, 12, 1> e;
  e.head<6>() = errors.step;
  if (target.control_body) {
    const Vector6 w = config.epsilon * config.body_weights;
    J.bottomRows<6>() = w.asDiagonal() * J.bottomRows<6>();
    e.tail<6>() = w.asDiagonal() * errors.body;
  } else {
    J.bottomRows<6>().setZero();
    e.tail<6>().setZero();
  }
  // Eq. 7: Δθ = (ĴᵀĴ + λ²E)⁻¹ Ĵᵀ e, with joint limits by clamping: a coordinate that would
  // leave its range is moved to the bound, its column removed and its motion taken out of the
  // residual, then the rest is solved again (at most once per coordinate).
  LegVector dtheta = LegVector::Zero();
  Eigen::Matrix<double, kNumLegCoords, 1> active = Eigen::Matrix<double, kNumLegCoords, 1>::Ones();
  // ĴᵀĴ once per step; a pass with clamped columns masks its rows and columns:
  // (Ĵ A)ᵀ(Ĵ A) = A ĴᵀĴ A for the 0/1 diagonal A of active columns. lazyProduct: a fixed
  // 11 × 12 × 11 product, coefficient-wise (Eigen's GEMM path packs and blocks for big matrices).
  const Eigen::Matrix<double, kNumLegCoords, kNumLegCoords> JtJ = J.transpose().lazyProduct(J);
  for (int pass = 0; pass < kNumLegCoords; ++pass) {
    Eigen::Matrix<double, kNumLegCoords, kNumLegCoords> H =
        active.asDiagonal() * JtJ * active.asDiagonal();
    H.diagonal().array() += config.lambda * config.lambda;
    const LegVector d = H.llt().solve(active.asDiagonal() * (J.transpose() * e));
    bool clamped = false;
    for (int k = 0; k < kNumLegCoords; ++k) {
      if (active[k] == 0.0) continue;
      const double q = q_rad[model.CoordJoints()[k]];
      const double target =
          std::clamp(q + dtheta[k] + d[k], model.CoordLower_rad(k), model.CoordUpper_rad(k));
      if (target != q + dtheta[k] + d[k]) {
        const double fixed = target - q;
        e -= J.col(k) * (fixed - dtheta[k]);
        dtheta[k] = fixed;
        active[k] = 0.0;
        clamped = true;
      }
    }
    if (!clamped) {
      for (int k = 0; k < kNumLegCoords; ++k) {
        if (active[k] != 0.0) dtheta[k] += d[k];
      }
      break;
    }
  }
  const double largest = dtheta.cwiseAbs().maxCoeff();
  if (largest > config.max_step_rad) dtheta *= config.max_step_rad / largest;  // stays in the box
  for (int k = 0; k < kNumLegCoords; ++k) {
    const JointId j = model.CoordJoints()[k];
    q_rad[j] = std::clamp(q_rad[j] + dtheta[k], model.CoordLower_rad(k), model.CoordUpper_rad(k));
  }
  ApplyCoupling(model, q_rad);
  return dtheta;
}

}  // namespace

Eigen::Isometry3d SwingInStance(const SolverData& data, Side stance) {
  return FootPose_T(data, stance).inverse() * FootPose_T(data, OtherSide(stance));
}

Eigen::Isometry3d TorsoInFoot(const SolverData& data, Side foot) {
  return FootPose_T(data, foot).inverse();
}

Eigen::Matrix<double, 12, kNumLegCoords> ComputeStepAndBodyJacobian(const RobotModel& model,
                                                                    const SolverData& data,
                                                                    Side stance) {
  const Side swing = OtherSide(stance);
  const auto J_st = LegColumns(model, data, stance);
  const auto J_sw = LegColumns(model, data, swing);
  const Eigen::Matrix3d R_T_S = FootPose_T(data, stance).linear();
  const Eigen::Vector3d p_st = FootPose_T(data, stance).translation();
  const Eigen::Vector3d p_sw = FootPose_T(data, swing).translation();
  Matrix12x11 J;
  // d/dt R_Sᵀ(p_x − p_S) = R_Sᵀ[(ṗ_x − ṗ_S) + (p_x − p_S) × ω_S]; ω_rel = R_Sᵀ(ω_x − ω_S).
  J.block<3, kNumLegCoords>(0, 0) = R_T_S.transpose() * (J_sw.topRows<3>() - J_st.topRows<3>() +
                                                         Skew(p_sw - p_st) * J_st.bottomRows<3>());
  J.block<3, kNumLegCoords>(3, 0) =
      R_T_S.transpose() * (J_sw.bottomRows<3>() - J_st.bottomRows<3>());
  // The torso (origin 0 in T, at rest in T).
  J.block<3, kNumLegCoords>(6, 0) =
      R_T_S.transpose() * (-J_st.topRows<3>() + Skew(-p_st) * J_st.bottomRows<3>());
  J.block<3, kNumLegCoords>(9, 0) = -R_T_S.transpose() * J_st.bottomRows<3>();
  return J;
}

LegVector InverseKinematicsStep(const RobotModel& model, const SolverData& data,
                                const InverseKinematicsTarget& target,
                                const InverseKinematicsConfig& config, JointVector& q_rad) {
  return Step(model, data, target, config, Errors(data, target), q_rad);
}

InverseKinematicsResult SolveInverseKinematics(const RobotModel& model, SolverData& data,
                                               const InverseKinematicsTarget& target,
                                               const InverseKinematicsConfig& config,
                                               JointVector& q_rad) {
  InverseKinematicsResult result;
  ClampToLimits(model, q_rad);
  double last_error = 0.0;
  for (int it = 0;; ++it) {
    UpdateKinematics(model, data, q_rad, KinematicsDetail::kLegFrames);
    const TaskErrors e = Errors(data, target);
    result.iterations = it;
    result.position_error_m = e.step.head<3>().norm();
    result.orientation_error_rad = e.step.tail<3>().norm();
    result.body_position_error_m = e.body.head<3>().norm();
    if (result.position_error_m <= config.position_tolerance_m &&
        result.orientation_error_rad <= config.orientation_tolerance_rad) {
      result.status = InverseKinematicsStatus::kConverged;
      break;
    }
    if (it >= config.max_iterations) {
      result.status = InverseKinematicsStatus::kNotConverged;
      break;
    }
    const double error = e.step.norm();
    if (config.min_error_decrease > 0.0 && it > 0 &&
        error > (1.0 - config.min_error_decrease) * last_error) {
      result.status = InverseKinematicsStatus::kStalled;
      break;
    }
    last_error = error;
    Step(model, data, target, config, e, q_rad);
  }
  result.limited = false;
  for (int k = 0; k < kNumLegCoords; ++k) {
    const double q = q_rad[model.CoordJoints()[k]];
    if (q <= model.CoordLower_rad(k) + 1e-9 || q >= model.CoordUpper_rad(k) - 1e-9)
      result.limited = true;
  }
  return result;
}

}  // namespace safefall
