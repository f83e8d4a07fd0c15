#include "server/nao/robot_trial.h"

#include <algorithm>
#include <cmath>

#include "controller/heading.h"

namespace safefall {

void RobotTrialRecorder::Start(double t_s, const RobotState& state, const TrialRequest& request,
                               const std::string& first_event, const RobotTrialConfig& config) {
  config_ = config;
  result_ = TrialResult{};
  result_.source = "live";
  result_.request = request;
  result_.inertia_shaping = request.controller.inertia_shaping;
  active_ = true;
  finished_ = false;
  start_s_ = t_s;
  next_sample_s_ = next_frame_s_ = t_s;
  p_W_com_start_ = p_W_com_last_ = state.p_W_com;
  AddEvent(t_s, first_event);
}

void RobotTrialRecorder::AddEvent(double t_s, const std::string& event, const std::string& detail) {
  if (active_) result_.events.push_back({t_s - start_s_, event, detail, {}});
}

void RobotTrialRecorder::Tick(double t_s, const RobotState& state, const FallStatus& status,
                              const std::vector<BodyPose>& bodies, bool non_foot_body_down) {
  if (!active_) return;
  p_W_com_last_ = state.p_W_com;
  if (t_s + 1e-9 >= next_sample_s_) {
    TrackSample s;
    s.t_s = t_s - start_s_;
    s.p_W_com = state.p_W_com;
    if (state.has_cop) s.p_W_cop = state.p_W_cop;
    s.p_W_capture_point = state.p_W_capture_point;
    s.support_polygon_W.assign(state.support_polygon_W.begin(),
                               state.support_polygon_W.begin() + state.support_polygon_size);
    s.lean_rad = state.lean_rad;
    result_.com_track.push_back(std::move(s));
    next_sample_s_ += config_.sample_period_s;
  }
  if (!bodies.empty() && t_s + 1e-9 >= next_frame_s_) {
    result_.frames.push_back({t_s - start_s_, bodies});
    next_frame_s_ += config_.frame_period_s;
  }
  if (status.trigger_time_s && !result_.trigger_time_s) {
    result_.trigger_time_s = *status.trigger_time_s - start_s_;
    result_.predicted_time_to_fall_s = status.time_to_fall_s;
  }
  const bool fallen = non_foot_body_down || status.phase == FallPhase::kFallen ||
                      state.p_W_com.z() < config_.fallen_com_height_fraction * p_W_com_start_.z() ||
                      state.lean_rad > config_.fallen_lean_rad;
  if (fallen) {
    Finish(t_s, state, status, true);
  } else if (t_s - start_s_ >= config_.max_time_s) {
    Finish(t_s, state, status, false);
  }
}

void RobotTrialRecorder::Finish(double t_s, const RobotState& state, const FallStatus& status,
                                bool fell) {
  result_.fell = fell;
  result_.fall_end_time_s = t_s - start_s_;
  const Eigen::Vector3d d = state.p_W_com - p_W_com_start_;
  com_heading_deg_ = HeadingDegFromVector(d.head<2>());
  const Eigen::Matrix3d R = state.R_W_torso.toRotationMatrix();
  tilt_heading_deg_ = HeadingDegFromVector(R.col(2).head<2>());
  yaw_deg_ = std::atan2(R(1, 0), R(0, 0)) * kDegPerRad;
  if (fell) {
    result_.fall_heading_deg = com_heading_deg_;
    const double from_s = result_.trigger_time_s ? *result_.trigger_time_s : 0.0;
    result_.time_to_fall_s = *result_.fall_end_time_s - from_s;
    AddEvent(t_s, "fallen");
  } else {
    AddEvent(t_s, "survived");
  }
  result_.predicted_heading_deg = status.predicted_heading_deg;
  result_.default_heading_deg = status.default_heading_deg;
  result_.support_action_used = std::string(SupportActionName(status.action_used));
  active_ = false;
  finished_ = true;
}

void RobotTrialRecorder::Abort(double t_s, const std::string& why) {
  if (!active_) return;
  AddEvent(t_s, "aborted", why);
  result_.fell = false;
  result_.fall_end_time_s = t_s - start_s_;
  active_ = false;
  finished_ = true;
}

std::optional<TrialResult> RobotTrialRecorder::Take() {
  if (!finished_) return std::nullopt;
  finished_ = false;
  return std::move(result_);
}

}  // namespace safefall
