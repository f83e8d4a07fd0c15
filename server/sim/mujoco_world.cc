#include "server/sim/mujoco_world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numbers>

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
  rod_out_ = false;
  rod_touched_robot_ = false;
  ParkRod();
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
  if (push_.rod) {  // a rod still out is put away
    rod_out_ = false;
    ParkRod();
  }
  push_ = ActivePush{};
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

bool MujocoWorld::StartRodPush(const Eigen::Vector3d& p_W_aim, const Eigen::Vector3d& dir_in_W,
                               double speed_mps, double stroke_m, double duration_s) {
  const Eigen::Vector3d dir_W = dir_in_W.normalized();
  constexpr double kBackOff_m = 1.0;
  const Eigen::Vector3d p_W_far = p_W_aim - kBackOff_m * dir_W;
  double distance_m = 0.0;
  if (!RayToRobot(p_W_far, dir_W, 2.0 * kBackOff_m, &distance_m)) return false;
  const Eigen::Vector3d p_W_tip = p_W_far + (distance_m - kRodStartGap_m) * dir_W;
  EndPush();
  push_ = ActivePush{};
  push_.active = true;
  push_.rod = true;
  push_.start_s = data_->time;
  push_.end_s = data_->time + duration_s;
  push_.rod_motion.p_W_tip_start = p_W_tip;
  push_.rod_motion.dir_W = dir_W;
  push_.rod_motion.speed_mps = speed_mps;
  push_.rod_motion.stroke_m = stroke_m;
  rod_out_ = true;
  MoveRod();
  mj_kinematics(model(), data_);  // the rod's pose is current before the next step
  return true;
}

void MujocoWorld::EndPush() {
  if (push_.rod) {
    RodMotion& r = push_.rod_motion;
    if (push_.active) {
      r.extension_at_retract_m =
          std::min(r.stroke_m, r.speed_mps * std::max(0.0, data_->time - push_.start_s));
      r.retracting = true;
      r.retract_start_s = data_->time;
    }
    push_.active = false;
    return;
  }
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

Eigen::Vector3d MujocoWorld::RodTipWorld() const {
  const int mocap = scene_->rod_mocap;
  const Eigen::Map<const Eigen::Vector3d> p_W_center(data_->mocap_pos + 3 * mocap);
  return p_W_center + push_.rod_motion.dir_W * (kRodHalfLength_m + kRodRadius_m);
}

void MujocoWorld::ParkRod() {
  // Under the floor, out of reach (the rod collides with robot geoms only).
  mjtNum* pos = data_->mocap_pos + 3 * scene_->rod_mocap;
  pos[0] = 0.0;
  pos[1] = 0.0;
  pos[2] = -1.0;
}

void MujocoWorld::MoveRod() {
  if (!rod_out_) return;
  RodMotion& r = push_.rod_motion;
  const double t = data_->time;
  double extension_m;
  if (push_.active && t >= push_.end_s) EndPush();
  if (r.retracting) {
    extension_m = r.extension_at_retract_m - kRodRetractSpeed_mps * (t - r.retract_start_s);
    if (extension_m < -0.05) {
      rod_out_ = false;
      ParkRod();
      return;
    }
  } else {
    extension_m = std::min(r.stroke_m, r.speed_mps * (t - push_.start_s));
  }
  const Eigen::Vector3d p_W_tip = r.p_W_tip_start + r.dir_W * extension_m;
  const Eigen::Vector3d p_W_center = p_W_tip - r.dir_W * (kRodHalfLength_m + kRodRadius_m);
  mjtNum* pos = data_->mocap_pos + 3 * scene_->rod_mocap;
  for (int i = 0; i < 3; ++i) pos[i] = p_W_center[i];
  // Capsule axis (local z) along dir_W: a rotation about the horizontal axis z × dir.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = z.cross(r.dir_W).normalized();
  const double half = 0.25 * std::numbers::pi;  // rotate z by 90° onto the horizontal dir
  mjtNum* quat = data_->mocap_quat + 4 * scene_->rod_mocap;
  quat[0] = std::cos(half);
  for (int i = 0; i < 3; ++i) quat[1 + i] = std::sin(half) * axis[i];
}

bool MujocoWorld::RayToRobot(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W, double max_m,
                             double* distance_m) const {
  const mjtNum pnt[3] = {p_W.x(), p_W.y(), p_W.z()};
  const mjtNum vec[3] = {dir_W.x(), dir_W.y(), dir_W.z()};
  int geom = -1;
  // Static geoms (floor, objects) excluded; the rod's own body excluded.
  const mjtNum d = mj_ray(model(), data_, pnt, vec, nullptr, 0, scene_->rod_body, &geom);
  if (d < 0 || geom < 0 || !scene_->IsRobotBody(model()->geom_bodyid[geom]) || d > max_m) {
    return false;
  }
  *distance_m = d;
  return true;
}

void MujocoWorld::ApplyPushForce() {
  if (push_.rod) return;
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
  MoveRod();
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
      if (m->geom_bodyid[other] == scene_->rod_body) rod_touched_robot_ = true;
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
