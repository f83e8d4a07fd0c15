// Foot-to-foot inverse kinematics with body placement for the NAO's shared hip joint (paper
// §IV-A, Eq. 5–8): damped least squares over the 11 leg coordinates.
//
// Reads:   RobotModel, a JointVector (start), an InverseKinematicsTarget.
// Writes:  the leg joints of the JointVector (arms and head untouched; the coupled slave follows
//          its master), SolverData (kinematics of the result).
// Params:  InverseKinematicsConfig (λ, ε, body-task weights, tolerances, iteration limit).
//
// Tasks, both relative to the stance foot (the foot that stays on the ground), in the stance
// ankle frame S:
//   step task  (6): the swing ankle frame to X_S_swing_target          (Eq. 3–4, J_{R−L})
//   body task  (6, weighted by ε · body_weights): the torso to X_S_torso_target     (Eq. 5)
// Each iteration solves Eq. 6–8: Δθ = (ĴᵀĴ + λ²E)⁻¹ Ĵᵀ [e_step; ε W e_body], Ĵ = [J_step; ε W
// J_body], then clamps θ to the joint ranges. Errors are position differences and rotation vectors
// log(R_target R_currentᵀ), both in S.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "controller/robot_interface.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

struct InverseKinematicsConfig {
  double lambda = 0.02;  // Eq. 5–7 damping λ [m per rad]
  double epsilon = 0.3;  // Eq. 5 body-task weight ε (low: the step wins)
  // Per-component weights of the body task [x, y, z, rx, ry, rz] in S. Default: body position
  // only (the body orientation is left free; the shared joint cannot keep it, paper §IV-A).
  Eigen::Matrix<double, 6, 1> body_weights =
      (Eigen::Matrix<double, 6, 1>() << 1, 1, 1, 0, 0, 0).finished();
  int max_iterations = 30;
  double position_tolerance_m = 5e-4;         // converged when the step task is within both
  double orientation_tolerance_rad = 0.0044;  // 0.25°
  double max_step_rad = 0.3;                  // per-iteration clamp of max |Δθ_k|
  // Stop early (kStalled) when an iteration shrinks the step error |[Δp; Δφ]| by less than this
  // fraction: the target is out of reach or a joint limit blocks it, and more iterations only
  // creep. 0 = never (run to tolerance or max_iterations).
  double min_error_decrease = 0.0;
};

struct InverseKinematicsTarget {
  Side stance = Side::kLeft;
  Eigen::Isometry3d X_S_swing = Eigen::Isometry3d::Identity();  // swing ankle frame in S
  bool control_body = true;
  Eigen::Isometry3d X_S_torso = Eigen::Isometry3d::Identity();  // torso frame in S
};

enum class InverseKinematicsStatus {
  kConverged,     // step task within tolerance
  kNotConverged,  // max_iterations reached (target out of reach or blocked by a joint limit)
  kStalled,       // the step error stopped shrinking (InverseKinematicsConfig::min_error_decrease)
};

struct InverseKinematicsResult {
  InverseKinematicsStatus status = InverseKinematicsStatus::kNotConverged;
  int iterations = 0;
  double position_error_m = 0.0;  // step task, final
  double orientation_error_rad = 0.0;
  double body_position_error_m = 0.0;  // body task, final (not part of convergence)
  bool limited = false;                // a leg joint ended at its range limit
  bool ok() const { return status == InverseKinematicsStatus::kConverged; }
};

// Current relative poses after UpdateKinematics: swing ankle in the stance ankle frame, torso in
// a foot's ankle frame.
Eigen::Isometry3d SwingInStance(const SolverData& data, Side stance);
Eigen::Isometry3d TorsoInFoot(const SolverData& data, Side foot);

// The stacked task Jacobian (12 × 11) of Eq. 6 without weights: rows 0–5 the step task, rows 6–11
// the body task, both in S, over the leg coordinates. Needs UpdateKinematics.
Eigen::Matrix<double, 12, kNumLegCoords> ComputeStepAndBodyJacobian(const RobotModel& model,
                                                                    const SolverData& data,
                                                                    Side stance);

// One Eq. 7 iteration from the kinematics in `data` (which must be at q_rad): updates the leg
// joints of q_rad (clamped) and returns Δθ (11 × 1). Does NOT re-run UpdateKinematics.
LegVector InverseKinematicsStep(const RobotModel& model, const SolverData& data,
                                const InverseKinematicsTarget& target,
                                const InverseKinematicsConfig& config, JointVector& q_rad);

// Iterates UpdateKinematics + InverseKinematicsStep until converged or max_iterations. q_rad is
// the start on entry (first clamped to the joint ranges, coupling applied) and the result on exit
// (within the joint ranges either way). Only the leg joints change. The kinematics it leaves in
// `data` are the legs' frames only (KinematicsDetail::kLegFrames: no CoM, no arm/head hinges).
[[nodiscard]] InverseKinematicsResult SolveInverseKinematics(const RobotModel& model,
                                                             SolverData& data,
                                                             const InverseKinematicsTarget& target,
                                                             const InverseKinematicsConfig& config,
                                                             JointVector& q_rad);

}  // namespace safefall
