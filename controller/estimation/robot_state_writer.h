// RobotStateWriter: the part every estimator shares. From a body pose and joint angles/rates
// (BalanceInput) it fills the whole RobotState through the solver's ComputeBalanceState: CoM and
// its velocity, CoP from the FSRs, capture point, support polygon of the loaded soles, lean and
// lean rate, feet. An estimator decides only where the body is (BalanceInput.base) and how fast.
//
// Reads: SensorFrame, BalanceInput. Writes: RobotState (every field). No heap use per tick.
#pragma once

#include <memory>

#include "controller/estimation/robot_state.h"
#include "controller/robot_interface.h"
#include "controller/solver/balance_state.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

class RobotStateWriter {
 public:
  RobotStateWriter(std::shared_ptr<const RobotModel> model, const BalanceConfig& config);
  // The next Write is a first one (no rates from differences).
  void Reset() { first_ = true; }
  void Write(const SensorFrame& sensors, const BalanceInput& in, bool from_ground_truth,
             RobotState& out);
  const RobotModel& model() const { return *model_; }
  // The solver scratch Write computes on; an estimator may run kinematics on it first.
  SolverData& data() { return data_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  BalanceConfig config_;
  SolverData data_;
  BalanceState balance_;
  bool first_ = true;
  double last_time_s_ = 0.0;
  double last_lean_rad_ = 0.0;
};

}  // namespace safefall
