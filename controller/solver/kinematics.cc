#include "controller/solver/kinematics.h"

#include <cmath>
#include <limits>

#include "controller/solver/spatial.h"

namespace safefall {
namespace {

// Coupling factor of hinge j on its coordinate: the slave turns multiplier rad per rad.
double CoordFactor(const RobotModel& model, int j) {
  return j == model.Coupling().slave ? model.Coupling().multiplier : 1.0;
}

}  // namespace

Eigen::Isometry3d BasePose::X_W_T() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_W_torso;
  X.translation() = p_W_torso;
  return X;
}

void UpdateKinematics(const RobotModel& model, SolverData& data, const JointVector& q_rad,
                      KinematicsDetail detail) {
  data.q_rad = q_rad;
  data.detail = detail;
  const std::vector<KinematicBody>& tree = model.KinematicTree();
  const std::size_t n = tree.size();

  // Body frames, parents first. A hinge turns its body about the axis through the anchor, and
  // neither the axis nor the anchor moves with it: a_T = R_T_P a_P, o_T = p_T_P + R_T_P o_P,
  // R = R_T_P R_P_B Rot(a, q − q_ref) (Rodrigues, KinematicBody), p = o_T − R o_B. The torso
  // (tree[0]) is the frame T itself.
  auto place = [&](std::size_t i) {
    const KinematicBody& k = tree[i];
    const auto parent = static_cast<std::size_t>(k.parent);
    const Eigen::Matrix3d& R_T_P = data.R_T_body[parent];
    const Eigen::Vector3d& p_T_P = data.p_T_body[parent];
    Eigen::Matrix3d& R = data.R_T_body[i];
    Eigen::Vector3d& p = data.p_T_body[i];
    if (k.joint < 0) {
      R.noalias() = R_T_P * k.R_P_B;
      p = p_T_P + R_T_P * k.p_P_B;
      return;
    }
    const auto j = static_cast<std::size_t>(k.joint);
    const double angle = q_rad[j] - k.q_ref_rad;
    const double c = std::cos(angle), s = std::sin(angle);
    const Eigen::Matrix3d R_P = c * k.R_P_B + s * k.R_P_B_cross + (1.0 - c) * k.R_P_B_outer;
    R.noalias() = R_T_P * R_P;
    data.axis_T[j].noalias() = R_T_P * k.axis_P;
    data.anchor_T[j] = p_T_P + R_T_P * k.anchor_P;
    p = data.anchor_T[j] - R * k.anchor_B;
  };
  data.R_T_body[0].setIdentity();
  data.p_T_body[0].setZero();
  if (detail == KinematicsDetail::kLegFrames) {
    for (int i : model.LegChainTreeIndices()) place(static_cast<std::size_t>(i));
  } else {
    for (std::size_t i = 1; i < n; ++i) place(i);
  }
  for (Side s : {Side::kLeft, Side::kRight}) {
    Eigen::Isometry3d& X = data.X_T_foot[Index(s)];
    const auto i = static_cast<std::size_t>(model.FootTreeIndex(s));
    X.setIdentity();
    X.linear() = data.R_T_body[i];
    X.translation() = data.p_T_body[i];
  }

  if (detail == KinematicsDetail::kLegFrames) {
    // Nothing else is valid: say so with NaN rather than leave the previous configuration's.
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    for (JointId j : model.NonLegJoints()) {
      data.axis_T[j].setConstant(kNaN);
      data.anchor_T[j].setConstant(kNaN);
    }
    data.mass_kg = kNaN;
    data.p_T_com.setConstant(kNaN);
    data.I_T_com.setConstant(kNaN);
    data.valid = true;
    return;
  }

  // Subtree mass, first moment and (kFull) second moment about the torso origin: each body's own
  // terms, then one backward pass (children follow their parents in the tree) accumulates them.
  const bool inertia = detail == KinematicsDetail::kFull;
  for (std::size_t i = n; i-- > 0;) {
    const KinematicBody& k = tree[i];
    const auto b = static_cast<std::size_t>(k.mj_body);
    const Eigen::Matrix3d& R = data.R_T_body[i];
    const Eigen::Vector3d p = BodyCom_T(model, data, i);
    data.subtree_mass_kg[b] = k.mass_kg;
    data.subtree_moment_T[b] = k.mass_kg * p;
    if (inertia) {
      const Eigen::Matrix3d RI = R * k.I_B_com;
      data.subtree_inertia_T[b].noalias() = RI * R.transpose();
      data.subtree_inertia_T[b] += k.mass_kg * PointInertia(p);
    }
  }
  for (std::size_t i = n; i-- > 1;) {
    const auto b = static_cast<std::size_t>(tree[i].mj_body);
    const auto up =
        static_cast<std::size_t>(tree[static_cast<std::size_t>(tree[i].parent)].mj_body);
    data.subtree_mass_kg[up] += data.subtree_mass_kg[b];
    data.subtree_moment_T[up] += data.subtree_moment_T[b];
    if (inertia) data.subtree_inertia_T[up] += data.subtree_inertia_T[b];
  }
  const auto ut = static_cast<std::size_t>(model.TorsoBody());
  data.mass_kg = data.subtree_mass_kg[ut];
  data.p_T_com = data.subtree_moment_T[ut] / data.mass_kg;
  data.I_T_com =
      inertia
          ? Eigen::Matrix3d(data.subtree_inertia_T[ut] - data.mass_kg * PointInertia(data.p_T_com))
          : Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  data.valid = true;
}

void EnsureKinematics(const RobotModel& model, SolverData& data, const JointVector& q_rad,
                      KinematicsDetail detail) {
  if (data.valid && data.detail >= detail && data.q_rad == q_rad) return;
  UpdateKinematics(model, data, q_rad, detail);
}

const Eigen::Isometry3d& FootPose_T(const SolverData& data, Side side) {
  return data.X_T_foot[Index(side)];
}

Eigen::Isometry3d FootPose_W(const SolverData& data, Side side, const BasePose& base) {
  return base.X_W_T() * data.X_T_foot[Index(side)];
}

LegJacobian ComputeLegJacobian(const RobotModel& model, const SolverData& data, Side side) {
  LegJacobian J;
  const Eigen::Vector3d p = data.X_T_foot[Index(side)].translation();
  const auto& joints = model.LegJoints(side);
  for (int i = 0; i < 6; ++i) {
    const int j = joints[i];
    const double f = CoordFactor(model, j);
    const Eigen::Vector3d& a = data.axis_T[j];
    J.block<3, 1>(0, i) = f * a.cross(p - data.anchor_T[j]);
    J.block<3, 1>(3, i) = f * a;
  }
  return J;
}

FootToFootJacobian ComputeFootToFootJacobian(const RobotModel& model, const SolverData& data) {
  FootToFootJacobian J = FootToFootJacobian::Zero();
  const LegJacobian J_L = ComputeLegJacobian(model, data, Side::kLeft);
  const LegJacobian J_R = ComputeLegJacobian(model, data, Side::kRight);
  for (int i = 0; i < 6; ++i) {
    J.col(model.LegCoords(Side::kRight)[i]) += J_R.col(i);  // Eq. 4: [J_R  −J_L]
    J.col(model.LegCoords(Side::kLeft)[i]) -= J_L.col(i);
  }
  return J;
}

const Eigen::Vector3d& Com_T(const SolverData& data) { return data.p_T_com; }

Eigen::Vector3d Com_W(const SolverData& data, const BasePose& base) {
  return base.p_W_torso + base.R_W_torso * data.p_T_com;
}

ComJacobian ComputeComJacobian(const RobotModel& model, const SolverData& data, Root root) {
  ComJacobian J = ComJacobian::Zero();
  const double M = data.mass_kg;
  const Eigen::Vector3d first_moment = M * data.p_T_com;
  for (int j = 0; j < kNumJoints; ++j) {
    const JointId jid = static_cast<JointId>(j);
    const auto b = static_cast<std::size_t>(model.JointBody(jid));
    const Eigen::Vector3d& a = data.axis_T[j];
    const Eigen::Vector3d& o = data.anchor_T[j];
    const bool on_stance_chain =
        (root == Root::kLeftFoot && model.JointMovesFoot(jid, Side::kLeft)) ||
        (root == Root::kRightFoot && model.JointMovesFoot(jid, Side::kRight));
    // Moving part D: the subtree below the hinge, or (re-rooted) everything else turning by −q.
    // ṗ_com = (M_D / M) a × (c_D − o) = a × (first moment of D − M_D o) / M.
    Eigen::Vector3d col;
    if (!on_stance_chain) {
      col = a.cross(data.subtree_moment_T[b] - data.subtree_mass_kg[b] * o) / M;
    } else {
      const double M_D = M - data.subtree_mass_kg[b];
      col = -a.cross(first_moment - data.subtree_moment_T[b] - M_D * o) / M;
    }
    J.col(model.CoordOfJoint(jid)) += CoordFactor(model, j) * col;
  }
  return J;
}

Eigen::Vector3d ComVelocity_W(const RobotModel& model, const SolverData& data, const BasePose& base,
                              const Eigen::Vector3d& v_W_torso,
                              const Eigen::Vector3d& omega_W_torso, const JointVector& qdot_rad_s) {
  Eigen::Vector3d v_T = Eigen::Vector3d::Zero();
  for (int j = 0; j < kNumJoints; ++j) {
    const auto b = static_cast<std::size_t>(model.JointBody(static_cast<JointId>(j)));
    v_T += data.axis_T[j].cross(data.subtree_moment_T[b] -
                                data.subtree_mass_kg[b] * data.anchor_T[j]) *
           qdot_rad_s[j];
  }
  v_T /= data.mass_kg;
  const Eigen::Vector3d r_W = base.R_W_torso * data.p_T_com;
  return v_W_torso + omega_W_torso.cross(r_W) + base.R_W_torso * v_T;
}

}  // namespace safefall
