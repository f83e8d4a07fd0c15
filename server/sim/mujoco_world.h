// The simulated world: owns the mjData of one scene (floor, NAO, objects), applies pushes, steps
// physics, and watches contacts for fall outcomes (non-foot body on the floor, objects touched).
// Reads/writes only its own mjData; the mjModel is shared and never modified.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "server/sim/scene_model.h"

namespace safefall {

struct ActivePush {
  bool active = false;
  int body = -1;
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_point = Eigen::Vector3d::Zero();  // application point, body frame
  double start_s = 0.0;
  double end_s = 0.0;
};

class MujocoWorld {
 public:
  explicit MujocoWorld(std::shared_ptr<const SceneModel> scene);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  // Puts the robot in the keyframe pose (qpos, ctrl), zero velocity, clears pushes and contacts.
  void ResetToKeyframe(int key);

  // Starts a push of `force_W` at the world point p_W on `body`, lasting duration_s.
  void StartPush(int body, const Eigen::Vector3d& force_W, const Eigen::Vector3d& p_W,
                 double duration_s);
  void EndPush();
  const ActivePush& push() const { return push_; }
  Eigen::Vector3d PushPointWorld() const;

  // One physics step. Returns false on divergence (non-finite state or a MuJoCo warning).
  bool Step();

  double time_s() const { return data_->time; }
  double timestep_s() const { return scene_->model->opt.timestep; }
  // Robot CoM (world), from MuJoCo (ground truth).
  Eigen::Vector3d RobotCom() const;
  // True once a robot body other than a foot has touched the floor since the last reset.
  bool NonFootFloorContact() const { return non_foot_floor_contact_; }
  // True once a robot body other than a foot has landed on an object (the robot fell onto it).
  bool NonFootObjectContact() const { return non_foot_object_contact_; }
  // Objects (indices into scene().objects) touched by the robot since the last reset.
  const std::vector<bool>& ObjectsTouched() const { return objects_touched_; }

  // Largest number of contacts / constraint rows in any step since the last reset, and the
  // capacities the scene's <size nconmax njmax> gives (a step beyond them is a MuJoCo warning,
  // reported as divergence). Tests keep the scene's sizes honest with these.
  int PeakContacts() const { return peak_contacts_; }
  int PeakConstraints() const { return peak_constraints_; }

  const SceneModel& scene() const { return *scene_; }
  const mjModel* model() const { return scene_->model.get(); }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

 private:
  void ScanContacts();
  void ApplyPushForce();

  std::shared_ptr<const SceneModel> scene_;
  mjData* data_ = nullptr;
  ActivePush push_;
  bool non_foot_floor_contact_ = false;
  bool non_foot_object_contact_ = false;
  std::vector<bool> objects_touched_;
  int peak_contacts_ = 0;
  int peak_constraints_ = 0;
};

}  // namespace safefall
