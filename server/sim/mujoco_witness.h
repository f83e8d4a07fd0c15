// The trial record's measurements of a simulated robot: the MuJoCo world's exact state
// (TrialWitness). Used by the simulation backend and by the fake NAO's ground-truth trial.
#pragma once

#include <string>
#include <vector>

#include "server/backend/trial_recorder.h"
#include "server/sim/mujoco_world.h"

namespace safefall {

class MujocoWitness final : public TrialWitness {
 public:
  explicit MujocoWitness(const MujocoWorld& world) : world_(world) {}

  double time_s() const override { return world_.time_s(); }
  Eigen::Vector3d p_W_com() const override { return world_.RobotCom(); }
  bool NonFootBodyDown() const override {
    return world_.NonFootFloorContact() || world_.NonFootObjectContact();
  }
  void BodyPoses(std::vector<BodyPose>& out) const override;
  std::vector<ObjectHit> ObjectsHit() const override;

 private:
  const MujocoWorld& world_;
};

}  // namespace safefall
