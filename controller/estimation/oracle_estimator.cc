#include "controller/estimation/oracle_estimator.h"

#include <algorithm>
#include <cmath>

#include "controller/solver/kinematics.h"
#include "controller/solver/support.h"

namespace safefall {
namespace {

double LeanOf(const Eigen::Matrix3d& R_W_T) {
  return std::acos(std::clamp(R_W_T(2, 2), -1.0, 1.0));  // angle between torso z and world z
}

double FilterGain(double dt_s, double tau_s) { return dt_s <= 0.0 ? 1.0 : dt_s / (dt_s + tau_s); }

}  // namespace

OracleEstimator::OracleEstimator(std::shared_ptr<const RobotModel> model,
                                 const OracleEstimatorConfig& config)
    : model_(std::move(model)), config_(config), data_(*model_) {}

void OracleEstimator::Reset(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) {
  first_ = true;
  anchor_side_ = -1;
  anchor_feature_ = -1;
  qdot_filtered_ = {};
  v_W_torso_filtered_.setZero();
  Update(sensors, truth, out);
}

void OracleEstimator::Update(const SensorFrame& sensors, const GroundTruth* truth,
                             RobotState& out) {
  BalanceInput in;
  in.q_rad = sensors.q_rad;
  in.has_fsr = true;
  in.fsr_N = sensors.fsr_N;
  if (truth) {
    UpdateFromTruth(sensors, *truth, in);
  } else {
    UpdateFromImu(sensors, in);
  }
  ComputeBalanceState(*model_, data_, in, config_.balance, balance_);
  Finish(sensors, in, out);
  out.from_ground_truth = truth != nullptr;
  first_ = false;
  last_time_s_ = sensors.time_s;
}

void OracleEstimator::UpdateFromTruth(const SensorFrame& /*sensors*/, const GroundTruth& truth,
                                      BalanceInput& in) {
  in.base.p_W_torso = truth.p_W_torso;
  in.base.R_W_torso = truth.R_W_torso.toRotationMatrix();
  in.has_velocity = true;
  in.v_W_torso = truth.v_W_torso;
  in.omega_W_torso = truth.omega_W_torso;
  in.qdot_rad_s = truth.qdot_rad_s;
}

// Eq. 10–13: P_b^0 = R_c^0 P_b^c + P_c^0 with the contact point C of the anchor foot.
void OracleEstimator::UpdateFromImu(const SensorFrame& sensors, BalanceInput& in) {
  const double yaw = sensors.has_yaw ? sensors.yaw_rad : 0.0;
  const Eigen::Matrix3d R_W_T = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(sensors.pitch_rad, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(sensors.roll_rad, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  UpdateKinematics(*model_, data_, sensors.q_rad, KinematicsDetail::kFramesAndCom);
  // Anchor foot: the one with more FSR force, with hysteresis (a switch needs
  // anchor_switch_ratio × the current foot's force) so equal loading does not flip it each tick.
  double force[2] = {0.0, 0.0};
  for (int f = 0; f < kNumFsrs; ++f) force[f < kRFsrFL ? 0 : 1] += sensors.fsr_N[f];
  int side = force[1] > force[0] ? 1 : 0;
  if (anchor_side_ >= 0) {
    const int other = 1 - anchor_side_;
    side = force[other] > config_.anchor_switch_ratio * force[anchor_side_] ? other : anchor_side_;
  }
  // Sole corners in the attitude frame (torso at the origin, world-oriented).
  auto corners = [&](int foot) {
    const Side s = foot == 0 ? Side::kLeft : Side::kRight;
    const Eigen::Isometry3d& X_T_A = FootPose_T(data_, s);
    std::array<Eigen::Vector3d, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = R_W_T * (X_T_A * model_->Sole(s).corners_A[i]);
    return c;
  };
  // Contact feature: 0–3 the lowest corner, 4 + i the lowest edge (i, i + 1), 8 flat (centre).
  auto lowest_feature = [&](const std::array<Eigen::Vector3d, 4>& c) {
    int lo = 0;
    for (int i = 1; i < 4; ++i)
      if (c[i].z() < c[lo].z()) lo = i;
    double zmax = c[0].z();
    for (int i = 1; i < 4; ++i) zmax = std::max(zmax, c[i].z());
    if (zmax - c[lo].z() < config_.flat_tolerance_m) return 8;
    const int next = (lo + 1) % 4, prev = (lo + 3) % 4;
    const int other = c[next].z() < c[prev].z() ? next : prev;
    if (c[other].z() - c[lo].z() < config_.edge_tolerance_m) return 4 + (other == next ? lo : prev);
    return lo;
  };
  auto point_of = [](const std::array<Eigen::Vector3d, 4>& c, int feature) -> Eigen::Vector3d {
    if (feature == 8) return 0.25 * (c[0] + c[1] + c[2] + c[3]);
    if (feature >= 4) return 0.5 * (c[feature - 4] + c[(feature - 3) % 4]);
    return c[feature];
  };
  const std::array<Eigen::Vector3d, 4> c_new = corners(side);
  const int feature = lowest_feature(c_new);
  const Eigen::Vector3d p_C = point_of(c_new, feature);
  if (anchor_side_ < 0) {
    // First tick: torso above the world origin (x, y unknown without ground truth).
    p_W_anchor_ = p_C.head<2>();
  } else if (side != anchor_side_ || feature != anchor_feature_) {
    // Re-anchor: the old contact point (still on the floor this tick) places the torso, which
    // places the new contact point in the world.
    const Eigen::Vector3d p_C_old = point_of(corners(anchor_side_), anchor_feature_);
    const Eigen::Vector2d p_W_T_now = p_W_anchor_ - p_C_old.head<2>();
    p_W_anchor_ = p_C.head<2>() + p_W_T_now;
  }
  const Eigen::Vector3d p_W_T(p_W_anchor_.x() - p_C.x(), p_W_anchor_.y() - p_C.y(), -p_C.z());
  anchor_side_ = side;
  anchor_feature_ = feature;

  const double dt = first_ ? 0.0 : sensors.time_s - last_time_s_;
  const double k = FilterGain(dt, config_.velocity_filter_tau_s);
  if (dt > 0.0) {
    v_W_torso_filtered_ += k * ((p_W_T - last_p_W_torso_) / dt - v_W_torso_filtered_);
    for (int j = 0; j < kNumJoints; ++j) {
      const double rate =
          sensors.has_qdot ? sensors.qdot_rad_s[j] : (sensors.q_rad[j] - last_q_rad_[j]) / dt;
      qdot_filtered_[j] += k * (rate - qdot_filtered_[j]);
    }
  }
  last_q_rad_ = sensors.q_rad;
  last_p_W_torso_ = p_W_T;
  in.base.p_W_torso = p_W_T;
  in.base.R_W_torso = R_W_T;
  in.has_velocity = true;
  in.v_W_torso = v_W_torso_filtered_;
  in.omega_W_torso = R_W_T * sensors.gyro_T_rad_s;
  in.qdot_rad_s = sensors.has_qdot ? sensors.qdot_rad_s : qdot_filtered_;
}

void OracleEstimator::Finish(const SensorFrame& sensors, const BalanceInput& in, RobotState& out) {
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
}

}  // namespace safefall
