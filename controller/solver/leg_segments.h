// LegSegments: a leg as it hangs from the hip — per segment between consecutive leg hinges (hip
// yaw-pitch, roll, pitch, knee, ankle pitch, ankle roll → foot) its mass and CoM, and the hip
// centre, in the torso frame T. The swing reaction (controller/fall/swing_reaction.h) weighs
// each segment by how far it moves with the foot.
//
// Reads:   RobotModel, SolverData after UpdateKinematics (subtree masses and first moments).
// Writes:  only its output. No heap allocation.
#pragma once

#include <Eigen/Core>
#include <array>

#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

struct LegSegments {
  std::array<double, 6> mass_kg{};
  std::array<Eigen::Vector3d, 6> p_T_com{};           // segment CoM [m]
  Eigen::Vector3d p_T_hip = Eigen::Vector3d::Zero();  // on the HipPitch hinge axis
};

LegSegments ComputeLegSegments(const RobotModel& model, const SolverData& data, Side side);

}  // namespace safefall
