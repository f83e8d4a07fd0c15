// Estimator: the one door through which the fall controller learns the robot's state (paper §III:
// the controller only talks to an interface). Implementations: OracleEstimator (ground truth, the
// paper's simulation) and ImuFsrEstimator (IMU + FSR anchor foot, paper §IV-B, Eq. 10–13); the
// configuration chooses (make_estimator.h).
//
// Reads:   SensorFrame, optionally GroundTruth (null when the profile gives none).
// Writes:  RobotState (every field, every tick). No heap allocation in Update.
#pragma once

#include "controller/estimation/robot_state.h"
#include "controller/robot_interface.h"

namespace safefall {

class Estimator {
 public:
  virtual ~Estimator() = default;
  // Starts over (clears filters and anchors) from a first reading.
  virtual void Reset(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) = 0;
  // One tick. `truth` may be null.
  virtual void Update(const SensorFrame& sensors, const GroundTruth* truth, RobotState& out) = 0;
};

}  // namespace safefall
