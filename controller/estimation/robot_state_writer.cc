#include "controller/estimation/robot_state_writer.h"

#include <algorithm>
#include <cmath>

#include "controller/solver/kinematics.h"
#include "controller/solver/support.h"

namespace safefall {
namespace {

double LeanOf(const Eigen::Matrix3d& R_W_T) {
  return std::acos(std::clamp(R_W_T(2, 2), -1.0, 1.0));  // angle between torso z and world z
}

}  // namespace

RobotStateWriter::RobotStateWriter(std::shared_ptr<const RobotModel> model,
                                   const BalanceConfig& config)
    : model_(std::move(model)), config_(config), data_(*model_) {}

void RobotStateWriter::Write(const SensorFrame& sensors, const BalanceInput& in,
                             bool from_ground_truth, RobotState& out) {
  ComputeBalanceState(*model_, data_, in, config_, balance_);
  out.valid = true;
  out.time_s = sensors.time_s;
  out.q_rad = sensors.q_rad;
  out.qdot_rad_s = in.qdot_rad_s;
  out.p_W_torso = in.base.p_W_torso;
  out.R_W_torso = Eigen::Quaterniond(in.base.R_W_torso);
  out.v_W_torso = in.v_W_torso;
  out.omega_W_torso = in.omega_W_torso;
  out.p_W_com = balance_.p_W_com;
  out.v_W_com = balance_.v_W_com;
  out.has_cop = balance_.has_cop;
  out.p_W_cop = balance_.p_W_cop.head<2>();
  out.p_W_capture_point = balance_.capture_point_W;
  out.omega_1_s = balance_.omega_1_s;
  out.foot_loaded = balance_.foot_in_contact;
  const SupportPolygon& poly = balance_.support_polygon_W;
  out.support_polygon_size = std::min(poly.size(), RobotState::kMaxPolygon);
  for (int i = 0; i < out.support_polygon_size; ++i) out.support_polygon_W[i] = poly.vertex(i);
  const double lean = LeanOf(in.base.R_W_torso);
  const double dt = first_ ? 0.0 : sensors.time_s - last_time_s_;
  out.lean_rate_rad_s = dt > 0.0 ? (lean - last_lean_rad_) / dt : 0.0;
  out.lean_rad = lean;
  last_lean_rad_ = lean;
  out.total_mass_kg = data_.mass_kg;
  for (Side s : {Side::kLeft, Side::kRight}) {
    out.X_W_foot[Index(s)] = FootPose_W(data_, s, in.base);
    out.sole_corners_W[Index(s)] = SoleCorners_W(*model_, data_, s, in.base);
  }
  out.from_ground_truth = from_ground_truth;
  first_ = false;
  last_time_s_ = sensors.time_s;
}

}  // namespace safefall
