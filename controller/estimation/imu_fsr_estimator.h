// ImuFsrEstimator: RobotState from the sensors a NAO has (paper §IV-B, Eq. 10–13): torso attitude
// from the IMU (roll, pitch, and yaw if the extra IMU gives it, else tracked from the gyro and a
// flat loaded foot: GyroYaw, the world then being the initial feet frame), position from the anchor
// foot — the FSR-loaded foot's contact feature (vertex, edge midpoint, or sole centre) is the
// contact point C, assumed fixed on the floor (no slip) until the contact feature changes, when it
// is re-anchored where it is estimated to be. The feature comes from the foot's FSRs by the
// paper's edge/vertex rule (fsr_contact.h); where the rule says nothing (no FSR ON: the sole pivots
// outside the sensors; three ON) from the sole's lowest points in the IMU attitude. Velocities by
// first-order low-pass filtered finite differences (joint velocities measured where the backend has
// them); the torso's velocity from the gyro about the fixed contact point, ω × (p_T − p_C), plus
// C's joint-driven motion in the torso frame, differenced (the rotation, most of a fall's speed,
// without a lag). The estimator of the `nao_hardware` profile and the only one a real robot can
// run.
//
// Reads:   SensorFrame (never GroundTruth). Writes: RobotState. Params: ImuFsrEstimatorConfig.
#pragma once

#include <array>
#include <memory>

#include "controller/estimation/estimator.h"
#include "controller/estimation/fsr_contact.h"
#include "controller/estimation/gyro_yaw.h"
#include "controller/estimation/robot_state_writer.h"

namespace safefall {

struct ImuFsrEstimatorConfig {
  BalanceConfig balance;
  double flat_tolerance_m = 0.003;      // sole corners within this height: foot flat (C = centre)
  double edge_tolerance_m = 0.003;      // two lowest corners within this: edge contact
  double velocity_filter_tau_s = 0.02;  // low-pass time constant of finite-difference rates
  // Torso velocity from the gyro about the fixed contact point C (plus C's joint-driven motion in
  // the torso frame, differenced); false: the estimated torso position differenced.
  bool velocity_from_gyro = true;
  double anchor_switch_ratio = 1.5;  // the other foot must carry this × more to become anchor
  bool contact_from_fsr = true;      // the paper's FSR edge/vertex rule; false: geometry only
  FsrContactRule fsr_rule;
  double yaw_hold_min_force_N = 10.0;  // a flat anchor foot this loaded holds the yaw (GyroYaw)
};

class ImuFsrEstimator final : public Estimator {
 public:
  ImuFsrEstimator(std::shared_ptr<const RobotModel> model,
                  const ImuFsrEstimatorConfig& config = {});
  // `truth` is ignored: this estimator uses only what a real robot measures.
  void Reset(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) override;
  void Update(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) override;
  // The anchor foot (Side index) and its contact feature (fsr_contact.h numbering) of the last
  // Update; -1 before the first.
  int anchor_side() const { return anchor_side_; }
  int contact_feature() const { return anchor_feature_; }

 private:
  ImuFsrEstimatorConfig config_;
  RobotStateWriter writer_;
  GyroYaw yaw_;  // without a yaw sensor
  bool first_ = true;
  double last_time_s_ = 0.0;
  JointVector last_q_rad_{};
  JointVector qdot_filtered_{};
  Eigen::Vector3d last_p_W_torso_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_torso_filtered_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_T_contact_filtered_ = Eigen::Vector3d::Zero();  // ṗ_T_C, low-passed
  std::array<std::array<Eigen::Vector3d, 4>, 2> last_corners_T_{};  // sole corners, torso frame
  int anchor_side_ = -1;                                            // Side index of the anchor foot
  int anchor_feature_ = -1;  // 0..3 vertex, 4..7 edge (i, i+1), 8 flat centre
  Eigen::Vector2d p_W_anchor_ = Eigen::Vector2d::Zero();
};

}  // namespace safefall
