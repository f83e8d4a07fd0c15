#include "controller/estimation/imu_fsr_estimator.h"

#include <algorithm>
#include <cmath>

#include "controller/solver/kinematics.h"

namespace safefall {
namespace {

double FilterGain(double dt_s, double tau_s) { return dt_s <= 0.0 ? 1.0 : dt_s / (dt_s + tau_s); }

// The sole corners of one foot in the torso frame.
std::array<Eigen::Vector3d, 4> SoleCorners_T(const SolverData& data, const RobotModel& model,
                                             Side s) {
  const Eigen::Isometry3d& X_T_A = FootPose_T(data, s);
  std::array<Eigen::Vector3d, 4> c;
  for (int i = 0; i < 4; ++i) c[i] = X_T_A * model.Sole(s).corners_A[i];
  return c;
}

}  // namespace

ImuFsrEstimator::ImuFsrEstimator(std::shared_ptr<const RobotModel> model,
                                 const ImuFsrEstimatorConfig& config)
    : config_(config), writer_(std::move(model), config.balance) {}

void ImuFsrEstimator::Reset(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) {
  first_ = true;
  anchor_side_ = -1;
  anchor_feature_ = -1;
  yaw_.Reset();
  qdot_filtered_ = {};
  v_W_torso_filtered_.setZero();
  v_T_contact_filtered_.setZero();
  writer_.Reset();
  Update(sensors, truth, out);
}

// Eq. 10–13: P_b^0 = R_c^0 P_b^c + P_c^0 with the contact point C of the anchor foot.
void ImuFsrEstimator::Update(const SensorFrame& sensors, const GroundTruth* /*truth*/,
                             RobotState& out) {
  BalanceInput in;
  in.q_rad = sensors.q_rad;
  in.has_fsr = true;
  in.fsr_N = sensors.fsr_N;
  SolverData& data = writer_.data();
  const RobotModel& model = writer_.model();
  // The torso's level frame (roll and pitch); the yaw is added below.
  const Eigen::Matrix3d R_level_T =
      (Eigen::AngleAxisd(sensors.pitch_rad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(sensors.roll_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  UpdateKinematics(model, data, sensors.q_rad, KinematicsDetail::kFramesAndCom);
  // Anchor foot: the one with more FSR force, with hysteresis (a switch needs
  // anchor_switch_ratio × the current foot's force) so equal loading does not flip it each tick.
  double force[2] = {0.0, 0.0};
  for (int f = 0; f < kNumFsrs; ++f) force[f < kRFsrFL ? 0 : 1] += sensors.fsr_N[f];
  int side = force[1] > force[0] ? 1 : 0;
  if (anchor_side_ >= 0) {
    const int other = 1 - anchor_side_;
    side = force[other] > config_.anchor_switch_ratio * force[anchor_side_] ? other : anchor_side_;
  }
  // Sole corners in the torso frame, once per tick, and in a frame with the torso at the origin
  // and the orientation R (their heights do not depend on the yaw).
  const std::array<std::array<Eigen::Vector3d, 4>, 2> corners_T = {
      SoleCorners_T(data, model, Side::kLeft), SoleCorners_T(data, model, Side::kRight)};
  auto corners_in = [&](const Eigen::Matrix3d& R, int foot) {
    std::array<Eigen::Vector3d, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = R * corners_T[foot][i];
    return c;
  };
  // Contact feature: 0–3 the lowest corner, 4 + i the lowest edge (i, i + 1), 8 flat (centre).
  auto lowest_feature = [&](const std::array<Eigen::Vector3d, 4>& c) {
    int lo = 0;
    for (int i = 1; i < 4; ++i)
      if (c[i].z() < c[lo].z()) lo = i;
    double zmax = c[0].z();
    for (int i = 1; i < 4; ++i) zmax = std::max(zmax, c[i].z());
    if (zmax - c[lo].z() < config_.flat_tolerance_m) return kContactFeatureFlat;
    const int next = (lo + 1) % 4, prev = (lo + 3) % 4;
    const int other = c[next].z() < c[prev].z() ? next : prev;
    if (c[other].z() - c[lo].z() < config_.edge_tolerance_m) return 4 + (other == next ? lo : prev);
    return lo;
  };
  auto point_of = [](const std::array<Eigen::Vector3d, 4>& c, int feature) -> Eigen::Vector3d {
    if (feature == kContactFeatureFlat) return 0.25 * (c[0] + c[1] + c[2] + c[3]);
    if (feature >= 4) return 0.5 * (c[feature - 4] + c[(feature - 3) % 4]);
    return c[feature];
  };
  int feature = kContactFeatureUnknown;
  if (config_.contact_from_fsr) {
    const int first = side == 0 ? kLFsrFL : kRFsrFL;
    feature = FsrContactFeature({sensors.fsr_N[first], sensors.fsr_N[first + 1],
                                 sensors.fsr_N[first + 2], sensors.fsr_N[first + 3]},
                                config_.fsr_rule);
  }
  if (feature == kContactFeatureUnknown) feature = lowest_feature(corners_in(R_level_T, side));
  const double dt = first_ ? 0.0 : sensors.time_s - last_time_s_;
  // Yaw: the extra IMU's, or tracked from the gyro and the flat loaded anchor foot (GyroYaw).
  double yaw = sensors.yaw_rad;
  if (!sensors.has_yaw) {
    const bool flat = feature == kContactFeatureFlat && force[side] >= config_.yaw_hold_min_force_N;
    const Eigen::Vector3d x_level_A =
        R_level_T * FootPose_T(data, side == 0 ? Side::kLeft : Side::kRight).rotation().col(0);
    yaw = yaw_.Update(dt, sensors.gyro_T_rad_s, sensors.roll_rad, sensors.pitch_rad,
                      flat ? side : -1, std::atan2(x_level_A.y(), x_level_A.x()));
  }
  const Eigen::Matrix3d R_W_T = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * R_level_T;
  auto corners = [&](int foot) { return corners_in(R_W_T, foot); };
  const std::array<Eigen::Vector3d, 4> c_new = corners(side);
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

  const double k = FilterGain(dt, config_.velocity_filter_tau_s);
  // The contact point C in the torso frame (its orientation): it moves there with the joints only.
  const Eigen::Vector3d p_T_C = point_of(corners_T[side], feature);
  if (dt > 0.0) {
    if (config_.velocity_from_gyro) {
      // Eq. 10 differentiated with C fixed on the floor: v_T = ω × (p_T − p_C) − R_W_T ṗ_T_C.
      // The gyro's ω has no lag; only C's motion in the torso frame (the joints, small while
      // the servos hold) is differenced and low-passed. Differencing the torso position itself
      // lagged and under-read the push's velocity at 30 Hz (docs/controller.md *Trigger at 30 Hz*).
      const Eigen::Vector3d p_T_C_last = point_of(last_corners_T_[side], feature);
      v_T_contact_filtered_ += k * ((p_T_C - p_T_C_last) / dt - v_T_contact_filtered_);
      const Eigen::Vector3d omega_W = R_W_T * sensors.gyro_T_rad_s;
      v_W_torso_filtered_ = omega_W.cross(-(R_W_T * p_T_C)) - R_W_T * v_T_contact_filtered_;
    } else {
      v_W_torso_filtered_ += k * ((p_W_T - last_p_W_torso_) / dt - v_W_torso_filtered_);
    }
    for (int j = 0; j < kNumJoints; ++j) {
      const double rate =
          sensors.has_qdot ? sensors.qdot_rad_s[j] : (sensors.q_rad[j] - last_q_rad_[j]) / dt;
      qdot_filtered_[j] += k * (rate - qdot_filtered_[j]);
    }
  }
  last_q_rad_ = sensors.q_rad;
  last_corners_T_ = corners_T;
  last_p_W_torso_ = p_W_T;
  in.base.p_W_torso = p_W_T;
  in.base.R_W_torso = R_W_T;
  in.has_velocity = true;
  in.v_W_torso = v_W_torso_filtered_;
  in.omega_W_torso = R_W_T * sensors.gyro_T_rad_s;
  in.qdot_rad_s = sensors.has_qdot ? sensors.qdot_rad_s : qdot_filtered_;
  writer_.Write(sensors, in, false, out);
  first_ = false;
  last_time_s_ = sensors.time_s;
}

}  // namespace safefall
