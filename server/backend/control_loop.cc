#include "server/backend/control_loop.h"

#include <cstdio>

namespace safefall {

ControlLoop::ControlLoop(RobotInterface& robot, FallController& controller)
    : robot_(robot), controller_(controller) {}

void ControlLoop::Reset(const JointVector& q_hold_rad) {
  link_lost_ = robot_.ReadSensors(sensors_) == SensorRead::kLinkLost;
  controller_.Reset(sensors_, robot_.ReadGroundTruth(truth_) ? &truth_ : nullptr, q_hold_rad);
  last_phase_ = FallPhase::kBalancing;
  recorder_ = TrialRecorder{};
}

bool ControlLoop::Control() {
  if (robot_.ReadSensors(sensors_) == SensorRead::kLinkLost) {
    if (!link_lost_) Emit(sensors_.time_s, "link_lost");
    link_lost_ = true;
    return false;
  }
  const GroundTruth* truth = robot_.ReadGroundTruth(truth_) ? &truth_ : nullptr;
  if (link_lost_) {  // back: start over from the pose the robot is in now
    link_lost_ = false;
    Emit(sensors_.time_s, "link_restored");
    controller_.Reset(sensors_, truth, sensors_.q_rad);
    last_phase_ = FallPhase::kBalancing;
  }
  controller_.Update(sensors_, truth, command_);
  robot_.WriteCommand(command_);
  const FallPhase phase = controller_.status().phase;
  if (phase != last_phase_) OnPhaseChange(phase);
  return true;
}

// The one emitter of the phase events.
void ControlLoop::OnPhaseChange(FallPhase phase) {
  const double t_s = sensors_.time_s;
  // A trigger with an action goes from balancing to acting in one tick (FallController).
  if (phase == FallPhase::kFalling ||
      (last_phase_ == FallPhase::kBalancing && phase == FallPhase::kActing)) {
    Emit(t_s, "fall_detected");
    const FallStatus& status = controller_.status();
    if (status.no_safe_action && status.clearance_m) {
      // Objects: no candidate avoids every object; the planner minimised the worst hit.
      char detail[96];
      std::snprintf(detail, sizeof detail, "%s: predicted clearance %.3f m",
                    std::string(SupportActionName(status.action_used)).c_str(),
                    *status.clearance_m);
      Emit(t_s, "no_safe_action", detail);
    }
    if (release_on_trigger_ && release_push_) release_push_();
  }
  if (phase == FallPhase::kActing) {
    Emit(t_s, "action_started", std::string(SupportActionName(controller_.status().action_used)));
  }
  if (phase == FallPhase::kFallen && sink_) {
    sink_(TrialEvent{t_s, "fallen", {}, {}});  // the trial records its own fall end
  }
  last_phase_ = phase;
}

void ControlLoop::Record(const TrialWitness& witness, bool push_active) {
  recorder_.Tick(witness, controller_.state(), controller_.status(), push_active);
}

void ControlLoop::Emit(double t_s, const std::string& event, const std::string& detail,
                       const std::string& cause) {
  recorder_.AddEvent(t_s, event, detail);
  if (sink_) sink_(TrialEvent{t_s, event, detail, cause});
}

void ControlLoop::MarkDiverged(double t_s) {
  recorder_.MarkDiverged(t_s);
  if (std::optional<TrialResult> r = recorder_.Take()) diverged_trial_ = std::move(r);
}

std::optional<TrialResult> ControlLoop::TakeFinishedTrial() {
  std::optional<TrialResult> r = std::move(diverged_trial_);
  diverged_trial_.reset();
  if (!r) r = recorder_.Take();
  return r;
}

void ControlLoop::StartTrial(const TrialWitness& witness, const TrialRequest& request,
                             const TrialRecorderConfig& config) {
  release_on_trigger_ = request.push.release_on_trigger;
  recorder_.Start(witness, request, config);  // records "push_started" in the trial
  if (sink_) sink_(TrialEvent{witness.time_s(), "push_started", {}, {}});
}

}  // namespace safefall
