// The world mjModel for one set of objects: models/nao/scene.xml plus one static cylinder geom
// per object. Immutable once built and shared by every Simulation (and sweep worker) using the
// same object set. Also resolves the ids the world needs (bodies, geoms, sensors, actuators).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "controller/profile.h"
#include "controller/robot_interface.h"
#include "server/backend/backend_types.h"

namespace safefall {

struct SceneModel {
  std::shared_ptr<const mjModel> model;
  std::vector<ObjectSpec> objects;
  std::vector<int> object_geom;  // geom id per object
  int floor_geom = -1;
  int rod_body = -1, rod_mocap = -1;  // the actuator push's rod (mocap body "push_rod")
  int torso_body = -1;
  std::array<int, 2> foot_body{-1, -1};      // l_ankle, r_ankle
  std::array<int, kNumJoints> joint_qpos{};  // qpos address per JointId
  std::array<int, kNumJoints> joint_dof{};   // dof address per JointId
  std::array<int, kNumJoints> actuator{};    // actuator id per JointId (-1: RHipYawPitch)
  std::array<int, kNumFsrs> fsr_adr{};       // sensordata address per FsrId
  int accel_adr = -1, gyro_adr = -1;
  int robot_first_body = -1;  // bodies [first, nbody) belong to the robot
  int key_stand = -1, key_single_left = -1, key_single_right = -1;

  // Keyframe id of a pose name, -1 if unknown.
  int KeyframeOf(const std::string& pose) const;
  bool IsRobotBody(int body) const { return body >= robot_first_body; }
  bool IsFootBody(int body) const { return body == foot_body[0] || body == foot_body[1]; }
  // Index in `objects` of a geom, -1 if it is not an object.
  int ObjectOfGeom(int geom) const;
};

// Builds the scene for `objects` from model_dir/scene.xml, the robot standing on `foot_shape`
// soles (the box geoms l/r_sole, or the curved l/r_sole_curved_* cylinders: the other set neither
// collides nor is drawn). Returns nullptr and fills *error with MuJoCo's message (or a
// missing-name message) on failure.
std::shared_ptr<const SceneModel> LoadSceneModel(const std::string& model_dir,
                                                 const std::vector<ObjectSpec>& objects,
                                                 std::string* error,
                                                 FootShape foot_shape = FootShape::kRectangular);

// The scene for the viewer (GET /api/v1/model): bodies, drawable geoms (objects named
// "object:<name>"), the controlled joints and their ranges.
ModelDescription DescribeScene(const SceneModel& scene);

}  // namespace safefall
