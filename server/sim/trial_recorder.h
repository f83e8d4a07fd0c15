// TrialRecorder: measures one push trial from the push to the end of the fall (docs/architecture.md
// *Conventions*, fall outcome): samples the CoM track every 10 ms, collects events, decides when
// the fall has ended (CoM height below 45 % of its value at the push, a non-foot body on the floor,
// or a non-foot body landing on an object — a robot caught by the vase it fell onto has fallen) and
// computes the outcome (fall heading = heading of the horizontal CoM displacement from the push to
// the fall end).
#pragma once

#include <optional>

#include "controller/estimation/robot_state.h"
#include "server/backend/backend_types.h"
#include "server/sim/mujoco_world.h"

namespace safefall {

struct TrialRecorderConfig {
  double sample_period_s = 0.01;
  double frame_period_s = 1.0 / 30.0;  // body poses for replay
  double fallen_com_height_fraction = 0.45;
  double survive_after_push_s = 3.0;  // no fall this long after the push ends: survived
  double max_time_s = 3.0;            // hard bound from the push start
};

class TrialRecorder {
 public:
  void Start(const MujocoWorld& world, const TrialRequest& request,
             const TrialRecorderConfig& config);
  bool active() const { return active_; }
  bool finished() const { return finished_; }
  void AddEvent(double t_s, const std::string& event, const std::string& detail = {});
  // Called after every control tick with the world and the controller's view.
  void Tick(const MujocoWorld& world, const RobotState& state, const FallStatus& status,
            bool push_active);
  void MarkDiverged(double t_s);
  std::optional<TrialResult> Take();

 private:
  void Finish(const MujocoWorld& world, const FallStatus& status, bool fell);
  void Sample(const MujocoWorld& world, const RobotState& state);
  void SampleFrame(const MujocoWorld& world);

  TrialRecorderConfig config_;
  TrialResult result_;
  bool active_ = false, finished_ = false, taken_ = true;
  double start_s_ = 0.0, next_sample_s_ = 0.0, next_frame_s_ = 0.0, push_end_s_ = 0.0;
  Eigen::Vector3d p_W_com_start_ = Eigen::Vector3d::Zero();
  std::optional<double> predicted_time_to_fall_s_;  // the controller's figure at the trigger
};

}  // namespace safefall
