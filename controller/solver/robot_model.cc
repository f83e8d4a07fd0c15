#include "controller/solver/robot_model.h"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "controller/joint_speed_limits.h"
#include "controller/solver/spatial.h"

namespace safefall {
namespace {

using Matrix3Row = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Eigen::Matrix3d BodyRotation(const mjData* d, int body) {
  return Eigen::Map<const Matrix3Row>(d->xmat + 9 * body);
}
Eigen::Vector3d BodyPosition(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body);
}

bool IsDescendant(const mjModel* m, int body, int ancestor) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == ancestor) return true;
  }
  return ancestor == 0;
}

std::string Str(std::string_view s) { return std::string(s); }

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

}  // namespace

JointVector NaoV5NoLoadSpeeds_rad_s() { return kJointMaxSpeed_rad_s; }

RobotModel::~RobotModel() = default;

RobotModelLoad RobotModel::Load(const std::string& mjcf_path, const RobotModelConfig& config) {
  char error[1024] = "";
  mjModel* mj = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
  if (mj == nullptr) {
    return {nullptr, "RobotModel: cannot load MJCF '" + mjcf_path + "': " + error};
  }
  return Build(mj, config);
}

RobotModelLoad RobotModel::LoadFromString(std::string_view mjcf_xml,
                                          const RobotModelConfig& config) {
  // mjVFS is large (≈2 MB of fixed arrays): heap, once.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  constexpr const char* kName = "inline_robot_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(mjcf_xml.size())) != 0) {
    mj_deleteVFS(vfs.get());
    return {nullptr, "RobotModel: cannot create the in-memory MJCF file"};
  }
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[index], mjcf_xml.data(), mjcf_xml.size());
  char error[1024] = "";
  mjModel* mj = mj_loadXML(kName, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (mj == nullptr) return {nullptr, std::string("RobotModel: cannot load MJCF string: ") + error};
  return Build(mj, config);
}

RobotModelLoad RobotModel::Build(mjModel* mj_raw, const RobotModelConfig& config) {
  std::unique_ptr<mjModel, ModelDeleter> mj(mj_raw);
  const mjModel* m = mj.get();
  std::shared_ptr<RobotModel> model(new RobotModel());
  RobotModel& r = *model;
  r.config_ = config;
  auto fail = [](const std::string& what) {
    return RobotModelLoad{nullptr, "RobotModel: " + what};
  };

  // ---- bodies ------------------------------------------------------------------------------
  r.torso_body_ = mj_name2id(m, mjOBJ_BODY, config.torso_body.c_str());
  if (r.torso_body_ <= 0) return fail("no body named '" + config.torso_body + "'");
  for (Side s : {Side::kLeft, Side::kRight}) {
    const std::string& name = config.foot_bodies[Index(s)];
    const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (b <= 0 || !IsDescendant(m, b, r.torso_body_)) {
      return fail("no foot body '" + name + "' below '" + config.torso_body + "'");
    }
    r.foot_body_[Index(s)] = b;
  }
  if (!config.root_joint.empty()) {
    const int j = mj_name2id(m, mjOBJ_JOINT, config.root_joint.c_str());
    if (j < 0) return fail("no root joint '" + config.root_joint + "'");
    if (m->jnt_type[j] != mjJNT_FREE || m->jnt_bodyid[j] != r.torso_body_) {
      return fail("root joint '" + config.root_joint + "' is not a free joint of '" +
                  config.torso_body + "'");
    }
    r.root_qpos_adr_ = m->jnt_qposadr[j];
  }
  // The torso itself must not be moved by anything but the free root.
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_bodyid[j] == r.torso_body_ && m->jnt_type[j] != mjJNT_FREE) {
      return fail("torso body '" + config.torso_body + "' has a non-free joint");
    }
  }
  if (m->body_parentid[r.torso_body_] != 0) return fail("torso must be a child of the world body");

  // ---- joints ------------------------------------------------------------------------------
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string name = Str(kJointNames[j]);
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (id < 0) return fail("no joint named '" + name + "'");
    if (m->jnt_type[id] != mjJNT_HINGE) return fail("joint '" + name + "' is not a hinge");
    if (!IsDescendant(m, m->jnt_bodyid[id], r.torso_body_) || m->jnt_bodyid[id] == r.torso_body_) {
      return fail("joint '" + name + "' is not below the torso");
    }
    r.mj_joint_[j] = id;
    r.qpos_adr_[j] = m->jnt_qposadr[id];
    r.joint_body_[j] = m->jnt_bodyid[id];
    JointLimit& lim = r.limits_[j];
    if (m->jnt_limited[id]) {
      lim.lower_rad = m->jnt_range[2 * id];
      lim.upper_rad = m->jnt_range[2 * id + 1];
    } else {
      lim.lower_rad = -std::numeric_limits<double>::infinity();
      lim.upper_rad = std::numeric_limits<double>::infinity();
    }
    lim.speed_rad_s = config.speed_limit_rad_s[j];
    for (int a = 0; a < m->nu; ++a) {
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == id &&
          m->actuator_forcelimited[a]) {
        lim.torque_Nm = std::max(std::abs(m->actuator_forcerange[2 * a]),
                                 std::abs(m->actuator_forcerange[2 * a + 1]));
      }
    }
  }

  // ---- the coupling (stated once, checked against the MJCF equality if there is one) -------
  const JointCoupling& c = config.coupling;
  const bool hyp_pair = (c.master == kLHipYawPitch && c.slave == kRHipYawPitch) ||
                        (c.master == kRHipYawPitch && c.slave == kLHipYawPitch);
  if (!hyp_pair || !(std::abs(c.multiplier) > 0.0)) {
    return fail("the coupling must tie LHipYawPitch and RHipYawPitch with a non-zero multiplier");
  }
  for (int e = 0; e < m->neq; ++e) {
    if (m->eq_type[e] != mjEQ_JOINT) continue;
    const int j1 = m->eq_obj1id[e], j2 = m->eq_obj2id[e];
    const int ms = r.mj_joint_[c.master], sl = r.mj_joint_[c.slave];
    const double* poly = m->eq_data + mjNEQDATA * e;  // q1 = poly(q2)
    double expected = 0.0;
    if (j1 == sl && j2 == ms) {
      expected = c.multiplier;
    } else if (j1 == ms && j2 == sl) {
      expected = 1.0 / c.multiplier;
    } else {
      continue;
    }
    if (std::abs(poly[0]) > 1e-12 || std::abs(poly[1] - expected) > 1e-9 ||
        std::abs(poly[2]) > 1e-12 || std::abs(poly[3]) > 1e-12 || std::abs(poly[4]) > 1e-12) {
      return fail("the MJCF HipYawPitch equality is not q_slave = multiplier · q_master");
    }
  }
  if (r.limits_[c.slave].torque_Nm == 0.0)
    r.limits_[c.slave].torque_Nm = r.limits_[c.master].torque_Nm;

  // ---- coordinates -------------------------------------------------------------------------
  r.leg_joints_[Index(Side::kLeft)] = {kLHipYawPitch, kLHipRoll,    kLHipPitch,
                                       kLKneePitch,   kLAnklePitch, kLAnkleRoll};
  r.leg_joints_[Index(Side::kRight)] = {kRHipYawPitch, kRHipRoll,    kRHipPitch,
                                        kRKneePitch,   kRAnklePitch, kRAnkleRoll};
  r.arm_joints_[Index(Side::kLeft)] = {kLShoulderPitch, kLShoulderRoll, kLElbowYaw, kLElbowRoll,
                                       kLWristYaw};
  r.arm_joints_[Index(Side::kRight)] = {kRShoulderPitch, kRShoulderRoll, kRElbowYaw, kRElbowRoll,
                                        kRWristYaw};
  r.head_joints_ = {kHeadYaw, kHeadPitch};
  const Side six = config.six_dof_leg, five = OtherSide(six);
  int k = 0;
  r.coord_joint_[k++] = c.master;  // the shared HipYawPitch coordinate
  for (int i = 1; i < 6; ++i) r.coord_joint_[k++] = r.leg_joints_[Index(six)][i];
  for (int i = 1; i < 6; ++i) r.coord_joint_[k++] = r.leg_joints_[Index(five)][i];
  for (JointId j : r.arm_joints_[Index(Side::kLeft)]) r.coord_joint_[k++] = j;
  for (JointId j : r.arm_joints_[Index(Side::kRight)]) r.coord_joint_[k++] = j;
  for (JointId j : r.head_joints_) r.coord_joint_[k++] = j;
  for (int i = 0; i < kNumCoords; ++i) {
    const JointId j = r.coord_joint_[i];
    r.joint_coord_[j] = i;
    r.coord_lower_[i] = r.limits_[j].lower_rad;
    r.coord_upper_[i] = r.limits_[j].upper_rad;
  }
  r.joint_coord_[c.slave] = r.joint_coord_[c.master];
  {
    // Shared range: the master's range intersected with the slave's, mapped through the multiplier.
    double lo = r.limits_[c.slave].lower_rad / c.multiplier;
    double hi = r.limits_[c.slave].upper_rad / c.multiplier;
    if (lo > hi) std::swap(lo, hi);
    r.coord_lower_[0] = std::max(r.coord_lower_[0], lo);
    r.coord_upper_[0] = std::min(r.coord_upper_[0], hi);
  }
  for (Side s : {Side::kLeft, Side::kRight}) {
    for (int i = 0; i < 6; ++i) {
      const JointId j = r.leg_joints_[Index(s)][i];
      r.leg_coords_[Index(s)][i] = r.joint_coord_[j];
      if (!IsDescendant(m, r.foot_body_[Index(s)], r.joint_body_[j])) {
        return fail("joint '" + Str(kJointNames[j]) + "' does not move foot '" +
                    config.foot_bodies[Index(s)] + "'");
      }
    }
  }

  for (Side s : {Side::kLeft, Side::kRight}) {
    for (int j = 0; j < kNumJoints; ++j) {
      r.moves_foot_[Index(s)][j] = IsDescendant(m, r.foot_body_[Index(s)], r.joint_body_[j]);
    }
  }

  // ---- feet: sole rectangles and FSR positions, from the kinematics at qpos0 ---------------
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m));
  if (!d) return fail("mj_makeData failed");
  mj_kinematics(m, d.get());
  for (Side s : {Side::kLeft, Side::kRight}) {
    const int foot = r.foot_body_[Index(s)];
    const Eigen::Matrix3d R_W_A = BodyRotation(d.get(), foot);
    const Eigen::Vector3d p_W_A = BodyPosition(d.get(), foot);
    const std::string& gname = config.sole_geoms[Index(s)];
    const int g = mj_name2id(m, mjOBJ_GEOM, gname.c_str());
    if (g < 0) return fail("no sole geom '" + gname + "'");
    if (m->geom_type[g] != mjGEOM_BOX) return fail("sole geom '" + gname + "' is not a box");
    if (!IsDescendant(m, m->geom_bodyid[g], foot)) {
      return fail("sole geom '" + gname + "' is not on foot '" + config.foot_bodies[Index(s)] +
                  "'");
    }
    const Eigen::Matrix3d R_A_G =
        R_W_A.transpose() * Eigen::Map<const Matrix3Row>(d->geom_xmat + 9 * g);
    const Eigen::Vector3d p_A_G =
        R_W_A.transpose() * (Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g) - p_W_A);
    if (std::abs(std::abs(R_A_G(2, 2)) - 1.0) > 1e-6) {
      return fail("sole geom '" + gname + "' is not parallel to the ankle frame's xy plane");
    }
    const Eigen::Vector3d half(m->geom_size[3 * g], m->geom_size[3 * g + 1],
                               m->geom_size[3 * g + 2]);
    // Bottom face = the face whose normal points to −z of the ankle frame.
    const double zsign = R_A_G(2, 2) > 0 ? -1.0 : 1.0;
    SoleRectangle& sole = r.soles_[Index(s)];
    const std::array<Eigen::Vector2d, 4> signs = {Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1),
                                                  Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1)};
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    double zsum = 0.0;
    for (int i = 0; i < 4; ++i) {
      // Corner of the bottom face in the geom frame, then in A.
      const Eigen::Vector3d c_A =
          p_A_G + R_A_G * Eigen::Vector3d(half.x() * signs[i].x(), half.y() * signs[i].y(),
                                          zsign * half.z());
      lo = lo.cwiseMin(c_A.head<2>());
      hi = hi.cwiseMax(c_A.head<2>());
      zsum += c_A.z();
    }
    sole.center_A = 0.5 * (lo + hi);
    sole.half_size = 0.5 * (hi - lo);
    sole.bottom_z_A = 0.25 * zsum;
    for (int i = 0; i < 4; ++i) {
      sole.corners_A[i] =
          Eigen::Vector3d(sole.center_A.x() + signs[i].x() * sole.half_size.x(),
                          sole.center_A.y() + signs[i].y() * sole.half_size.y(), sole.bottom_z_A);
    }
  }
  for (int f = 0; f < kNumFsrs; ++f) {
    const std::string name = Str(kFsrNames[f]);
    const int site = mj_name2id(m, mjOBJ_SITE, name.c_str());
    if (site < 0) return fail("no FSR site '" + name + "'");
    const Side s = r.FsrSide(static_cast<FsrId>(f));
    const int foot = r.foot_body_[Index(s)];
    if (!IsDescendant(m, m->site_bodyid[site], foot)) {
      return fail("FSR site '" + name + "' is not on foot '" + config.foot_bodies[Index(s)] + "'");
    }
    r.fsr_p_A_[f] =
        BodyRotation(d.get(), foot).transpose() *
        (Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site) - BodyPosition(d.get(), foot));
  }

  // ---- mass, keyframe ----------------------------------------------------------------------
  for (int b = 1; b < m->nbody; ++b) {
    if (IsDescendant(m, b, r.torso_body_)) r.total_mass_kg_ += m->body_mass[b];
  }
  if (!(r.total_mass_kg_ > 0.0)) return fail("the robot has no mass");
  const int key =
      config.stand_keyframe.empty() ? -1 : mj_name2id(m, mjOBJ_KEY, config.stand_keyframe.c_str());
  if (key >= 0) {
    r.has_stand_ = true;
    const double* qpos = m->key_qpos + m->nq * key;
    for (int j = 0; j < kNumJoints; ++j) r.stand_q_[j] = qpos[r.qpos_adr_[j]];
    if (r.root_qpos_adr_ >= 0) {
      const double* root = qpos + r.root_qpos_adr_;
      r.stand_p_W_torso_ = Eigen::Vector3d(root[0], root[1], root[2]);
      r.stand_R_W_torso_ =
          Eigen::Quaterniond(root[3], root[4], root[5], root[6]).normalized().toRotationMatrix();
    }
  }
  // ---- the kinematic tree below the torso (kinematics.cc computes FK from it) ---------------
  r.num_mj_bodies_ = m->nbody;
  std::vector<int> tree_index(static_cast<std::size_t>(m->nbody), -1);
  for (int b = r.torso_body_; b < m->nbody; ++b) {
    if (!IsDescendant(m, b, r.torso_body_)) continue;
    KinematicBody k;
    k.mj_body = b;
    if (b != r.torso_body_) {
      k.parent = tree_index[static_cast<std::size_t>(m->body_parentid[b])];
      if (k.parent < 0) return fail("body order: a body below the torso precedes its parent");
      k.p_P_B = Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * b);
      const mjtNum* q = m->body_quat + 4 * b;
      k.R_P_B = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
      const char* name = mj_id2name(m, mjOBJ_BODY, b);
      const std::string body_name = name != nullptr ? name : "#" + std::to_string(b);
      if (m->body_jntnum[b] > 1) {
        return fail("body '" + body_name + "' has more than one joint (one hinge per body)");
      }
      if (m->body_jntnum[b] == 1) {
        const int jnt = m->body_jntadr[b];
        if (m->jnt_type[jnt] != mjJNT_HINGE) {
          return fail("body '" + body_name + "' below the torso has a non-hinge joint");
        }
        int joint = -1;
        for (int j = 0; j < kNumJoints; ++j) {
          if (r.mj_joint_[j] == jnt) joint = j;
        }
        if (joint < 0) return fail("body '" + body_name + "' has a hinge that is not a NAO joint");
        k.joint = joint;
        k.axis_B = Eigen::Map<const Eigen::Vector3d>(m->jnt_axis + 3 * jnt).normalized();
        k.anchor_B = Eigen::Map<const Eigen::Vector3d>(m->jnt_pos + 3 * jnt);
        k.q_ref_rad = m->qpos0[m->jnt_qposadr[jnt]];
      }
      k.axis_P = k.R_P_B * k.axis_B;
      k.anchor_P = k.p_P_B + k.R_P_B * k.anchor_B;
      k.R_P_B_cross = k.R_P_B * Skew(k.axis_B);
      k.R_P_B_outer = k.axis_P * k.axis_B.transpose();
    }
    k.mass_kg = m->body_mass[b];
    k.p_B_com = Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * b);
    const mjtNum* iq = m->body_iquat + 4 * b;
    const Eigen::Matrix3d R_B_I =
        Eigen::Quaterniond(iq[0], iq[1], iq[2], iq[3]).normalized().toRotationMatrix();
    k.I_B_com = R_B_I * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b).asDiagonal() *
                R_B_I.transpose();
    tree_index[static_cast<std::size_t>(b)] = static_cast<int>(r.tree_.size());
    r.tree_.push_back(k);
  }
  for (Side s : {Side::kLeft, Side::kRight}) {
    r.foot_tree_index_[Index(s)] = tree_index[static_cast<std::size_t>(r.foot_body_[Index(s)])];
  }
  for (std::size_t i = 1; i < r.tree_.size(); ++i) {
    const int b = r.tree_[i].mj_body;
    if (IsDescendant(m, r.foot_body_[0], b) || IsDescendant(m, r.foot_body_[1], b)) {
      r.leg_chain_.push_back(static_cast<int>(i));
    } else if (r.tree_[i].joint >= 0) {
      r.non_leg_joints_.push_back(static_cast<JointId>(r.tree_[i].joint));
    }
  }
  return {std::move(model), ""};
}

CoordVector CoordsFromJoints(const RobotModel& model, const JointVector& q) {
  CoordVector x;
  for (int k = 0; k < kNumCoords; ++k) x[k] = q[model.CoordJoints()[k]];
  return x;
}

void JointsFromCoords(const RobotModel& model, const CoordVector& coords, JointVector& q) {
  for (int k = 0; k < kNumCoords; ++k) q[model.CoordJoints()[k]] = coords[k];
  ApplyCoupling(model, q);
}

void ApplyCoupling(const RobotModel& model, JointVector& q) {
  const JointCoupling& c = model.Coupling();
  q[c.slave] = c.multiplier * q[c.master];
}

void ClampToLimits(const RobotModel& model, JointVector& q) {
  for (int j = 0; j < kNumJoints; ++j) {
    const JointLimit& lim = model.Limit(static_cast<JointId>(j));
    q[j] = std::clamp(q[j], lim.lower_rad, lim.upper_rad);
  }
  const JointCoupling& c = model.Coupling();
  q[c.master] = std::clamp(q[c.master], model.CoordLower_rad(0), model.CoordUpper_rad(0));
  ApplyCoupling(model, q);
}

}  // namespace safefall
