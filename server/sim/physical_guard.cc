#include "server/sim/physical_guard.h"

#include <cmath>
#include <cstdio>

namespace safefall {
namespace {

// Mass-weighted linear velocity of the robot's body CoMs (world frame) [m/s].
Eigen::Vector3d RobotComVelocity(const MujocoWorld& world) {
  const mjModel* m = world.model();
  const SceneModel& scene = world.scene();
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  double mass_kg = 0.0;
  mjtNum vel[6];
  for (int b = scene.robot_first_body; b < m->nbody; ++b) {
    mj_objectVelocity(m, world.data(), mjOBJ_BODY, b, vel, 0);  // at xipos, world frame
    momentum += m->body_mass[b] * Eigen::Vector3d(vel[3], vel[4], vel[5]);
    mass_kg += m->body_mass[b];
  }
  return mass_kg > 0.0 ? Eigen::Vector3d(momentum / mass_kg) : Eigen::Vector3d::Zero();
}

}  // namespace

std::string NonPhysicalReason(const MujocoWorld& world, const PhysicalBounds& b) {
  char text[160];
  const Eigen::Vector3d p_W_com = world.RobotCom();
  if (std::abs(p_W_com.x()) > b.arena_half_width_m ||
      std::abs(p_W_com.y()) > b.arena_half_width_m || p_W_com.z() < b.min_com_height_m ||
      p_W_com.z() > b.max_com_height_m) {
    std::snprintf(text, sizeof text, "non-physical: robot CoM at (%.1f, %.1f, %.1f) m", p_W_com.x(),
                  p_W_com.y(), p_W_com.z());
    return text;
  }
  const double speed_m_s = RobotComVelocity(world).norm();
  if (speed_m_s > b.max_com_speed_m_s) {
    std::snprintf(text, sizeof text, "non-physical: robot CoM speed %.1f m/s", speed_m_s);
    return text;
  }
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const SceneModel& scene = world.scene();
  for (int dof = 0; dof < m->nv; ++dof) {
    if (!scene.IsRobotBody(m->dof_bodyid[dof])) continue;
    if (std::abs(d->qvel[dof]) > b.max_dof_speed) {
      std::snprintf(text, sizeof text, "non-physical: DoF %d speed %.0f", dof, d->qvel[dof]);
      return text;
    }
  }
  return {};
}

}  // namespace safefall
