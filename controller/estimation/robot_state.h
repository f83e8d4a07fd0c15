// RobotState: what the controller believes about the robot this tick — the output of an
// Estimator (oracle from ground truth in the ideal profile, IMU + FSR estimation on hardware).
// World frame W; 2-D quantities are ground-plane (x, y). Fixed capacity: no heap per tick.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "controller/robot_interface.h"

namespace safefall {

struct RobotState {
  static constexpr int kMaxPolygon = 16;

  double time_s = 0.0;
  JointVector q_rad{};
  JointVector qdot_rad_s{};
  Eigen::Vector3d p_W_torso = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_W_torso = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_W_torso = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_W_torso = Eigen::Vector3d::Zero();

  Eigen::Vector3d p_W_com = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_com = Eigen::Vector3d::Zero();
  bool has_cop = false;
  Eigen::Vector2d p_W_cop = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_W_capture_point = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, kMaxPolygon> support_polygon_W{};  // counter-clockwise
  int support_polygon_size = 0;
  std::array<bool, 2> foot_loaded{false, false};  // left, right
  double lean_rad = 0.0;                          // torso tilt from vertical

  // ---- added by issue 4 (all optional readers; defaults keep older code valid) ----------------
  bool valid = false;              // an Estimator filled this tick
  bool from_ground_truth = false;  // oracle (exact pose) vs. IMU + anchor-foot estimate
  double omega_1_s = 0.0;          // LIPM ω = √(g / z_com) used for the capture point [1/s]
  double lean_rate_rad_s = 0.0;    // d(lean)/dt
  double total_mass_kg = 0.0;
  // Ankle frames of the feet in the world, by Side (left, right).
  std::array<Eigen::Isometry3d, 2> X_W_foot{Eigen::Isometry3d::Identity(),
                                            Eigen::Isometry3d::Identity()};
  // Sole bottom corners in the world, by Side, SoleRectangle::corners_A order (CCW from above).
  std::array<std::array<Eigen::Vector3d, 4>, 2> sole_corners_W{};
};

}  // namespace safefall
