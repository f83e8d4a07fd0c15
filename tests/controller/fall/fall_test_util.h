// Shared inputs of the fall-controller unit tests (no physics): the NAO model path and the
// standing keyframe as sensor readings + ground truth.
#pragma once

#include <string>

#include "controller/robot_interface.h"
#include "controller/solver/robot_model.h"

namespace safefall::testing {

inline const std::string kNaoModelPath = std::string(SAFEFALL_MODEL_DIR) + "/nao.xml";

// Standing keyframe as sensors + truth (FSRs evenly loaded).
inline void StandingInputs(const RobotModel& model, SensorFrame& s, GroundTruth& t) {
  s.q_rad = model.StandJoints_rad();
  for (double& f : s.fsr_N) f = 6.5;
  t.p_W_torso = model.StandTorsoPosition_W();
  t.R_W_torso = Eigen::Quaterniond(model.StandTorsoRotation_W());
}

}  // namespace safefall::testing
