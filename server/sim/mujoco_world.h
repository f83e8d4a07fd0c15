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

// The pushing rod of an actuator push: a kinematic (mocap) capsule whose tip moves along dir_W
// at speed_mps for at most stroke_m, holds there until end_s, then retracts at
// kRodRetractSpeed_mps and is parked under the floor. It only pushes (contact, no adhesion).
struct RodMotion {
  Eigen::Vector3d p_W_tip_start = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_W = Eigen::Vector3d::UnitX();  // horizontal unit vector
  double speed_mps = 0.0;
  double stroke_m = 0.0;
  bool retracting = false;
  double retract_start_s = 0.0;
  double extension_at_retract_m = 0.0;
};

struct ActivePush {
  bool active = false;  // force applied, or rod advancing / holding (not retracting)
  bool rod = false;     // an actuator push (rod) instead of a force
  int body = -1;
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_point = Eigen::Vector3d::Zero();  // application point, body frame
  double start_s = 0.0;
  double end_s = 0.0;
  RodMotion rod_motion;
};

inline constexpr double kRodRadius_m = 0.012;     // rounded tip: a capsule of this radius
inline constexpr double kRodHalfLength_m = 0.15;  // capsule half-length (cylinder part)
inline constexpr double kRodStartGap_m = 0.01;    // tip to robot surface at the start
inline constexpr double kRodRetractSpeed_mps = 0.5;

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
  // Starts an actuator push aimed at p_W_aim along dir_W (horizontal unit): a ray from the far
  // side finds the robot's surface, the rod's tip starts kRodStartGap_m before it and moves along
  // dir_W at speed_mps for at most stroke_m; it retracts after duration_s or at EndPush().
  // Returns false (and changes nothing) if the ray misses the robot.
  [[nodiscard]] bool StartRodPush(const Eigen::Vector3d& p_W_aim, const Eigen::Vector3d& dir_W,
                                  double speed_mps, double stroke_m, double duration_s);
  // Ends a force push; starts the retraction of a rod.
  void EndPush();
  const ActivePush& push() const { return push_; }
  Eigen::Vector3d PushPointWorld() const;
  // The rod's tip (world) and whether the rod is out (advancing, holding or retracting).
  Eigen::Vector3d RodTipWorld() const;
  bool RodOut() const { return push_.rod && rod_out_; }
  // Distance [m] from p_W along the horizontal unit dir_W to the first robot geom, if any
  // within max_m (the rod's start is placed from it).
  [[nodiscard]] bool RayToRobot(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W,
                                double max_m, double* distance_m) const;
  // True once the rod has touched the robot since the last reset (tests, diagnostics).
  bool RodTouchedRobot() const { return rod_touched_robot_; }
  int rod_body() const { return scene_->rod_body; }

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
  void MoveRod();
  void ParkRod();

  std::shared_ptr<const SceneModel> scene_;
  mjData* data_ = nullptr;
  ActivePush push_;
  bool rod_out_ = false;
  bool rod_touched_robot_ = false;
  bool non_foot_floor_contact_ = false;
  bool non_foot_object_contact_ = false;
  std::vector<bool> objects_touched_;
  int peak_contacts_ = 0;
  int peak_constraints_ = 0;
};

}  // namespace safefall
