// FallController: the paper's direction-changing fall controller behind RobotInterface.
// Each tick: estimate → detect → predict → plan → execute, at the backend's control period.
//
// Reads: SensorFrame (+ GroundTruth where the profile allows it). Writes: JointCommand.
// Params: FallControllerConfig (API /controller), avoid-objects (API /objects).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "controller/estimation/robot_state.h"
#include "controller/fall/fall_config.h"
#include "controller/robot_interface.h"

namespace safefall {

// An object the robot must not fall onto: a vertical cylinder on the floor.
struct AvoidObject {
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();
  double radius_m = 0.05;
  double weight = 1.0;
};

class FallController {
 public:
  // Builds the robot model from the MJCF (models/nao/nao.xml). nullptr + *error on failure.
  static std::unique_ptr<FallController> Create(const std::string& robot_mjcf_path,
                                                std::string* error);
  ~FallController();

  void SetConfig(const FallControllerConfig& config);
  void SetObjects(const std::vector<AvoidObject>& objects);
  // Starts over in `balancing`, holding the pose `q_hold_rad`.
  void Reset(const SensorFrame& sensors, const GroundTruth* truth, const JointVector& q_hold_rad);
  // One control tick. `truth` is null when the profile gives no ground truth.
  void Update(const SensorFrame& sensors, const GroundTruth* truth, JointCommand& out);

  const FallStatus& status() const;
  const RobotState& state() const;

  struct Impl;

 private:
  explicit FallController(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace safefall
