// RobotTrialRecorder: a live trial on a robot backend, where no ground truth exists. It starts at
// the fall detection (or at a push of the fake NAO), samples the *estimated* CoM track every
// 10 ms and the estimated body poses at 30 Hz, and ends when the controller reports the fall over,
// the estimated CoM has dropped below 45 % of its start height, the torso lean passes 70°, or
// after max_time_s. Fall heading = heading of the estimated horizontal CoM displacement from the
// start to the end (the same definition as the simulator's trials, on the estimate).
#pragma once

#include <optional>
#include <vector>

#include "controller/estimation/robot_state.h"
#include "server/backend/backend_types.h"

namespace safefall {

struct RobotTrialConfig {
  double sample_period_s = 0.01;
  double frame_period_s = 1.0 / 30.0;
  double fallen_com_height_fraction = 0.45;
  double fallen_lean_rad = 1.22;  // 70°
  double max_time_s = 3.0;
};

class RobotTrialRecorder {
 public:
  void Start(double t_s, const RobotState& state, const TrialRequest& request,
             const std::string& first_event, const RobotTrialConfig& config = {});
  bool active() const { return active_; }
  void AddEvent(double t_s, const std::string& event, const std::string& detail = {});
  // After every control tick; `bodies` are the estimated body poses (may be empty).
  void Tick(double t_s, const RobotState& state, const FallStatus& status,
            const std::vector<BodyPose>& bodies);
  // Ends it now (link lost, e-stop): kept, with fell = false unless it had fallen.
  void Abort(double t_s, const std::string& why);
  std::optional<TrialResult> Take();
  // Of the last finished trial: the heading of the estimated CoM displacement, and the heading
  // of the torso's tilt at the end (the trial's fall_heading_deg).
  double com_heading_deg() const { return com_heading_deg_; }
  double tilt_heading_deg() const { return tilt_heading_deg_; }

 private:
  void Finish(double t_s, const RobotState& state, const FallStatus& status, bool fell);

  RobotTrialConfig config_;
  TrialResult result_;
  bool active_ = false, finished_ = false;
  double start_s_ = 0.0, next_sample_s_ = 0.0, next_frame_s_ = 0.0;
  Eigen::Vector3d p_W_com_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_com_last_ = Eigen::Vector3d::Zero();
  double com_heading_deg_ = 0.0, tilt_heading_deg_ = 0.0;
  double yaw_rad_ = 0.0, last_t_s_ = -1.0;
};

}  // namespace safefall
