#include "server/sim/mujoco_world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

namespace safefall {
namespace {

// MuJoCo prints warnings by default; the world reads d->warning instead and reports divergence
// itself, so the global handler only needs to stay quiet.
void QuietWarning(const char*) {}

bool AllFinite(const mjtNum* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

MujocoWorld::MujocoWorld(std::shared_ptr<const SceneModel> scene) : scene_(std::move(scene)) {
  static std::once_flag quiet_once;
  std::call_once(quiet_once, [] { mju_user_warning = QuietWarning; });
  data_ = mj_makeData(scene_->model.get());
  objects_touched_.assign(scene_->objects.size(), false);
}

MujocoWorld::~MujocoWorld() { mj_deleteData(data_); }

void MujocoWorld::ResetToKeyframe(int key) {
  const mjModel* m = model();
  if (key >= 0) {
    mj_resetDataKeyframe(m, data_, key);
  } else {
    mj_resetData(m, data_);
  }
  std::memset(data_->warning, 0, sizeof(data_->warning));
  push_ = ActivePush{};
  non_foot_floor_contact_ = false;
  non_foot_object_contact_ = false;
  objects_touched_.assign(scene_->objects.size(), false);
  mj_forward(m, data_);
  peak_contacts_ = data_->ncon;
  peak_constraints_ = data_->nefc;
}

void MujocoWorld::StartPush(int body, const Eigen::Vector3d& force_W, const Eigen::Vector3d& p_W,
                            double duration_s) {
  EndPush();
  push_.active = true;
  push_.body = body;
  push_.force_W = force_W;
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_W_B(data_->xmat +
                                                                             9 * body);
  const Eigen::Map<const Eigen::Vector3d> p_W_B(data_->xpos + 3 * body);
  push_.p_B_point = R_W_B.transpose() * (p_W - p_W_B);
  push_.start_s = data_->time;
  push_.end_s = data_->time + duration_s;
}

void MujocoWorld::EndPush() {
  if (push_.body >= 0) {
    std::memset(data_->xfrc_applied + 6 * push_.body, 0, 6 * sizeof(mjtNum));
  }
  push_.active = false;
}

Eigen::Vector3d MujocoWorld::PushPointWorld() const {
  if (push_.body < 0) return Eigen::Vector3d::Zero();
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_W_B(data_->xmat +
                                                                             9 * push_.body);
  const Eigen::Map<const Eigen::Vector3d> p_W_B(data_->xpos + 3 * push_.body);
  return p_W_B + R_W_B * push_.p_B_point;
}

void MujocoWorld::ApplyPushForce() {
  if (!push_.active) return;
  if (data_->time >= push_.end_s) {
    EndPush();
    return;
  }
  // xfrc_applied acts at the body's CoM (xipos): move the force there with its moment.
  const Eigen::Vector3d p_W = PushPointWorld();
  const Eigen::Map<const Eigen::Vector3d> p_W_com(data_->xipos + 3 * push_.body);
  const Eigen::Vector3d torque_W = (p_W - p_W_com).cross(push_.force_W);
  mjtNum* f = data_->xfrc_applied + 6 * push_.body;
  for (int i = 0; i < 3; ++i) {
    f[i] = push_.force_W[i];
    f[3 + i] = torque_W[i];
  }
}

bool MujocoWorld::Step() {
  const mjModel* m = model();
  ApplyPushForce();
  mj_step(m, data_);
  peak_contacts_ = std::max(peak_contacts_, data_->ncon);
  peak_constraints_ = std::max(peak_constraints_, data_->nefc);
  for (int w = 0; w < mjNWARNING; ++w) {
    if (data_->warning[w].number > 0) return false;
  }
  if (!AllFinite(data_->qpos, m->nq) || !AllFinite(data_->qvel, m->nv)) return false;
  ScanContacts();
  return true;
}

void MujocoWorld::ScanContacts() {
  const mjModel* m = model();
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    for (int side = 0; side < 2; ++side) {
      const int g = side == 0 ? con.geom1 : con.geom2;
      const int other = side == 0 ? con.geom2 : con.geom1;
      const int body = m->geom_bodyid[g];
      if (!scene_->IsRobotBody(body)) continue;
      if (other == scene_->floor_geom && !scene_->IsFootBody(body)) non_foot_floor_contact_ = true;
      const int obj = scene_->ObjectOfGeom(other);
      if (obj >= 0) {
        objects_touched_[obj] = true;
        if (!scene_->IsFootBody(body)) non_foot_object_contact_ = true;
      }
    }
  }
}

Eigen::Vector3d MujocoWorld::RobotCom() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->subtree_com + 3 * scene_->torso_body);
}

}  // namespace safefall
