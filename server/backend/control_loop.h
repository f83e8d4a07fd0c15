// ControlLoop: the one control tick every backend runs, live or headless (docs/architecture.md
// *The backend seam*). Control(): read the sensors → estimator → fall controller → write the
// command, and map the controller's phase changes to events (fall_detected, action_started,
// fallen), ending a release_on_trigger push at the trigger. Record(): after the robot moved
// (physics stepped, or the robot's next frame), the trial of the latest push is recorded from
// the controller's RobotState and what the backend measures (TrialWitness).
//
// A read that fails (link lost) emits "link_lost" once and holds the controller (no update, no
// command: the robot's own watchdog keeps it safe); the first fresh read after it emits
// "link_restored" and restarts the controller from the pose it reads.
//
// Reads: RobotInterface. Writes: RobotInterface commands, events to the sink, TrialResults.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "controller/fall/fall_controller.h"
#include "controller/robot_interface.h"
#include "server/backend/trial_recorder.h"

namespace safefall {

class ControlLoop {
 public:
  using EventSink = std::function<void(const TrialEvent&)>;

  // Both must outlive the loop.
  ControlLoop(RobotInterface& robot, FallController& controller);

  void SetEventSink(EventSink sink) { sink_ = std::move(sink); }
  // How the backend ends a push early (release_on_trigger); simulated backends only.
  void SetReleasePush(std::function<void()> release) { release_push_ = std::move(release); }

  // Starts over: reads the robot, resets the controller holding q_hold_rad, drops the trial.
  void Reset(const JointVector& q_hold_rad);
  // The first half of a tick. Returns false when the robot could not be read.
  bool Control();
  // The second half, after the robot moved: records the trial in progress.
  void Record(const TrialWitness& witness, bool push_active);

  // An event at time t_s: into the trial in progress and to the sink (cause: a reset's).
  void Emit(double t_s, const std::string& event, const std::string& detail = {},
            const std::string& cause = {});
  // A push started now: records its trial (and emits push_started).
  void StartTrial(const TrialWitness& witness, const TrialRequest& request,
                  const TrialRecorderConfig& config);
  // The backend's state diverged: the trial in progress ends diverged (fell: false) and is kept
  // across the Reset that follows, until taken.
  void MarkDiverged(double t_s);
  bool TrialFinished() const { return diverged_trial_.has_value() || recorder_.finished(); }
  std::optional<TrialResult> TakeFinishedTrial();

  const SensorFrame& sensors() const { return sensors_; }
  bool link_lost() const { return link_lost_; }
  const FallController& controller() const { return controller_; }

 private:
  void OnPhaseChange(FallPhase phase);

  RobotInterface& robot_;
  FallController& controller_;
  EventSink sink_;
  std::function<void()> release_push_;
  SensorFrame sensors_;
  GroundTruth truth_;
  JointCommand command_;
  FallPhase last_phase_ = FallPhase::kBalancing;
  bool release_on_trigger_ = false;
  bool link_lost_ = false;
  TrialRecorder recorder_;
  std::optional<TrialResult> diverged_trial_;  // ended by MarkDiverged, survives Reset
};

}  // namespace safefall
