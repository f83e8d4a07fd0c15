// The solver's one-call summary for the estimator, the controller and the snapshot (docs/api.md
// fields com, cop, capture_point, support_polygon): CoM position/velocity, CoP, capture point and
// the support polygon, all in the world.
//
// Reads:   RobotModel; BalanceInput (q, base pose, optional base twist + joint rates, optional
//          FSR forces, optional contact points).
// Writes:  SolverData (UpdateKinematics at input.q_rad, frames and CoM only: no inertias) and
//          the BalanceState. No allocation.
// Params:  BalanceConfig.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>

#include "controller/robot_interface.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"
#include "controller/solver/support.h"
#include "controller/solver/support_polygon.h"

namespace safefall {

struct BalanceInput {
  JointVector q_rad{};
  BasePose base;
  // Base twist (world) and joint rates; without them v_W_com = 0 and the capture point is the CoM
  // projection.
  bool has_velocity = false;
  Eigen::Vector3d v_W_torso = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_W_torso = Eigen::Vector3d::Zero();
  JointVector qdot_rad_s{};
  // FSR forces: give the CoP and which soles are loaded.
  bool has_fsr = false;
  FsrForces fsr_N{};
  // Contact points (world x, y), e.g. from GroundTruth: if non-empty, the support polygon is
  // their convex hull instead of the loaded soles'.
  std::span<const Eigen::Vector2d> contact_points_W{};
};

struct BalanceConfig {
  CopConfig cop;
  CapturePointConfig capture;
  double ground_z_m = 0.0;
  // Without FSRs, a sole counts as in contact when its lowest corner is this close to the ground.
  double sole_contact_height_m = 0.005;
};

struct BalanceState {
  Eigen::Vector3d p_W_com = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_com = Eigen::Vector3d::Zero();
  bool has_cop = false;
  Eigen::Vector3d p_W_cop = Eigen::Vector3d::Zero();
  double omega_1_s = 0.0;  // √(g / z_com)
  Eigen::Vector2d capture_point_W = Eigen::Vector2d::Zero();
  std::array<bool, 2> foot_in_contact{false, false};  // by Side
  SupportPolygon support_polygon_W;                   // world (x, y)
};

void ComputeBalanceState(const RobotModel& model, SolverData& data, const BalanceInput& input,
                         const BalanceConfig& config, BalanceState& out);

}  // namespace safefall
