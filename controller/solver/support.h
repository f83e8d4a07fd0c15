// Support quantities: centre of pressure from the FSRs, capture point, the support polygon of
// the loaded soles (paper §II-A, §IV-B).
//
// Reads:   RobotModel (FSR positions and sole rectangles in the ankle frames), SolverData (foot
//          poses after UpdateKinematics), a BasePose, FSR forces [N] (SensorFrame::fsr_N order).
// Writes:  only its outputs. No heap allocation.
// Params:  CopConfig, CapturePointConfig.
#pragma once

#include <Eigen/Core>
#include <array>

#include "controller/robot_interface.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"
#include "controller/solver/support_polygon.h"

namespace safefall {

using FsrForces = std::array<double, kNumFsrs>;  // [N], FsrId order

struct CopConfig {
  // A foot whose FSRs sum to less than this is unloaded: no CoP, not in the support polygon.
  double min_foot_force_N = 2.0;
};

struct CapturePointConfig {
  double gravity_m_s2 = 9.81;
  double min_height_m = 0.02;  // CoM height floor for ω = √(g/z) (robot lying on the ground)
};

// CoP of one foot: the force-weighted mean of its FSR positions.
struct FootCop {
  bool valid = false;                             // force_N ≥ min_foot_force_N
  double force_N = 0.0;                           // sum of the foot's 4 FSRs
  Eigen::Vector3d p_A = Eigen::Vector3d::Zero();  // ankle frame [m]
};

struct Cop {
  bool valid = false;                             // at least one foot loaded
  double force_N = 0.0;                           // total normal force of the loaded feet
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // combined CoP, world [m]
  std::array<FootCop, 2> feet{};                  // by Side
  std::array<Eigen::Vector3d, 2> p_W_foot{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

FootCop ComputeFootCop(const RobotModel& model, Side side, const FsrForces& fsr_N,
                       const CopConfig& config = {});
// Per-foot CoPs put in the world by the foot poses (data after UpdateKinematics + base), and
// their force-weighted combination.
Cop ComputeCop(const RobotModel& model, const SolverData& data, const BasePose& base,
               const FsrForces& fsr_N, const CopConfig& config = {});

// ω = √(g / z) with z = CoM height above the ground plane (floored at min_height_m) [1/s].
double CapturePointOmega_1_s(const Eigen::Vector3d& p_W_com, double ground_z_m,
                             const CapturePointConfig& config = {});
// Instantaneous capture point ξ = x + ẋ/ω, horizontal (x, y) world [m] (Pratt et al. 2006).
Eigen::Vector2d CapturePoint_W(const Eigen::Vector3d& p_W_com, const Eigen::Vector3d& v_W_com,
                               double ground_z_m, const CapturePointConfig& config = {});

// The sole corners of a foot in the world [m] (SoleRectangle::corners_A through X_W_A).
std::array<Eigen::Vector3d, 4> SoleCorners_W(const RobotModel& model, const SolverData& data,
                                             Side side, const BasePose& base);
// Convex hull of the (x, y) world corners of the feet with loaded[side] true.
SupportPolygon SupportPolygonFromFeet_W(const RobotModel& model, const SolverData& data,
                                        const BasePose& base, const std::array<bool, 2>& loaded);

}  // namespace safefall
