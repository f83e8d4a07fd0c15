#include "controller/estimation/oracle_estimator.h"

namespace safefall {

OracleEstimator::OracleEstimator(std::shared_ptr<const RobotModel> model,
                                 const OracleEstimatorConfig& config)
    : writer_(std::move(model), config.balance) {}

void OracleEstimator::Reset(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) {
  writer_.Reset();
  Update(sensors, truth, out);
}

void OracleEstimator::Update(const SensorFrame& sensors, const GroundTruth* truth,
                             RobotState& out) {
  if (!truth) {  // a backend without ground truth cannot run the oracle
    out.valid = false;
    out.from_ground_truth = false;
    return;
  }
  BalanceInput in;
  in.q_rad = sensors.q_rad;
  in.has_fsr = true;
  in.fsr_N = sensors.fsr_N;
  in.base.p_W_torso = truth->p_W_torso;
  in.base.R_W_torso = truth->R_W_torso.toRotationMatrix();
  in.has_velocity = true;
  in.v_W_torso = truth->v_W_torso;
  in.omega_W_torso = truth->omega_W_torso;
  in.qdot_rad_s = truth->qdot_rad_s;
  writer_.Write(sensors, in, true, out);
}

}  // namespace safefall
