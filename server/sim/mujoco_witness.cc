#include "server/sim/mujoco_witness.h"

#include <mujoco/mujoco.h>

namespace safefall {

void MujocoWitness::BodyPoses(std::vector<BodyPose>& out) const {
  const mjModel* m = world_.model();
  const mjData* d = world_.data();
  for (int b = world_.scene().robot_first_body; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    out.push_back(
        {name ? name : "", Eigen::Vector3d(d->xpos + 3 * b), Eigen::Vector4d(d->xquat + 4 * b)});
  }
  if (world_.push().rod) {  // an actuator push's rod, for replay (every frame of its trial)
    const int rod = world_.rod_body();
    out.push_back(
        {"push_rod", Eigen::Vector3d(d->xpos + 3 * rod), Eigen::Vector4d(d->xquat + 4 * rod)});
  }
}

std::vector<TrialWitness::ObjectHit> MujocoWitness::ObjectsHit() const {
  std::vector<ObjectHit> hit;
  const std::vector<bool>& touched = world_.ObjectsTouched();
  for (std::size_t i = 0; i < touched.size(); ++i) {
    const ObjectSpec& o = world_.scene().objects[i];
    if (touched[i]) hit.push_back({o.name, o.x_m, o.y_m});
  }
  return hit;
}

}  // namespace safefall
