// RobotTrialRecorder: a live trial on a robot backend, where no ground truth exists. It starts at
// the fall detection (or at a push of the fake NAO), samples the *estimated* CoM track every
// 10 ms and the estimated body poses at 30 Hz, and ends when the estimated robot touches the
// floor with a body other than its feet (as the simulator's trial does), the controller reports
// the fall over, the estimated CoM has dropped below 45 % of its start height, the torso lean
// passes 70°, or after max_time_s. Fall heading = the heading of the estimated CoM displacement
// from the start to the fall end, as the simulator's TrialRecorder measures the true one.
//
// The estimate is in the robot's initial feet frame even without a yaw sensor: the IMU + FSR
// estimator tracks the yaw from the gyro and the flat loaded foot (controller/estimation/
// gyro_yaw.h). Before, the estimate was yaw-free and this recorder turned the torso's tilt by a
// yaw it integrated itself: 4-5° below the truth in the lift-right fall (the tilt direction at the
// end is not the CoM displacement's), now 0-3° above it (simulator, 4 seeds x 3 release delays).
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
  // After every control tick; `bodies` are the estimated body poses (may be empty);
  // `non_foot_body_down`: the estimated robot touches the floor with a body other than its feet
  // (estimated_scene.h), where the simulator's trial ends too.
  void Tick(double t_s, const RobotState& state, const FallStatus& status,
            const std::vector<BodyPose>& bodies, bool non_foot_body_down = false);
  // Ends it now (link lost, e-stop): kept, with fell = false unless it had fallen.
  void Abort(double t_s, const std::string& why);
  std::optional<TrialResult> Take();
  // Of the last finished trial: the heading of the estimated CoM displacement (the trial's
  // fall_heading_deg), of the torso's tilt at the end (its z axis on the ground plane), and the
  // torso's estimated yaw at the end.
  double com_heading_deg() const { return com_heading_deg_; }
  double tilt_heading_deg() const { return tilt_heading_deg_; }
  double yaw_deg() const { return yaw_deg_; }

 private:
  void Finish(double t_s, const RobotState& state, const FallStatus& status, bool fell);

  RobotTrialConfig config_;
  TrialResult result_;
  bool active_ = false, finished_ = false;
  double start_s_ = 0.0, next_sample_s_ = 0.0, next_frame_s_ = 0.0;
  Eigen::Vector3d p_W_com_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_com_last_ = Eigen::Vector3d::Zero();
  double com_heading_deg_ = 0.0, tilt_heading_deg_ = 0.0, yaw_deg_ = 0.0;
};

}  // namespace safefall
