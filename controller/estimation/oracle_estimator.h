// OracleEstimator: RobotState from the backend's ground truth (the paper's simulation had
// "perfect knowledge", Table I), through the solver's ComputeBalanceState: CoM and its velocity,
// CoP from the FSRs, capture point, support polygon of the loaded soles, lean.
//
// When `truth` is null (nao_hardware profile) it does not crash but falls back to a modest
// estimate (paper §IV-B, Eq. 10–13): torso attitude from the IMU (roll, pitch, and yaw if the extra
// IMU gives it, else 0), position from the anchor foot — the FSR-loaded foot's lowest sole point
// (vertex, or edge midpoint, or sole centre) is the contact point C, assumed fixed on the floor
// (no slip) until the contact feature changes, when it is re-anchored where it is estimated to
// be. Velocities by first-order low-pass filtered finite differences. Good enough to trigger and
// to predict roughly; a proper IMU + FSR estimator is a later issue.
//
// Reads:   SensorFrame, GroundTruth (optional). Writes: RobotState. Params: OracleEstimatorConfig.
#pragma once

#include <memory>

#include "controller/estimation/estimator.h"
#include "controller/solver/balance_state.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

struct OracleEstimatorConfig {
  BalanceConfig balance;
  // Fallback (no ground truth):
  double flat_tolerance_m = 0.003;      // sole corners within this height: foot flat (C = centre)
  double edge_tolerance_m = 0.003;      // two lowest corners within this: edge contact
  double velocity_filter_tau_s = 0.02;  // low-pass time constant of finite-difference rates
  double anchor_switch_ratio = 1.5;     // the other foot must carry this × more to become anchor
};

class OracleEstimator final : public Estimator {
 public:
  OracleEstimator(std::shared_ptr<const RobotModel> model,
                  const OracleEstimatorConfig& config = {});
  void Reset(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) override;
  void Update(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) override;

 private:
  void UpdateFromTruth(const SensorFrame& sensors, const GroundTruth& truth, BalanceInput& in);
  void UpdateFromImu(const SensorFrame& sensors, BalanceInput& in);
  void Finish(const SensorFrame& sensors, const BalanceInput& in, RobotState& out);

  std::shared_ptr<const RobotModel> model_;
  OracleEstimatorConfig config_;
  SolverData data_;
  BalanceState balance_;
  bool first_ = true;
  double last_time_s_ = 0.0;
  double last_lean_rad_ = 0.0;
  // Fallback state.
  JointVector last_q_rad_{};
  JointVector qdot_filtered_{};
  Eigen::Vector3d last_p_W_torso_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_torso_filtered_ = Eigen::Vector3d::Zero();
  int anchor_side_ = -1;     // Side index of the anchor foot
  int anchor_feature_ = -1;  // 0..3 vertex, 4..7 edge (i, i+1), 8 flat centre
  Eigen::Vector2d p_W_anchor_ = Eigen::Vector2d::Zero();
};

}  // namespace safefall
