#include "server/nao/estimated_scene.h"

#include <cmath>
#include <limits>

namespace safefall {

void PoseSceneByEstimate(const SceneModel& scene, const RobotState& state, mjData* fk) {
  const mjModel* m = scene.model.get();
  mju_zero(fk->qpos, m->nq);
  for (int i = 0; i < 3; ++i) fk->qpos[i] = state.p_W_torso[i];
  fk->qpos[3] = state.R_W_torso.w();
  fk->qpos[4] = state.R_W_torso.x();
  fk->qpos[5] = state.R_W_torso.y();
  fk->qpos[6] = state.R_W_torso.z();
  for (int j = 0; j < kNumJoints; ++j) fk->qpos[scene.joint_qpos[j]] = state.q_rad[j];
  mj_kinematics(m, fk);
}

double LowestNonFootHeight_m(const SceneModel& scene, const mjData* fk) {
  const mjModel* m = scene.model.get();
  const int floor = scene.floor_geom;
  const double floor_z = fk->geom_xpos[3 * floor + 2];
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    if (!scene.IsRobotBody(body) || scene.IsFootBody(body) || body == scene.rod_body) continue;
    const bool collides = (m->geom_contype[g] & m->geom_conaffinity[floor]) != 0 ||
                          (m->geom_conaffinity[g] & m->geom_contype[floor]) != 0;
    if (!collides) continue;
    const mjtNum* R = fk->geom_xmat + 9 * g;  // row-major: R[6..8] is the world z row
    const mjtNum* size = m->geom_size + 3 * g;
    const double z = fk->geom_xpos[3 * g + 2];
    double bottom;
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE:
        bottom = z - size[0];
        break;
      case mjGEOM_CAPSULE:  // axis along local z, half-length size[1]
        bottom = z - std::abs(R[8]) * size[1] - size[0];
        break;
      case mjGEOM_BOX:
        bottom = z - std::abs(R[6]) * size[0] - std::abs(R[7]) * size[1] - std::abs(R[8]) * size[2];
        break;
      default:  // its bounding sphere (the model has spheres, capsules and boxes only)
        bottom = z - m->geom_rbound[g];
    }
    lowest = std::min(lowest, bottom - floor_z);
  }
  return lowest;
}

}  // namespace safefall
