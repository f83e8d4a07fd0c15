// SolverData: the preallocated per-tick scratch of the solver (no heap use per tick), the Data half
// of the Model/Data split. Created once per RobotModel (allocates here, never afterwards); every
// algorithm takes (const RobotModel&, SolverData&, inputs).
//
// Reads:   nothing by itself. Written by UpdateKinematics (kinematics.h), read by every other
//          solver function. It never sees the world's physics data (docs/architecture.md *Layers*).
//
// All fields are in the torso frame T (the kinematics are computed with the torso at the origin
// with identity orientation); world quantities are obtained by the rigid transform of a
// BasePose (kinematics.h). Fields are valid after UpdateKinematics until the next call.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "controller/robot_interface.h"
#include "controller/solver/robot_model.h"

namespace safefall {
// How much UpdateKinematics computes (kinematics.h documents the levels), least to most.
enum class KinematicsDetail : int { kLegFrames, kFramesAndCom, kFull };
}  // namespace safefall

namespace safefall {

class SolverData {
 public:
  explicit SolverData(const RobotModel& model);
  ~SolverData() = default;
  SolverData(const SolverData&) = delete;
  SolverData& operator=(const SolverData&) = delete;

  // ---- written by UpdateKinematics -------------------------------------------------------------
  bool valid = false;   // UpdateKinematics has run
  JointVector q_rad{};  // the configuration the fields below belong to
  KinematicsDetail detail = KinematicsDetail::kLegFrames;  // how much of them it computed

  // Per body of RobotModel::KinematicTree() (same index): body frame in T.
  std::vector<Eigen::Matrix3d> R_T_body;
  std::vector<Eigen::Vector3d> p_T_body;

  // Per hinge (indexed by JointId): unit axis and a point on it, torso frame.
  std::array<Eigen::Vector3d, kNumJoints> axis_T{};
  std::array<Eigen::Vector3d, kNumJoints> anchor_T{};

  // Ankle frames (indexed by Side): X_T_foot = pose of the foot's ankle frame in T.
  std::array<Eigen::Isometry3d, 2> X_T_foot{Eigen::Isometry3d::Identity(),
                                            Eigen::Isometry3d::Identity()};

  // Whole body: total mass [kg], CoM in T [m], centroidal CRB inertia about the CoM in T
  // [kg·m²] (Eq. 9's I, docs/solver.md). The inertias (I_T_com, subtree_inertia_T) are
  // computed only by UpdateKinematics(…, KinematicsDetail::kFull): inertia_valid() says so, and
  // I_T_com is NaN otherwise.
  bool inertia_valid() const { return valid && detail == KinematicsDetail::kFull; }
  double mass_kg = 0.0;
  Eigen::Vector3d p_T_com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_T_com = Eigen::Matrix3d::Zero();

  // Per MuJoCo body (size nbody; body 0 = world, unused): subtree mass [kg], subtree first
  // moment Σ m p [kg·m] and subtree second moment about the torso origin
  // Σ (R Ī Rᵀ + m(|p|²E − p pᵀ)) [kg·m²], all in T. The "moving part" of a hinge is a subtree
  // or its complement (J_I and the CoM Jacobian re-rooting, docs/solver.md *Roots*).
  std::vector<double> subtree_mass_kg;
  std::vector<Eigen::Vector3d> subtree_moment_T;
  std::vector<Eigen::Matrix3d> subtree_inertia_T;
};

}  // namespace safefall
