// The paper's lift-right experiment as the NAO tests run it, the controller lifting the right
// foot; the simulator's profile with the robot's limits at the fake NAO's rate (12 ms cycle, one
// cycle of command latency, no ground truth, no yaw sensor), so that its trial is the one to
// compare with. Two pushes:
//   * LiftRightRequest: a forward force 20 % above the smallest toppling one, released at the
//     fall detection. Its fall is sensitive to the trigger's timing (the simulator's own trial
//     gives 22-43° over noise seeds 0-11 on the curved sole): a test of the estimate against the
//     robot's own truth.
//   * PaperLiftRightRequest: the paper's push, a linear actuator (a rod at 0.1 m/s, 0.2 m stroke,
//     retracted at the trigger; trigger_lean_deg 10, docs/reproduction.md): 84.6-88.6° over noise
//     seeds 0-11 (curved sole), the test of the outcome.
#pragma once

#include "server/backend/backend_types.h"

namespace safefall::testing {

inline constexpr double kLiftPush_N = 1.2 * 8.5;  // 20 % above the smallest toppling forward push

inline TrialRequest LiftRightRequest() {
  TrialRequest r;
  r.pose = "stand";
  r.push.heading_deg = 0.0;
  r.push.force_N = kLiftPush_N;
  r.push.duration_s = 1.5;
  r.push.release_on_trigger = true;
  r.controller.support_action = SupportAction::kLiftRight;
  r.max_time_s = 3.0;
  r.profile = Profile::NaoHardware();
  r.profile.control_period_s = 0.012;
  r.profile.command_latency_s = 0.012;
  r.profile.has_yaw = false;
  return r;
}

inline TrialRequest PaperLiftRightRequest() {
  TrialRequest r = LiftRightRequest();
  r.push = PushSpec{};
  r.push.kind = "actuator";
  r.push.heading_deg = 0.0;
  r.push.speed_mps = 0.1;
  r.push.stroke_m = 0.2;
  r.push.duration_s = 3.0;
  r.push.release_on_trigger = true;
  r.controller.trigger_lean_deg = 10.0;
  r.max_time_s = 4.0;
  return r;
}

}  // namespace safefall::testing
