// Placeholder implementation: holds the reset pose and reports `balancing`. Replaced by the
// full detector/predictor/planner/shaper pipeline (issue 4).
#include "controller/fall/fall_controller.h"

#include <algorithm>
#include <cmath>

namespace safefall {

struct FallController::Impl {
  FallControllerConfig config;
  std::vector<AvoidObject> objects;
  JointVector q_hold_rad{};
  FallStatus status;
  RobotState state;
};

std::unique_ptr<FallController> FallController::Create(const std::string& /*robot_mjcf_path*/,
                                                       std::string* /*error*/) {
  return std::unique_ptr<FallController>(new FallController(std::make_unique<Impl>()));
}

FallController::FallController(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FallController::~FallController() = default;

void FallController::SetConfig(const FallControllerConfig& config) { impl_->config = config; }
void FallController::SetObjects(const std::vector<AvoidObject>& objects) {
  impl_->objects = objects;
}

void FallController::Reset(const SensorFrame& sensors, const GroundTruth* truth,
                           const JointVector& q_hold_rad) {
  impl_->q_hold_rad = q_hold_rad;
  impl_->status = FallStatus{};
  JointCommand unused;
  Update(sensors, truth, unused);
}

void FallController::Update(const SensorFrame& sensors, const GroundTruth* truth,
                            JointCommand& out) {
  RobotState& s = impl_->state;
  s.time_s = sensors.time_s;
  s.q_rad = sensors.q_rad;
  if (truth) {
    s.p_W_torso = truth->p_W_torso;
    s.R_W_torso = truth->R_W_torso;
  }
  s.lean_rad =
      std::acos(std::clamp(std::cos(sensors.roll_rad) * std::cos(sensors.pitch_rad), -1.0, 1.0));
  out.q_target_rad = impl_->q_hold_rad;
  out.stiffness = FilledJointVector(1.0);
}

const FallStatus& FallController::status() const { return impl_->status; }
const RobotState& FallController::state() const { return impl_->state; }

}  // namespace safefall
