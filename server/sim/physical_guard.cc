#include "server/sim/physical_guard.h"

#include <cmath>
#include <cstdio>

namespace safefall {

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
  const double speed_m_s = world.RobotComVelocity().norm();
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
