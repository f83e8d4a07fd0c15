#include "server/nao/nao_robot.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace safefall {

NaoRobot::NaoRobot(NaoLinkOptions options) : link_(std::move(options)) {}

bool NaoRobot::Connect(std::string* error, double timeout_s) {
  has_frame_ = false;
  const auto t0 = std::chrono::steady_clock::now();
  if (!link_.Connect(error, timeout_s)) return false;
  const double spent_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double frame_timeout_s = timeout_s < 0.0 ? 1.0 : std::max(timeout_s - spent_s, 0.001);
  if (!WaitForFrame(frame_timeout_s)) {
    char what[96];
    std::snprintf(what, sizeof what, "connected, but no sensor frame from the bridge within %g s",
                  frame_timeout_s);
    *error = what;
    link_.Close();
    return false;
  }
  return true;
}

bool NaoRobot::WaitForFrame(double timeout_s) {
  link::SensorMsg msg;
  if (link_.WaitFrame(timeout_s, &msg) != NaoLink::Wait::kFrame) return false;
  latest_ = msg;
  has_frame_ = true;
  return true;
}

SensorRead NaoRobot::ReadSensors(SensorFrame& out) {
  if (!has_frame_) return SensorRead::kLinkLost;
  link::ToSensorFrame(latest_, &out);
  out.sequence = latest_.seq;
  out.age_s = link_.SinceLastFrame_s();
  return link_.Lost() ? SensorRead::kLinkLost : SensorRead::kFresh;
}

void NaoRobot::WriteCommand(const JointCommand& command) {
  if (!has_frame_) return;
  link::CommandMsg c;
  c.answers = latest_.seq;
  link::JointVectorToLink(command.q_target_rad, 0.0, &c.q_rad);
  link::JointVectorToLink(command.stiffness, 0.0, &c.stiffness);
  for (int i = 0; i < link::kNumLinkJoints; ++i) {
    if (link::JointOfLinkIndex(i) < 0) {  // hands: hold where they are, as stiff as they are
      c.q_rad[i] = latest_.q_rad[i];
      c.stiffness[i] = std::clamp(latest_.stiffness[i], 0.0, 1.0);
    }
    if (!std::isfinite(c.q_rad[i])) c.q_rad[i] = latest_.q_rad[i];
    c.stiffness[i] = std::isfinite(c.stiffness[i]) ? std::clamp(c.stiffness[i], 0.0, 1.0) : 0.0;
  }
  c.rearm = rearm_next_;
  rearm_next_ = false;
  link_.SendCommand(c);
}

bool NaoRobot::EmergencyStop() {
  link::CommandMsg c;
  c.answers = latest_.seq;
  c.q_rad = latest_.q_rad;
  c.stiffness.fill(0.0);
  c.estop = true;
  return link_.SendCommand(c);
}

Capabilities NaoRobot::GetCapabilities() const {
  Capabilities c;
  c.has_joint_velocities = false;
  c.has_yaw = false;
  c.has_ground_truth = false;
  c.can_push = can_push_;
  c.control_period_s = link_.hello().cycle_period_s > 0 ? link_.hello().cycle_period_s : 0.012;
  return c;
}

}  // namespace safefall
