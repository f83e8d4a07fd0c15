// Forward kinematics, foot Jacobians (paper Eq. 1–4), CoM and the whole-body CoM Jacobian.
//
// Reads:   RobotModel, a JointVector (all 24 hinges as measured; the coupled slave is used as
//          given by FK, and follows its master in every Jacobian column).
// Writes:  SolverData (UpdateKinematics); the other functions only read SolverData.
// Params:  none.
//
// Conventions. Frames: T = torso ("body" in the paper), A = a foot's ankle frame, W = world.
// 6-row Jacobians are [linear (3); angular (3)], expressed in T, per unit coordinate rate
// [m/rad; rad/rad]. Coordinates are ordered as in robot_model.h. Jacobians are analytic
// (geometric hinge columns a × (p − o), a) from the axes and anchors of SolverData.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "controller/robot_interface.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

// Floating-base pose: the torso frame in the world (only needed for world quantities).
struct BasePose {
  Eigen::Vector3d p_W_torso = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_W_torso = Eigen::Matrix3d::Identity();
  Eigen::Isometry3d X_W_T() const;
};

// Which body stays fixed in space when a joint moves. kTorso: classic base-rooted kinematics.
// kLeftFoot / kRightFoot: the tree re-rooted at the stance foot (docs/solver.md *Roots*) — a hinge
// between the stance foot and the torso moves everything above it, the opposite way.
enum class Root : int { kTorso, kLeftFoot, kRightFoot };
inline constexpr Root RootAtFoot(Side stance) {
  return stance == Side::kLeft ? Root::kLeftFoot : Root::kRightFoot;
}

using LegJacobian = Eigen::Matrix<double, 6, 6>;                     // Eq. 1–2
using FootToFootJacobian = Eigen::Matrix<double, 6, kNumLegCoords>;  // Eq. 4, (6 x 11)
using ComJacobian = Eigen::Matrix<double, 3, kNumCoords>;            // (3 x 23)

// How much UpdateKinematics computes. kLegFrames: the frames of the two leg chains only (leg
// hinge axes/anchors, foot frames), all the inverse kinematics needs; the other hinges' axes and
// anchors and the CoM are NaN. kFramesAndCom: every body frame, hinge axis/anchor, subtree
// masses and first moments (everything but the inertias), which is all that estimation needs
// every tick. kFull adds the subtree second moments and the centroidal inertia
// (CentroidalInertia_T, ComputeInertiaJacobian); without them those return NaN.
// (The enum itself is declared in solver_data.h, which records the level of its contents.)

// Forward kinematics at q with the torso at the origin (RobotModel::KinematicTree): hinge
// axes/anchors, foot frames, per-body subtree mass and first moment, total CoM and — with kFull —
// second moments and centroidal inertia. No allocation. Call once per tick before the functions
// below.
void UpdateKinematics(const RobotModel& model, SolverData& data, const JointVector& q_rad,
                      KinematicsDetail detail = KinematicsDetail::kFull);
// UpdateKinematics unless `data` already holds at least `detail` for exactly these angles (the
// same q gives the same result, so a caller that has just run it does not pay twice).
void EnsureKinematics(const RobotModel& model, SolverData& data, const JointVector& q_rad,
                      KinematicsDetail detail);

// Pose of a foot's ankle frame in the torso frame (X_T_A) / in the world (X_W_A).
const Eigen::Isometry3d& FootPose_T(const SolverData& data, Side side);
Eigen::Isometry3d FootPose_W(const SolverData& data, Side side, const BasePose& base);

// Eq. 1–2: the 6×6 leg Jacobian of the foot's ankle-frame origin and orientation relative to
// the torso, in T: [ṗ_T_A; ω_T_A] = J θ̇_leg, columns = RobotModel::LegJoints(side) (column 0:
// that side's HipYawPitch hinge, i.e. the shared coordinate). Unlike the paper's 5-column J for
// the 5-dof leg, the shared hinge's effect on that leg is kept (it does move both feet).
LegJacobian ComputeLegJacobian(const RobotModel& model, const SolverData& data, Side side);

// Eq. 3–4: J_{R−L} (6 × 11), [d(p_T_R − p_T_L); ω_T_R − ω_T_L] per unit leg coordinate, columns
// in coordinate order (robot_model.h). With the right leg as the 6-dof one this is the paper's
// [J_R  −J_L]; the shared column is J_R's HipYawPitch column minus J_L's.
FootToFootJacobian ComputeFootToFootJacobian(const RobotModel& model, const SolverData& data);

// Whole-body CoM in T / W [m].
const Eigen::Vector3d& Com_T(const SolverData& data);
// The CoM of body `i` of RobotModel::KinematicTree() in T (needs the body frames).
inline Eigen::Vector3d BodyCom_T(const RobotModel& model, const SolverData& data, std::size_t i) {
  return data.p_T_body[i] + data.R_T_body[i] * model.KinematicTree()[i].p_B_com;
}
Eigen::Vector3d Com_W(const SolverData& data, const BasePose& base);

// Whole-body CoM Jacobian (3 × 23) in T: ṗ_com = J θ̇ with `root` held fixed in space. With
// Root::kTorso it is the CoM velocity relative to the torso; with a foot root, relative to that
// foot (expressed in the current torso axes). The shared column is the sum of both hinges'.
ComJacobian ComputeComJacobian(const RobotModel& model, const SolverData& data,
                               Root root = Root::kTorso);

// World CoM velocity [m/s] from the torso's world twist and all 24 joint rates (the slave's
// measured rate is used as given): v = v_torso + ω × (c − p_torso) + R_W_T Σ_j a_j × (c_j − o_j)
// m_j/M q̇_j.
Eigen::Vector3d ComVelocity_W(const RobotModel& model, const SolverData& data, const BasePose& base,
                              const Eigen::Vector3d& v_W_torso,
                              const Eigen::Vector3d& omega_W_torso, const JointVector& qdot_rad_s);

}  // namespace safefall
