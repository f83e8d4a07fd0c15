// Shared inputs of the fall-controller unit tests (no physics): the NAO model path, the
// standing keyframe as sensor readings + ground truth, and a controller reset on them.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "controller/fall/fall_controller.h"
#include "controller/robot_interface.h"
#include "controller/solver/robot_model.h"
#include "server/common/build_paths.h"

namespace safefall::testing {

inline const std::string kNaoModelPath = std::string(DefaultModelDir()) + "/nao.xml";

// Standing keyframe as sensors + truth (FSRs evenly loaded).
inline void StandingInputs(const RobotModel& model, SensorFrame& s, GroundTruth& t) {
  s.q_rad = model.StandJoints_rad();
  for (double& f : s.fsr_N) f = 6.5;
  t.p_W_torso = model.StandTorsoPosition_W();
  t.R_W_torso = Eigen::Quaterniond(model.StandTorsoRotation_W());
}

// A FallController on the NAO model, configured with `config` and reset on the standing inputs,
// which it fills into `s` and `t`. Null (with a test failure recorded) if a model fails to load.
inline std::unique_ptr<FallController> StandingController(SensorFrame& s, GroundTruth& t,
                                                          const FallControllerConfig& config = {}) {
  std::string error;
  auto c = FallController::Create(kNaoModelPath, &error);
  const RobotModelLoad model = RobotModel::Load(kNaoModelPath);
  if (!c || !model) {
    ADD_FAILURE() << error << model.error;
    return nullptr;
  }
  c->SetConfig(config);
  StandingInputs(*model.model, s, t);
  c->Reset(s, &t, s.q_rad);
  return c;
}

}  // namespace safefall::testing
