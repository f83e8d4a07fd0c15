#include "controller/solver/kinematics.h"

#include <mujoco/mujoco.h>

namespace safefall {
namespace {

using Matrix3Row = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// |p|²E − p pᵀ
Eigen::Matrix3d PointInertia(const Eigen::Vector3d& p) {
  return p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose();
}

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

void UpdateKinematics(const RobotModel& model, SolverData& data, const JointVector& q_rad) {
  const mjModel* m = model.Mj();
  mjData* d = data.Mj();
  for (int j = 0; j < kNumJoints; ++j)
    d->qpos[model.JointQposAdr(static_cast<JointId>(j))] = q_rad[j];
  mj_kinematics(m, d);
  data.q_rad = q_rad;

  // Everything relative to the torso frame (the identity when the torso has a free root).
  const int torso = model.TorsoBody();
  const Eigen::Matrix3d R_W_T = Eigen::Map<const Matrix3Row>(d->xmat + 9 * torso);
  const Eigen::Vector3d p_W_T = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * torso);
  const Eigen::Matrix3d R_T_W = R_W_T.transpose();

  for (int j = 0; j < kNumJoints; ++j) {
    const int id = model.JointMjId(static_cast<JointId>(j));
    data.axis_T[j] = R_T_W * Eigen::Map<const Eigen::Vector3d>(d->xaxis + 3 * id);
    data.anchor_T[j] = R_T_W * (Eigen::Map<const Eigen::Vector3d>(d->xanchor + 3 * id) - p_W_T);
  }
  for (Side s : {Side::kLeft, Side::kRight}) {
    const int b = model.FootBody(s);
    Eigen::Isometry3d& X = data.X_T_foot[Index(s)];
    X.setIdentity();
    X.linear() = R_T_W * Eigen::Map<const Matrix3Row>(d->xmat + 9 * b);
    X.translation() = R_T_W * (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * b) - p_W_T);
  }

  // Subtree mass, first moment and second moment about the torso origin (children have larger
  // ids than their parents in MuJoCo, so one backward pass accumulates them).
  for (int b = m->nbody - 1; b >= torso; --b) {
    const auto ub = static_cast<std::size_t>(b);
    if (m->body_rootid[b] != torso) continue;
    const double mass = m->body_mass[b];
    const Eigen::Vector3d p = R_T_W * (Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b) - p_W_T);
    const Eigen::Matrix3d R = R_T_W * Eigen::Map<const Matrix3Row>(d->ximat + 9 * b);
    const Eigen::Vector3d inertia_diag = Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b);
    data.subtree_mass_kg[ub] = mass;
    data.subtree_moment_T[ub] = mass * p;
    data.subtree_inertia_T[ub] =
        R * inertia_diag.asDiagonal() * R.transpose() + mass * PointInertia(p);
  }
  for (int b = m->nbody - 1; b > torso; --b) {
    if (m->body_rootid[b] != torso) continue;
    const auto ub = static_cast<std::size_t>(b);
    const auto up = static_cast<std::size_t>(m->body_parentid[b]);
    data.subtree_mass_kg[up] += data.subtree_mass_kg[ub];
    data.subtree_moment_T[up] += data.subtree_moment_T[ub];
    data.subtree_inertia_T[up] += data.subtree_inertia_T[ub];
  }
  const auto ut = static_cast<std::size_t>(torso);
  data.mass_kg = data.subtree_mass_kg[ut];
  data.p_T_com = data.subtree_moment_T[ut] / data.mass_kg;
  data.I_T_com = data.subtree_inertia_T[ut] - data.mass_kg * PointInertia(data.p_T_com);
  data.valid = true;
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
