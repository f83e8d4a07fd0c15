#include "server/backend/trial_recorder.h"

#include <cstdio>

#include "controller/heading.h"

namespace safefall {

void TrialRecorder::Start(const TrialWitness& witness, const TrialRequest& request,
                          const TrialRecorderConfig& config) {
  config_ = config;
  result_ = TrialResult{};
  result_.request = request;
  result_.inertia_shaping = request.controller.inertia_shaping;
  active_ = true;
  finished_ = false;
  taken_ = false;
  predicted_time_to_fall_s_.reset();
  start_s_ = witness.time_s();
  next_sample_s_ = start_s_;
  next_frame_s_ = start_s_;
  push_end_s_ = start_s_ + request.push.duration_s;
  p_W_com_start_ = witness.p_W_com();
  AddEvent(start_s_, "push_started");
}

void TrialRecorder::AddEvent(double t_s, const std::string& event, const std::string& detail) {
  if (!active_) return;
  result_.events.push_back({t_s - start_s_, event, detail, {}});
}

void TrialRecorder::Sample(const TrialWitness& witness, const RobotState& state) {
  TrackSample s;
  s.t_s = witness.time_s() - start_s_;
  s.p_W_com = witness.p_W_com();
  if (state.has_cop) s.p_W_cop = state.p_W_cop;
  s.p_W_capture_point = state.p_W_capture_point;
  s.support_polygon_W.assign(state.support_polygon_W.begin(),
                             state.support_polygon_W.begin() + state.support_polygon_size);
  s.lean_rad = state.lean_rad;
  result_.com_track.push_back(std::move(s));
}

void TrialRecorder::SampleFrame(const TrialWitness& witness) {
  TrialFrame frame;
  frame.t_s = witness.time_s() - start_s_;
  witness.BodyPoses(frame.bodies);
  result_.frames.push_back(std::move(frame));
}

void TrialRecorder::Tick(const TrialWitness& witness, const RobotState& state,
                         const FallStatus& status, bool push_active) {
  if (!active_) return;
  const double t = witness.time_s();
  if (t + 1e-9 >= next_sample_s_) {
    Sample(witness, state);
    next_sample_s_ += config_.sample_period_s;
  }
  if (t + 1e-9 >= next_frame_s_) {
    SampleFrame(witness);
    next_frame_s_ += config_.frame_period_s;
  }
  if (status.trigger_time_s && !result_.trigger_time_s) {
    result_.trigger_time_s = *status.trigger_time_s - start_s_;
    predicted_time_to_fall_s_ = status.time_to_fall_s;
  }
  if (push_active) push_end_s_ = t;
  const double com_z = witness.p_W_com().z();
  const bool fallen =
      com_z < config_.fallen_com_height_fraction * p_W_com_start_.z() || witness.NonFootBodyDown();
  if (fallen) {
    Finish(witness, status, true);
  } else if (t - push_end_s_ > config_.survive_after_push_s || t - start_s_ >= config_.max_time_s) {
    Finish(witness, status, false);
  }
}

void TrialRecorder::Finish(const TrialWitness& witness, const FallStatus& status, bool fell) {
  const double t = witness.time_s();
  Sample(witness, RobotState{});  // final CoM sample (support quantities are meaningless now)
  SampleFrame(witness);
  result_.fell = fell;
  result_.fall_end_time_s = t - start_s_;
  const Eigen::Vector3d d = witness.p_W_com() - p_W_com_start_;
  if (fell) {
    result_.fall_heading_deg = HeadingDegFromVector(d.head<2>());
    const double from_s = result_.trigger_time_s ? *result_.trigger_time_s : 0.0;
    result_.time_to_fall_s = *result_.fall_end_time_s - from_s;
    AddEvent(t, "fallen");
  } else {
    AddEvent(t, "survived");
  }
  result_.predicted_heading_deg = status.predicted_heading_deg;
  result_.predicted_time_to_fall_s = predicted_time_to_fall_s_;
  result_.default_heading_deg = status.default_heading_deg;
  result_.support_action_used = std::string(SupportActionName(status.action_used));
  result_.shaping_used = status.shaping_used;
  result_.predicted_clearance_m = status.clearance_m;
  result_.plan_candidates.assign(status.candidates.begin(),
                                 status.candidates.begin() + status.candidate_count);
  for (const TrialWitness::ObjectHit& hit : witness.ObjectsHit()) {
    result_.objects_hit.push_back(hit.name);
    char where[96];
    std::snprintf(where, sizeof where, "%s at (%.2f, %.2f) m", hit.name.c_str(), hit.x_m, hit.y_m);
    AddEvent(witness.time_s(), "object_hit", where);
  }
  active_ = false;
  finished_ = true;
}

void TrialRecorder::MarkDiverged(double t_s) {
  if (!active_) return;
  AddEvent(t_s, "sim_diverged");
  result_.diverged = true;
  result_.fell = false;
  active_ = false;
  finished_ = true;
}

std::optional<TrialResult> TrialRecorder::Take() {
  if (!finished_ || taken_) return std::nullopt;
  taken_ = true;
  return std::move(result_);
}

}  // namespace safefall
