// The FallPredictor's input from a robot state: the CoM state and mass from RobotState, the
// centroidal inertia from the kinematics at the measured angles (world axes), and the heading
// origin and fallen height from the CoM at rest (paper §II-A; docs/controller.md).
//
// Reads: RobotState, RobotModel. Writes: `data` (kinematics at state.q_rad, only when stale).
#pragma once

#include <Eigen/Core>

#include "controller/estimation/robot_state.h"
#include "controller/fall/fall_predictor.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

// `p_W_com_rest`: the CoM at rest (its x-y is the heading origin); the fall ends with the CoM
// below fallen_com_height_fraction × its height.
FallPredictorInput PredictorInputFrom(const RobotState& state, const RobotModel& model,
                                      SolverData& data, const Eigen::Vector3d& p_W_com_rest,
                                      double fallen_com_height_fraction);

}  // namespace safefall
