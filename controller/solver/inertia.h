// Centroidal composite-rigid-body (CRB) inertia and its Jacobian (paper §II-C, Eq. 9;
// docs/solver.md *J_I analytically*).
//
// Reads:   RobotModel, SolverData after UpdateKinematics (subtree masses and moments).
// Writes:  only its outputs. No heap allocation.
// Params:  the Root (which body is held fixed while a joint moves).
//
// I_G: the locked inertia of the whole robot about its CoM [kg·m²], expressed in the torso
// frame T (RotateInertia to get it in W). Strung-out 6-vector (the paper's Î):
// [Ixx, Iyy, Izz, Ixy, Iyz, Izx] (tensor entries, Ixy = −Σ m x y).
#pragma once

#include <Eigen/Core>

#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

using StrungOutInertia = Eigen::Matrix<double, 6, 1>;          // [Ixx Iyy Izz Ixy Iyz Izx]
using InertiaJacobian = Eigen::Matrix<double, 6, kNumCoords>;  // Eq. 9 (6 × 23); leftCols<11>()
                                                               // is the paper's 6 × 11 J_I

StrungOutInertia StringOut(const Eigen::Matrix3d& I);
Eigen::Matrix3d UnstringInertia(const StrungOutInertia& v);

// I_G about the CoM, torso frame [kg·m²] (= SolverData::I_T_com; NaN unless UpdateKinematics ran
// with KinematicsDetail::kFull).
const Eigen::Matrix3d& CentroidalInertia_T(const SolverData& data);
// Parallel-axis theorem: I_P = I_G + M(|c − P|²E − (c − P)(c − P)ᵀ), same frame for all inputs.
Eigen::Matrix3d InertiaAboutPoint(const Eigen::Matrix3d& I_G, double mass_kg,
                                  const Eigen::Vector3d& p_com, const Eigen::Vector3d& p_pivot);
// R I Rᵀ (e.g. R_W_torso to express I_T in the world).
Eigen::Matrix3d RotateInertia(const Eigen::Matrix3d& R_B_A, const Eigen::Matrix3d& I_A);

// Eq. 9: δÎ_G = J_I δθ, analytically (docs/solver.md: closed-form column per hinge), with
// `root` held fixed in space, expressed in the current torso axes. Columns: all 23 coordinates
// (legs first, then arms, head); the shared column is the sum of both HipYawPitch hinges'.
// Needs UpdateKinematics with KinematicsDetail::kFull (NaN otherwise).
InertiaJacobian ComputeInertiaJacobian(const RobotModel& model, const SolverData& data, Root root);
// Columns rotated to another frame: each column's 3×3 δI → R δI Rᵀ.
InertiaJacobian RotateInertiaJacobian(const Eigen::Matrix3d& R_B_A, const InertiaJacobian& J_A);

}  // namespace safefall
