// The scene posed by the estimate on a robot backend (no ground truth): the viewer's body poses,
// and whether the estimated robot touches the floor with a body other than its feet — where a
// live trial on a robot ends, as the simulator's trial ends at the first non-foot contact with
// the floor (MujocoWorld::NonFootFloorContact). The estimate stands its anchor sole on the
// floor, so a geom's lowest
// point below floor + tolerance_m counts as a contact. Only the geoms that collide with the floor
// (contype/conaffinity) of the robot's non-foot bodies; spheres, capsules and boxes exactly,
// other shapes by their bounding sphere.
//
// Reads: SceneModel, RobotState. Writes: the mjData given (positions, mj_kinematics).
#pragma once

#include <mujoco/mujoco.h>

#include "controller/estimation/robot_state.h"
#include "server/sim/scene_model.h"

namespace safefall {

// Poses `fk` (an mjData of scene.model) as the estimate says: the torso's free joint and the
// joints, then mj_kinematics.
void PoseSceneByEstimate(const SceneModel& scene, const RobotState& state, mjData* fk);

// Of a posed `fk`: the height above the floor of the lowest non-foot robot geom [m] (+inf if
// there is none).
double LowestNonFootHeight_m(const SceneModel& scene, const mjData* fk);

// How far above the floor an estimated non-foot geom counts as on it: at the simulator's true
// first non-foot contact of the lift-right falls (force push seeds 0-7, actuator push seeds 0-3,
// 12 ms, nao_hardware noise) the estimate of the cycle before put the lowest one 0.5-1.8 cm up
// (with 0 the live trial ended up to 112 ms after the truth, its heading 7.4° off).
inline constexpr double kFloorContactTolerance_m = 0.02;

inline bool NonFootBodyOnFloor(const SceneModel& scene, const mjData* fk,
                               double tolerance_m = kFloorContactTolerance_m) {
  return LowestNonFootHeight_m(scene, fk) <= tolerance_m;
}

}  // namespace safefall
