// OracleEstimator: RobotState from the backend's ground truth (the paper's simulation had
// "perfect knowledge", Table I): the exact torso pose and velocities, the measured joint angles
// and FSRs, through the shared RobotStateWriter. Only a backend with ground truth can run it
// (the simulator's `ideal` profile, `ground_truth_pose`); without truth the state stays invalid.
//
// Reads:   SensorFrame, GroundTruth. Writes: RobotState. Params: OracleEstimatorConfig.
#pragma once

#include <memory>

#include "controller/estimation/estimator.h"
#include "controller/estimation/robot_state_writer.h"

namespace safefall {

struct OracleEstimatorConfig {
  BalanceConfig balance;
};

class OracleEstimator final : public Estimator {
 public:
  OracleEstimator(std::shared_ptr<const RobotModel> model,
                  const OracleEstimatorConfig& config = {});
  void Reset(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) override;
  void Update(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) override;

 private:
  RobotStateWriter writer_;
};

}  // namespace safefall
