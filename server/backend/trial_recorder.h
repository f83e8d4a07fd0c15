// TrialRecorder: measures one push trial from the push to the end of the fall
// (docs/architecture.md *Conventions*, fall outcome): samples the CoM track every 10 ms, collects
// events, decides when the fall has ended (CoM height below kFallenComHeightFraction of its value
// at the push, or a non-foot body down on the floor or on an object — a robot caught by the vase
// it fell onto has fallen) and computes the outcome (fall heading = heading of the horizontal CoM
// displacement from the push to the fall end).
//
// Reads: the controller's RobotState (support quantities) and what the backend measures of its
// robot (TrialWitness: the simulator its exact physics state, a robot its estimated state).
// Never a physics engine directly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "controller/estimation/robot_state.h"
#include "controller/fall/fall_config.h"
#include "controller/fall/fall_outcome.h"
#include "server/backend/backend_types.h"

namespace safefall {

// What a backend measures of its robot for the trial record, after each tick.
class TrialWitness {
 public:
  virtual ~TrialWitness() = default;
  virtual double time_s() const = 0;
  virtual Eigen::Vector3d p_W_com() const = 0;
  // A body other than a foot is down on the floor or on an object (since the last reset).
  virtual bool NonFootBodyDown() const = 0;
  // Body poses for replay (may stay empty on a backend without them).
  virtual void BodyPoses(std::vector<BodyPose>& out) const = 0;
  // The objects touched since the last reset, with where they stand.
  struct ObjectHit {
    std::string name;
    double x_m = 0.0;
    double y_m = 0.0;
  };
  virtual std::vector<ObjectHit> ObjectsHit() const = 0;
};

struct TrialRecorderConfig {
  double sample_period_s = 0.01;
  double frame_period_s = 1.0 / 30.0;  // body poses for replay
  double fallen_com_height_fraction = kFallenComHeightFraction;
  double survive_after_push_s = 3.0;  // no fall this long after the push ends: survived
  double max_time_s = 3.0;            // hard bound from the push start
};

class TrialRecorder {
 public:
  void Start(const TrialWitness& witness, const TrialRequest& request,
             const TrialRecorderConfig& config);
  bool active() const { return active_; }
  bool finished() const { return finished_; }
  void AddEvent(double t_s, const std::string& event, const std::string& detail = {});
  // Called after every control tick with the backend's measurement and the controller's view.
  void Tick(const TrialWitness& witness, const RobotState& state, const FallStatus& status,
            bool push_active);
  void MarkDiverged(double t_s);
  std::optional<TrialResult> Take();

 private:
  void Finish(const TrialWitness& witness, const FallStatus& status, bool fell);
  void Sample(const TrialWitness& witness, const RobotState& state);
  void SampleFrame(const TrialWitness& witness);

  TrialRecorderConfig config_;
  TrialResult result_;
  bool active_ = false, finished_ = false, taken_ = true;
  double start_s_ = 0.0, next_sample_s_ = 0.0, next_frame_s_ = 0.0, push_end_s_ = 0.0;
  Eigen::Vector3d p_W_com_start_ = Eigen::Vector3d::Zero();
  std::optional<double> predicted_time_to_fall_s_;  // the controller's figure at the trigger
};

}  // namespace safefall
